"""PlanClient against the loopback server: every success and failure path of both formats."""
from __future__ import annotations

import json
import socket
import threading
from email.utils import formatdate
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path
from typing import List

import pytest

from adm_llm import wire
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


def make_client(server: FakeLlmServer, api: str = "responses", log=None, **overrides) -> tuple:
    sleeps = Recorder()
    config = ClientConfig(api=api, base_url=server.base_url, timeout=2.0, backoff_base=0.1,
                          **overrides)
    return PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps,
                      log=log or (lambda message: None)), sleeps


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
    assert result.posts == 1 and result.retries == 0 and result.failure == ""
    assert (result.api, result.dialect) == (api, "openai")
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
    assert result.success and result.posts == 2 and result.retries == 1
    assert sleeps.sleeps and sleeps.sleeps[0] >= 2.0


def test_500s_back_off_exponentially_then_succeed(server):
    server.script(["server_error", "server_error", "server_error"])
    client, sleeps = make_client(server)
    result = client.request_plan(QUERY, [])
    assert result.success and result.posts == 4 and result.retries == 3
    # equal jitter: the n-th retry waits between base*2^(n-1)/2 and base*2^(n-1)
    for n, delay in enumerate(sleeps.sleeps, start=1):
        assert 0.1 * 2 ** (n - 1) / 2 <= delay <= 0.1 * 2 ** (n - 1)


def test_retries_run_out(server):
    server.script([], default="server_error")
    client, sleeps = make_client(server, max_retries=2)
    result = client.request_plan(QUERY, [])
    assert not result.success
    assert result.posts == 3 and len(sleeps.sleeps) == 2
    assert result.failure == "transport"
    assert result.errors[0].startswith("transport: gave up after 3 attempts")


def test_a_stall_past_the_timeout_is_retried(server):
    server.script(["stall"], stall_seconds=1.5)
    sleeps = Recorder()
    config = ClientConfig(base_url=server.base_url, timeout=0.5, backoff_base=0.01)
    result = PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps).request_plan(QUERY, [])
    assert result.success and result.posts == 2


@pytest.mark.parametrize("api", ["responses", "chat"])
@pytest.mark.parametrize("behaviour,kind", [("malformed", "malformed_json"),
                                            ("schema_invalid", "schema_invalid"),
                                            ("refusal", "refusal"),
                                            ("incomplete", "incomplete")])
def test_an_unusable_answer_is_one_ask_with_a_reaskable_failure(server, api, behaviour, kind):
    """The client never re-asks by itself: the caller's budget is the only one."""
    server.script([behaviour])
    client, sleeps = make_client(server, api)
    result = client.request_plan(QUERY, ["step 1 (grasp): out_of_order: earlier feedback"])
    assert not result.success
    assert result.failure == kind and kind in wire.REASKABLE
    assert result.errors == [result.errors[0]] and result.errors[0].startswith(kind)
    assert result.posts == 1 and not sleeps.sleeps
    sent = server.state.requests[-1]["body"]
    messages = sent["input"] if api == "responses" else sent["messages"]
    assert "earlier feedback" in messages[-1]["content"]
    assert result.usage.input_tokens > 0  # the unusable answer's tokens count too


def test_a_client_error_is_not_retried(server):
    server.script([])
    sleeps = Recorder()
    config = ClientConfig(api="chat", base_url=server.base_url + "/wrong", timeout=1.0)
    result = PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps).request_plan(QUERY, [])
    assert not result.success and result.posts == 1 and not sleeps.sleeps
    assert result.failure == "invalid_request" and "HTTP 404" in result.errors[0]


def test_connection_refused_is_retried_and_reported():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    sleeps = Recorder()
    config = ClientConfig(base_url=f"http://127.0.0.1:{port}", timeout=1.0, max_retries=2)
    result = PlanClient(config, SCHEMA, PROMPT, KEY, sleep=sleeps).request_plan(QUERY, [])
    assert not result.success and result.posts == 3 and result.retries == 2
    assert result.failure == "transport" and "connection error" in result.errors[0]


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


def test_auto_finds_the_dialect_of_llama_cpp_python_and_keeps_it(server):
    server.script([], profile="llama_cpp_python")
    logged: List[str] = []
    client, sleeps = make_client(server, "chat", log=logged.append)
    first = client.request_plan(QUERY, [])
    assert first.success, first.errors
    assert (first.posts, first.retries, first.dialect) == (2, 0, "json_object_schema")
    assert first.errors[0].startswith("format_rejected: HTTP 500")
    assert not sleeps.sleeps  # a refused format is not a transient failure
    sent = [r["body"]["response_format"] for r in server.state.requests]
    assert sent[0]["type"] == "json_schema"
    assert sent[1] == {"type": "json_object", "schema": SCHEMA}
    second = client.request_plan(QUERY, [])
    assert second.success and second.posts == 1 and second.errors == []
    assert len(server.state.requests) == 3
    assert any("refused dialect openai" in line for line in logged)
    assert sum("using it from now on" in line for line in logged) == 1


def test_a_chosen_dialect_the_server_refuses_is_an_invalid_request_not_retried(server):
    server.script([], profile="llama_cpp_python")
    client, sleeps = make_client(server, "chat", dialect="openai")
    result = client.request_plan(QUERY, [])
    assert not result.success
    assert (result.failure, result.posts, result.retries) == ("invalid_request", 1, 0)
    assert not sleeps.sleeps and result.failure not in wire.REASKABLE


