"""Request bodies, response parsing and failure classes of the two OpenAI wire formats.

responses: POST {base_url}/v1/responses with text.format = json_schema, strict, store false.
chat:      POST {base_url}/v1/chat/completions with a structured-output dialect:
  openai              response_format {type: json_schema, json_schema: {name, schema, strict}}:
                      OpenAI, llama.cpp's llama-server, Ollama, vLLM.
  json_object_schema  response_format {type: json_object, schema}: llama-cpp-python's server,
                      which answers json_schema with HTTP 500 "Input should be 'text' or
                      'json_object'" and turns this schema into a grammar (also vLLM).
  json_object         response_format {type: json_object}, the schema in the system prompt:
                      any server with a JSON mode; the client's schema check does the rest.
The C++ transport (llm_transport.cpp) implements the same; test/fixtures/llm_exchanges.json
holds the cases both are tested on.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

APIS = ("responses", "chat")
DIALECTS = ("openai", "json_object_schema", "json_object")
# Failure kinds of an unusable answer that a new request with the reason can fix.
REASKABLE = frozenset({"refusal", "incomplete", "no_output", "malformed_answer", "malformed_json",
                       "schema_invalid"})

def load_system_prompt(path: str) -> str:
    """The system prompt shared with the C++ transport (config/llm_system_prompt.txt)."""
    with open(path, encoding="utf-8") as f:
        return f.read().strip()


SCHEMA_NAME = "adm_plan"


class WireError(Exception):
    """The server answered, but not with a usable plan. `kind` names the reason."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(f"{kind}: {message}")
        self.kind = kind


@dataclass
class Usage:
    input_tokens: int = 0
    output_tokens: int = 0
    total_tokens: int = 0

    def add(self, other: "Usage") -> None:
        self.input_tokens += other.input_tokens
        self.output_tokens += other.output_tokens
        self.total_tokens += other.total_tokens


@dataclass
class Answer:
    text: str
    usage: Usage = field(default_factory=Usage)


def user_message(query_json: str, feedback: List[str]) -> str:
    if not feedback:
        return query_json
    reasons = "\n".join(f"- {line}" for line in feedback)
    return (f"{query_json}\n\nYour previous plan was rejected for these reasons:\n{reasons}\n"
            "Answer with a corrected plan.")


def dialects_to_try(api: str, setting: str) -> Tuple[str, ...]:
    """The dialects `auto` tries in order, or the one chosen. The Responses API has one."""
    if setting == "auto":
        return DIALECTS if api == "chat" else ("openai",)
    if setting not in DIALECTS:
        raise ValueError(f"unknown dialect {setting!r} (auto, {', '.join(DIALECTS)})")
    if api == "responses" and setting != "openai":
        raise ValueError(f"dialect {setting} is a chat dialect: use api chat (backend openai_chat)")
    return (setting,)


def response_format(dialect: str, schema: Dict[str, Any]) -> Dict[str, Any]:
    if dialect == "openai":
        return {"type": "json_schema",
                "json_schema": {"name": SCHEMA_NAME, "schema": schema, "strict": True}}
    if dialect == "json_object_schema":
        return {"type": "json_object", "schema": schema}
    if dialect == "json_object":
        return {"type": "json_object"}
    raise ValueError(f"unknown dialect {dialect!r}")


def system_message(dialect: str, system_prompt: str, schema: Dict[str, Any]) -> str:
    """json_object carries no schema on the wire, so the prompt states it."""
    if dialect != "json_object":
        return system_prompt
    return (f"{system_prompt}\nAnswer with JSON that follows this JSON Schema:\n"
            f"{json.dumps(schema, separators=(',', ':'), sort_keys=True)}")


def request_body(api: str, model: str, schema: Dict[str, Any], system_prompt: str,
                 query_json: str, feedback: List[str], max_output_tokens: int,
                 dialect: str = "openai") -> Dict[str, Any]:
    messages = [{"role": "system", "content": system_message(dialect, system_prompt, schema)},
                {"role": "user", "content": user_message(query_json, feedback)}]
    if api == "responses":
        return {
            "model": model,
            "input": messages,
            "text": {"format": {"type": "json_schema", "name": SCHEMA_NAME, "schema": schema,
                                "strict": True}},
            "store": False,
            "max_output_tokens": max_output_tokens,
        }
    if api == "chat":
        return {
            "model": model,
            "messages": messages,
            "response_format": response_format(dialect, schema),
            "max_tokens": max_output_tokens,
        }
    raise ValueError(f"unknown api {api!r}")


