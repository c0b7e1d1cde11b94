"""The real-model benchmark's arithmetic (scripts/real_model_bench.py): rows from
mission_report's document and adm_bench's live.csv, and the direction of ADM against
unfiltered on input tokens. Hand-worked numbers; the benchmark itself is not a test."""
from __future__ import annotations

from pathlib import Path

import pytest

import real_model_bench as bench


def test_a_sim_missions_row_comes_from_the_reports_counters():
    doc = {"complete": True, "delivered": 5, "total": 5, "time": 174.9, "llm_sessions": 10,
           "first_asks_accepted": 8, "asks": 13, "reasks": 3, "fallbacks": 1,
           "input_tokens": 9412, "output_tokens": 5162, "ask_latency_p50": 2.5,
           "ask_latency_p95": 7.0}
    row = bench.sim_row(True, doc)
    assert row["outcome"] == "complete" and row["delivered"] == "5/5"
    assert row["schema"] == "query's own"
    assert bench.first_ask_share(row) == "80 %"  # 8 of 10 sessions
    assert bench.sim_row(False, None) == {"run": "sim mission", "schema": "plan.schema.json",
                                          "method": "adm", "seed": "", "outcome": "no report"}


def live(method: str, seed: int, input_tokens: int) -> dict:
    return {"method": method, "seed": str(seed), "llm_calls": "4", "first_ask_accepted": "1",
            "asks": "9", "reasks": "5", "fallbacks": "2", "input_tokens": str(input_tokens),
            "output_tokens": "300", "latency_p50": "2.25", "latency_p95": "6.5", "success": "1",
            "steps": "80", "model_steps": "12", "policy_steps": "20"}


def test_the_token_direction_sums_the_paired_seeds_per_schema():
    # ADM 800 + 900 = 1700 against unfiltered 1000 + 1000 = 2000: -15.0 %.
    rows = [bench.pilot_row(True, live("adm", 1, 800)), bench.pilot_row(True, live("adm", 2, 900)),
            bench.pilot_row(True, live("unfiltered", 1, 1000)),
            bench.pilot_row(True, live("unfiltered", 2, 1000))]
    assert bench.first_ask_share(rows[0]) == "25 %"
    assert rows[0]["outcome"] == "success" and rows[0]["model_steps"] == "12"
    (line,) = bench.token_direction(rows)
    assert "ADM input tokens 1700 against unfiltered 2000: -15.0 %" in line
    # No unfiltered tokens (the pilot did not run): no direction is claimed.
    assert bench.token_direction(rows[:2]) == []


def test_a_server_that_exits_is_named_with_its_log(tmp_path: Path):
    (tmp_path / "test" / "local_llm").mkdir(parents=True)
    server = tmp_path / "test" / "local_llm" / "local_llm_server"
    server.write_text("#!/bin/sh\necho 'no GGUF here' >&2\nexit 1\n")
    server.chmod(0o755)
    with pytest.raises(RuntimeError, match=r"local_llm_server exited \(1\): see .*server.log"):
        bench.start_server(tmp_path, 18499, tmp_path / "server.log")
    assert "no GGUF here" in (tmp_path / "server.log").read_text()
