"""Twin scenes for the detector: the robot's D435i view of a few cans, rendered by PyBullet
exactly as bullet_world publishes it (424x240, 42 degrees vertical, depth in millimetres),
passed through the real detector core (the detect_frame tool built with the workspace), and
the detections put back into the world frame to compare with the physics' truth."""
from __future__ import annotations

import json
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
    clearly_empty: List[bool]  # per candidate asked about, as onboard_detector judges absence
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


def look(twin: Twin, tool: str, candidates: Sequence[Tuple[str, float, float]] = (),
         camera: Camera = D435) -> Frame:
    """What the detector makes of the robot's view; each candidate (class, x, y) is judged
    for a verified absence."""
    position, forward, up = twin.optical_pose("camera_color_optical_frame")
    rgb, depth = twin.render(camera, position, forward, up, depth=True)
    f = camera.fy
    cx, cy = camera.principal_point
    right, down = np.cross(forward, up), -up
    rotation = np.stack([right, down, forward], axis=1)  # world from optical
    pose = [f"{v:.9f}" for v in list(rotation.flatten()) + list(position)]
    asked = [item for cls, x, y in candidates for item in ("--candidate", cls, str(x), str(y))]
    with tempfile.TemporaryDirectory() as folder:
        colour_path, depth_path = f"{folder}/colour.png", f"{folder}/depth.png"
        cv2.imwrite(colour_path, cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
        cv2.imwrite(depth_path, np.round(depth * 1000.0).astype(np.uint16))
        result = subprocess.run([tool, CLASSES, str(f), str(f), str(cx), str(cy), colour_path,
                                 depth_path, "--world-from-camera", *pose, *asked],
                                check=True, capture_output=True, text=True)
    out = json.loads(result.stdout)
    seen = [Seen(d["class"], position + rotation @ np.asarray(d["position"]), d["diameter"],
                 d["lying_yaw"]) for d in out["detections"]]
    return Frame(seen, out["rejections"], [a["clearly_empty"] for a in out["absence"]], rgb)


def axis_point(twin: Twin, name: str) -> np.ndarray:
    """The truth the detector's position stands for: the point on the can's axis at the
    height of its centre."""
    return twin.can_pose(name)[0]
