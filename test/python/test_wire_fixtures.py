"""The recorded exchanges that the C++ transport is tested on too: both must agree."""
from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from adm_llm import wire

ROOT = Path(__file__).resolve().parents[2]
EXCHANGES = json.loads((ROOT / "test" / "fixtures" / "llm_exchanges.json").read_text())["exchanges"]
SCHEMA = json.loads((ROOT / "config" / "plan.schema.json").read_text())


@pytest.mark.parametrize("exchange", EXCHANGES, ids=[e["name"] for e in EXCHANGES])
def test_recorded_exchange(exchange):
    api, body, expect = exchange["api"], exchange["response"], exchange["expect"]
    usage = wire.usage_of(api, body)
    assert (usage.input_tokens, usage.output_tokens, usage.total_tokens) == (
        expect["usage"]["input"], expect["usage"]["output"], expect["usage"]["total"])
    kind = "ok"
    plan = None
    try:
        text = wire.parse(api, body).text
        plan = json.loads(text)
        errors = list(jsonschema.Draft7Validator(SCHEMA).iter_errors(plan))
        if errors:
            kind = "schema_invalid"
    except wire.WireError as error:
        kind = error.kind
    except json.JSONDecodeError:
        kind = "malformed_json"
    assert kind == expect["kind"]
    if kind == "ok":
        assert [s["skill"] for s in plan["steps"]] == expect["skills"]
        assert [s["entity_id"] for s in plan["steps"]] == expect["entities"]


def test_request_bodies_match_the_documented_shapes():
    body = wire.request_body("responses", "m", SCHEMA, "prompt", "{}", ["reason"], 100)
    assert body["text"]["format"] == {"type": "json_schema", "name": "adm_plan", "schema": SCHEMA,
                                      "strict": True}
    assert body["store"] is False
    assert "reason" in body["input"][1]["content"]
    chat = wire.request_body("chat", "m", SCHEMA, "prompt", "{}", [], 100)
    assert chat["response_format"]["json_schema"]["strict"] is True
    assert chat["messages"][1]["content"] == "{}"


def test_recorded_requests_are_what_the_client_sends():
    recorded = json.loads((ROOT / "test" / "fixtures" / "llm_exchanges.json").read_text())["requests"]
    prompt = wire.load_system_prompt(str(ROOT / "config" / "llm_system_prompt.txt"))
    for api, body in recorded.items():
        assert wire.request_body(api, "gpt-5-mini", SCHEMA, prompt, '{"records":[]}',
                                 ["step 1 (grasp): out_of_order: grasp must follow approach"],
                                 2000) == body
