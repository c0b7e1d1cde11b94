# llm_client parameters. The API key comes from api_key_file (mode 0600), else from
# OPENAI_API_KEY; never from the parameter server.
base_url: https://api.openai.com   # a local server: http://127.0.0.1:8080 (llama.cpp), :11434 (Ollama)
model: gpt-5-mini                  # the paper used gpt-5-mini-2025-08-07
dialect: auto                      # structured output: auto | openai | json_object_schema | json_object
                                   # (README, "Local models"); auto finds and remembers it
timeout: 60.0                      # seconds for one HTTP request, all of it (a slow drip too)
max_retries: 4                     # transient failures only: 408/409/429, a 5xx naming no request field, timeouts
backoff_base: 1.0                  # seconds, doubled per retry, equal jitter
backoff_max: 30.0
max_output_tokens: 2000
max_retry_after: 5.0               # seconds: the cap on a server's Retry-After
deadline: 120.0                    # seconds for a whole plan request: tries, waits and re-asks
max_response_bytes: 4194304        # a larger answer is refused unread
api_key_file: ""                   # a file holding the key, readable by its owner only
