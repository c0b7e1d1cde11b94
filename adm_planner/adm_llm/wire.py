"""Request bodies and response parsing of the two OpenAI wire formats.

responses: POST {base_url}/v1/responses with text.format = json_schema, strict, store false.
chat:      POST {base_url}/v1/chat/completions with response_format = json_schema (Ollama,
           llama.cpp server, vLLM and other OpenAI-compatible servers).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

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


def request_body(api: str, model: str, schema: Dict[str, Any], system_prompt: str,
                 query_json: str, feedback: List[str], max_output_tokens: int) -> Dict[str, Any]:
    messages = [{"role": "system", "content": system_prompt},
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
            "response_format": {"type": "json_schema",
                                "json_schema": {"name": SCHEMA_NAME, "schema": schema,
                                                "strict": True}},
            "max_tokens": max_output_tokens,
        }
    raise ValueError(f"unknown api {api!r}")


def endpoint(api: str, base_url: str) -> str:
    path = "/v1/responses" if api == "responses" else "/v1/chat/completions"
    return base_url.rstrip("/") + path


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
