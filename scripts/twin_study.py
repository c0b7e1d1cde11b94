#!/usr/bin/python3
"""Table III in the twin: paired seeds of static, unfiltered and ADM memory through the real
graph (twin.launch: memory_server, planner, skill_executor on bullet_world), synthetic sensors
by default as the paper's arena had. Each seed gets its own relocation schedule, the same for
every method. Writes trials.csv (one row per trial), table3.csv (per method) and table3.png.

Usage: twin_study.py OUT_DIR [--seeds 20] [--first-seed 0] [--methods static,unfiltered,adm]
                     [--jobs 2] [--max-rtf 5] [--timeout 400] [--sensors synthetic]
                     [--pushes 2] [--containers 5] [--base omnidirectional]

--containers 6 is the paper's arena: the twin's five cans and a sixth (blue) at a free spot
drawn by the seed. --pushes sets how many cans someone pushes in each seed. --base differential
drives the twin as the paper's differential-drive base (twin.launch base:=differential).

Two trials at once, each capped at 5x real time, use the two cores better than one trial
uncapped: with no cap bullet_world starves the control loops, which then lag in simulated time
and the missions take longer in it (6 trials: 161 s wall at 2 x 4x, 143 s at 2 x 6x, against
37 s a trial alone uncapped)."""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import os
import queue
import random
import subprocess
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import rospkg
import yaml

METHODS = ("static", "unfiltered", "adm")
# A trial where no skill finished for this long (simulated s) has nothing left to do: a
# navigation across the arena takes under 20 s, the planner's watchdog replans after 15.
STALL = 90.0
# The paper's Table III (PyBullet, 20 paired seeds per method).
PAPER = {"static": (50.0, 87.5, 1828), "unfiltered": (100.0, 100.0, 3976),
         "adm": (100.0, 100.0, 1035)}
# Its stale-target visits per trial ("from 0.9 to 0.4"); none given for static memory.
PAPER_STALE = {"static": "", "unfiltered": 0.9, "adm": 0.4}


def twin_config() -> Path:
    return Path(rospkg.RosPack().get_path("adm")) / "config" / "twin"


def wilson_interval(successes: int, trials: int, z: float = 1.96) -> Tuple[float, float]:
    """The Wilson score interval of a binomial proportion, as fractions."""
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    centre = p + z * z / (2 * trials)
    spread = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials))
    scale = 1 + z * z / trials
    return max(0.0, (centre - spread) / scale), min(1.0, (centre + spread) / scale)


def free_spot(rng: random.Random, origin: Sequence[float], mission: dict, stations: dict,
              taken: List[Tuple[float, float]]) -> Tuple[float, float]:
    """Where someone pushes a can: 0.5-1.2 m from where it stood, on the floor, 0.3 m clear
    of the walls, 0.5 m of a bin, 0.35 m of a pillar, 0.4 m of the robot's start and 0.3 m of
    the other cans' places."""
    x0, y0, x1, y1 = mission["arena"]
    bins = [s["position"] for s in stations["stations"]]
    start = mission["robot_start"][:2]
    for _ in range(10000):
        distance, heading = rng.uniform(0.5, 1.2), rng.uniform(-math.pi, math.pi)
        x, y = origin[0] + distance * math.cos(heading), origin[1] + distance * math.sin(heading)
        clear = (x0 + 0.3 <= x <= x1 - 0.3 and y0 + 0.3 <= y <= y1 - 0.3
                 and all(math.dist((x, y), b) > 0.5 for b in bins)
                 and all(math.dist((x, y), o[:2]) > 0.35 + o[2] for o in mission.get("obstacles", []))
                 and math.dist((x, y), start) > 0.4
                 and all(math.dist((x, y), t) > 0.3 for t in taken))
        if clear:
            return round(x, 2), round(y, 2)
    raise RuntimeError(f"no free spot for a can pushed from {origin}")


