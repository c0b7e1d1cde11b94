"""A real instruct model plans, with and without the query's own schema (issue 23): the sim
mission (launch/sim.launch) and the live pilot's paired seeds (adm_bench --live-only), both
planned by SmolLM2-135M-Instruct through llama-cpp-python's server (test/local_llm). Prints,
per run: planning calls that asked the model, first asks accepted, re-asks, fallbacks, tokens
from the server's `usage`, ask latency p50 and p95 (nearest rank), the mission's time and
outcome, and for the pilot the steps that came from the model and from the policy. Writes
real_model.csv. A benchmark, not a test: it asserts nothing about the model's choices.

Usage: /usr/bin/python3 scripts/real_model_bench.py OUT_DIR [--port 18460] [--sim-timeout 300]
           [--pilot-seeds 3] [--skip-sim] [--skip-pilot]
Run after `source .ws/devel/setup.bash`; the server's GGUF comes from `scripts/adm deps test`."""
from __future__ import annotations

import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path
from typing import Dict, List, Optional

MASTER_PORT = 11780  # the mission's own ROS master, apart from rostest's, twin_study's and CI's
SIM_FIELDS = ("llm_sessions", "first_asks_accepted", "asks", "reasks", "fallbacks",
              "input_tokens", "output_tokens", "ask_latency_p50", "ask_latency_p95")


def start_server(root: Path, port: int, log: Path) -> subprocess.Popen:
    """SmolLM2 on llama-cpp-python's server; returns once it answers /v1/models."""
    server = subprocess.Popen([str(root / "test" / "local_llm" / "local_llm_server"), "--port",
                               str(port), "--model", "smollm2"], stdout=log.open("w"),
                              stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if server.poll() is not None:
            raise RuntimeError(f"local_llm_server exited ({server.returncode}): see {log}")
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/v1/models", timeout=2):
                return server
        except OSError:
            time.sleep(1)
    stop(server)
    raise RuntimeError(f"local_llm_server did not answer within 120 s: see {log}")


def stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def sim_mission(url: str, query_schema: bool, timeout: float, out: Path) -> Optional[dict]:
    """One sim mission planned by the model; mission_report's document, or None."""
    name = f"sim_{'query' if query_schema else 'plan'}_schema"
    report = out / f"{name}.json"
    report.unlink(missing_ok=True)
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{MASTER_PORT}",
               ROS_LOG_DIR=str(out / "logs" / name))
    command = ["roslaunch", "-p", str(MASTER_PORT), "adm", "sim.launch", "backend:=openai_chat",
               f"base_url:={url}", "model:=smollm2", f"query_schema:={str(query_schema).lower()}",
               f"timeout:={timeout}", f"report_json:={report}"]
    with (out / f"{name}.log").open("w", encoding="utf-8") as log:
        try:
            subprocess.run(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                           timeout=120 + 3 * timeout, check=False)
        except subprocess.TimeoutExpired:
            log.write("\nreal_model_bench: the mission was cut off\n")
    try:
        return json.loads(report.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def sim_row(query_schema: bool, doc: Optional[dict]) -> Dict[str, object]:
    row: Dict[str, object] = {"run": "sim mission", "schema": schema_name(query_schema),
                              "method": "adm", "seed": ""}
    if doc is None:
        return dict(row, outcome="no report")
    row.update({key: doc.get(key, "") for key in SIM_FIELDS})
    row.update(outcome="complete" if doc.get("complete") else "not complete",
               delivered=f"{doc.get('delivered', 0)}/{doc.get('total', 0)}",
               time=doc.get("time", ""), model_steps="", policy_steps="")
    return row


def pilot(url: str, query_schema: bool, seeds: int, out: Path) -> List[dict]:
    """The live pilot's paired seeds, ADM then unfiltered; adm_bench's live.csv rows."""
    name = f"pilot_{'query' if query_schema else 'plan'}_schema"
    command = ["rosrun", "adm", "adm_bench", "--out", str(out / name), "--live-url", url, "--live-api", "openai_chat",
               "--live-model", "smollm2", "--live-only", "--live-seeds", str(seeds), "--no-plot"]
    if not query_schema:
        command.append("--live-plan-schema")
    (out / name).mkdir(parents=True, exist_ok=True)
    with (out / f"{name}.log").open("w", encoding="utf-8") as log:
        subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, check=False)
    try:
        with (out / name / "live.csv").open(encoding="utf-8") as f:
            return list(csv.DictReader(f))
    except OSError:
        return []


