"""Camera calibration files in camera_info_manager's YAML format (what
camera_calibration's cameracalibrator writes and camera_info_manager reads): image_width,
image_height, camera_name, camera_matrix, distortion_model, distortion_coefficients,
rectification_matrix, projection_matrix, each matrix as {rows, cols, data}.

camera_info_manager is C++ only in Debian (libcamera-info-manager-dev) and its Python port is
not packaged, so this reads the documented format with PyYAML."""
from __future__ import annotations

import os
import stat
from typing import Any, Dict, List

import yaml
from sensor_msgs.msg import CameraInfo

MAX_BYTES = 1 << 20  # a calibration is a few hundred bytes; refuse anything huge unread


class CalibrationError(ValueError):
    """The calibration file cannot be used; the message names the file and the reason."""


def _matrix(doc: Dict[str, Any], key: str, rows: int, cols: int, path: str) -> List[float]:
    node = doc.get(key)
    if not isinstance(node, dict) or not isinstance(node.get("data"), list):
        raise CalibrationError(f"{path}: `{key}` must be a map with rows, cols and data")
    data = node["data"]
    if node.get("rows", rows) != rows or node.get("cols", cols) != cols or len(data) != rows * cols:
        raise CalibrationError(f"{path}: `{key}` must be {rows} x {cols}")
    try:
        values = [float(v) for v in data]
    except (TypeError, ValueError):
        raise CalibrationError(f"{path}: `{key}` holds a value that is not a number") from None
    if not all(v == v and abs(v) != float("inf") for v in values):
        raise CalibrationError(f"{path}: `{key}` holds a value that is not finite")
    return values


def load_calibration(url: str) -> CameraInfo:
    """A CameraInfo from a calibration file (a path, or a file:// URL as camera_info_url)."""
    path = url[len("file://"):] if url.startswith("file://") else url
    try:
        info = os.stat(path)
    except OSError as error:
        raise CalibrationError(f"{path}: {error.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise CalibrationError(f"{path}: not a regular file (a FIFO or a device is refused)")
    if info.st_size > MAX_BYTES:
        raise CalibrationError(f"{path}: {info.st_size} bytes, more than a calibration holds")
    try:
        with open(path, "rb") as f:
            doc = yaml.safe_load(f.read(MAX_BYTES).decode("utf-8"))
    except UnicodeDecodeError:
        raise CalibrationError(f"{path}: not UTF-8 text") from None
    except yaml.YAMLError as error:
        raise CalibrationError(f"{path}: not YAML ({error})") from None
    if not isinstance(doc, dict):
        raise CalibrationError(f"{path}: not a camera_info_manager calibration")
    msg = CameraInfo()
    try:
        msg.width, msg.height = int(doc["image_width"]), int(doc["image_height"])
    except (KeyError, TypeError, ValueError):
        raise CalibrationError(f"{path}: image_width and image_height must be integers") from None
    if msg.width <= 0 or msg.height <= 0:
        raise CalibrationError(f"{path}: the image size must be positive")
    msg.K = _matrix(doc, "camera_matrix", 3, 3, path)
    if msg.K[0] <= 0 or msg.K[4] <= 0:
        raise CalibrationError(f"{path}: the focal lengths must be positive")
    msg.distortion_model = str(doc.get("distortion_model", "plumb_bob"))
    if msg.distortion_model not in ("plumb_bob", "rational_polynomial"):
        raise CalibrationError(f"{path}: distortion_model {msg.distortion_model} is not supported")
    coefficients = doc.get("distortion_coefficients", {"rows": 1, "cols": 5, "data": [0.0] * 5})
    count = len(coefficients.get("data", [])) if isinstance(coefficients, dict) else 0
    msg.D = _matrix({"d": coefficients}, "d", 1, count, path) if count else []
    msg.R = _matrix(doc, "rectification_matrix", 3, 3, path) if "rectification_matrix" in doc else [
        1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.P = _matrix(doc, "projection_matrix", 3, 4, path) if "projection_matrix" in doc else [
        msg.K[0], 0.0, msg.K[2], 0.0, 0.0, msg.K[4], msg.K[5], 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg
