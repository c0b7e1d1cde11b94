"""Ground-plane projection and blob detection of the Tello bridge, without ROS."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
from adm_drone.detection import (adaptive_value_floor, detect_blobs, ground_point,  # noqa: E402
                                 ground_shift,
                                 touches_border,
                                 load_detection_config, pixel_ray, ray_passes_near, to_ground,
                                 white_patch_gains)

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


def test_a_line_of_sight_through_the_gripper_is_the_held_can():
    # The drone at (1, 0.5, 1.5) looking straight down; the gripper holds a can 0.34 m up at
    # (1.3, 0.5): 1.16 m below the camera and 0.3 m across. Pixel u = 160 + du has the map
    # ray (du / 250, 0, -1), so du = 250 * 0.3 / 1.16 = 64.66 px looks through the gripper.
    gripper = np.array([1.3, 0.5, 0.34])
    du = 250 * 0.3 / 1.16
    assert ray_passes_near(T, R @ pixel_ray(160 + du, 120, K), gripper, 0.1)
    # Projected to the floor, that blob is a can at x = 1 + 1.5 * 0.3 / 1.16 = 1.388, which
    # is not there.
    assert np.allclose(ground_point(160 + du, 120, K, R, T), [1.388, 0.5, 0.0], atol=1e-3)
    # 40 px further out the ray passes 1.16 * 40 / 250 = 0.186 m beside the gripper at its
    # height, 0.186 * cos(atan(104.66 / 250)) = 0.171 m from it: another can.
    assert not ray_passes_near(T, R @ pixel_ray(160 + du + 40, 120, K), gripper, 0.1)
    assert ray_passes_near(T, R @ pixel_ray(160 + du + 40, 120, K), gripper, 0.175)
    # A gripper behind the camera is never on its line of sight.
    assert not ray_passes_near(T, -(R @ pixel_ray(160 + du, 120, K)), gripper, 0.1)


def test_the_ground_shift_of_a_frame_whose_moment_is_uncertain_by_hand():
    # A can 0.12 m high is placed on the plane z = 0.06. The drone 0.1 m further along x a
    # moment earlier: every ground point moves 0.1 m.
    assert ground_shift(160, 120, K, 0.12, (R, T), (R, T + [0.1, 0, 0])) == pytest.approx(0.1)
    # Turned 90 degrees about the vertical: the point straight below stays where it is ...
    yaw = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert ground_shift(160, 120, K, 0.12, (R, T), (yaw @ R, T)) == pytest.approx(0.0)
    # ... and u = 160 + 50, the map ray (0.2, 0, -1), meets z = 0.06 at 1.44 * 0.2 = 0.288 m
    # along x; turned, along y: sqrt(2) * 0.288 = 0.407 m apart.
    assert ground_shift(210, 120, K, 0.12, (R, T), (yaw @ R, T)) == pytest.approx(0.288 * 2 ** 0.5)
    # A pose looking up has no ground point: the shift is unbounded.
    assert ground_shift(160, 120, K, 0.12, (R, T), (np.eye(3), T)) == float("inf")


def test_a_ray_above_the_horizon_has_no_ground_point():
    assert ground_point(160, 120, K, np.eye(3), T) is None  # looking up


def test_detection_localizes_a_can_and_rejects_a_wrong_size():
    sys.path.insert(0, str(ROOT / "scripts"))
    import make_perception_bags as bags
    config = load_detection_config(str(ROOT / "config" / "perception_classes.yaml"))
    results = {}
    rejected = []
    for blob in detect_blobs(bags.render(), config):
        detection, reason = to_ground(blob, K, R, T, config.size_tolerance)
        if detection is None:
            rejected.append(reason)
        else:
            results[detection.cls] = detection
    assert rejected == ["wrong_size"]
    assert math.hypot(results["red_can"].x - 0.8, results["red_can"].y - 0.3) < 0.01
    assert math.hypot(results["blue_can"].x - 1.3, results["blue_can"].y - 0.7) < 0.01
    assert abs(results["red_can"].diameter - 0.066) < 0.015
    assert results["blue_can"].confidence >= 0.55


def forward_camera(pitch_deg: float) -> np.ndarray:
    """The Tello's forward camera looking along map +x, pitched down: columns are the optical
    x (right), y (down) and z (forward) axes in map."""
    p = math.radians(pitch_deg)
    x = np.array([0.0, -1.0, 0.0])
    z = np.array([math.cos(p), 0.0, -math.sin(p)])
    return np.column_stack([x, np.cross(z, x), z])


def test_expected_silhouette_by_hand():
    from adm_drone.detection import expected_silhouette_diameter
    assert math.isclose(expected_silhouette_diameter(0.066, 0.12, 0.0), 0.066)
    # 45 degrees: pi/4 * 0.066^2 * 0.7071 + 0.066 * 0.12 * 0.7071 = 0.0080192 m^2
    assert math.isclose(expected_silhouette_diameter(0.066, 0.12, math.pi / 4),
                        2 * math.sqrt(0.0080192 / math.pi), rel_tol=1e-4)


def test_tilted_forward_views_localize_upright_cans():
    """A forward camera pitched 30-90 degrees down from 2 m, 960 x 720 (the Tello's size):
    the silhouette of an upright can is checked at the view's tilt and its centroid meets
    the plane at half the can's height."""
    sys.path.insert(0, str(ROOT / "scripts"))
    import make_perception_bags as bags
    config = load_detection_config(str(ROOT / "config" / "perception_classes.yaml"))
    K = np.array([[550.0, 0, 480], [0, 550.0, 360], [0, 0, 1]])
    for pitch in (30, 45, 60, 90):
        R_map_opt = forward_camera(pitch) if pitch < 90 else np.diag([1.0, -1.0, -1.0])
        camera = np.array([0.0, 0.5, 2.0])
        ahead = 2.0 / math.tan(math.radians(pitch)) if pitch < 90 else 0.0
        truth = {"red_can": (ahead - 0.15, 0.40), "blue_can": (ahead + 0.2, 0.75)}
        cans = [(cls.split("_")[0], xy, 0.066) for cls, xy in truth.items()]
        image = bags.render_view(K, R_map_opt, camera, 960, 720, cans)
        found = {}
        for blob in detect_blobs(image, config):
            detection, reason = to_ground(blob, K, R_map_opt, camera, config.size_tolerance)
            assert detection is not None, (pitch, blob.cls.name, reason)
            found[detection.cls] = detection
        for cls, (x, y) in truth.items():
            error = math.hypot(found[cls].x - x, found[cls].y - y)
            print(f"pitch {pitch}: {cls} error {error * 100:.2f} cm", file=sys.stderr)
            assert error < 0.02, (pitch, cls, error)
            assert abs(found[cls].diameter - 0.066) < 0.02, (pitch, cls, found[cls].diameter)
        # The flat-object check that was here before rejects a tilted can as the wrong size.
        if pitch <= 45:
            flat = [type(c)(c.name, c.ranges, c.diameter, 0.0) for c in config.classes]
            reasons = {to_ground(b, K, R_map_opt, camera, config.size_tolerance)[1]
                       for b in detect_blobs(image, config, flat)}
            assert reasons == {"wrong_size"}, (pitch, reasons)


def test_the_value_floor_drops_in_a_dim_scene_but_not_below_the_minimum():
    # Bright level 200: 0.3 * 200 = 60 is under the configured 70. Level 100: 30. Level 20:
    # 6, held at the minimum 12. Bright level 255 leaves the configured 70.
    assert adaptive_value_floor(70, 200) == 60
    assert adaptive_value_floor(70, 100) == 30
    assert adaptive_value_floor(70, 20) == 12
    assert adaptive_value_floor(70, 255) == 70


def test_white_patch_gains_neutralise_a_warm_illuminant():
    # A grey floor lit warm, (B, G, R) = (100, 150, 200), with a saturated red patch: the
    # neutral half is the floor, so B is raised 2x and G 4/3 to match R.
    image = np.full((20, 20, 3), (100, 150, 200), np.uint8)
    image[:5, :5] = (0, 0, 255)
    assert white_patch_gains(image) == pytest.approx([2.0, 4.0 / 3.0, 1.0], rel=1e-6)
    # Under white light the gains stay 1; a channel at 0 is raised by at most 3.
    assert white_patch_gains(np.full((8, 8, 3), 180, np.uint8)) == pytest.approx([1.0, 1.0, 1.0])
    assert white_patch_gains(np.full((8, 8, 3), (0, 90, 90), np.uint8))[0] == 3.0


def test_a_can_in_dim_warm_light_is_still_found():
    sys.path.insert(0, str(ROOT / "scripts"))
    import make_perception_bags as bags
    config = load_detection_config(str(ROOT / "config" / "perception_classes.yaml"))
    # The bag scene at a quarter of its brightness, tinted warm: without the rules, V of the
    # cans falls under the floor of 70 and nothing segments.
    dim = np.clip(bags.render().astype(np.float32) * np.array([0.15, 0.22, 0.3]), 0, 255)
    found = {}
    for blob in detect_blobs(dim.astype(np.uint8), config):
        detection, _ = to_ground(blob, K, R, T, config.size_tolerance)
        if detection is not None:
            found[detection.cls] = detection
    assert math.hypot(found["red_can"].x - 0.8, found["red_can"].y - 0.3) < 0.02, found
    assert math.hypot(found["blue_can"].x - 1.3, found["blue_can"].y - 0.7) < 0.02, found


def test_a_blob_that_touches_the_frame_edge_is_marked():
    # A 960 x 720 frame: a box from x 0 or to x 960 (x + w), or from y 0 or to y 720, touches it.
    assert touches_border(0, 300, 20, 30, 960, 720)
    assert touches_border(940, 300, 20, 30, 960, 720)
    assert touches_border(400, 690, 20, 30, 960, 720)
    assert not touches_border(1, 1, 20, 30, 960, 720)
    image = np.full((120, 160, 3), 110, np.uint8)
    image[50:70, 0:15] = (30, 30, 220)     # a red can cut by the left edge
    image[50:70, 80:95] = (30, 30, 220)    # one inside the frame
    config = load_detection_config(str(ROOT / "config" / "perception_classes.yaml"))
    blobs = sorted(detect_blobs(image, config), key=lambda b: b.u)
    assert [b.at_border for b in blobs] == [True, False]



def test_the_segmentation_values_all_come_from_the_shared_file(tmp_path):
    shipped = load_detection_config(str(ROOT / "config" / "perception_classes.yaml"))
    assert (shipped.relative_value_floor, shipped.min_value, shipped.white_patch_share,
            shipped.max_white_gain, shipped.min_area, shipped.size_tolerance) == (
        0.3, 12, 0.05, 3.0, 12.0, 0.5)
    # Changed in the file, each is read (onboard_detector reads the same keys; its
    # min_area is min_area_onboard).
    text = (ROOT / "config" / "perception_classes.yaml").read_text()
    for old, new in (("relative_value_floor: 0.3", "relative_value_floor: 0.4"),
                     ("min_value: 12", "min_value: 20"),
                     ("white_patch_share: 0.05", "white_patch_share: 0.1"),
                     ("max_white_gain: 3.0", "max_white_gain: 2.0"),
                     ("min_area_aerial: 12", "min_area_aerial: 40")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "classes.yaml"
    path.write_text(text)
    changed = load_detection_config(str(path))
    assert (changed.relative_value_floor, changed.min_value, changed.white_patch_share,
            changed.max_white_gain, changed.min_area) == (0.4, 20, 0.1, 2.0, 40.0)
    # A 6 x 5 pixel patch (contour area 20) passes the shipped floor of 12, not the changed 40.
    image = np.full((60, 80, 3), 110, np.uint8)
    image[20:26, 30:35] = (30, 30, 220)
    assert len(detect_blobs(image, shipped)) == 1
    assert detect_blobs(image, changed) == []


def segmentation_cases():
    vectors = ROOT / "test" / "fixtures" / "segmentation"
    return [(vectors / case["image"], case) for case in
            yaml.safe_load((vectors / "vectors.yaml").read_text())["cases"]]


@pytest.mark.parametrize("image,case", segmentation_cases(),
                         ids=lambda x: x.name if isinstance(x, Path) else "")
def test_the_shared_segmentation_vectors(image, case):
    """The vectors onboard_detector's segment matches too (gtest Segment.SharedVectors)."""
    config = load_detection_config(str(ROOT / "config" / "perception_classes.yaml"))
    config.min_area = float(case["min_area"])
    found = sorted((b.cls.name, b.area, round(b.u, 9), round(b.v, 9))
                   for b in detect_blobs(cv2.imread(str(image)), config))
    expected = sorted((b["class"], float(b["area"]), float(b["u"]), float(b["v"]))
                      for b in case["blobs"])
    assert found == expected
