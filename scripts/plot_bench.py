#!/usr/bin/python3
"""Figures of adm_bench, for the CSVs OUT_DIR holds: Table II (success with Wilson intervals,
context on a log scale), one figure per ablation, and the readings table (each reading's
score against the paper, and DN-14's success beside the paper's). Usage: plot_bench.py OUT_DIR"""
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


METHODS = ["no_memory", "static_memory", "unfiltered_dynamic", "adm", "oracle_state"]


CLOSEST_SHOWN = 10  # combinations of readings drawn, the closest to the paper first


def readings_figure(rows: List[Dict[str, str]], path: Path) -> None:
    """Left: the paper's cells inside our intervals and its orderings kept, for the
    repository's reading, each reading alone and the closest combinations (every combination
    is in readings.csv). Right: DN-14 success by method under the repository's reading, each
    reading alone and the closest combination, with the paper's as black bars."""
    paper = next(r for r in rows if r["readings"] == "paper")
    everything = [r for r in rows if r["readings"] != "paper"]
    score = [int(r["cells_inside"]) + int(r["orderings_kept"]) for r in everything]
    closest = everything[max(range(len(everything)), key=lambda i: (score[i], -i))]
    combinations = sorted((i for i, r in enumerate(everything) if "+" in r["readings"]),
                          key=lambda i: (-score[i], i))[:CLOSEST_SHOWN]
    tables = [r for r in everything if "+" not in r["readings"]] + \
        [everything[i] for i in combinations]
    fig, (ax_score, ax_dn) = plt.subplots(1, 2, figsize=(15, max(4.5, 0.3 * len(tables) + 1.5)),
                                          gridspec_kw={"width_ratios": [1.1, 1]})
    ys = list(range(len(tables)))[::-1]
    cells = [int(r["cells_inside"]) for r in tables]
    orders = [int(r["orderings_kept"]) for r in tables]
    ax_score.barh(ys, cells, color="tab:blue", label="paper cells inside our 95 % intervals (of 20)")
    ax_score.barh(ys, orders, left=cells, color="tab:orange", label="paper orderings kept (of 9)")
    ax_score.set_yticks(ys)
    ax_score.set_yticklabels([r["readings"].replace("+", " + ") for r in tables], fontsize=6)
    ax_score.set_xlim(0, 29)
    combined = sum("+" in r["readings"] for r in everything)
    ax_score.set_title(f"Closeness to the paper: each reading alone, and the {len(combinations)} "
                       f"closest of {combined} combinations\n(closest: {closest['readings']})",
                       fontsize=8)
    ax_score.legend(fontsize=7, loc="lower right")
    shown = [r for r in tables if "+" not in r["readings"]]
    if closest not in shown:
        shown.append(closest)
    width = 0.8 / (len(shown) + 1)
    for i, row in enumerate(shown):
        xs = [j + (i - len(shown) / 2) * width for j in range(len(METHODS))]
        label = row["readings"] if "+" not in row["readings"] else "the closest combination"
        ax_dn.bar(xs, [float(row[f"DN-14 {m} %"]) for m in METHODS], width, label=label)
    xs = [j + (len(shown) / 2) * width for j in range(len(METHODS))]
    ax_dn.bar(xs, [float(paper[f"DN-14 {m} %"]) for m in METHODS], width, color="black",
              label="paper")
    ax_dn.set_xticks(range(len(METHODS)))
    ax_dn.set_xticklabels(METHODS, fontsize=7, rotation=15)
    ax_dn.set_ylabel("DN-14 success (%)")
    ax_dn.set_ylim(0, 105)
    ax_dn.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: List[str]) -> int:
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[1])
    if (out / "table2.csv").exists():
        figure(read(out / "table2.csv"), "method", "Task-level memory comparison",
               out / "table2.png")
    if (out / "readings.csv").exists():
        readings_figure(read(out / "readings.csv"), out / "readings.png")
    for path in sorted(out.glob("ablation_*.csv")):
        name = path.stem[len("ablation_"):]
        figure(read(path), "variant", f"ADM ablation: {name}", out / f"ablation_{name}.png")
    print(f"figures in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