def endpoint(api: str, base_url: str) -> str:
    path = "/v1/responses" if api == "responses" else "/v1/chat/completions"
    return base_url.rstrip("/") + path


_NAMES_FORMAT = re.compile(r"response_format|text\.format|json_schema")
_VALIDATION = re.compile(r"validation error|invalid request|unrecognized request argument",
                         re.IGNORECASE)


def names_request_field(error_text: str, request_keys: List[str]) -> bool:
    """Whether an error body points at a field of the request: a validation error, a key
    with an underscore (max_tokens), or a plain key quoted or in a path ('model', body.model)."""
    if _VALIDATION.search(error_text):
        return True
    for key in request_keys:
        if "_" in key and re.search(rf"\b{re.escape(key)}\b", error_text):
            return True
        if re.search(rf"['\"]{re.escape(key)}['\"]|\.{re.escape(key)}\b|\b{re.escape(key)}\.\w",
                     error_text):
            return True
    return False


def classify_rejection(api: str, status: int, error_text: str,
                       request_keys: List[str]) -> str:
    """What a non-200 answer means for the next step:
      no_responses_api  404 on /v1/responses: the server has only chat (say so; auto falls back)
      format_rejected   the server refused the structured-output format (try the next dialect)
      invalid_request   a 4xx, or a 5xx that names a request field: the same request fails again
      transient         408, 409, 429 and other 5xx: retry with backoff"""
    if status in (408, 409, 429):
        return "transient"
    if status == 404 and api == "responses":
        return "no_responses_api"
    if status >= 400 and _NAMES_FORMAT.search(error_text):
        return "format_rejected"
    if 400 <= status < 500:
        return "invalid_request"
    if status >= 500 and names_request_field(error_text, request_keys):
        return "invalid_request"
    return "transient"


def _int(value: Any) -> int:
    return value if isinstance(value, int) else 0


def usage_of(api: str, body: Any) -> Usage:
    """Token usage of an answer, also of one that carries no usable plan."""
    u = body.get("usage") if isinstance(body, dict) else None
    if not isinstance(u, dict):
        return Usage()
    if api == "responses":
        return Usage(_int(u.get("input_tokens")), _int(u.get("output_tokens")),
                     _int(u.get("total_tokens")))
    return Usage(_int(u.get("prompt_tokens")), _int(u.get("completion_tokens")),
                 _int(u.get("total_tokens")))


def parse_responses(body: Dict[str, Any]) -> Answer:
    """The plan text of a Responses API answer. The message is not assumed to be output[0]:
    reasoning items may come first."""
    usage = usage_of("responses", body)
    if body.get("status") == "incomplete":
        reason = (body.get("incomplete_details") or {}).get("reason", "unknown")
        raise WireError("incomplete", f"the response is incomplete ({reason})")
    if body.get("error"):
        raise WireError("api_error", str(body["error"]))
    texts: List[str] = []
    for item in body.get("output") or []:
        if item.get("type") != "message":
            continue
        for part in item.get("content") or []:
            if part.get("type") == "refusal":
                raise WireError("refusal", part.get("refusal", ""))
            if part.get("type") == "output_text":
                texts.append(part.get("text", ""))
    if not texts:
        raise WireError("no_output", "the response holds no output_text message")
    return Answer("".join(texts), usage)


def parse_chat(body: Dict[str, Any]) -> Answer:
    usage = usage_of("chat", body)
    choices = body.get("choices") or []
    if not choices:
        raise WireError("no_output", "the completion has no choices")
    choice = choices[0]
    message = choice.get("message") or {}
    if message.get("refusal"):
        raise WireError("refusal", message["refusal"])
    if choice.get("finish_reason") == "length":
        raise WireError("incomplete", "the completion hit the token limit")
    content: Optional[str] = message.get("content")
    if not content:
        raise WireError("no_output", "the completion message is empty")
    return Answer(content, usage)


def parse(api: str, body: Any) -> Answer:
    """The plan text of an answer, or WireError: whatever shape a server sends (a top-level
    list, `output` as a string, a number for `text`) is a classified error, never a crash."""
    if not isinstance(body, dict):
        raise WireError("malformed_answer", f"the answer is a JSON {type(body).__name__}, "
                                            "not an object")
    try:
        answer = parse_responses(body) if api == "responses" else parse_chat(body)
    except (AttributeError, TypeError, KeyError, IndexError) as error:
        raise WireError("malformed_answer", f"unexpected shape: {type(error).__name__}: {error}") from None
    if not isinstance(answer.text, str):
        raise WireError("malformed_answer", f"the text is a {type(answer.text).__name__}")
    return answer
