#!/usr/bin/python3
"""Random twin worlds through the whole graph (twin.launch world_seed:=N, adm_sim/worlds.py):
each seed's mission ends complete with every can in its bin by the physics' truth, or with a
named reason. Prints one row per seed and a summary: completion against the truth, false
completions (the planner said complete, the world disagrees), stalls, skills per can and the
real-time factor; writes worlds.csv. A benchmark, not a test (the CI test runs 2 seeds).

Usage: twin_worlds.py OUT_DIR [--seeds 50] [--first-seed 0] [--sensors synthetic]
                      [--jobs 2] [--max-rtf 5] [--timeout 900]
Replay one seed: roslaunch adm twin.launch sensors:=synthetic world_seed:=N"""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import queue
import sys
from pathlib import Path
from typing import List, Optional

import yaml

from adm_sim.worlds import generate_world

sys.path.insert(0, str(Path(__file__).resolve().parent))
from twin_study import STALL, run_trial, twin_config  # noqa: E402


def world_row(seed: int, mission: dict, doc: Optional[dict], wall: float) -> dict:
    """One seed's figures; `doc` is mission_report's document (None: no report)."""
    cans = [c for c in mission["cans"] if c["class"] != "brown_cup"]
    doc = doc or {}
    truth = doc.get("truth") or {}
    time = float(doc.get("time", 0.0) or 0.0)
    if not doc:
        outcome = "no report"
    elif doc.get("complete"):
        outcome = "complete"
    elif doc.get("false_completion"):
        outcome = "false completion"
    elif doc.get("stalled"):
        outcome = "stalled"
    else:
        outcome = doc.get("ended_by") or "not complete"
    return {"seed": seed, "cans": len(cans), "lying": sum(1 for c in cans if c.get("lying")),
            "pushes": len(mission["relocations"]), "pillars": len(mission["obstacles"]),
            "cups": len(mission["cans"]) - len(cans), "outcome": outcome,
            "in_bins": f"{truth.get('correct', 0)}/{truth.get('to_deliver', len(cans))}",
            "skills_per_can": round(doc.get("skills_executed", 0) / len(cans), 1),
            "time": round(time, 1), "wall": round(wall, 1),
            "rtf": round(time / wall, 2) if wall > 0 else 0.0}


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", type=Path)
    parser.add_argument("--seeds", type=int, default=50)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--sensors", default="synthetic", choices=("synthetic", "rendered"))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--max-rtf", type=float, default=5.0)
    parser.add_argument("--timeout", type=float, default=900.0, help="simulated seconds a world")
    parser.add_argument("--port", type=int, default=11700, help="first ROS master port")
    args = parser.parse_args(argv[1:])
    base_file = twin_config() / "mission.yaml"
    base = yaml.safe_load(base_file.read_text(encoding="utf-8"))
    statics = yaml.safe_load((twin_config() / "static_memory.yaml").read_text(encoding="utf-8"))
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    missions = {seed: generate_world(seed, base, statics) for seed in seeds}
    ports: "queue.Queue[int]" = queue.Queue()
    for k in range(args.jobs):
        ports.put(args.port + k)
    (args.out / "trials").mkdir(parents=True, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = {seed: pool.submit(run_trial, "adm", seed, base_file, args.out, ports,
                                     args.timeout, args.sensors, args.max_rtf,
                                     [f"world_seed:={seed}"]) for seed in seeds}
        rows = []
        for seed in seeds:
            doc, wall = futures[seed].result()
            row = world_row(seed, missions[seed], doc, wall)
            rows.append(row)
            print(" ".join(f"{k} {v}" for k, v in row.items()), flush=True)
    with (args.out / "worlds.csv").open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    outcomes = [r["outcome"] for r in rows]
    complete = outcomes.count("complete")
    print(f"worlds {len(rows)} ({args.sensors}): complete {complete}, false completions "
          f"{outcomes.count('false completion')}, stalled {outcomes.count('stalled')} (no skill "
          f"finished for {STALL:.0f} s), other endings {len(rows) - complete - outcomes.count('false completion') - outcomes.count('stalled')}; "
          f"skills per can {sum(r['skills_per_can'] for r in rows) / len(rows):.1f}; "
          f"real-time factor {sum(r['rtf'] for r in rows) / len(rows):.2f} per job")
    return 0 if complete == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