def seeded_mission(seed: int, mission: dict, stations: dict, pushes: int = 2,
                   containers: int = 0) -> dict:
    """The arena with this seed's relocation schedule: `pushes` cans, each pushed once at a
    time in 30-110 s to a free spot 0.5-1.2 m away. With `containers` above the mission's own
    count, cans are added, red and blue in turn as the mission's alternate, each at a free
    spot 0.5-1.2 m from the arena's centre. One world per seed, for every method."""
    rng = random.Random(seed)
    out = dict(mission)
    cans = [c for c in mission["cans"] if c["class"] != "brown_cup"]
    taken = [tuple(c["position"]) for c in mission["cans"]]
    x0, y0, x1, y1 = mission["arena"]
    for i in range(len(cans), containers):
        spot = free_spot(rng, ((x0 + x1) / 2, (y0 + y1) / 2), mission, stations, taken)
        taken.append(spot)
        cans.append({"name": f"c{i + 1}", "class": "red_can" if i % 2 == 0 else "blue_can",
                     "position": list(spot)})
    out["cans"] = cans + [c for c in mission["cans"] if c["class"] == "brown_cup"]
    relocations = []
    for can in rng.sample(cans, pushes):
        to = free_spot(rng, can["position"], mission, stations, taken)
        taken.append(to)
        relocations.append({"at": round(rng.uniform(30.0, 110.0), 1), "name": can["name"],
                            "to": list(to)})
    out["relocations"] = sorted(relocations, key=lambda r: r["at"])
    return out


def trial_row(method: str, seed: int, doc: Optional[dict], wall: float, expected: int) -> dict:
    """One trial's figures. Success: every can in its right bin by the physics' truth and
    nothing held when the planner finished or the time ran out."""
    doc = doc or {}
    truth = doc.get("truth") or {}
    correct = int(truth.get("correct", 0))
    success = bool(doc) and correct == expected and truth.get("held") is None
    return {"method": method, "seed": seed, "success": int(success),
            "completion": round(correct / expected, 3) if expected else 0.0,
            "correct": correct, "planner_delivered": doc.get("delivered", 0),
            "time": doc.get("time", ""), "delivery_time": doc.get("delivery_time") or "",
            "path": truth.get("path", ""),
            "stale_target_visits": doc.get("stale_target_visits", ""),
            "stale_target_disproved": doc.get("stale_target_disproved", ""),
            "planner_calls": doc.get("planner_calls", ""),
            "context": doc.get("context_proxy_total", ""), "wall": round(wall, 1),
            "report": "ok" if doc else "missing"}


def run_trial(method: str, seed: int, mission_file: Path, out: Path, ports: "queue.Queue[int]",
              timeout: float, sensors: str, max_rtf: float,
              extra: Sequence[str] = ()) -> Tuple[Optional[dict], float]:
    """One trial on a ROS master of its own (a free port from `ports`, returned after);
    `extra` are more twin.launch arguments."""
    port = ports.get()
    try:
        return _run_trial(method, seed, mission_file, out, port, timeout, sensors, max_rtf, extra)
    finally:
        ports.put(port)


def _run_trial(method: str, seed: int, mission_file: Path, out: Path, port: int, timeout: float,
               sensors: str, max_rtf: float, extra: Sequence[str]) -> Tuple[Optional[dict], float]:
    report = out / "trials" / f"{method}_{seed}.json"
    report.unlink(missing_ok=True)
    logs = out / "logs" / f"{method}_{seed}"
    logs.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{port}", ROS_LOG_DIR=str(logs))
    command = ["roslaunch", "-p", str(port), "adm", "twin.launch", f"sensors:={sensors}",
               f"seed:={seed}", f"mission:={mission_file}", f"memory_mode:={method}",
               f"max_real_time_factor:={max_rtf}", f"timeout:={timeout}", f"stall:={STALL}",
               f"report_json:={report}", *extra]
    started = time.monotonic()
    with (logs / "roslaunch.out").open("w", encoding="utf-8") as log:
        try:
            # Wall limit: a trial that hangs is cut off and reported as missing.
            subprocess.run(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                           timeout=60 + timeout * 2, check=False)
        except subprocess.TimeoutExpired:
            log.write(f"\ntwin_study: trial cut off after {60 + timeout * 2:.0f} s wall\n")
    wall = time.monotonic() - started
    try:
        return json.loads(report.read_text(encoding="utf-8")), wall
    except (OSError, ValueError):
        return None, wall


