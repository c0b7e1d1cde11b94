"""llm_client warns about a missing key only when the planner's backend calls the LLM."""
from __future__ import annotations

from adm_llm.node import missing_key_warning

OPENAI = "https://api.openai.com"


def test_policy_backend_needs_no_key() -> None:
    assert missing_key_warning("policy", OPENAI, None) == ""


def test_llm_backend_without_key_names_the_variable_and_the_file_option() -> None:
    warning = missing_key_warning("openai_responses", OPENAI, None)
    assert "OPENAI_API_KEY" in warning and "api_key_file:=" in warning
    assert missing_key_warning("openai_chat", OPENAI, "") != ""


def test_a_key_or_a_local_server_silences_it() -> None:
    assert missing_key_warning("openai_chat", OPENAI, "sk-x") == ""
    assert missing_key_warning("openai_chat", "http://127.0.0.1:8080", None) == ""
