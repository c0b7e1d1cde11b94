#!/usr/bin/env python3
"""Makes calls with the official `openai` package (the wire format's reference) and prints
what it parsed, for test_openai_sdk_wire.py. Run with the local-LLM environment's Python.

stdin:  {"base_url": "http://127.0.0.1:PORT", "calls": [{"api": "responses"|"chat",
         "kwargs": {...}}, ...]}
stdout: one JSON object per call: what the SDK read from the answer, or its error.
"""
import json
import sys

import openai


def read_responses(r):
    message = [item for item in r.output if item.type == "message"]
    parts = [part for item in message for part in item.content]
    return {"status": r.status, "output_text": r.output_text,
            "refusal": next((p.refusal for p in parts if p.type == "refusal"), None),
            "incomplete_reason": r.incomplete_details.reason if r.incomplete_details else None,
            "usage": [r.usage.input_tokens, r.usage.output_tokens, r.usage.total_tokens]}


def read_chat(r):
    choice = r.choices[0]
    return {"content": choice.message.content, "refusal": choice.message.refusal,
            "finish_reason": choice.finish_reason,
            "usage": [r.usage.prompt_tokens, r.usage.completion_tokens, r.usage.total_tokens]}


def main():
    job = json.load(sys.stdin)
    client = openai.OpenAI(base_url=job["base_url"] + "/v1", api_key="sdk-probe-key",
                           max_retries=0, timeout=10.0)
    for call in job["calls"]:
        try:
            if call["api"] == "responses":
                out = read_responses(client.responses.create(**call["kwargs"]))
            else:
                out = read_chat(client.chat.completions.create(**call["kwargs"]))
        except Exception as error:  # noqa: BLE001 - reported to the test, which fails on it
            out = {"error": f"{type(error).__name__}: {error}"}
        print(json.dumps(out), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