def mean(values: List[float]) -> Optional[float]:
    return sum(values) / len(values) if values else None


def summarize(rows: List[dict]) -> List[dict]:
    table = []
    for method in METHODS:
        trials = [r for r in rows if r["method"] == method]
        if not trials:
            continue
        wins = [r for r in trials if r["success"]]
        low, high = wilson_interval(len(wins), len(trials))
        table.append({
            "method": method, "trials": len(trials), "success": len(wins),
            "success_pct": round(100.0 * len(wins) / len(trials), 1),
            "wilson_low_pct": round(100.0 * low, 1), "wilson_high_pct": round(100.0 * high, 1),
            "completion_pct": round(100.0 * mean([r["completion"] for r in trials]), 1),
            "success_time_s": _round(mean([float(r["time"]) for r in wins])),
            # The paper's clock stops at the last delivery ("six completed deliveries over
            # 166.8 s"); ours runs on until the completion rule's sweeps confirm it.
            "success_delivery_time_s": _round(mean([float(r["delivery_time"]) for r in wins
                                                    if r["delivery_time"] != ""])),
            "success_path_m": _round(mean([float(r["path"]) for r in wins])),
            "stale_target_visits": _round(mean([float(r["stale_target_visits"]) for r in trials
                                                if r["stale_target_visits"] != ""])),
            "stale_target_disproved": _round(mean([float(r["stale_target_disproved"])
                                                   for r in trials
                                                   if r["stale_target_disproved"] != ""])),
            "paper_stale_target_visits": PAPER_STALE[method],
            "context": _round(mean([float(r["context"]) for r in trials if r["context"] != ""]), 0),
            "paper_success_pct": PAPER[method][0], "paper_completion_pct": PAPER[method][1],
            "paper_context": PAPER[method][2]})
    return table


def _round(value: Optional[float], digits: int = 1):
    return "" if value is None else round(value, digits)