def test_no_responses_api_says_so_and_auto_falls_back_to_chat(server):
    server.script([], profile="llama_cpp_python")
    client, _ = make_client(server, "responses", dialect="openai")
    result = client.request_plan(QUERY, [])
    assert (result.success, result.failure, result.posts) == (False, "no_responses_api", 1)
    assert "this server has no Responses API" in result.errors[0]
    assert "use api chat" in result.errors[0]
    logged: List[str] = []
    auto, _ = make_client(server, "responses", log=logged.append)
    first = auto.request_plan(QUERY, [])
    assert first.success, first.errors
    # 404 on /v1/responses, json_schema refused on chat, json_object_schema answered
    assert (first.posts, first.api, first.dialect) == (3, "chat", "json_object_schema")
    assert auto.request_plan(QUERY, []).posts == 1
    assert any("has no Responses API" in line for line in logged)


def test_a_500_that_names_a_request_field_is_not_retried():
    """vLLM and FastAPI servers report a bad field as a 5xx now and then; the same request
    would fail again, so it is not retried (a plain 500 is: see above)."""
    class Handler(BaseHTTPRequestHandler):
        def do_POST(self) -> None:
            self.rfile.read(int(self.headers["Content-Length"]))
            body = b'{"error": "max_tokens must be at most 1024"}'
            self.send_response(500)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args) -> None:
            pass

    httpd = HTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        sleeps = Recorder()
        config = ClientConfig(api="chat", base_url=f"http://127.0.0.1:{httpd.server_address[1]}",
                              timeout=2.0)
        result = PlanClient(config, SCHEMA, PROMPT, None, sleep=sleeps,
                            log=lambda m: None).request_plan(QUERY, [])
    finally:
        httpd.shutdown()
        httpd.server_close()
    assert (result.failure, result.posts, result.retries) == ("invalid_request", 1, 0)
    assert not sleeps.sleeps


def test_a_lone_surrogate_in_an_error_is_escaped_for_ros(server):
    """json.loads keeps lone surrogates; rospy cannot encode them, so errors escape them."""
    client, _ = make_client(server, "chat")
    client._plan_text = lambda api, answer, validator=None: (_ for _ in ()).throw(
        wire.WireError("schema_invalid", "'\ud800' is not one of ['navigate']"))
    server.script([])
    result = client.request_plan(QUERY, [])
    assert result.failure == "schema_invalid"
    result.errors[0].encode("utf-8")  # would raise UnicodeEncodeError unescaped
    assert "\\ud800" in result.errors[0]


@pytest.mark.parametrize("number", ["1e999", "-44e36992", "NaN", "Infinity"])
def test_a_number_no_double_holds_is_malformed_json(server, number):
    """json.loads would read 1e999 as inf, which json.dumps writes as Infinity: not JSON."""
    client, _ = make_client(server, "chat")
    plan = ('{"rationale": "r", "steps": [{"skill": "navigate", "entity_id": null, '
            '"station_id": null, "pose": {"x": %s, "y": 0, "yaw": 0}}]}' % number)
    with pytest.raises(wire.WireError, match="malformed_json"):
        client._plan_text("chat", {"choices": [{"message": {"content": plan},
                                                "finish_reason": "stop"}]})


def narrowed(schema: dict, entity_ids: List[int]) -> dict:
    """The template with entity_id an enum, as the planner's querySchema narrows it."""
    query_schema = json.loads(json.dumps(schema))
    step = query_schema["properties"]["steps"]["items"]["properties"]
    step["entity_id"] = {"type": ["integer", "null"], "enum": entity_ids + [None]}
    return query_schema


@pytest.mark.parametrize("api", ["responses", "chat"])
def test_the_querys_own_schema_goes_on_the_wire_and_judges_the_answer(server, api):
    client, _ = make_client(server, api)
    server.script([])
    accepted = client.request_plan(QUERY, [], narrowed(SCHEMA, [4]))
    assert accepted.success, accepted.errors
    body = server.state.requests[-1]["body"]
    sent = (body["text"]["format"]["schema"] if api == "responses"
            else body["response_format"]["json_schema"]["schema"])
    assert sent == narrowed(SCHEMA, [4])
    # The same answer (entity 4) under a query that exposes only entity 9 is refused by the
    # client before the planner sees it, and is worth a re-ask.
    server.script([])
    refused = client.request_plan(QUERY, [], narrowed(SCHEMA, [9]))
    assert not refused.success and refused.failure == "schema_invalid"
    assert "is not one of [9, None]" in refused.errors[-1]
    # Without one, the client's own schema (config/plan.schema.json) is the judge again.
    server.script([])
    assert client.request_plan(QUERY, []).success


def test_the_clients_defaults_are_config_llm_client_yaml():
    # config/llm_client.yaml is the one home of the client's settings: the dataclass's
    # defaults (and the C++ transport's, checked by LoadLlmConfig in gtest) agree with it.
    from pathlib import Path

    import yaml

    from adm_llm.client import ClientConfig
    shipped = yaml.safe_load((Path(__file__).resolve().parents[2] / "config" / "llm_client.yaml")
                             .read_text(encoding="utf-8"))
    defaults = ClientConfig()
    for key in ("timeout", "max_retries", "backoff_base", "backoff_max", "max_retry_after",
                "max_output_tokens", "deadline", "max_response_bytes", "base_url", "model",
                "dialect"):
        assert getattr(defaults, key) == shipped[key], key
