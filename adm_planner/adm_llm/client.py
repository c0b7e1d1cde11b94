"""HTTP transport of the LLM planner backends: retries, backoff, Retry-After, re-asks."""
from __future__ import annotations

import email.utils
import http.client
import json
import random
import socket
import threading
import time
import urllib.parse
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple

import jsonschema

from adm_llm import wire

RETRYABLE_STATUS = {408, 409, 429}


@dataclass
class ClientConfig:
    api: str = "responses"                 # responses | chat
    base_url: str = "https://api.openai.com"
    model: str = "gpt-5-mini"
    timeout: float = 60.0                  # seconds for one HTTP request, all of it
    max_retries: int = 4                   # extra tries on 408/409/429/5xx and connection errors
    backoff_base: float = 1.0              # seconds; doubles per retry, with jitter
    backoff_max: float = 30.0
    max_retry_after: float = 5.0           # cap on a server's Retry-After
    max_reasks: int = 2                    # re-asks on refusal, incomplete or invalid output
    max_output_tokens: int = 2000
    deadline: float = 120.0                # seconds for a whole plan request: tries, waits, re-asks
    max_response_bytes: int = 4 << 20      # a larger answer is refused unread


@dataclass
class PlanResult:
    success: bool
    plan_json: str = ""
    errors: List[str] = field(default_factory=list)
    attempts: int = 0
    usage: wire.Usage = field(default_factory=wire.Usage)
    latency: float = 0.0


class TransportError(Exception):
    """No usable HTTP answer after all retries."""

    def __init__(self, message: str, attempts: int) -> None:
        super().__init__(message)
        self.attempts = attempts


class HttpFailure(Exception):
    """One HTTP exchange failed; `retryable` says whether trying again can help."""

    def __init__(self, message: str, retryable: bool) -> None:
        super().__init__(message)
        self.retryable = retryable


def redact(text: str, secret: Optional[str]) -> str:
    """`text` without `secret`: a server may echo the request headers into its error page."""
    return text.replace(secret, "<redacted>") if secret else text


def retry_after_seconds(value: Optional[str], now: Optional[float] = None) -> Optional[float]:
    """Retry-After as seconds: either delta-seconds or an HTTP date."""
    if not value:
        return None
    try:
        return max(0.0, float(value))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError):
        return None
    return max(0.0, when.timestamp() - (time.time() if now is None else now))


