"""Which frames of a stream the bridge processes, at most `rate` a second on average."""
from __future__ import annotations

from typing import Optional


class FrameSchedule:
    """Frames are taken on a fixed schedule, one per period, with a quarter period of slack.

    A plain "at least one period since the last frame taken" rule halves a stream that
    arrives at exactly the limit's rate: a frame stamped a millisecond early is skipped, and
    the next one is a whole period later. Here a frame is taken when it is at most a quarter
    period early for its slot; the next slot is one period after this one (or after the
    frame, when it came late), so slots are a period apart and the rate never exceeds `rate`
    however the frames jitter. (A quarter, not a half: a stream at twice the rate then falls
    clear of the boundary and every other frame is taken.)
    """

    def __init__(self, rate: float) -> None:
        if rate <= 0:
            raise ValueError(f"the frame rate must be positive, got {rate}")
        self.period = 1.0 / rate
        self.next_slot: Optional[float] = None

    def take(self, stamp: float) -> bool:
        """Whether the frame stamped `stamp` (seconds) is processed."""
        if self.next_slot is not None and stamp < self.next_slot - self.period / 4:
            return False
        slot = stamp if self.next_slot is None else max(self.next_slot, stamp)
        self.next_slot = slot + self.period
        return True
