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

/// The two OpenAI wire formats and the structured-output dialects of the chat API, the same
/// as adm_llm.wire on the Python side (its docstring names the servers of each dialect).
enum class WireApi { kResponses, kChat };
WireApi wireApiFromBackend(const std::string& backend);  ///< openai_responses | openai_chat
std::string apiName(WireApi api);                        ///< responses | chat

enum class Dialect { kOpenai, kJsonObjectSchema, kJsonObject };
std::string dialectName(Dialect dialect);
/// The dialects `setting` tries in order: auto gives all for chat, openai for responses.
std::vector<Dialect> dialectsToTry(WireApi api, const std::string& setting);

/// What a non-200 answer means; the same rules as adm_llm.wire.classify_rejection.
enum class Rejection { kTransient, kNoResponsesApi, kFormatRejected, kInvalidRequest };
Rejection classifyRejection(WireApi api, long status, const std::string& error_text,
                            const std::vector<std::string>& request_keys);
/// Whether an error body points at a field of the request (a validation error, max_tokens,
/// 'model', body.model).
bool namesRequestField(const std::string& error_text, const std::vector<std::string>& request_keys);
/// Failure kinds of an unusable answer that a new ask with the reason can fix.
bool reaskableFailure(const std::string& kind);

struct LlmConfig {
  WireApi api = WireApi::kResponses;
  std::string dialect = "auto";  ///< auto | openai | json_object_schema | json_object
  std::string base_url = "https://api.openai.com";
  std::string model = "gpt-5-mini";
  double timeout = 60.0;      ///< seconds per HTTP request
  int max_retries = 4;        ///< transient failures only
  double backoff_base = 1.0;  ///< seconds, doubled per retry, equal jitter
  double backoff_max = 30.0;
  double max_retry_after = 5.0;  ///< seconds: the cap on a server's Retry-After
  int max_output_tokens = 2000;
};

/// `defaults` with the transport's keys of an llm_client parameter file
/// (config/llm_client.yaml: timeout, max_retries, backoff_base, backoff_max,
/// max_retry_after, max_output_tokens), so that adm_bench's C++ client and llm_client read
/// their settings from one file. A key that is not a number (or not positive) throws
/// std::invalid_argument naming it; base_url, model and dialect stay the caller's.
LlmConfig loadLlmConfig(const std::string& path, LlmConfig defaults = {});

struct TokenUsage {
  long input = 0;
  long output = 0;
  long total = 0;
  bool reported = false;  ///< the answer carried a usage object; zeros are then not estimates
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
                           const std::vector<std::string>& feedback, int max_output_tokens,
                           Dialect dialect = Dialect::kOpenai);
std::string endpoint(WireApi api, const std::string& base_url);
/// Token usage of an answer, also of one that carries no usable plan.
TokenUsage usageOf(WireApi api, const nlohmann::json& body);
/// The plan text of an answer. Throws WireError (refusal, incomplete, no_output, api_error).
std::string planText(WireApi api, const nlohmann::json& body);
/// `text` with raw control characters inside JSON strings escaped (\u000a): the grammar of
/// llama-cpp-python's server lets a model write them, and JSON forbids them. Python's
/// json.loads(strict=False) reads the same.
std::string escapeControlCharactersInStrings(const std::string& text);
/// Retry-After as seconds (delta-seconds or HTTP date), or a negative value.
double retryAfterSeconds(const std::string& value, double now_epoch);

/// One ask. `failure` is empty on success, else the last error's kind (see reaskableFailure).
struct LlmAnswer {
  bool success = false;
  std::string plan_json;
  std::vector<std::string> errors;
  std::string failure;
  int posts = 0;    ///< HTTP POSTs: retries and dialect probes included
  int retries = 0;  ///< POSTs repeated after a transient failure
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
/// shares the plan schema, the query builder and the validator with the ROS path. One
/// requestPlan is one ask: the caller owns the re-ask budget. With dialect auto it finds the
/// dialect (and, without /v1/responses, the chat API) the server accepts and keeps it.
class LlmClient {
 public:
  LlmClient(LlmConfig config, JsonSchema schema, std::string system_prompt, std::string api_key,
            std::function<void(double)> sleep = {},
            std::function<void(const std::string&)> log = {});
  /// One ask under `schema` (the query's own), or the client's plan schema when null.
  LlmAnswer requestPlan(const std::string& query, const std::vector<std::string>& feedback,
                        const JsonSchema* schema = nullptr);
  WireApi api() const { return api_; }
  Dialect dialect() const { return dialects_[dialect_index_]; }
  /// Seconds before the retry-th retry (1-based): exponential with equal jitter.
  double backoff(int retry);
  /// POST JSON; public so tests and tools can talk to the fake server's control endpoint.
  HttpResponse post(const std::string& url, const std::string& body) const;

 private:
  struct Rejected {
    Rejection kind;  ///< kTransient here means: transport failure after all retries
    std::string message;
  };
  /// The answer's JSON, or a Rejected (thrown). Only transient failures are retried.
  nlohmann::json postWithRetries(const nlohmann::json& body, LlmAnswer& answer);
  /// Under auto: moves to the next dialect or to chat; false when nothing is left to try.
  bool switchAfter(const Rejected& rejected);
  std::string checkedPlan(const nlohmann::json& answer, const JsonSchema& schema) const;

  LlmConfig config_;
  WireApi api_;
  std::vector<Dialect> dialects_;
  std::size_t dialect_index_ = 0;
  bool confirmed_ = false;
  std::function<void(const std::string&)> log_;
  JsonSchema schema_;
  std::string system_prompt_;
  std::string api_key_;  // never logged, never in an error message
  std::function<void(double)> sleep_;
  std::mt19937_64 rng_{std::random_device{}()};
};

}  // namespace adm::planner
