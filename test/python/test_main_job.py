"""The README's main job as a newcomer runs it: `scripts/adm run` ends with the summary, a
clean shutdown and exit status 0, with no error banner, and shows the paper's loop (a
relocation under the plan replanned as memory_change). A failed mission exits non-zero and
says why."""
from __future__ import annotations

import os
import re
import socket
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_main_job(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, ADM_SKIP_DEPS="1", ROS_MASTER_URI=f"http://localhost:{free_port()}")
    return subprocess.run(["bash", str(ROOT / "scripts" / "adm"), "run", *args], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=600, check=False)


def test_a_completed_mission_ends_cleanly_and_shows_a_memory_change_replan() -> None:
    run = run_main_job()
    assert run.returncode == 0, run.stdout[-3000:]
    assert "has died" not in run.stdout and "Initiating shutdown" not in run.stdout
    assert "OPENAI_API_KEY" not in run.stdout  # the policy backend needs no key
    assert "mission complete: delivered 5/5" in run.stdout
    replans = re.search(r"replans by reason: (.*)", run.stdout).group(1)
    assert int(re.search(r"memory_change (\d+)", replans).group(1)) >= 1, replans
    # The last screen: the summary, roslaunch's own shutdown, and the verdict.
    tail = run.stdout[run.stdout.index("mission complete: delivered"):]
    assert "ERROR" not in tail and "[adm] mission complete" in re.sub(r"\x1b\[[0-9;]*m", "", tail)


def test_a_mission_out_of_time_exits_non_zero_and_says_why() -> None:
    run = run_main_job("timeout:=3")
    assert run.returncode == 1, run.stdout[-3000:]
    assert "has died" not in run.stdout
    assert re.search(r"mission NOT complete: .*time limit of 3 s passed", run.stdout), run.stdout[-2000:]
