"""Random twin worlds in CI: two seeds of adm_sim/worlds.py through the whole graph with
synthetic sensors (scripts/twin_worlds.py, the benchmark's own runner). Each must end
complete by the physics' truth: no false completion, no stall."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_two_random_worlds_complete_by_the_truth(tmp_path: Path) -> None:
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "twin_worlds.py"), str(tmp_path),
                          "--seeds", "2", "--first-seed", "0", "--port", "11760"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=1500, check=False)
    assert run.returncode == 0, run.stdout[-4000:]
    assert "complete 2, false completions 0, stalled 0" in run.stdout, run.stdout[-4000:]
