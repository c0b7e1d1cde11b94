"""FrameSchedule: which Tello frames tello_bridge processes (adm_drone/schedule.py). Each
case is worked by hand: a frame is taken when it is at most a quarter period (0.05 s at 5 Hz)
early for its slot, and the next slot is a period after max(slot, frame)."""
from __future__ import annotations

import pytest
from adm_drone.schedule import FrameSchedule


def taken(rate: float, stamps) -> list:
    schedule = FrameSchedule(rate)
    return [t for t in stamps if schedule.take(t)]


def test_a_stream_at_the_limit_rate_is_kept_whole_despite_jitter() -> None:
    # 5 Hz frames, each up to 10 ms early or late; the old "0.2 s since the last one" rule
    # skipped 0.199 and 0.599 and so kept half.
    stamps = [0.0, 0.199, 0.401, 0.599, 0.8]
    assert taken(5.0, stamps) == stamps


def test_a_stream_at_twice_the_rate_keeps_every_other_frame() -> None:
    # 10 Hz: 0.1 is 0.1 s early for the slot 0.2 (too early), 0.2 is on time, and so on.
    stamps = [i * 0.1 for i in range(10)]
    assert taken(5.0, stamps) == pytest.approx([0.0, 0.2, 0.4, 0.6, 0.8])


def test_a_25_fps_stream_is_thinned_to_the_rate() -> None:
    # Frames every 0.04 s for 1 s: the slots at 0, 0.2, 0.4, ... each take the first frame
    # from 0.05 s before them: 0, 0.16, 0.36, 0.56, 0.76, 0.96.
    stamps = [i * 0.04 for i in range(25)]
    assert taken(5.0, stamps) == pytest.approx([0.0, 0.16, 0.36, 0.56, 0.76, 0.96])


def test_slots_stay_a_period_apart_so_the_rate_is_never_exceeded() -> None:
    # A late frame (0.35, for slot 0.2) moves the next slot to 0.55: a frame is taken for it
    # from 0.5 on, so 0.44 and 0.499 are not, 0.51 is.
    assert taken(5.0, [0.0, 0.35, 0.44, 0.51]) == [0.0, 0.35, 0.51]
    assert taken(5.0, [0.0, 0.35, 0.499]) == [0.0, 0.35]


def test_after_a_pause_the_schedule_starts_again_from_the_next_frame() -> None:
    # Nothing from 0 to 10 s: 10.0 is taken for the slot 10.0, so the next slot is 10.2 and
    # 10.1 is too early for it, 10.16 is not.
    assert taken(5.0, [0.0, 10.0, 10.1, 10.16]) == [0.0, 10.0, 10.16]


def test_a_rate_that_is_not_positive_is_refused() -> None:
    with pytest.raises(ValueError, match="positive"):
        FrameSchedule(0.0)
