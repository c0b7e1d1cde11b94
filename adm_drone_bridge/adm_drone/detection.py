"""Colour-blob detection and ground-plane projection for the Tello camera. ROS-free."""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import cv2
import numpy as np
import yaml


@dataclass
class ColourClass:
    name: str
    ranges: List[Tuple[Tuple[int, int, int], Tuple[int, int, int]]]
    diameter: float
    height: float = 0.0  # of an upright cylinder; 0: a flat object


@dataclass
class DetectionConfig:
    """config/perception_classes.yaml, read as onboard_detector's loadDetectorConfig reads it,
    with the drone's own smallest blob (min_area_aerial)."""
    classes: List[ColourClass]
    size_tolerance: float = 0.5
    relative_value_floor: float = 0.3
    min_value: int = 12
    white_patch_share: float = 0.05
    max_white_gain: float = 3.0
    min_area: float = 12.0


@dataclass
class Blob:
    cls: ColourClass
    u: float          # centroid, pixels
    v: float
    area: float       # pixels
    fill: float       # area / enclosing-circle area: 1 for a disc
    at_border: bool = False  # touches the frame's edge: part of the can may lie outside it


@dataclass
class GroundDetection:
    cls: str
    x: float
    y: float
    diameter: float   # metres: the object's diameter that the silhouette implies
    confidence: float


def load_detection_config(path: str) -> DetectionConfig:
    with open(path, encoding="utf-8") as f:
        table = yaml.safe_load(f)
    classes = []
    for c in table["classes"]:
        ranges = [tuple(map(tuple, c["hsv"]))]
        if "hsv_wrap" in c:
            ranges.append(tuple(map(tuple, c["hsv_wrap"])))
        classes.append(ColourClass(c["name"], ranges, float(c["diameter"]),
                                   float(c.get("height", 0.0))))
    defaults = DetectionConfig(classes)
    return DetectionConfig(
        classes,
        size_tolerance=float(table.get("size_tolerance", defaults.size_tolerance)),
        relative_value_floor=float(table.get("relative_value_floor",
                                             defaults.relative_value_floor)),
        min_value=int(table.get("min_value", defaults.min_value)),
        white_patch_share=float(table.get("white_patch_share", defaults.white_patch_share)),
        max_white_gain=float(table.get("max_white_gain", defaults.max_white_gain)),
        min_area=float(table.get("min_area_aerial", defaults.min_area)))


def white_patch_gains(bgr: np.ndarray, share: float = 0.05, max_gain: float = 3.0) -> np.ndarray:
    """Per-channel (B, G, R) gains by the white-patch rule on the scene's neutral surfaces, as
    onboard_detector's whitePatchGains: the illuminant is the mean colour of the brightest
    `share` (by their largest channel) of the less saturated half of the pixels, and each
    weaker channel is raised to match the strongest, by at most `max_gain`. A warm room then
    no longer turns a brown object red; under white light the gains stay near 1."""
    hsv = cv2.cvtColor(bgr, cv2.COLOR_BGR2HSV)
    saturation, value = hsv[..., 1], hsv[..., 2]
    neutral = saturation <= np.quantile(saturation, 0.5)
    brightest = neutral & (value >= np.quantile(value[neutral], 1.0 - share))
    illuminant = bgr[brightest].reshape(-1, 3).mean(axis=0)
    strongest = illuminant.max()
    if strongest <= 0:
        return np.ones(3)
    with np.errstate(divide="ignore"):
        return np.where(illuminant > 0, np.minimum(max_gain, strongest / illuminant), max_gain)


def adaptive_value_floor(configured: int, bright_level: float, relative: float = 0.3,
                         minimum: int = 12) -> int:
    """The V floor to segment with, as onboard_detector's adaptiveValueFloor: the configured
    one, lowered in a dim scene to `relative` of its bright level (the 90th-percentile V),
    never below `minimum`."""
    return min(configured, max(minimum, int(round(relative * bright_level))))


def touches_border(x: int, y: int, w: int, h: int, width: int, height: int) -> bool:
    """Whether a bounding box (x, y, w, h) reaches the edge of a width x height frame. A can
    cut by the frame's edge has its visible centroid shifted inward of the can's."""
    return x <= 0 or y <= 0 or x + w >= width or y + h >= height