def pilot_row(query_schema: bool, r: dict) -> Dict[str, object]:
    return {"run": "live pilot", "schema": schema_name(query_schema), "method": r["method"],
            "seed": r["seed"], "llm_sessions": r["llm_calls"],
            "first_asks_accepted": r["first_ask_accepted"], "asks": r["asks"],
            "reasks": r["reasks"], "fallbacks": r["fallbacks"],
            "input_tokens": r["input_tokens"], "output_tokens": r["output_tokens"],
            "ask_latency_p50": round(float(r["latency_p50"]), 3),
            "ask_latency_p95": round(float(r["latency_p95"]), 3),
            "outcome": "success" if r["success"] == "1" else "failed", "delivered": "",
            "time": f"{r['steps']} steps", "model_steps": r["model_steps"],
            "policy_steps": r["policy_steps"]}


def schema_name(query_schema: bool) -> str:
    return "query's own" if query_schema else "plan.schema.json"


def first_ask_share(row: Dict[str, object]) -> str:
    try:
        sessions = int(row["llm_sessions"])
        return f"{100.0 * int(row['first_asks_accepted']) / sessions:.0f} %" if sessions else "-"
    except (KeyError, ValueError):
        return "-"


def token_direction(rows: List[Dict[str, object]]) -> List[str]:
    """ADM against unfiltered on input tokens, per schema, over the pilot's paired seeds."""
    lines = []
    for schema in sorted({str(r["schema"]) for r in rows if r["run"] == "live pilot"}):
        total = {m: sum(int(r["input_tokens"]) for r in rows if r["run"] == "live pilot"
                        and r["schema"] == schema and r["method"] == m)
                 for m in ("adm", "unfiltered")}
        if total["unfiltered"]:
            change = 100.0 * (total["adm"] - total["unfiltered"]) / total["unfiltered"]
            lines.append(f"live pilot, {schema}: ADM input tokens {total['adm']} against "
                         f"unfiltered {total['unfiltered']}: {change:+.1f} % (the paper: -14.4 %)")
    return lines


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", type=Path)
    parser.add_argument("--port", type=int, default=18460, help="the model server's port")
    parser.add_argument("--sim-timeout", type=float, default=300.0, help="simulated seconds")
    parser.add_argument("--pilot-seeds", type=int, default=3)
    parser.add_argument("--skip-sim", action="store_true")
    parser.add_argument("--skip-pilot", action="store_true")
    args = parser.parse_args(argv[1:])
    root = Path(__file__).resolve().parent.parent  # the checkout: test/local_llm
    args.out.mkdir(parents=True, exist_ok=True)
    url = f"http://127.0.0.1:{args.port}"
    server = start_server(root, args.port, args.out / "local_llm_server.log")
    rows: List[Dict[str, object]] = []
    try:
        for query_schema in (True, False):
            if not args.skip_sim:
                started = time.monotonic()
                rows.append(sim_row(query_schema, sim_mission(url, query_schema,
                                                              args.sim_timeout, args.out)))
                rows[-1]["wall"] = round(time.monotonic() - started, 1)
                print_row(rows[-1])
            if not args.skip_pilot:
                started = time.monotonic()
                for r in pilot(url, query_schema, args.pilot_seeds, args.out):
                    rows.append(pilot_row(query_schema, r))
                    print_row(rows[-1])
                print(f"  (pilot, {schema_name(query_schema)}: "
                      f"{time.monotonic() - started:.0f} s wall)", flush=True)
    finally:
        stop(server)
    if rows:
        fields = list(dict.fromkeys(key for row in rows for key in row))
        with (args.out / "real_model.csv").open("w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=fields, restval="")
            writer.writeheader()
            writer.writerows(rows)
    for line in token_direction(rows):
        print(line)
    return 0


def print_row(row: Dict[str, object]) -> None:
    print(f"{row['run']:<11} {row['schema']:<16} {row['method']:<10} seed {row['seed'] or '-':>2}: "
          f"{row['outcome']} {row.get('delivered', '')} in {row.get('time', '')}; LLM sessions "
          f"{row.get('llm_sessions', '-')}, first asks accepted {row.get('first_asks_accepted', '-')} "
          f"({first_ask_share(row)}), re-asks {row.get('reasks', '-')}, fallbacks "
          f"{row.get('fallbacks', '-')}, tokens {row.get('input_tokens', '-')}/"
          f"{row.get('output_tokens', '-')}, ask latency p50 {row.get('ask_latency_p50', '-')} s, "
          f"p95 {row.get('ask_latency_p95', '-')} s"
          + (f", model/policy steps {row['model_steps']}/{row['policy_steps']}"
             if row.get("model_steps") not in (None, "") else ""), flush=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
