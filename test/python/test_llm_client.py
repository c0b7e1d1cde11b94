"""PlanClient against the loopback server: every success and failure path of both formats."""
from __future__ import annotations

import json
import socket
from email.utils import formatdate
from pathlib import Path
from typing import List

import pytest

from adm_llm.client import ClientConfig, PlanClient, retry_after_seconds
from adm_llm.fake_server import FakeLlmServer

CONFIG = Path(__file__).resolve().parents[2] / "config"
SCHEMA = json.loads((CONFIG / "plan.schema.json").read_text())
PROMPT = (CONFIG / "llm_system_prompt.txt").read_text().strip()
QUERY = json.dumps({
    "goal": {"text": "deliver", "completion": "all delivered"},
    "robot": {"pose": [0, 0, 0], "holding": None, "last_outcome": None},
    "static": {"rules": [], "skills": [],
               "stations": [{"id": "bin_red", "position": [3, 1], "accepts": ["red_can"]}]},
    "records": [{"id": 4, "class": "red_can", "position": [1, 0], "confidence": 0.9,
                 "status": "observed"}],
    "terminal": {"delivered": [], "count": 0},
}, separators=(",", ":"))
KEY = "test-key-not-real"


@pytest.fixture(scope="module")
def server():
    s = FakeLlmServer().start()
    yield s
    s.stop()


class Recorder:
    def __init__(self) -> None:
        self.sleeps: List[float] = []

    def __call__(self, seconds: float) -> None:
        self.sleeps.append(seconds)


def make_client(server: FakeLlmServer, api: str = "responses", **overrides) -> tuple:
    sleeps = Recorder()
    config = ClientConfig(api=api, base_url=server.base_url, timeout=2.0, backoff_base=0.1,
                          **overrides)
    return PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps), sleeps


@pytest.mark.parametrize("api", ["responses", "chat"])
def test_a_valid_plan_with_usage_and_the_real_request_shape(server, api):
    server.script([])
    client, _ = make_client(server, api)
    result = client.request_plan(QUERY, [])
    assert result.success, result.errors
    plan = json.loads(result.plan_json)
    assert [s["skill"] for s in plan["steps"]] == ["navigate", "approach", "grasp", "navigate",
                                                   "deliver"]
    assert plan["steps"][0]["entity_id"] == 4
    assert result.attempts == 1
    assert result.usage.input_tokens > 0 and result.usage.total_tokens == (
        result.usage.input_tokens + result.usage.output_tokens)
    request = server.state.requests[-1]
    assert request["authorized"]
    body = request["body"]
    assert body["model"] == "gpt-5-mini"
    if api == "responses":
        assert request["path"] == "/v1/responses"
        assert body["store"] is False
        assert body["text"]["format"]["type"] == "json_schema"
        assert body["text"]["format"]["strict"] is True
        assert body["text"]["format"]["schema"] == SCHEMA
    else:
        assert request["path"] == "/v1/chat/completions"
        assert body["response_format"]["json_schema"]["strict"] is True


def test_429_honours_retry_after(server):
    server.script(["rate_limited"], retry_after="2")
    client, sleeps = make_client(server)
    result = client.request_plan(QUERY, [])
    assert result.success and result.attempts == 2
    assert sleeps.sleeps and sleeps.sleeps[0] >= 2.0


def test_500s_back_off_exponentially_then_succeed(server):
    server.script(["server_error", "server_error", "server_error"])
    client, sleeps = make_client(server)
    result = client.request_plan(QUERY, [])
    assert result.success and result.attempts == 4
    # equal jitter: the n-th retry waits between base*2^(n-1)/2 and base*2^(n-1)
    for n, delay in enumerate(sleeps.sleeps, start=1):
        assert 0.1 * 2 ** (n - 1) / 2 <= delay <= 0.1 * 2 ** (n - 1)


def test_retries_run_out(server):
    server.script([], default="server_error")
    client, sleeps = make_client(server, max_retries=2)
    result = client.request_plan(QUERY, [])
    assert not result.success
    assert result.attempts == 3 and len(sleeps.sleeps) == 2
    assert "gave up after 3 attempts" in result.errors[0]


def test_a_stall_past_the_timeout_is_retried(server):
    server.script(["stall"], stall_seconds=1.5)
    sleeps = Recorder()
    config = ClientConfig(base_url=server.base_url, timeout=0.5, backoff_base=0.01)
    result = PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps).request_plan(QUERY, [])
    assert result.success and result.attempts == 2


@pytest.mark.parametrize("api", ["responses", "chat"])
@pytest.mark.parametrize("behaviour,kind", [("malformed", "malformed_json"),
                                            ("schema_invalid", "schema_invalid"),
                                            ("refusal", "refusal"),
                                            ("incomplete", "incomplete")])
def test_unusable_answers_are_re_asked_with_the_reason(server, api, behaviour, kind):
    server.script([behaviour])
    client, _ = make_client(server, api)
    result = client.request_plan(QUERY, ["step 1 (grasp): out_of_order: earlier feedback"])
    assert result.success, result.errors
    assert result.errors[0].startswith(kind)
    second = server.state.requests[-1]["body"]
    messages = second["input"] if api == "responses" else second["messages"]
    assert kind in messages[-1]["content"]
    assert "earlier feedback" in messages[-1]["content"]
    assert result.usage.input_tokens > 0  # the unusable answer's tokens count too


def test_re_asks_run_out(server):
    server.script([], default="refusal")
    client, _ = make_client(server, max_reasks=2)
    result = client.request_plan(QUERY, [])
    assert not result.success
    assert len(result.errors) == 3 and all(e.startswith("refusal") for e in result.errors)


def test_a_client_error_is_not_retried(server):
    server.script([])
    sleeps = Recorder()
    config = ClientConfig(base_url=server.base_url + "/wrong", timeout=1.0)
    result = PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps).request_plan(QUERY, [])
    assert not result.success and result.attempts == 1 and not sleeps.sleeps
    assert "HTTP 404" in result.errors[0]


def test_connection_refused_is_retried_and_reported():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    sleeps = Recorder()
    config = ClientConfig(base_url=f"http://127.0.0.1:{port}", timeout=1.0, max_retries=2)
    result = PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps).request_plan(QUERY, [])
    assert not result.success and result.attempts == 3
    assert "connection error" in result.errors[0]


def test_the_key_never_appears_in_errors(server):
    server.script([], default="server_error")
    client, _ = make_client(server, max_retries=1)
    result = client.request_plan(QUERY, [])
    assert KEY not in json.dumps(result.errors)
    assert all(KEY not in json.dumps(r) for r in server.state.requests)


def test_retry_after_accepts_seconds_and_http_dates():
    assert retry_after_seconds("3") == 3.0
    assert retry_after_seconds(None) is None
    assert retry_after_seconds("soon") is None
    assert 9.0 <= retry_after_seconds(formatdate(1000.0 + 10.0, usegmt=True), now=1000.0) <= 10.0
