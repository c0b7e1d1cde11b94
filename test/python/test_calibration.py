"""The camera_info_manager calibration reader of tello_bridge: the real format, and every
kind of bad file refused with a reason that names it (a FIFO, /dev/zero, bytes that are not
UTF-8, a matrix of the wrong size, a value that is not finite)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
from adm_drone.calibration import CalibrationError, load_calibration  # noqa: E402

GOOD = ROOT / "test" / "fixtures" / "tello_synthetic_calibration.yaml"


def test_the_fixture_reads_as_camera_info():
    info = load_calibration("file://" + str(GOOD))
    assert (info.width, info.height) == (320, 240)
    assert list(info.K) == [250.0, 0.0, 160.0, 0.0, 250.0, 120.0, 0.0, 0.0, 1.0]
    assert info.distortion_model == "plumb_bob" and list(info.D) == [-0.08, 0.01, 0.0, 0.0, 0.0]
    assert len(info.P) == 12 and info.P[2] == 160.0


def write(tmp_path: Path, text: bytes) -> str:
    path = tmp_path / "calibration.yaml"
    path.write_bytes(text)
    return str(path)


@pytest.mark.parametrize("edit, reason", [
    (lambda s: s.replace(b"[250.0, 0.0, 160.0, 0.0, 250.0, 120.0, 0.0, 0.0, 1.0]",
                         b"[250.0, 0.0, 160.0]"), "must be 3 x 3"),
    (lambda s: s.replace(b"250.0, 0.0, 160.0, 0.0, 250.0", b"250.0, 0.0, .nan, 0.0, 250.0", 1),
     "not finite"),
    (lambda s: s.replace(b"image_width: 320", b"image_width: wide"), "must be integers"),
    (lambda s: s.replace(b"plumb_bob", b"fisheye"), "not supported"),
    (lambda s: b"camera_name: \xff\xfe broken\n" + s, "not UTF-8"),
    (lambda s: b"- just\n- a list\n", "not a camera_info_manager calibration"),
    (lambda s: b"image_width: [unclosed\n", "not YAML"),
])
def test_a_bad_file_is_refused_with_its_reason(tmp_path, edit, reason):
    with pytest.raises(CalibrationError, match=reason):
        load_calibration(write(tmp_path, edit(GOOD.read_bytes())))


def test_a_fifo_and_a_device_are_refused_unread(tmp_path):
    fifo = tmp_path / "calibration.fifo"
    os.mkfifo(fifo)
    with pytest.raises(CalibrationError, match="not a regular file"):
        load_calibration(str(fifo))  # would block forever if it were opened
    with pytest.raises(CalibrationError, match="not a regular file"):
        load_calibration("/dev/zero")
    with pytest.raises(CalibrationError, match="No such file"):
        load_calibration(str(tmp_path / "missing.yaml"))
