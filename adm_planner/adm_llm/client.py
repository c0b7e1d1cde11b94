"""HTTP transport of the LLM planner backends: dialects, failure classes, retries, backoff,
Retry-After. One call is one ask; the caller owns the re-asks."""
from __future__ import annotations

import email.utils
import http.client
import json
import math
import random
import socket
import sys
import threading
import time
import urllib.parse
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple

import jsonschema

from adm_llm import wire

@dataclass
class ClientConfig:
    api: str = "responses"                 # responses | chat
    dialect: str = "auto"                  # auto | openai | json_object_schema | json_object
    base_url: str = "https://api.openai.com"
    model: str = "gpt-5-mini"
    timeout: float = 60.0                  # seconds for one HTTP request, all of it
    max_retries: int = 4                   # extra tries on transient failures only
    backoff_base: float = 1.0              # seconds; doubles per retry, with jitter
    backoff_max: float = 30.0
    max_retry_after: float = 5.0           # cap on a server's Retry-After
    max_output_tokens: int = 2000
    deadline: float = 120.0                # seconds for one plan request: tries and waits
    max_response_bytes: int = 4 << 20      # a larger answer is refused unread


@dataclass
class PlanResult:
    """One ask: the caller owns the re-ask budget (the planner's or the benchmark's
    max_reasks), so re-asks never nest. `failure` is "" on success, else the kind of the
    last error; a kind in wire.REASKABLE is worth a re-ask with `errors` as feedback."""
    success: bool
    plan_json: str = ""
    errors: List[str] = field(default_factory=list)
    failure: str = ""
    posts: int = 0                         # HTTP POSTs, retries and dialect probes included
    retries: int = 0                       # POSTs repeated after a transient failure
    api: str = ""
    dialect: str = ""
    usage: wire.Usage = field(default_factory=wire.Usage)
    latency: float = 0.0


