"""The Table III runner (scripts/twin_study.py): its arithmetic and schedules, and one short
seed per method through the twin."""
from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import twin_study

CONFIG = Path(__file__).resolve().parents[2] / "config" / "twin"


def test_wilson_interval_matches_the_papers_table_iii():
    # The paper: 10 of 20 is 29.9-70.1 %, 20 of 20 is 83.9-100 %.
    low, high = twin_study.wilson_interval(10, 20)
    assert (round(100 * low, 1), round(100 * high, 1)) == (29.9, 70.1)
    low, high = twin_study.wilson_interval(20, 20)
    assert round(100 * low, 1) == 83.9 and high == pytest.approx(1.0)
    assert twin_study.wilson_interval(0, 0) == (0.0, 1.0)


def load(name: str) -> dict:
    return yaml.safe_load((CONFIG / name).read_text(encoding="utf-8"))


def test_a_seed_has_one_schedule_for_every_method_and_seeds_differ():
    mission, stations = load("mission.yaml"), load("static_memory.yaml")
    first = twin_study.seeded_mission(3, mission, stations)
    assert first == twin_study.seeded_mission(3, mission, stations)
    assert first["relocations"] != twin_study.seeded_mission(4, mission, stations)["relocations"]
    assert first["cans"] == mission["cans"] and first["drone"] == mission["drone"]


@pytest.mark.parametrize("seed", range(20))
def test_every_push_lands_on_free_floor_away_from_where_the_can_stood(seed):
    mission, stations = load("mission.yaml"), load("static_memory.yaml")
    start = {c["name"]: c["position"] for c in mission["cans"]}
    x0, y0, x1, y1 = mission["arena"]
    pushes = twin_study.seeded_mission(seed, mission, stations)["relocations"]
    assert len(pushes) == 2 and len({p["name"] for p in pushes}) == 2
    assert [p["at"] for p in pushes] == sorted(p["at"] for p in pushes)
    for push in pushes:
        x, y = push["to"]
        assert 30.0 <= push["at"] <= 110.0 and push["name"] != "cup"
        assert 0.5 - 0.01 <= math.dist((x, y), start[push["name"]]) <= 1.2 + 0.01
        assert x0 + 0.3 <= x <= x1 - 0.3 and y0 + 0.3 <= y <= y1 - 0.3
        assert all(math.dist((x, y), s["position"]) > 0.5 for s in stations["stations"])
        assert all(math.dist((x, y), o[:2]) > 0.35 + o[2] for o in mission["obstacles"])


@pytest.mark.parametrize("seed", range(10))
def test_the_papers_six_containers_and_one_push(seed):
    mission, stations = load("mission.yaml"), load("static_memory.yaml")
    world = twin_study.seeded_mission(seed, mission, stations, pushes=1, containers=6)
    cans = [c for c in world["cans"] if c["class"] != "brown_cup"]
    assert [c["name"] for c in cans] == ["c1", "c2", "c3", "c4", "c5", "c6"]
    assert cans[:5] == [c for c in mission["cans"] if c["class"] != "brown_cup"]
    assert cans[5]["class"] == "blue_can"  # three red, three blue
    x0, y0, x1, y1 = mission["arena"]
    x, y = cans[5]["position"]
    assert 0.5 - 0.01 <= math.dist((x, y), ((x0 + x1) / 2, (y0 + y1) / 2)) <= 1.2 + 0.01
    assert all(math.dist((x, y), c["position"]) > 0.3 for c in mission["cans"])
    assert len(world["relocations"]) == 1
    assert any(c["class"] == "brown_cup" for c in world["cans"])  # the cup stays


def test_success_is_every_can_in_its_bin_by_the_truth_and_nothing_held():
    done = {"delivered": 5, "time": 150.0, "stale_target_visits": 1, "context_proxy_total": 900,
            "truth": {"correct": 5, "held": None, "path": 20.5}}
    row = twin_study.trial_row("adm", 0, done, 30.0, 5)
    assert (row["success"], row["completion"], row["path"], row["context"]) == (1, 1.0, 20.5, 900)
    # The planner says 5/5 but a can fell out of its bin: 4 of 5, a failure.
    fell = dict(done, truth={"correct": 4, "held": None, "path": 20.5})
    assert twin_study.trial_row("adm", 0, fell, 30.0, 5)["success"] == 0
    assert twin_study.trial_row("adm", 0, fell, 30.0, 5)["completion"] == 0.8
    held = dict(done, truth={"correct": 5, "held": "c1"})
    assert twin_study.trial_row("adm", 0, held, 30.0, 5)["success"] == 0
    missing = twin_study.trial_row("static", 0, None, 900.0, 5)
    assert (missing["success"], missing["report"]) == (0, "missing")


def test_the_table_counts_successes_and_averages_only_successful_times():
    rows = [twin_study.trial_row("static", s, {"time": 100.0 + s, "delivery_time": 60.0 + s,
                                               "stale_target_visits": s,
                                               "stale_target_disproved": 2 * s,
                                               "context_proxy_total": 1000,
                                               "truth": {"correct": 5 - s, "held": None,
                                                         "path": 10.0}}, 1.0, 5)
            for s in range(2)]
    (static,) = twin_study.summarize(rows)
    assert (static["trials"], static["success"], static["success_pct"]) == (2, 1, 50.0)
    assert static["completion_pct"] == 90.0       # (1.0 + 0.8) / 2
    assert static["success_time_s"] == 100.0      # the failed trial's time is left out
    assert static["success_delivery_time_s"] == 60.0  # and its last delivery's
    assert static["stale_target_visits"] == 0.5
    assert static["stale_target_disproved"] == 1.0  # (0 + 2) / 2, counted apart
    assert static["paper_success_pct"] == 50.0


def test_one_short_seed_per_method_runs_through_the_real_graph(tmp_path):
    """CI's Table III on the paper's terms: seed 0 of each method in the twin (synthetic
    sensors), six containers, the differential base, two at once. Every trial must report, the
    tables must be written, and the schedule must be the seed's."""
    script = Path(__file__).resolve().parents[2] / "scripts" / "twin_study.py"
    run = subprocess.run([sys.executable, str(script), str(tmp_path), "--seeds", "1",
                          "--timeout", "300", "--port", "11690", "--containers", "6",
                          "--base", "differential"],
                         capture_output=True, text=True, timeout=900, check=False)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    rows = list(csv.DictReader((tmp_path / "trials.csv").open(encoding="utf-8")))
    assert sorted(r["method"] for r in rows) == ["adm", "static", "unfiltered"]
    assert all(int(r["context"]) > 0 and float(r["path"]) > 0 for r in rows)
    # The last delivery is timed on the mission's clock, before the mission ends.
    assert all(0 < float(r["delivery_time"]) <= float(r["time"]) for r in rows
               if int(r["planner_delivered"]) > 0)
    table = list(csv.DictReader((tmp_path / "table3.csv").open(encoding="utf-8")))
    assert [t["method"] for t in table] == ["static", "unfiltered", "adm"]
    assert (tmp_path / "table3.png").stat().st_size > 10000
    schedule = yaml.safe_load((tmp_path / "missions" / "seed_0.yaml").read_text(encoding="utf-8"))
    assert schedule == twin_study.seeded_mission(0, load("mission.yaml"),
                                                 load("static_memory.yaml"), containers=6)
    assert len([c for c in schedule["cans"] if c["class"] != "brown_cup"]) == 6
    assert "Table III, differential base: 3 trials" in run.stdout
