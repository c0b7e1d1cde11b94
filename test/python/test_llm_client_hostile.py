"""PlanClient against hostile or broken servers on the loopback: every case ends in a
classified error (or a plan), within its deadline, with the API key never sent to another
host and never in an error text."""
from __future__ import annotations

import json
import socket
import threading
import time
from typing import Callable, List

import pytest

from adm_llm.client import ClientConfig, PlanClient
from test_llm_client import PROMPT, QUERY, SCHEMA, Recorder

KEY = "sk-test-SECRET123"


class RawServer:
    """A TCP server on 127.0.0.1 that reads one HTTP request per connection and lets
    `respond(sock, request_bytes)` write whatever bytes it likes."""

    def __init__(self, respond: Callable[[socket.socket, bytes], None]) -> None:
        self.respond = respond
        self.requests: List[bytes] = []
        self.listener = socket.create_server(("127.0.0.1", 0))
        self.listener.settimeout(0.2)
        self.port = self.listener.getsockname()[1]
        self.running = True
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def serve(self) -> None:
        while self.running:
            try:
                conn, _ = self.listener.accept()
            except socket.timeout:
                continue
            threading.Thread(target=self.handle, args=(conn,), daemon=True).start()

    def handle(self, conn: socket.socket) -> None:
        with conn:
            conn.settimeout(5)
            data = b""
            try:
                while b"\r\n\r\n" not in data:
                    data += conn.recv(65536)
                head, _, rest = data.partition(b"\r\n\r\n")
                length = next((int(line.split(b":")[1]) for line in head.split(b"\r\n")
                               if line.lower().startswith(b"content-length")), 0)
                while len(rest) < length:
                    rest += conn.recv(65536)
                self.requests.append(head + b"\r\n\r\n" + rest)
                self.respond(conn, head)
            except OSError:
                pass

    def stop(self) -> None:
        self.running = False
        self.thread.join(timeout=2)
        self.listener.close()


def answer(status: str, body: bytes, extra: str = "") -> bytes:
    return (f"HTTP/1.1 {status}\r\nContent-Type: application/json\r\n"
            f"Content-Length: {len(body)}\r\n{extra}Connection: close\r\n\r\n").encode() + body


def json_answer(payload) -> Callable[[socket.socket, bytes], None]:
    body = json.dumps(payload).encode()
    return lambda conn, _head: conn.sendall(answer("200 OK", body))


def client_for(url: str, api: str = "responses", **overrides) -> PlanClient:
    settings = dict(api=api, base_url=url, timeout=3.0, max_retries=1, backoff_base=0.01)
    settings.update(overrides)
    return PlanClient(ClientConfig(**settings), SCHEMA, PROMPT, KEY, sleep=Recorder(),
                      log=lambda message: None)


@pytest.fixture
def serve():
    servers: List[RawServer] = []

    def start(respond) -> RawServer:
        servers.append(RawServer(respond))
        return servers[-1]

    yield start
    for server in servers:
        server.stop()


def assert_clean(result) -> None:
    assert not result.success
    assert result.errors
    for error in result.errors:
        assert KEY not in error


def test_a_redirect_to_another_host_is_not_followed_and_gets_no_key(serve):
    other = serve(json_answer({"output": []}))
    redirect = serve(lambda conn, _h: conn.sendall(answer(
        "302 Found", b"", f"Location: http://localhost:{other.port}/v1/responses\r\n")))
    result = client_for(redirect.url).request_plan(QUERY, [])
    assert_clean(result)
    assert "redirect to localhost:" in result.errors[0] and "not followed" in result.errors[0]
    assert other.requests == []
    assert result.posts == 1  # not retried


def test_a_key_that_the_server_reflects_is_redacted(serve):
    def reflect(conn, head):
        conn.sendall(answer("400 Bad Request", head))

    server = serve(reflect)
    result = client_for(server.url).request_plan(QUERY, [])
    assert_clean(result)
    assert b"Bearer sk-test-SECRET123" in server.requests[0]  # it was sent, to this server
    assert "<redacted>" in result.errors[0]


@pytest.mark.parametrize("payload, kind", [
    ([1, 2, 3], "malformed_answer"),                   # a top-level list
    ({"output": "a string"}, "malformed_answer"),      # output as a string
    ({"output": [{"type": "message", "content": [{"type": "output_text", "text": 7}]}]},
     "malformed_answer"),                              # an integer text
])
def test_answers_of_the_wrong_shape_are_classified(serve, payload, kind):
    result = client_for(serve(json_answer(payload)).url).request_plan(QUERY, [])
    assert_clean(result)
    assert result.errors[0].startswith(kind + ":"), result.errors