class Rejected(Exception):
    """No usable HTTP answer; `kind` is transport, invalid_request, format_rejected or
    no_responses_api."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(f"{kind}: {message}")
        self.kind = kind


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


def finite_float(text: str) -> float:
    """A JSON number that fits a double: 1e999 would become inf, which no JSON can carry on."""
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"number {text[:24]} is out of range")
    return value


def error_text(data: bytes) -> str:
    """An error body as text for classification and messages, whatever its bytes."""
    return data[:2000].decode("utf-8", errors="replace")


def schema_problem(error: jsonschema.ValidationError) -> str:
    """One schema violation for the model to correct: where, and what. A step that matches
    none of a query schema's forms says what is wrong with the nearest form, not only that
    no form matched."""
    where = "$" + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in error.path)
    if error.context:
        forms: Dict[Any, List[jsonschema.ValidationError]] = {}
        for sub in error.context:
            forms.setdefault(sub.relative_schema_path[0], []).append(sub)
        # The nearest form: one of the step's own skill, with the fewest problems (as the
        # planner's JsonSchema judges it).
        nearest = min(forms.values(), key=lambda problems: (
            any(list(p.relative_path)[:1] == ["skill"] for p in problems), len(problems)))
        return f"{where}: matches none of the allowed forms (nearest: {nearest[0].message})"
    return f"{where}: {error.message}"


class PlanClient:
    """Asks an OpenAI-compatible server for a plan that follows the plan schema. With dialect
    auto it finds the structured-output dialect (and, for a server without /v1/responses, the
    chat API) that the server accepts, remembers it for later requests and logs it."""

    def __init__(self, config: ClientConfig, schema: Dict[str, Any], system_prompt: str,
                 api_key: Optional[str], sleep: Callable[[float], None] = time.sleep,
                 rng: Optional[random.Random] = None,
                 log: Callable[[str], None] = lambda message: print(message, file=sys.stderr)) -> None:
        if config.api not in wire.APIS:
            raise ValueError(f"api must be responses or chat, not {config.api!r}")
        self.config = config
        self.schema = schema
        self.system_prompt = system_prompt
        self.validator = jsonschema.Draft7Validator(schema)
        self._api_key = api_key  # never logged, never put in an error message
        self._sleep = sleep
        self._rng = rng or random.Random()
        self._log = log
        self._lock = threading.Lock()  # the node serves requests on several threads
        self._api = config.api
        self._dialects = wire.dialects_to_try(config.api, config.dialect)
        self._dialect = 0
        self._confirmed = False

    @property
    def api(self) -> str:
        return self._api

    @property
    def dialect(self) -> str:
        return self._dialects[self._dialect]

    def backoff(self, retry: int) -> float:
        """Exponential backoff with equal jitter for the retry-th retry (1-based)."""
        cap = min(self.config.backoff_max, self.config.backoff_base * 2 ** (retry - 1))
        return cap / 2 + self._rng.uniform(0, cap / 2)

    def request_plan(self, query_json: str, feedback: List[str],
                     schema: Optional[Dict[str, Any]] = None) -> PlanResult:
        """One ask, under `schema` (the query's own) or the client's plan schema. Never
        raises: every failure ends up in `errors`, with the key redacted."""
        start = time.monotonic()
        self._deadline = start + self.config.deadline
        result = PlanResult(success=False)
        try:
            if schema is None:
                self._ask(query_json, feedback, result, self.schema, self.validator)
            else:
                self._ask(query_json, feedback, result, schema, jsonschema.Draft7Validator(schema))
        except Exception as error:  # noqa: BLE001 - the service must answer whatever happens
            result.errors.append(f"internal: {type(error).__name__}: {error}")
            result.failure = "internal"
        # A model may write lone surrogates, which json.loads keeps and which rospy cannot
        # encode: the errors quote them, so they are escaped here.
        result.errors = [redact(e, self._api_key).encode("utf-8", "backslashreplace").decode("utf-8")
                         for e in result.errors]
        result.latency = time.monotonic() - start
        return result

    def _ask(self, query_json: str, feedback: List[str], result: PlanResult,
             schema: Dict[str, Any], validator: jsonschema.Draft7Validator) -> None:
        while True:
            with self._lock:
                api, dialect = self._api, self.dialect
            result.api, result.dialect = api, dialect
            body = wire.request_body(api, self.config.model, schema, self.system_prompt,
                                     query_json, feedback, self.config.max_output_tokens, dialect)
            try:
                answer_json = self._post_with_retries(api, body, result)
            except Rejected as error:
                result.errors.append(str(error))
                if self._switch_after(error, api, dialect):
                    continue
                result.failure = ("invalid_request" if error.kind == "format_rejected"
                                  else error.kind)
                return
            self._confirm(api, dialect)
            result.usage = wire.usage_of(api, answer_json)
            try:
                result.plan_json = self._plan_text(api, answer_json, validator)
                result.success = True
            except wire.WireError as error:
                result.errors.append(str(error))
                result.failure = error.kind
            return

    def _switch_after(self, error: Rejected, api: str, dialect: str) -> bool:
        """Under auto: the next dialect after a format rejection, chat after a missing
        Responses route. Each is tried once; the switch holds for later requests."""
        if self.config.dialect != "auto":
            return False
        with self._lock:
            if (api, dialect) != (self._api, self.dialect):
                return True  # another request switched meanwhile: use what it found
            if error.kind == "format_rejected" and self._dialect + 1 < len(self._dialects):
                self._dialect += 1
                self._log(f"llm_client: {self.config.base_url} refused dialect {dialect} "
                          f"({error}); trying {self.dialect}")
                return True
            if error.kind == "no_responses_api" and self._api == "responses":
                self._api, self._dialects, self._dialect = "chat", wire.DIALECTS, 0
                self._log(f"llm_client: {self.config.base_url} has no Responses API; "
                          "using chat (set api chat, backend openai_chat, to skip this probe)")
                return True
        return False

    def _confirm(self, api: str, dialect: str) -> None:
        with self._lock:
            if self._confirmed or (api, dialect) != (self._api, self.dialect):
                return
            self._confirmed = True
        if self.config.dialect == "auto":
            self._log(f"llm_client: {self.config.base_url} accepts api {api}, "
                      f"dialect {dialect}; using it from now on")

    def _plan_text(self, api: str, answer_json: Any,
                   validator: Optional[jsonschema.Draft7Validator] = None) -> str:
        text = wire.parse(api, answer_json).text
        try:
            # strict=False: raw control characters inside strings, which the grammar of
            # llama-cpp-python's server lets a model write (seen with a tiny model); the plan
            # is written out again below as strict JSON.
            plan = json.loads(text, strict=False, parse_float=finite_float,
                              parse_constant=finite_float)
        except json.JSONDecodeError as error:
            raise wire.WireError("malformed_json", f"the plan is not JSON ({error.msg})") from None
        except ValueError as error:
            raise wire.WireError("malformed_json", f"the plan is not JSON ({error})") from None
        problems = sorted((validator or self.validator).iter_errors(plan), key=lambda e: list(e.path))
        if problems:
            raise wire.WireError("schema_invalid", "; ".join(schema_problem(e) for e in problems[:5]))
        return json.dumps(plan, separators=(",", ":"), sort_keys=True)

    def _remaining(self) -> float:
        return self._deadline - time.monotonic()

    def _post_with_retries(self, api: str, body: Dict[str, Any], result: PlanResult) -> Any:
        """The answer's JSON, or Rejected. Only transient failures are retried."""
        url = wire.endpoint(api, self.config.base_url)
        last = ""
        tries = self.config.max_retries + 1
        for attempt in range(1, tries + 1):
            wait = None
            result.posts += 1
            try:
                status, headers, data = self._post(url, body)
            except HttpFailure as error:
                if not error.retryable:
                    raise Rejected("transport", str(error)) from None
                last = str(error)
            else:
                if status == 200:
                    try:
                        # Bytes that are not UTF-8 become U+FFFD: the answer and its usage
                        # are still read, and the plan check says what is wrong with it.
                        return json.loads(data.decode("utf-8", errors="replace"))
                    except (ValueError, RecursionError):
                        raise Rejected("transport", "HTTP 200 with a body that is not JSON") from None
                text = error_text(data)
                last = f"HTTP {status}: {text[:200]!r}"
                kind = wire.classify_rejection(api, status, text, list(body))
                if kind == "no_responses_api":
                    raise Rejected(kind, f"this server has no Responses API (HTTP 404 on "
                                         f"{url}); use api chat (backend openai_chat)")
                if kind != "transient":
                    raise Rejected(kind, last)
                wait = retry_after_seconds(headers.get("retry-after"))
            if attempt == tries:
                break
            delay = self.backoff(attempt)
            if wait is not None:
                delay = max(delay, min(wait, self.config.max_retry_after))
            if delay >= self._remaining():
                raise Rejected("transport", f"deadline: {self.config.deadline:g} s would pass "
                                            f"before try {attempt + 1}, last: {last}")
            self._sleep(delay)
            result.retries += 1
        raise Rejected("transport", f"gave up after {tries} attempts, last: {last}")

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
