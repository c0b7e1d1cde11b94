"""Ground-plane projection and blob detection of the Tello bridge, without ROS."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "adm_drone_bridge"))
from adm_drone.detection import detect_blobs, ground_point, load_classes, to_ground  # noqa: E402

K = np.array([[250.0, 0, 160], [0, 250.0, 120], [0, 0, 1]])
R = np.diag([1.0, -1.0, -1.0])      # looking straight down
T = np.array([1.0, 0.5, 1.5])


def test_the_principal_point_lands_below_the_camera():
    assert np.allclose(ground_point(160, 120, K, R, T), [1.0, 0.5, 0.0])


def test_a_pixel_off_centre_by_hand():
    # u = 160 + 50: ray (0.2, 0, 1) in the optical frame -> map (0.2, 0, -1); from 1.5 m up
    # it meets the floor 0.3 m along map x.
    assert np.allclose(ground_point(210, 120, K, R, T), [1.3, 0.5, 0.0])
    # v = 120 + 25: optical y is map -y, so 0.15 m towards -y
    assert np.allclose(ground_point(160, 145, K, R, T), [1.0, 0.35, 0.0])


def test_a_ray_above_the_horizon_has_no_ground_point():
    assert ground_point(160, 120, K, np.eye(3), T) is None  # looking up


def test_detection_localizes_a_can_and_rejects_a_wrong_size():
    sys.path.insert(0, str(ROOT / "scripts"))
    import make_perception_bags as bags
    classes, tolerance = load_classes(str(ROOT / "config" / "perception_classes.yaml"))
    results = {}
    rejected = []
    for blob in detect_blobs(bags.render(), classes):
        detection, reason = to_ground(blob, K, R, T, tolerance)
        if detection is None:
            rejected.append(reason)
        else:
            results[detection.cls] = detection
    assert rejected == ["wrong_size"]
    assert math.hypot(results["red_can"].x - 0.8, results["red_can"].y - 0.3) < 0.01
    assert math.hypot(results["blue_can"].x - 1.3, results["blue_can"].y - 0.7) < 0.01
    assert abs(results["red_can"].diameter - 0.066) < 0.015
    assert results["blue_can"].confidence >= 0.55
