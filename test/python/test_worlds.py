"""The random twin worlds: seeded, within the issue's ranges, collision-free and reachable."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "sim"))
from adm_sim.worlds import (CAN_SPACING, PILLAR_CLEARANCE, generate_world,  # noqa: E402
                            reachable_from, reachable_near)

BASE = yaml.safe_load((ROOT / "config/twin/mission.yaml").read_text())
STATICS = yaml.safe_load((ROOT / "config/twin/static_memory.yaml").read_text())
BINS = [tuple(s["position"]) for s in STATICS["stations"]]


def test_a_seed_gives_the_same_world() -> None:
    assert generate_world(17, BASE, STATICS) == generate_world(17, BASE, STATICS)
    assert generate_world(17, BASE, STATICS) != generate_world(18, BASE, STATICS)


def test_a_corridor_behind_a_wall_of_pillars_is_not_reachable() -> None:
    arena = [0.0, 0.0, 2.0, 1.0]
    wall = [(1.0, 0.1 + 0.2 * k, 0.1) for k in range(5)]  # pillars side by side across x = 1
    cells, x0, y0 = reachable_from((0.5, 0.5), arena, wall, [], 0.15)
    assert reachable_near((0.5, 0.5), 0.1, cells, x0, y0)
    assert not reachable_near((1.6, 0.5), 0.3, cells, x0, y0)


@pytest.mark.parametrize("seed", range(50))
def test_worlds_are_in_range_collision_free_and_reachable(seed: int) -> None:
    mission = generate_world(seed, BASE, STATICS)
    cans = [c for c in mission["cans"] if c["class"] != "brown_cup"]
    cups = [c for c in mission["cans"] if c["class"] == "brown_cup"]
    assert 3 <= len(cans) <= 8 and {c["class"] for c in cans} == {"red_can", "blue_can"}
    assert len(cups) <= 2 and len(mission["obstacles"]) <= 3 and len(mission["relocations"]) <= 3
    floor = [tuple(c["position"]) for c in mission["cans"]]
    for i, a in enumerate(floor):
        for b in floor[i + 1:]:
            assert math.dist(a, b) >= CAN_SPACING
        for px, py, _half in mission["obstacles"]:
            assert math.dist(a, (px, py)) >= PILLAR_CLEARANCE
    cells, x0, y0 = reachable_from((0.0, 0.0), mission["arena"],
                                   [tuple(o) for o in mission["obstacles"]], BINS, 0.15)
    for point in floor + [tuple(r["to"]) for r in mission["relocations"]]:
        assert reachable_near(point, 0.45, cells, x0, y0), point
    assert max(mission["synthetic"]["reveal_at"].values()) < 33.0  # the drone's first loop
