"""HTTP transport of the LLM planner backends: retries, backoff, Retry-After, re-asks."""
from __future__ import annotations

import email.utils
import json
import random
import socket
import time
import urllib.error
import urllib.request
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
    timeout: float = 60.0                  # seconds per HTTP request
    max_retries: int = 4                   # extra tries on 408/409/429/5xx and connection errors
    backoff_base: float = 1.0              # seconds; doubles per retry, with jitter
    backoff_max: float = 30.0
    max_retry_after: float = 60.0          # cap on a server's Retry-After
    max_reasks: int = 2                    # re-asks on refusal, incomplete or invalid output
    max_output_tokens: int = 2000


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
        start = time.monotonic()
        result = PlanResult(success=False)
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
                break
            result.usage.add(wire.usage_of(self.config.api, answer_json))
            try:
                result.plan_json = self._plan_text(answer_json)
                result.success = True
                break
            except wire.WireError as error:
                result.errors.append(str(error))
                asked_with = list(feedback) + [str(error)]
        result.latency = time.monotonic() - start
        return result

    def _plan_text(self, answer_json: Dict[str, Any]) -> str:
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

    def _post_with_retries(self, body: Dict[str, Any]) -> Tuple[Dict[str, Any], int]:
        url = wire.endpoint(self.config.api, self.config.base_url)
        last = ""
        tries = self.config.max_retries + 1
        for attempt in range(1, tries + 1):
            wait = None
            try:
                status, headers, data = self._post(url, body)
            except (urllib.error.URLError, socket.timeout, ConnectionError, OSError) as error:
                last = f"connection error: {getattr(error, 'reason', error)}"
            else:
                if status == 200:
                    try:
                        return json.loads(data), attempt
                    except ValueError:
                        raise TransportError("HTTP 200 with a body that is not JSON", attempt) from None
                last = f"HTTP {status}: {data[:200]!r}"
                if status not in RETRYABLE_STATUS and status < 500:
                    raise TransportError(last, attempt)
                wait = retry_after_seconds(headers.get("Retry-After"))
            if attempt == tries:
                break
            delay = self.backoff(attempt)
            if wait is not None:
                delay = max(delay, min(wait, self.config.max_retry_after))
            self._sleep(delay)
        raise TransportError(f"gave up after {tries} attempts, last: {last}", tries)

    def _post(self, url: str, body: Dict[str, Any]) -> Tuple[int, Dict[str, str], bytes]:
        headers = {"Content-Type": "application/json"}
        if self._api_key:
            headers["Authorization"] = f"Bearer {self._api_key}"
        request = urllib.request.Request(url, data=json.dumps(body).encode(), headers=headers,
                                         method="POST")
        try:
            with urllib.request.urlopen(request, timeout=self.config.timeout) as response:
                return response.status, dict(response.headers), response.read()
        except urllib.error.HTTPError as error:
            return error.code, dict(error.headers or {}), error.read()
