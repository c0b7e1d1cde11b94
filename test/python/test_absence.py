"""The synthetic sensors' verified absence (adm_sim/absence.py) against the cases that the
memory core's rule passes too (test/fixtures/absence/vectors.yaml, gtest Absence.SharedVectors),
and its two values from config/perception_classes.yaml, the file onboard_detector reads."""
from __future__ import annotations

from pathlib import Path

import yaml
from adm.msg import EntityRecord

from adm_sim.absence import AbsenceRule, load_absence_rule, verified_absent

ROOT = Path(__file__).resolve().parents[2]
STATUSES = {"observed": EntityRecord.OBSERVED, "assigned": EntityRecord.ASSIGNED,
            "grasped": EntityRecord.GRASPED, "delivered": EntityRecord.DELIVERED,
            "failed": EntityRecord.FAILED}


def test_the_shared_absence_vectors():
    root = yaml.safe_load((ROOT / "test" / "fixtures" / "absence" / "vectors.yaml").read_text())
    rule = AbsenceRule(root["match_radius"], 0.9)
    assert len(root["cases"]) >= 10
    for case in root["cases"]:
        sightings = [(cls, x, y) for cls, x, y, _ in case["sightings"]]
        verdict = verified_absent(STATUSES[case["status"]], case["class"], *case["spot"],
                                  sightings, rule, lambda: case["seen_whole"])
        assert verdict == case["absent"], case["name"]


def test_the_sensor_is_asked_last():
    asked = []
    rule = AbsenceRule(0.15, 0.9)
    seen_whole = lambda: asked.append(1) or True  # noqa: E731
    assert not verified_absent(EntityRecord.GRASPED, "red_can", 1.0, 1.0, [], rule, seen_whole)
    assert not verified_absent(EntityRecord.OBSERVED, "red_can", 1.0, 1.0,
                               [("red_can", 1.1, 1.0)], rule, seen_whole)
    assert asked == []
    assert verified_absent(EntityRecord.OBSERVED, "red_can", 1.0, 1.0, [], rule, seen_whole)
    assert asked == [1]


def test_the_rule_values_come_from_the_perception_file(tmp_path):
    shipped = ROOT / "config" / "perception_classes.yaml"
    assert load_absence_rule(str(shipped)) == AbsenceRule(0.15, 0.9)
    changed = tmp_path / "classes.yaml"
    changed.write_text(shipped.read_text()
                       .replace("absence_match_radius: 0.15", "absence_match_radius: 0.25")
                       .replace("absence_confidence: 0.9", "absence_confidence: 0.8"))
    assert load_absence_rule(str(changed)) == AbsenceRule(0.25, 0.8)