def detect_blobs(bgr: np.ndarray, config: DetectionConfig,
                 classes: Optional[Sequence[ColourClass]] = None) -> List[Blob]:
    """Connected regions of each class's colour (all of config's, or `classes`), of at least
    config.min_area pixels, after white balance and with each range's V floor lowered in a dim
    scene (the onboard detector's rules): a warm room or a dim one would otherwise shift or
    cut every can's colour."""
    gains = white_patch_gains(bgr, config.white_patch_share, config.max_white_gain)
    balanced = np.clip(bgr.astype(np.float32) * gains, 0, 255).astype(np.uint8)
    hsv = cv2.cvtColor(balanced, cv2.COLOR_BGR2HSV)
    bright = float(np.quantile(hsv[..., 2], 0.9))
    blobs = []
    for cls in config.classes if classes is None else classes:
        mask = np.zeros(hsv.shape[:2], np.uint8)
        for low, high in cls.ranges:
            floor = adaptive_value_floor(int(low[2]), bright, config.relative_value_floor,
                                         config.min_value)
            low = (low[0], low[1], floor)
            mask |= cv2.inRange(hsv, np.array(low, np.uint8), np.array(high, np.uint8))
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        for contour in contours:
            area = cv2.contourArea(contour)
            if area < config.min_area:
                continue
            m = cv2.moments(contour)
            (_, _), radius = cv2.minEnclosingCircle(contour)
            fill = area / max(1e-9, np.pi * radius * radius)
            x, y, w, h = cv2.boundingRect(contour)
            blobs.append(Blob(cls, m["m10"] / m["m00"], m["m01"] / m["m00"], area, min(1.0, fill),
                              touches_border(x, y, w, h, bgr.shape[1], bgr.shape[0])))
    return blobs


def pixel_ray(u: float, v: float, K: np.ndarray) -> np.ndarray:
    """Unit ray through pixel (u, v) in the optical frame (z forward, x right, y down)."""
    ray = np.array([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], 1.0])
    return ray / np.linalg.norm(ray)


def ground_point(u: float, v: float, K: np.ndarray, R: np.ndarray, t: np.ndarray,
                 ground_z: float = 0.0) -> Optional[np.ndarray]:
    """Where the ray through (u, v) meets the plane z = ground_z of map; R, t map the optical
    frame into map. None when the ray does not point down to the plane."""
    direction = R @ pixel_ray(u, v, K)
    if direction[2] >= -1e-6:
        return None
    s = (ground_z - t[2]) / direction[2]
    return t + s * direction if s > 0 else None


def ray_passes_near(origin: np.ndarray, direction: np.ndarray, point: np.ndarray,
                    radius: float) -> bool:
    """Whether the ray from `origin` along `direction` passes within `radius` of `point`, in
    front of the origin."""
    unit = direction / np.linalg.norm(direction)
    along = float((point - origin) @ unit)
    if along <= 0.0:
        return False
    return float(np.linalg.norm(point - origin - along * unit)) <= radius


Pose = Tuple[np.ndarray, np.ndarray]  # a camera's rotation and position in the map


def ground_shift(u: float, v: float, K: np.ndarray, height: float, newer: Pose,
                 older: Pose) -> float:
    """How far the ground point of pixel (u, v), on the plane at `height` (where to_ground puts
    an object of that height: half way up), moves between two camera poses (R, t): the error
    of a frame taken at one of them but placed at the other. Infinite when either ray misses
    the plane."""
    a = ground_point(u, v, K, newer[0], newer[1], ground_z=height / 2.0)
    b = ground_point(u, v, K, older[0], older[1], ground_z=height / 2.0)
    if a is None or b is None:
        return float("inf")
    return float(np.linalg.norm(a[:2] - b[:2]))


def expected_silhouette_diameter(diameter: float, height: float, tilt: float) -> float:
    """The diameter of the disc with the area of an upright cylinder seen `tilt` radians from
    straight down: its top, an ellipse of area pi/4 d^2 cos(tilt), and its side, d h sin(tilt).
    Straight down it is d; at 45 degrees a can of 0.066 x 0.12 m looks 1.53 times as wide."""
    area = np.pi / 4.0 * diameter ** 2 * np.cos(tilt) + diameter * height * np.sin(tilt)
    return float(2.0 * np.sqrt(area / np.pi))


def to_ground(blob: Blob, K: np.ndarray, R: np.ndarray, t: np.ndarray,
              size_tolerance: float) -> Tuple[Optional[GroundDetection], str]:
    """Project a blob onto the ground; reject it with a reason when its size is wrong. The
    centroid's ray meets the plane at half the object's height (the middle of what is seen,
    from straight down to a side view), and the size check expects the silhouette an upright
    cylinder has at the ray's tilt."""
    direction = R @ pixel_ray(blob.u, blob.v, K)
    centre = ground_point(blob.u, blob.v, K, R, t, ground_z=blob.cls.height / 2.0)
    if centre is None:
        return None, "above_horizon"
    tilt = float(np.arccos(np.clip(-direction[2], -1.0, 1.0)))
    # Metric size from the pixel area at the blob's range.
    distance = float(np.linalg.norm(centre - t))
    pixels = 2.0 * np.sqrt(blob.area / np.pi)
    seen = pixels * distance / K[0, 0]
    ratio = seen / expected_silhouette_diameter(blob.cls.diameter, blob.cls.height, tilt)
    if abs(ratio - 1.0) > size_tolerance:
        return None, "wrong_size"
    confidence = float(np.clip(0.55 + 0.4 * blob.fill * (1.0 - abs(ratio - 1.0)), 0.0, 0.95))
    return GroundDetection(blob.cls.name, float(centre[0]), float(centre[1]),
                           blob.cls.diameter * ratio, confidence), ""
