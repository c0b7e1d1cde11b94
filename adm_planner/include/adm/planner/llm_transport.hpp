#pragma once

#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adm/planner/plan_io.hpp"

namespace adm::planner {

/// The two OpenAI wire formats (the same as adm_llm.wire on the Python side).
enum class WireApi { kResponses, kChat };
WireApi wireApiFromBackend(const std::string& backend);  ///< openai_responses | openai_chat

struct LlmConfig {
  WireApi api = WireApi::kResponses;
  std::string base_url = "https://api.openai.com";
  std::string model = "gpt-5-mini";
  double timeout = 60.0;      ///< seconds per HTTP request
  int max_retries = 4;        ///< on 408/409/429/5xx and connection errors
  double backoff_base = 1.0;  ///< seconds, doubled per retry, equal jitter
  double backoff_max = 30.0;
  double max_retry_after = 60.0;
  int max_reasks = 2;  ///< on refusal, incomplete, malformed or schema-invalid output
  int max_output_tokens = 2000;
};

struct TokenUsage {
  long input = 0;
  long output = 0;
  long total = 0;
};

/// The server answered, but with no usable plan; `kind` matches the Python client's names.
class WireError : public std::runtime_error {
 public:
  WireError(std::string kind, const std::string& message)
      : std::runtime_error(kind + ": " + message), kind(std::move(kind)) {}
  std::string kind;
};

nlohmann::json requestBody(WireApi api, const std::string& model, const nlohmann::json& schema,
                           const std::string& system_prompt, const std::string& query,
                           const std::vector<std::string>& feedback, int max_output_tokens);
std::string endpoint(WireApi api, const std::string& base_url);
/// Token usage of an answer, also of one that carries no usable plan.
TokenUsage usageOf(WireApi api, const nlohmann::json& body);
/// The plan text of an answer. Throws WireError (refusal, incomplete, no_output, api_error).
std::string planText(WireApi api, const nlohmann::json& body);
/// Retry-After as seconds (delta-seconds or HTTP date), or a negative value.
double retryAfterSeconds(const std::string& value, double now_epoch);

struct LlmAnswer {
  bool success = false;
  std::string plan_json;
  std::vector<std::string> errors;
  int attempts = 0;
  TokenUsage usage;
  double latency = 0.0;
};

/// One HTTP exchange; replaceable in tests.
struct HttpResponse {
  long status = 0;                             ///< 0: no answer (connection error or timeout)
  std::map<std::string, std::string> headers;  ///< lower-case names
  std::string body;
  std::string error;
};

/// C++ transport of the LLM backends over libcurl, for the benchmark's live-LLM mode. It
/// shares the plan schema, the query builder and the validator with the ROS path.
class LlmClient {
 public:
  LlmClient(LlmConfig config, JsonSchema schema, std::string system_prompt, std::string api_key,
            std::function<void(double)> sleep = {});
  LlmAnswer requestPlan(const std::string& query, const std::vector<std::string>& feedback);
  /// Seconds before the retry-th retry (1-based): exponential with equal jitter.
  double backoff(int retry);
  /// POST JSON; public so tests and tools can talk to the fake server's control endpoint.
  HttpResponse post(const std::string& url, const std::string& body) const;

 private:
  nlohmann::json postWithRetries(const nlohmann::json& body, int& attempts);
  std::string checkedPlan(const nlohmann::json& answer) const;

  LlmConfig config_;
  JsonSchema schema_;
  std::string system_prompt_;
  std::string api_key_;  // never logged, never in an error message
  std::function<void(double)> sleep_;
  std::mt19937_64 rng_{std::random_device{}()};
};

}  // namespace adm::planner