def write_csv(path: Path, rows: List[dict]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def plot(path: Path, table: List[dict]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = [t["method"] for t in table]
    fig, (ax_s, ax_c) = plt.subplots(1, 2, figsize=(9, 3.6))
    success = [t["success_pct"] for t in table]
    errors = [[s - t["wilson_low_pct"] for s, t in zip(success, table)],
              [t["wilson_high_pct"] - s for s, t in zip(success, table)]]
    ax_s.bar(names, success, yerr=errors, capsize=4, color="#4c72b0", label="ours")
    ax_s.scatter(names, [t["paper_success_pct"] for t in table], color="k", marker="_", s=400,
                 zorder=3, label="paper")
    ax_s.set_ylabel("success [%] (Wilson 95%)")
    ax_s.set_ylim(0, 105)
    ax_s.legend(loc="upper left")
    ax_c.bar(names, [t["context"] or 0 for t in table], color="#dd8452", label="ours")
    ax_c.scatter(names, [t["paper_context"] for t in table], color="k", marker="_", s=400,
                 zorder=3, label="paper")
    ax_c.set_ylabel("context proxy per trial")
    ax_c.legend(loc="upper left")
    fig.suptitle(f"Table III in the twin: {table[0]['trials']} paired seeds per method")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--methods", default=",".join(METHODS))
    parser.add_argument("--jobs", type=int, default=2,
                        help="trials at once, each with its own master")
    parser.add_argument("--max-rtf", type=float, default=5.0,
                        help="cap on each trial's real-time factor (0: as fast as it runs); "
                        "trials at once need one, or bullet_world starves the control loops "
                        "and they lag in simulated time")
    parser.add_argument("--timeout", type=float, default=400.0, help="simulated seconds a trial")
    parser.add_argument("--sensors", default="synthetic", choices=("synthetic", "rendered"))
    parser.add_argument("--mission", type=Path, default=twin_config() / "mission.yaml")
    parser.add_argument("--port", type=int, default=11600, help="first ROS master port")
    parser.add_argument("--pushes", type=int, default=2, help="cans pushed in each seed")
    parser.add_argument("--containers", type=int, default=0,
                        help="cans in the arena (0: the mission's own; the paper's is 6)")
    parser.add_argument("--base", default="omnidirectional",
                        choices=("omnidirectional", "differential"),
                        help="the twin's base (the paper's is differential)")
    args = parser.parse_args(argv[1:])
    methods = [m for m in args.methods.split(",") if m]
    unknown = [m for m in methods if m not in METHODS]
    if unknown or args.seeds < 1 or args.jobs < 1 or not args.timeout > 0 or \
            not args.max_rtf >= 0:
        parser.error(f"methods must be among {', '.join(METHODS)} (not {unknown}); "
                     "--seeds, --jobs and --timeout must be positive, --max-rtf not negative")
    mission = yaml.safe_load(args.mission.read_text(encoding="utf-8"))
    stations = yaml.safe_load((twin_config() / "static_memory.yaml").read_text(encoding="utf-8"))
    if args.pushes < 0 or args.pushes > len(mission["cans"]) or args.containers < 0:
        parser.error("--pushes must be between 0 and the cans of the mission, --containers "
                     "not negative")
    (args.out / "missions").mkdir(parents=True, exist_ok=True)
    (args.out / "trials").mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    expected = 0
    for seed in seeds:
        world = seeded_mission(seed, mission, stations, args.pushes, args.containers)
        expected = len([c for c in world["cans"] if c["class"] != "brown_cup"])
        path = args.out / "missions" / f"seed_{seed}.yaml"
        path.write_text(yaml.safe_dump(world), encoding="utf-8")
    trials = [(seed, method) for seed in seeds for method in methods]
    rows: List[dict] = []
    started = time.monotonic()
    ports: "queue.Queue[int]" = queue.Queue()
    for job in range(args.jobs):
        ports.put(args.port + job)
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_trial, method, seed, args.out / "missions" / f"seed_{seed}.yaml",
                               args.out, ports, args.timeout, args.sensors, args.max_rtf,
                               [f"base:={args.base}"]):
                   (seed, method)
                   for seed, method in trials}
        for future in concurrent.futures.as_completed(futures):
            seed, method = futures[future]
            doc, wall = future.result()
            row = trial_row(method, seed, doc, wall, expected)
            rows.append(row)
            print(f"[{len(rows)}/{len(trials)}] {method} seed {seed}: "
                  f"{'success' if row['success'] else 'FAILED'}, {row['correct']}/{expected} in "
                  f"the right bin, {row['time']} s simulated, path {row['path']} m, stale visits "
                  f"{row['stale_target_visits']}, context {row['context']}, {wall:.0f} s wall"
                  + ("" if doc else " (no report: see logs)"), flush=True)
    rows.sort(key=lambda r: (METHODS.index(r["method"]), r["seed"]))
    write_csv(args.out / "trials.csv", rows)
    table = summarize(rows)
    write_csv(args.out / "table3.csv", table)
    plot(args.out / "table3.png", table)
    print(f"Table III, {args.base} base: {len(trials)} trials in "
          f"{time.monotonic() - started:.0f} s wall "
          f"({args.jobs} at once, real-time factor "
          f"{'uncapped' if args.max_rtf == 0 else f'at most {args.max_rtf:g}'})")
    for t in table:
        print(f"  {t['method']:<10} success {t['success_pct']}% "
              f"[{t['wilson_low_pct']}, {t['wilson_high_pct']}] (paper {t['paper_success_pct']}), "
              f"completion {t['completion_pct']}% (paper {t['paper_completion_pct']}), "
              f"time {t['success_time_s']} s (last delivery {t['success_delivery_time_s']} s), "
              f"path {t['success_path_m']} m, "
              f"stale visits {t['stale_target_visits']} arrivals + "
              f"{t['stale_target_disproved']} disproved on the way "
              f"(paper {t['paper_stale_target_visits'] or '-'}), context {t['context']} "
              f"(paper {t['paper_context']})")
    return 0 if all(r["report"] == "ok" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
