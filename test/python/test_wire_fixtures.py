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
        plan = json.loads(text, strict=False)  # as PlanClient reads it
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


FIXTURES = json.loads((ROOT / "test" / "fixtures" / "llm_exchanges.json").read_text())


@pytest.mark.parametrize("case", FIXTURES["rejections"], ids=[c["name"] for c in FIXTURES["rejections"]])
def test_rejections_are_classified_as_the_cpp_transport_does(case):
    assert wire.classify_rejection(case["api"], case["status"], case["body"],
                                   case["request_keys"]) == case["expect"]


def test_chat_dialect_bodies_are_what_the_cpp_transport_sends_too():
    prompt = wire.load_system_prompt(str(ROOT / "config" / "llm_system_prompt.txt"))
    for dialect, body in FIXTURES["chat_dialects"].items():
        assert wire.request_body("chat", "gpt-5-mini", SCHEMA, prompt, '{"records":[]}',
                                 ["step 1 (grasp): out_of_order: grasp must follow approach"],
                                 2000, dialect) == body
    schema_in_prompt = FIXTURES["chat_dialects"]["json_object"]["messages"][0]["content"]
    assert json.loads(schema_in_prompt.split("JSON Schema:\n", 1)[1]) == SCHEMA


def test_dialect_settings():
    assert wire.dialects_to_try("chat", "auto") == ("openai", "json_object_schema", "json_object")
    assert wire.dialects_to_try("responses", "auto") == ("openai",)
    assert wire.dialects_to_try("chat", "json_object_schema") == ("json_object_schema",)
    with pytest.raises(ValueError, match="chat dialect"):
        wire.dialects_to_try("responses", "json_object")
    with pytest.raises(ValueError, match="unknown dialect"):
        wire.dialects_to_try("chat", "grammar")