class PlanClient:
    """Asks an OpenAI-compatible server for a plan that follows the plan schema."""

    def __init__(self, config: ClientConfig, schema: Dict[str, Any], system_prompt: str,
                 api_key: Optional[str], sleep: Callable[[float], None] = time.sleep,
                 rng: Optional[random.Random] = None) -> None:
        if config.api not in ("responses", "chat"):
            raise ValueError(f"api must be responses or chat, not {config.api!r}")
        self.config = config
        self.schema = schema
        self.system_prompt = system_prompt
        self.validator = jsonschema.Draft7Validator(schema)
        self._api_key = api_key  # never logged, never put in an error message
        self._sleep = sleep
        self._rng = rng or random.Random()

    def backoff(self, retry: int) -> float:
        """Exponential backoff with equal jitter for the retry-th retry (1-based)."""
        cap = min(self.config.backoff_max, self.config.backoff_base * 2 ** (retry - 1))
        return cap / 2 + self._rng.uniform(0, cap / 2)

    def request_plan(self, query_json: str, feedback: List[str]) -> PlanResult:
        """Never raises: every failure ends up in `errors`, with the API key redacted."""
        start = time.monotonic()
        self._deadline = start + self.config.deadline
        result = PlanResult(success=False)
        try:
            self._request_plan(query_json, feedback, result)
        except Exception as error:  # noqa: BLE001 - the service must answer whatever happens
            result.errors.append(f"internal: {type(error).__name__}: {error}")
        result.errors = [redact(e, self._api_key) for e in result.errors]
        result.latency = time.monotonic() - start
        return result

    def _request_plan(self, query_json: str, feedback: List[str], result: PlanResult) -> None:
        asked_with = list(feedback)
        for _ in range(self.config.max_reasks + 1):
            body = wire.request_body(self.config.api, self.config.model, self.schema,
                                     self.system_prompt, query_json, asked_with,
                                     self.config.max_output_tokens)
            try:
                answer_json, attempts = self._post_with_retries(body)
                result.attempts += attempts
            except TransportError as error:
                result.attempts += error.attempts
                result.errors.append(str(error))
                return
            try:
                result.usage.add(wire.usage_of(self.config.api, answer_json))
                result.plan_json = self._plan_text(answer_json)
                result.success = True
                return
            except wire.WireError as error:
                result.errors.append(str(error))
                asked_with = list(feedback) + [str(error)]
            if self._remaining() <= 0:
                result.errors.append(f"deadline: no plan within {self.config.deadline:g} s")
                return

    def _remaining(self) -> float:
        return self._deadline - time.monotonic()

    def _plan_text(self, answer_json: Any) -> str:
        text = wire.parse(self.config.api, answer_json).text
        try:
            plan = json.loads(text)
        except json.JSONDecodeError as error:
            raise wire.WireError("malformed_json", f"the plan is not JSON ({error.msg})") from None
        problems = sorted(self.validator.iter_errors(plan), key=lambda e: list(e.path))
        if problems:
            where = lambda e: "$" + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in e.path)
            raise wire.WireError("schema_invalid", "; ".join(f"{where(e)}: {e.message}" for e in problems[:5]))
        return json.dumps(plan, separators=(",", ":"), sort_keys=True)

    def _post_with_retries(self, body: Dict[str, Any]) -> Tuple[Any, int]:
        url = wire.endpoint(self.config.api, self.config.base_url)
        last = ""
        tries = self.config.max_retries + 1
        for attempt in range(1, tries + 1):
            wait = None
            try:
                status, headers, data = self._post(url, body)
            except HttpFailure as error:
                if not error.retryable:
                    raise TransportError(str(error), attempt) from None
                last = str(error)
            else:
                if status == 200:
                    try:
                        return json.loads(data), attempt
                    except (ValueError, RecursionError):
                        raise TransportError("HTTP 200 with a body that is not JSON", attempt) from None
                last = f"HTTP {status}: {data[:200]!r}"
                if status not in RETRYABLE_STATUS and status < 500:
                    raise TransportError(last, attempt)
                wait = retry_after_seconds(headers.get("retry-after"))
            if attempt == tries:
                break
            delay = self.backoff(attempt)
            if wait is not None:
                delay = max(delay, min(wait, self.config.max_retry_after))
            if delay >= self._remaining():
                raise TransportError(f"deadline: {self.config.deadline:g} s would pass before "
                                     f"try {attempt + 1}, last: {last}", attempt)
            self._sleep(delay)
        raise TransportError(f"gave up after {tries} attempts, last: {last}", tries)

    def _post(self, url: str, body: Dict[str, Any]) -> Tuple[int, Dict[str, str], bytes]:
        """One POST with a total time limit, no redirects and a size limit on the answer."""
        parts = urllib.parse.urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise HttpFailure(f"not an http(s) URL: {url}", retryable=False)
        limit = min(self.config.timeout, self._remaining())
        if limit <= 0:
            raise HttpFailure("deadline passed before the request", retryable=False)
        connection_class = (http.client.HTTPSConnection if parts.scheme == "https"
                            else http.client.HTTPConnection)
        connection = connection_class(parts.hostname, parts.port, timeout=limit)
        # A server that answers one byte a second never trips a per-read timeout; this timer
        # ends the whole exchange when its time is up, whatever it is doing.
        expired = threading.Event()

        def expire() -> None:
            expired.set()
            sock = connection.sock
            if sock is not None:
                try:
                    sock.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass

        timer = threading.Timer(limit, expire)
        timer.daemon = True
        headers = {"Content-Type": "application/json"}
        if self._api_key:
            headers["Authorization"] = f"Bearer {self._api_key}"
        timer.start()
        try:
            connection.request("POST", parts.path or "/", body=json.dumps(body).encode(),
                               headers=headers)
            response = connection.getresponse()
            answer_headers = {k.lower(): v for k, v in response.getheaders()}
            if 300 <= response.status < 400:
                where = urllib.parse.urlsplit(answer_headers.get("location", "")).netloc or "?"
                raise HttpFailure(f"HTTP {response.status}: redirect to {where} not followed "
                                  "(set base_url to the server that answers)", retryable=False)
            length = answer_headers.get("content-length")
            if length is not None and length.isdigit() and int(length) > self.config.max_response_bytes:
                raise HttpFailure(f"answer of {length} bytes is larger than max_response_bytes "
                                  f"{self.config.max_response_bytes}", retryable=False)
            data = response.read(self.config.max_response_bytes + 1)
            if length is not None and length.isdigit() and len(data) < int(length):
                raise http.client.IncompleteRead(data, int(length) - len(data))
            if len(data) > self.config.max_response_bytes:
                raise HttpFailure("answer larger than max_response_bytes "
                                  f"{self.config.max_response_bytes}", retryable=False)
            return response.status, answer_headers, data
        except HttpFailure:
            raise
        except (http.client.HTTPException, OSError, ValueError) as error:
            if expired.is_set():
                raise HttpFailure(f"timeout: no whole answer within {limit:.1f} s",
                                  retryable=True) from None
            raise HttpFailure(f"connection error: {type(error).__name__}: {error}",
                              retryable=True) from None
        finally:
            timer.cancel()
            connection.close()
