"""adm_bench end to end with a reduced seed count: the table, the CSV, the figures."""
from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import pytest
from workspace import bench_binary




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
