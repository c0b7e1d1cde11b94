#!/usr/bin/python3
"""The sweeps tello_bridge would cut from a twin world's scripted flight, offline: the flight's
camera poses at the Tello's frame rate, through the bridge's own SweepTracker with the twin's
Tello calibration. Prints each sweep's start, end and coverage. The robot's camera is left
out, so the coverage is the drone's alone. A tool to check a flight, not a test.

Usage: twin_sweeps.py [WORLD] [--window 10] [--min-gain 0.01] [--rate 2] [--laps 4]
                      [--footprint-range 3.5]
WORLD: a twin mission file (default config/twin/mission.yaml)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import List

import numpy as np
import yaml

from adm_drone.calibration import load_calibration
from adm_drone.coverage import SweepTracker
from adm_sim.twin_flight import DroneFlight, camera_pose

ROOT = Path(__file__).resolve().parent.parent


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("world", nargs="?", default=str(ROOT / "config/twin/mission.yaml"))
    parser.add_argument("--window", type=float, default=10.0, help="tello_bridge ~sweep/window")
    parser.add_argument("--min-gain", type=float, default=0.01, help="~sweep/min_gain")
    parser.add_argument("--rate", type=float, default=2.0, help="frames a second (twin tello_rate)")
    parser.add_argument("--laps", type=int, default=4)
    parser.add_argument("--footprint-range", type=float, default=3.5, help="~footprint_range")
    args = parser.parse_args(argv)
    with open(args.world, encoding="utf-8") as f:
        world = yaml.safe_load(f)
    drone = world["drone"]
    flight = DroneFlight(drone["waypoints"], float(drone["speed"]))
    info = load_calibration(f"file://{ROOT}/config/twin/tello_camera.yaml")
    K = np.array(info.K, dtype=float).reshape(3, 3)
    tracker = SweepTracker(tuple(world["arena"]), 0.05, args.window, args.min_gain)
    print(f"flight lap {flight.period:.1f} s; frames at {args.rate:g} Hz")
    for i in range(int(args.laps * flight.period * args.rate)):
        t = i / args.rate
        R, eye = camera_pose(*flight.pose(t), float(drone["camera_pitch"]))
        sweep = tracker.add_view(t, K, info.width, info.height, R, eye, args.footprint_range)
        if sweep is not None:
            print(f"sweep {sweep.started:7.1f} -> {sweep.ended:7.1f} s "
                  f"({sweep.ended - sweep.started:5.1f} s): coverage {sweep.coverage:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
