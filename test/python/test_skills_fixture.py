"""test/fixtures/skills_added.yaml is config/skills.yaml with exactly one entry more, so the
rostest that adds a skill tests the shipped file and not a copy that drifted from it."""
from __future__ import annotations

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def test_the_added_skills_file_is_the_shipped_one_plus_drop_in_bin():
    shipped = yaml.safe_load((ROOT / "config" / "skills.yaml").read_text())
    added = yaml.safe_load((ROOT / "test" / "fixtures" / "skills_added.yaml").read_text())
    new = added["default"].pop("drop_in_bin")
    assert added == shipped
    assert new == {"runs": "deliver", "args": {"station": "station"}, "hand": "holding",
                   "effect": "place", "after": "navigate"}
