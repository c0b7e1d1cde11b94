# llm_client parameters. The API key is read from OPENAI_API_KEY only.
base_url: https://api.openai.com   # a local server: http://127.0.0.1:8080 (llama.cpp), :11434 (Ollama)
model: gpt-5-mini                  # the paper used gpt-5-mini-2025-08-07
timeout: 60.0                      # seconds per HTTP request
max_retries: 4                     # on 408/409/429/5xx and connection errors
backoff_base: 1.0                  # seconds, doubled per retry, equal jitter
backoff_max: 30.0
max_reasks: 2                      # on refusal, incomplete, malformed or schema-invalid output
max_output_tokens: 2000