def test_an_answer_whose_bytes_are_not_utf8_is_read_with_replacement_characters(serve):
    """The plan's text carries \\xe4 followed by a quote (half a UTF-8 sequence): the answer
    is still read, its usage counted, and the plan checked: nothing is lost to a decode error."""
    plan = json.dumps({"rationale": "PLACEHOLDER", "steps": [
        {"skill": "navigate", "entity_id": 4, "station_id": None, "pose": None}]})
    content = json.dumps(plan).encode().replace(b"PLACEHOLDER", b"bad \xe4' byte")
    body = (b'{"choices": [{"index": 0, "message": {"role": "assistant", "content": ' + content
            + b'}, "finish_reason": "stop"}], "usage": {"prompt_tokens": 5, '
            b'"completion_tokens": 3, "total_tokens": 8}}')
    server = serve(lambda conn, _h: conn.sendall(answer("200 OK", body)))
    result = client_for(server.url, api="chat").request_plan(QUERY, [])
    assert result.success, result.errors
    assert result.usage.total_tokens == 8
    assert "\\ufffd" in result.plan_json  # U+FFFD, written as strict ASCII JSON


def test_json_nested_100k_deep_is_an_error_not_a_crash(serve):
    body = b"[" * 100000 + b"]" * 100000
    server = serve(lambda conn, _h: conn.sendall(answer("200 OK", body)))
    result = client_for(server.url).request_plan(QUERY, [])
    assert_clean(result)
    assert "not JSON" in result.errors[0]


@pytest.mark.parametrize("raw", [
    answer("200 OK", b'{"output": []}')[:-5],                              # a short body
    b"HTTP/1.1 FINE\r\n\r\n",                                              # a bad status line
    b"HTTP/1.1 200 OK\r\n" + b"".join(b"X-%d: y\r\n" % i for i in range(150)) + b"\r\n{}",
])
def test_broken_http_is_a_retried_connection_error(serve, raw):
    server = serve(lambda conn, _h: conn.sendall(raw))
    result = client_for(server.url).request_plan(QUERY, [])
    assert_clean(result)
    assert "connection error" in result.errors[0]
    assert result.posts == 2 and len(server.requests) == 2  # retried once


def test_a_server_that_answers_one_byte_a_second_is_cut_off_at_the_deadline(serve):
    stop = threading.Event()

    def dribble(conn, _head):
        for byte in answer("200 OK", b'{"output": []}' + b" " * 100):
            if stop.wait(1.0):
                return
            conn.sendall(bytes([byte]))

    server = serve(dribble)
    start = time.monotonic()
    result = client_for(server.url, timeout=2.0, max_retries=0).request_plan(QUERY, [])
    elapsed = time.monotonic() - start
    stop.set()
    assert_clean(result)
    assert "timeout: no whole answer within 2.0 s" in result.errors[0]
    assert elapsed < 10.0  # not the 120 s the dribble would take


def test_retry_after_is_capped_and_the_whole_call_has_a_deadline(serve):
    server = serve(lambda conn, _h: conn.sendall(answer("429 Too Many Requests", b"{}",
                                                        "Retry-After: 100000\r\n")))
    client = client_for(server.url, max_retries=3, max_retry_after=2.0, deadline=5.0)
    result = client.request_plan(QUERY, [])
    assert_clean(result)
    assert client._sleep.sleeps and max(client._sleep.sleeps) <= 2.0
    # With a deadline shorter than the capped waits, it stops before sleeping past it.
    client = client_for(server.url, max_retries=3, max_retry_after=60.0, deadline=5.0)
    result = client.request_plan(QUERY, [])
    assert "deadline" in result.errors[-1]
    assert sum(client._sleep.sleeps) < 5.0


def test_a_50_mb_answer_is_refused_without_being_read(serve):
    def huge(conn, _head):
        conn.sendall(b"HTTP/1.1 200 OK\r\nContent-Length: 52428800\r\n\r\n")
        try:
            conn.sendall(b" " * (1 << 20))
        except OSError:
            pass

    server = serve(huge)
    result = client_for(server.url).request_plan(QUERY, [])
    assert_clean(result)
    assert "larger than max_response_bytes" in result.errors[0]
    assert result.posts == 1


def test_a_large_answer_without_length_is_cut_at_the_limit(serve):
    def endless(conn, _head):
        conn.sendall(b"HTTP/1.1 200 OK\r\nConnection: close\r\n\r\n")
        try:
            for _ in range(64):
                conn.sendall(b" " * (1 << 20))
        except OSError:
            pass

    server = serve(endless)
    result = client_for(server.url, max_response_bytes=1 << 20).request_plan(QUERY, [])
    assert_clean(result)
    assert "larger than max_response_bytes" in result.errors[0]
