"""adm_bench end to end with a reduced seed count: the table, the CSV, the figures."""
from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

from workspace import bench_binary

from adm_llm.fake_server import PILOT_SKILLS, FakeLlmServer




def test_reduced_table_csv_and_figures(tmp_path: Path) -> None:
    out = subprocess.run([str(bench_binary()), "--out", str(tmp_path), "--seeds", "6",
                          "--no-ablations", "--quiet"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "Task-level memory evaluation, 6 paired seeds" in out.stdout
    assert "ADM - unfiltered dynamic" in out.stdout and "wall time" in out.stdout
    with (tmp_path / "table2.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0])[:4] == ["scenario", "method", "success", "context"]
    assert {r["scenario"] for r in rows} == {"S-6", "D-10", "DN-14"}
    methods = {r["method"] for r in rows}
    for name in ("adm", "static", "unfiltered", "no_memory", "oracle"):
        assert any(name in m for m in methods), name
    assert (tmp_path / "table2.png").stat().st_size > 10000


def test_the_readings_table_puts_the_paper_beside_each_reading(tmp_path: Path) -> None:
    out = subprocess.run([str(bench_binary()), "--readings", "--out", str(tmp_path), "--seeds",
                          "4"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "closest to the paper:" in out.stdout
    with (tmp_path / "readings.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["readings"] == "paper"
    assert rows[0]["DN-14 static_memory %"] == "62" and rows[0]["DN-14 context adm"] == "2212"
    assert rows[1]["readings"] == "repository"
    assert len(rows) == 1 + 2 ** 7  # the paper, then every combination of the 7 readings
    for row in rows[1:]:
        assert 0 <= int(row["cells_inside"]) <= 20 and 0 <= int(row["orderings_kept"]) <= 9
    assert (tmp_path / "readings.png").stat().st_size > 10000


def test_the_same_seed_gives_the_same_table(tmp_path: Path) -> None:
    runs = []
    for i in range(2):
        d = tmp_path / str(i)
        subprocess.run([str(bench_binary()), "--out", str(d), "--seeds", "4", "--no-ablations",
                        "--no-plot", "--quiet", "--threads", str(i + 1)], check=True,
                       capture_output=True, timeout=300)
        runs.append((d / "episodes.csv").read_text())
    assert runs[0] == runs[1]


def test_bad_arguments_are_refused(tmp_path: Path) -> None:
    out = subprocess.run([str(bench_binary()), "--seeds", "0"], capture_output=True, text=True)
    assert out.returncode == 2 and "--seeds must be >= 1" in out.stderr


def test_the_live_pilot_over_loopback_writes_the_papers_csv(tmp_path: Path) -> None:
    """The paper's pilot end to end over loopback, with GPT-format answers from the loopback
    server: three seeds per dynamic variant (six episodes), the pilot's seven skills, the
    paper's snapshot as the default model, and the CSV the paper's figure needs."""
    server = FakeLlmServer().start()
    try:
        out = subprocess.run([str(bench_binary()), "--live-url", server.base_url, "--live-seeds",
                              "3", "--live-only", "--out", str(tmp_path)],
                             capture_output=True, text=True, timeout=120)
        requests = list(server.state.requests)
    finally:
        server.stop()
    assert out.returncode == 0, out.stderr
    with (tmp_path / "live.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(r["method"], r["seed"]) for r in rows] == [
        (m, s) for m in ("adm", "unfiltered_dynamic") for s in ("1", "2", "3")]
    for r in rows:
        assert r["success"] == "1" and r["fallbacks"] == "0" and r["reasks"] == "0", r
        assert int(r["asks"]) == int(r["llm_calls"]) == int(r["http_posts"]) > 0, r
        assert int(r["total_tokens"]) == int(r["input_tokens"]) + int(r["output_tokens"]) > 0
        assert r["asks_without_usage"] == "0" and float(r["latency"]) > 0
        # The server's plans run as it wrote them, in the pilot's skills, under each query's
        # schema; a delivery replanned while holding is the policy's.
        assert int(r["model_steps"]) > int(r["policy_steps"]) and r["query_schema"] == "1", r
        assert int(r["first_ask_accepted"]) == int(r["llm_calls"]), r
    assert sum(int(r["http_posts"]) for r in rows) == len(requests)
    for request in requests:
        body = request["body"]
        assert request["path"] == "/v1/responses"
        assert body["model"] == "gpt-5-mini-2025-08-07"
        query = json.loads(body["input"][1]["content"])
        assert {s["name"] for s in query["static"]["skills"]} == PILOT_SKILLS
    with (tmp_path / "live_paths.csv").open() as f:
        path = [r for r in csv.DictReader(f) if r["method"] == "adm" and r["seed"] == "1"]
    assert len(path) == int(rows[0]["steps"])
    for before, after in zip(path, path[1:]):
        assert max(abs(int(after["x"]) - int(before["x"])),
                   abs(int(after["y"]) - int(before["y"]))) <= 1  # one cell per step
