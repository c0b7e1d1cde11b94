"""Twin scenes for the detector: the robot's D435i view of a few cans, rendered by PyBullet
exactly as bullet_world publishes it (424x240, 42 degrees vertical, depth in millimetres),
passed through the real detector core (the detect_frame tool built with the workspace), and
the detections put back into the world frame to compare with the physics' truth."""
from __future__ import annotations

import json
import math
import os
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import cv2
import numpy as np

from adm_sim.twin import Camera, CanSpec, Twin, TwinConfig

ROOT = Path(__file__).resolve().parents[2]
URDF = str(ROOT / "sim" / "urdf" / "jetrover_twin.urdf")
CLASSES = str(ROOT / "config" / "perception_classes.yaml")
D435 = Camera(424, 240, 42.0, near=0.1, far=6.0)  # bullet_world's default D435i mode


def detect_frame_tool() -> Optional[str]:
    """The built tool: $ADM_WS (or .ws) devel space."""
    workspace = Path(os.environ.get("ADM_WS", ROOT / ".ws"))
    tool = workspace / "devel" / "lib" / "adm" / "detect_frame"
    return str(tool) if tool.exists() else None


@dataclass
class Seen:
    cls: str
    world: np.ndarray  # on the can's axis, map frame
    diameter: float
    lying_yaw: Optional[float]  # the axis's yaw in map while it lies on its side, else None


@dataclass
class Frame:
    detections: List[Seen]
    rejections: List[str]
    seen_empty: List[bool]  # per candidate asked about, as onboard_detector judges absence
    rgb: np.ndarray


def light(level: float = 1.0, colour: Sequence[float] = (1.0, 1.0, 1.0),
          direction: Sequence[float] = (0.3, 0.2, 1.0)) -> dict:
    return {"light": level, "light_colour": tuple(colour), "light_direction": tuple(direction)}


def make_twin(cans: Sequence[CanSpec], obstacles: Sequence[Tuple[float, float, float]] = (),
              **lighting) -> Twin:
    twin = Twin(TwinConfig(cans=list(cans), obstacles=list(obstacles), **lighting), URDF)
    for _ in range(60):  # half a second: the arm settles and the cans rest on the floor
        twin.step()
    return twin


def add_box(twin: Twin, half: Sequence[float], position: Sequence[float],
            rgba: Sequence[float] = (0.55, 0.55, 0.55, 1.0)) -> None:
    twin._box(list(half), list(position), list(rgba))  # pylint: disable=protected-access


@dataclass
class View:
    rgb: np.ndarray
    depth: np.ndarray      # metres
    rotation: np.ndarray   # world from optical
    position: np.ndarray


def view(twin: Twin, camera: Camera = D435, turn: float = 0.0) -> View:
    """The robot's camera view, turned `turn` radians about the vertical through the camera
    (as when the robot turns in place)."""
    position, forward, up = twin.optical_pose("camera_color_optical_frame")
    c, s = math.cos(turn), math.sin(turn)
    yaw = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    forward, up = yaw @ forward, yaw @ up
    rgb, depth = twin.render(camera, position, forward, up, depth=True)
    right, down = np.cross(forward, up), -up
    return View(rgb, depth, np.stack([right, down, forward], axis=1), position)


def pose_arguments(v: View) -> List[str]:
    return [f"{x:.9f}" for x in list(v.rotation.flatten()) + list(v.position)]


def look(twin: Twin, tool: str, candidates: Sequence[Tuple[str, float, float]] = (),
         camera: Camera = D435, turn: float = 0.0, priors: Sequence[View] = ()) -> Frame:
    """What the detector makes of the robot's view; each candidate (class, x, y) is judged
    for a verified absence, on the depth of the `priors` (views taken before) and this one."""
    now = view(twin, camera, turn)
    f = camera.fy
    cx, cy = camera.principal_point
    asked = [item for cls, x, y in candidates for item in ("--candidate", cls, str(x), str(y))]
    with tempfile.TemporaryDirectory() as folder:
        colour_path, depth_path = f"{folder}/colour.png", f"{folder}/depth.png"
        cv2.imwrite(colour_path, cv2.cvtColor(now.rgb, cv2.COLOR_RGB2BGR))
        cv2.imwrite(depth_path, np.round(now.depth * 1000.0).astype(np.uint16))
        before = []
        for i, prior in enumerate(priors):
            path = f"{folder}/prior{i}.png"
            cv2.imwrite(path, np.round(prior.depth * 1000.0).astype(np.uint16))
            before += ["--prior", path, *pose_arguments(prior)]
        result = subprocess.run([tool, CLASSES, str(f), str(f), str(cx), str(cy), colour_path,
                                 depth_path, "--world-from-camera", *pose_arguments(now), *asked,
                                 *before],
                                check=True, capture_output=True, text=True)
    out = json.loads(result.stdout)
    seen = [Seen(d["class"], now.position + now.rotation @ np.asarray(d["position"]),
                 d["diameter"], d["lying_yaw"]) for d in out["detections"]]
    return Frame(seen, out["rejections"], [a["seen_empty"] for a in out["absence"]], now.rgb)


def axis_point(twin: Twin, name: str) -> np.ndarray:
    """The truth the detector's position stands for: the point on the can's axis at the
    height of its centre."""
    return twin.can_pose(name)[0]
