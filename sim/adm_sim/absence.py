"""The verified absence for the synthetic sensors of sim_world and bullet_world: the Python
statement of adm_memory's rule (adm/memory/absence.hpp), which onboard_detector and the
benchmark run. A sensor reports a class absent at a candidate's spot when memory may still
revise the candidate's record (neither grasped nor delivered), nothing of its class was
sighted within the match radius of the spot (in x and y), and a container standing there
would have been seen whole (the sensor's own question, asked last). Both statements pass the
cases of test/fixtures/absence/vectors.yaml; the radius and the report's confidence are
config/perception_classes.yaml's, which onboard_detector reads too."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Tuple

import yaml
from adm.msg import EntityRecord

# (class name, x, y) of each container sighted in the frame.
SightingXY = Tuple[str, float, float]


@dataclass(frozen=True)
class AbsenceRule:
    match_radius: float  # metres
    confidence: float  # of the absence report


def load_absence_rule(path: str) -> AbsenceRule:
    with open(path, encoding="utf-8") as f:
        root = yaml.safe_load(f)
    return AbsenceRule(float(root["absence_match_radius"]), float(root["absence_confidence"]))


def perception_may_revise(status: int) -> bool:
    return status not in (EntityRecord.GRASPED, EntityRecord.DELIVERED)


def sighted_near(seen: Iterable[SightingXY], class_name: str, x: float, y: float,
                 radius: float) -> bool:
    return any(cls == class_name and (sx - x) ** 2 + (sy - y) ** 2 < radius ** 2
               for cls, sx, sy in seen)


def verified_absent(status: int, class_name: str, x: float, y: float,
                    seen: Iterable[SightingXY], rule: AbsenceRule,
                    seen_whole: Callable[[], bool]) -> bool:
    return (perception_may_revise(status) and
            not sighted_near(seen, class_name, x, y, rule.match_radius) and seen_whole())
