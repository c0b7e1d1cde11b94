"""The loopback server speaks the real wire format, and our client sends what the official
client sends: proven with the `openai` package (pinned in test/local_llm/requirements.txt,
installed into the local-LLM environment by `scripts/adm deps`).

- The SDK parses every success answer of adm_llm.fake_server, for both APIs, and reads the
  same text, refusal, status and usage from it as adm_llm.wire does.
- For the same call, the request PlanClient sends equals, field by field, the one the SDK
  sends; both are captured on the loopback server."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

from adm_llm import wire
from adm_llm.client import ClientConfig, PlanClient
from adm_llm.fake_server import FakeLlmServer

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = json.loads((ROOT / "config" / "plan.schema.json").read_text())
PROMPT = wire.load_system_prompt(str(ROOT / "config" / "llm_system_prompt.txt"))
QUERY = json.dumps({"robot": {"holding": None},
                    "static": {"stations": [{"id": "bin_red", "accepts": ["red_can"]}]},
                    "records": [{"id": 4, "class": "red_can"}]}, separators=(",", ":"))
SUCCESS_BEHAVIOURS = ["valid", "malformed", "schema_invalid", "refusal", "incomplete",
                      "hallucinated", "grasp_while_holding", "onto_obstacle"]


def sdk(base_url: str, calls: List[Dict[str, Any]]) -> List[Dict[str, Any]]:
    venv = Path(os.environ.get("ADM_LOCAL_LLM_VENV", ROOT / ".ws" / "local-llm-venv"))
    python = venv / "bin" / "python"
    assert python.exists(), f"no local-LLM environment at {venv}: run `scripts/adm deps`"
    out = subprocess.run([str(python), str(ROOT / "test" / "local_llm" / "openai_sdk_probe.py")],
                         input=json.dumps({"base_url": base_url, "calls": calls}),
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    return [json.loads(line) for line in out.stdout.splitlines()]


@pytest.fixture()
def server():
    s = FakeLlmServer().start()
    yield s
    s.stop()


def ours(api: str, feedback: List[str]) -> Dict[str, Any]:
    return wire.request_body(api, "gpt-5-mini", SCHEMA, PROMPT, QUERY, feedback, 2000)


@pytest.mark.parametrize("api", ["responses", "chat"])
def test_the_sdk_parses_every_success_answer_as_wire_does(server, api):
    server.script(SUCCESS_BEHAVIOURS)
    body = ours(api, [])
    parsed = sdk(server.base_url, [{"api": api, "kwargs": body}] * len(SUCCESS_BEHAVIOURS))
    assert len(parsed) == len(SUCCESS_BEHAVIOURS)
    for behaviour, read in zip(SUCCESS_BEHAVIOURS, parsed):
        assert "error" not in read, (behaviour, read)
        # The same answer, read by adm_llm.wire (the fake server is deterministic).
        server.state.script = [behaviour]
        _, _, answer = server.state.answer(f"/v1/{'responses' if api == 'responses' else 'chat/completions'}", body)
        usage = wire.usage_of(api, answer)
        assert read["usage"] == [usage.input_tokens, usage.output_tokens, usage.total_tokens]
        try:
            text, kind = wire.parse(api, answer).text, "ok"
        except wire.WireError as error:
            text, kind = None, error.kind
        if kind == "refusal":
            assert read["refusal"], (behaviour, read)
        elif kind == "incomplete":
            assert (read.get("status"), read.get("finish_reason")) in (("incomplete", None),
                                                                       (None, "length"))
        else:
            assert kind == "ok", (behaviour, kind)
            assert read["output_text" if api == "responses" else "content"] == text


@pytest.mark.parametrize("api", ["responses", "chat"])
def test_our_request_equals_the_sdks_field_by_field(server, api):
    feedback = ["step 1 (grasp): out_of_order: grasp must follow approach"]
    server.script([])
    config = ClientConfig(api=api, dialect="openai", base_url=server.base_url, timeout=5.0)
    result = PlanClient(config, SCHEMA, PROMPT, "our-key", log=lambda m: None).request_plan(
        QUERY, feedback)
    assert result.success, result.errors
    sent_by_us = server.state.requests[-1]
    assert sdk(server.base_url, [{"api": api, "kwargs": ours(api, feedback)}])[0].get("error") is None
    sent_by_sdk = server.state.requests[-1]
    assert sent_by_us["path"] == sent_by_sdk["path"]
    assert sent_by_us["authorized"] and sent_by_sdk["authorized"]
    assert set(sent_by_us["body"]) == set(sent_by_sdk["body"])
    for name in sent_by_us["body"]:
        assert sent_by_us["body"][name] == sent_by_sdk["body"][name], name
