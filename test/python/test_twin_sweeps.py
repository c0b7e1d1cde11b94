"""The twin's own scripted flight, cut into sweeps as tello_bridge cuts them
(scripts/twin_sweeps.py): each whole sweep covers at least the planner's min_sweep_coverage,
so the rendered twin's missions can complete on the drone's sweeps alone."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def test_the_twin_flight_sweeps_cover_enough_to_count() -> None:
    with open(ROOT / "config" / "planner.yaml", encoding="utf-8") as f:
        needed = float(yaml.safe_load(f)["min_sweep_coverage"])
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "twin_sweeps.py"), "--laps", "3"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120,
                         check=True)
    coverages = [float(c) for c in re.findall(r"coverage (\d\.\d+)", run.stdout)]
    assert len(coverages) >= 3, run.stdout
    assert min(coverages) >= needed, run.stdout
