"""detect_frame (onboard_detector's core on a saved frame): bad input gets a clear error and
exit status 2, never a hang or a crash; a good frame gives JSON."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import cv2
import numpy as np
import pytest
from workspace import built_binary

ROOT = Path(__file__).resolve().parents[2]
CLASSES = str(ROOT / "config" / "perception_classes.yaml")
INTRINSICS = ["312.6", "312.6", "212", "119"]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(built_binary("detect_frame")), *args], capture_output=True,
                          timeout=20, check=False)


@pytest.fixture
def frame(tmp_path: Path):
    """A grey scene at 1.5 m with a red can's front face (0.066 x 0.12 m at 1 m)."""
    bgr = np.full((240, 424, 3), 110, np.uint8)
    depth = np.full((240, 424), 1500, np.uint16)
    bgr[100:138, 202:223] = (30, 30, 220)
    depth[100:138, 202:223] = 1000
    colour, depth_path = tmp_path / "colour.png", tmp_path / "depth.png"
    cv2.imwrite(str(colour), bgr)
    cv2.imwrite(str(depth_path), depth)
    return str(colour), str(depth_path)


def test_a_frame_gives_its_detection_as_json(frame):
    out = run(CLASSES, *INTRINSICS, *frame)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    [can] = result["detections"]
    assert can["class"] == "red_can" and abs(can["position"][2] - 1.026) < 0.01
    assert result["absence"] == []


def test_a_fifo_dev_zero_and_non_utf8_bytes_are_refused(frame, tmp_path: Path):
    fifo = tmp_path / "fifo.png"
    os.mkfifo(fifo)
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"\xff\xfe\x80 not an image \xc3\x28")
    for colour, why in ((str(fifo), b"not a regular file"), ("/dev/zero", b"not a regular file"),
                        (str(garbage), b"not an image"), (str(tmp_path / "none"), b"no such file")):
        out = run(CLASSES, *INTRINSICS, colour, frame[1])
        assert out.returncode == 2 and why in out.stderr, (colour, out.stderr)
    out = run(CLASSES, *INTRINSICS, frame[0], frame[0])  # 8-bit colour as depth
    assert out.returncode == 2 and b"not a 16-bit depth image" in out.stderr


def test_bad_numbers_and_options_are_refused(frame):
    out = run(CLASSES, "fx", *INTRINSICS[1:], *frame)
    assert out.returncode == 2 and b"FX is not a number" in out.stderr
    out = run(CLASSES, *INTRINSICS, *frame, "--candidate", "red_can", "1", "0")
    assert out.returncode == 2 and b"--candidate and --prior need --world-from-camera" in out.stderr
    out = run(CLASSES, *INTRINSICS, *frame, "--bogus")
    assert out.returncode == 2 and b"unknown or incomplete option --bogus" in out.stderr
    assert run(CLASSES).returncode == 2  # usage


POSE = ["1", "0", "0", "0", "1", "0", "0", "0", "1", "0", "0", "0"]  # R row by row, T


def test_a_prior_frame_that_is_no_depth_or_of_another_size_is_refused(frame, tmp_path: Path):
    out = run(CLASSES, *INTRINSICS, *frame, "--world-from-camera", *POSE, "--prior", frame[0], *POSE)
    assert out.returncode == 2 and b"not a 16-bit depth image" in out.stderr, out.stderr
    small = tmp_path / "small.png"
    cv2.imwrite(str(small), np.full((120, 212), 1500, np.uint16))
    out = run(CLASSES, *INTRINSICS, *frame, "--world-from-camera", *POSE, "--prior", str(small), *POSE)
    assert out.returncode == 2 and b"a prior depth image differs in size" in out.stderr, out.stderr
    out = run(CLASSES, *INTRINSICS, *frame, "--prior", frame[1], *POSE)
    assert out.returncode == 2 and b"--candidate and --prior need --world-from-camera" in out.stderr
    out = run(CLASSES, *INTRINSICS, *frame, "--world-from-camera", *POSE, "--prior", frame[1], "1")
    assert out.returncode == 2 and b"unknown or incomplete option --prior" in out.stderr
