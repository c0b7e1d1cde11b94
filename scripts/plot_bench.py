#!/usr/bin/python3
"""Figures of adm_bench: Table II (success with Wilson intervals, context on a log scale)
and one figure per ablation. Usage: plot_bench.py OUT_DIR"""
from __future__ import annotations

import csv
import sys
from collections import OrderedDict
from pathlib import Path
from typing import Dict, List

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCENARIOS = ["S-6", "D-10", "DN-14"]


def read(path: Path) -> List[Dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def grouped(rows: List[Dict[str, str]], key: str) -> "OrderedDict[str, Dict[str, Dict[str, str]]]":
    out: "OrderedDict[str, Dict[str, Dict[str, str]]]" = OrderedDict()
    for row in rows:
        out.setdefault(row[key], {})[row["scenario"]] = row
    return out


def figure(rows: List[Dict[str, str]], key: str, title: str, path: Path) -> None:
    groups = grouped(rows, key)
    fig, (ax_s, ax_c) = plt.subplots(1, 2, figsize=(12, 4.2))
    width = 0.8 / max(1, len(groups))
    for i, (label, by_scenario) in enumerate(groups.items()):
        xs = [j + (i - (len(groups) - 1) / 2) * width for j in range(len(SCENARIOS))]
        rs = [by_scenario.get(s) for s in SCENARIOS]
        success = [float(r["success"]) if r else 0.0 for r in rs]
        lo = [success[k] - float(r["success_lo"]) if r else 0.0 for k, r in enumerate(rs)]
        hi = [float(r["success_hi"]) - success[k] if r else 0.0 for k, r in enumerate(rs)]
        ax_s.bar(xs, success, width, yerr=[lo, hi], capsize=2, label=label)
        ax_c.bar(xs, [float(r["context"]) if r else 0.0 for r in rs], width, label=label)
    for ax in (ax_s, ax_c):
        ax.set_xticks(range(len(SCENARIOS)))
        ax.set_xticklabels(SCENARIOS)
    ax_s.set_ylabel("full-task success [%] (Wilson 95%)")
    ax_s.set_ylim(0, 105)
    ax_c.set_ylabel("context proxy per episode, sum of 48 + 18 n_t")
    ax_c.set_yscale("log")
    ax_s.legend(fontsize=8, loc="lower left")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: List[str]) -> int:
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[1])
    figure(read(out / "table2.csv"), "method", "Task-level memory comparison", out / "table2.png")
    for path in sorted(out.glob("ablation_*.csv")):
        name = path.stem[len("ablation_"):]
        figure(read(path), "variant", f"ADM ablation: {name}", out / f"ablation_{name}.png")
    print(f"figures in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
