#include "adm/planner/llm_transport.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>
#include <regex>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include <curl/curl.h>
#include <yaml-cpp/yaml.h>

#include "adm/memory/types.hpp"

namespace adm::planner {
namespace {

using nlohmann::json;

const char* kSchemaName = "adm_plan";

std::string userMessage(const std::string& query, const std::vector<std::string>& feedback) {
  if (feedback.empty()) return query;
  std::string out = query + "\n\nYour previous plan was rejected for these reasons:\n";
  for (const auto& line : feedback) out += "- " + line + "\n";
  return out + "Answer with a corrected plan.";
}

}  // namespace

std::string escapeControlCharactersInStrings(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  bool escaped = false;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (in_string && byte < 0x20) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04x", byte);
      out += code;
      escaped = false;
      continue;
    }
    out += c;
    if (escaped) {
      escaped = false;
    } else if (in_string && c == '\\') {
      escaped = true;
    } else if (c == '"') {
      in_string = !in_string;
    }
  }
  return out;
}

namespace {

long integer(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number_integer() ? j[key].get<long>() : 0;
}

std::size_t onBody(char* data, std::size_t size, std::size_t count, void* out) {
  static_cast<std::string*>(out)->append(data, size * count);
  return size * count;
}

std::size_t onHeader(char* data, std::size_t size, std::size_t count, void* out) {
  const std::string line(data, size * count);
  const auto colon = line.find(':');
  if (colon != std::string::npos) {
    std::string name = line.substr(0, colon);
    std::transform(name.begin(), name.end(), name.begin(), ::tolower);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r\n") + 1);
    (*static_cast<std::map<std::string, std::string>*>(out))[name] = value;
  }
  return size * count;
}

void initCurlOnce() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

}  // namespace

std::string apiName(WireApi api) { return api == WireApi::kResponses ? "responses" : "chat"; }

std::string dialectName(Dialect dialect) {
  switch (dialect) {
    case Dialect::kOpenai:
      return "openai";
    case Dialect::kJsonObjectSchema:
      return "json_object_schema";
    case Dialect::kJsonObject:
      return "json_object";
  }
  return "?";
}

std::vector<Dialect> dialectsToTry(WireApi api, const std::string& setting) {
  const std::vector<Dialect> all = {Dialect::kOpenai, Dialect::kJsonObjectSchema,
                                    Dialect::kJsonObject};
  if (setting == "auto") return api == WireApi::kChat ? all : std::vector<Dialect>{all[0]};
  for (const Dialect d : all) {
    if (dialectName(d) != setting) continue;
    if (api == WireApi::kResponses && d != Dialect::kOpenai) {
      throw memory::MemoryError("dialect " + setting +
                                " is a chat dialect: use api chat (backend openai_chat)");
    }
    return {d};
  }
  throw memory::MemoryError("unknown dialect '" + setting +
                            "' (auto, openai, json_object_schema, json_object)");
}

bool namesRequestField(const std::string& error_text,
                       const std::vector<std::string>& request_keys) {
  static const std::regex validation(
      "validation error|invalid request|unrecognized request argument", std::regex::icase);
  if (std::regex_search(error_text, validation)) return true;
  for (const auto& key : request_keys) {
    // Keys are the request's own field names: letters and underscores, nothing to escape.
    const std::string pattern =
        key.find('_') != std::string::npos
            ? "\\b" + key + "\\b"
            : "['\"]" + key + "['\"]|\\." + key + "\\b|\\b" + key + "\\.\\w";
    if (std::regex_search(error_text, std::regex(pattern))) return true;
  }
  return false;
}

Rejection classifyRejection(WireApi api, long status, const std::string& error_text,
                            const std::vector<std::string>& request_keys) {
  static const std::regex names_format("response_format|text\\.format|json_schema");
  if (status == 408 || status == 409 || status == 429) return Rejection::kTransient;
  if (status == 404 && api == WireApi::kResponses) return Rejection::kNoResponsesApi;
  if (status >= 400 && std::regex_search(error_text, names_format))
    return Rejection::kFormatRejected;
  if (status >= 400 && status < 500) return Rejection::kInvalidRequest;
  if (status >= 500 && namesRequestField(error_text, request_keys))
    return Rejection::kInvalidRequest;
  return Rejection::kTransient;
}

bool reaskableFailure(const std::string& kind) {
  return kind == "refusal" || kind == "incomplete" || kind == "no_output" ||
         kind == "malformed_answer" || kind == "malformed_json" || kind == "schema_invalid";
}

WireApi wireApiFromBackend(const std::string& backend) {
  if (backend == "openai_responses" || backend == "responses") return WireApi::kResponses;
  if (backend == "openai_chat" || backend == "chat") return WireApi::kChat;
  throw memory::MemoryError("unknown LLM backend '" + backend +
                            "' (openai_responses, openai_chat)");
}

json responseFormat(Dialect dialect, const json& schema) {
  switch (dialect) {
    case Dialect::kOpenai:
      return {{"type", "json_schema"},
              {"json_schema", {{"name", kSchemaName}, {"schema", schema}, {"strict", true}}}};
    case Dialect::kJsonObjectSchema:
      return {{"type", "json_object"}, {"schema", schema}};
    case Dialect::kJsonObject:
      break;
  }
  return {{"type", "json_object"}};
}

json requestBody(WireApi api, const std::string& model, const json& schema,
                 const std::string& system_prompt, const std::string& query,
                 const std::vector<std::string>& feedback, int max_output_tokens, Dialect dialect) {
  // json_object carries no schema on the wire, so the prompt states it (sorted keys, compact,
  // as Python's json.dumps(sort_keys=True, separators=(",", ":")) writes it).
  const std::string system =
      dialect == Dialect::kJsonObject
          ? system_prompt + "\nAnswer with JSON that follows this JSON Schema:\n" + schema.dump()
          : system_prompt;
  const json messages =
      json::array({{{"role", "system"}, {"content", system}},
                   {{"role", "user"}, {"content", userMessage(query, feedback)}}});
  if (api == WireApi::kResponses) {
    return {{"model", model},
            {"input", messages},
            {"text",
             {{"format",
               {{"type", "json_schema"},
                {"name", kSchemaName},
                {"schema", schema},
                {"strict", true}}}}},
            {"store", false},
            {"max_output_tokens", max_output_tokens}};
  }
  return {{"model", model},
          {"messages", messages},
          {"response_format", responseFormat(dialect, schema)},
          {"max_tokens", max_output_tokens}};
}

std::string endpoint(WireApi api, const std::string& base_url) {
  std::string base = base_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  return base + (api == WireApi::kResponses ? "/v1/responses" : "/v1/chat/completions");
}

TokenUsage usageOf(WireApi api, const json& body) {
  if (!body.is_object() || !body.contains("usage") || !body["usage"].is_object()) return {};
  const json& usage = body["usage"];
  if (api == WireApi::kResponses) {
    return {integer(usage, "input_tokens"), integer(usage, "output_tokens"),
            integer(usage, "total_tokens"), true};
  }
  return {integer(usage, "prompt_tokens"), integer(usage, "completion_tokens"),
          integer(usage, "total_tokens"), true};
}

std::string planText(WireApi api, const json& body) {
  if (api == WireApi::kResponses) {
    if (body.value("status", "") == "incomplete") {
      const json details = body.value("incomplete_details", json::object());
      throw WireError("incomplete",
                      "the response is incomplete (" +
                          (details.is_object() ? details.value("reason", "unknown") : "unknown") +
                          ")");
    }
    if (body.contains("error") && !body["error"].is_null())
      throw WireError("api_error", body["error"].dump());
    std::string text;
    bool found = false;
    // The message is not assumed to be output[0]: reasoning items may come first.
    for (const auto& item : body.value("output", json::array())) {
      if (item.value("type", "") != "message") continue;
      for (const auto& part : item.value("content", json::array())) {
        if (part.value("type", "") == "refusal")
          throw WireError("refusal", part.value("refusal", ""));
        if (part.value("type", "") == "output_text") {
          text += part.value("text", "");
          found = true;
        }
      }
    }
    if (!found) throw WireError("no_output", "the response holds no output_text message");
    return text;
  }
  const json choices = body.value("choices", json::array());
  if (!choices.is_array() || choices.empty())
    throw WireError("no_output", "the completion has no choices");
  const json& choice = choices[0];
  const json message = choice.value("message", json::object());
  if (message.contains("refusal") && message["refusal"].is_string() &&
      !message["refusal"].get<std::string>().empty()) {
    throw WireError("refusal", message["refusal"].get<std::string>());
  }
  if (choice.value("finish_reason", "") == "length") {
    throw WireError("incomplete", "the completion hit the token limit");
  }
  if (!message.contains("content") || !message["content"].is_string() ||
      message["content"].get<std::string>().empty()) {
    throw WireError("no_output", "the completion message is empty");
  }
  return message["content"].get<std::string>();
}

double retryAfterSeconds(const std::string& value, double now_epoch) {
  if (value.empty()) return -1.0;
  char* end = nullptr;
  const double seconds = std::strtod(value.c_str(), &end);
  if (end != value.c_str() && *end == '\0') return std::max(0.0, seconds);
  std::tm tm{};
  if (strptime(value.c_str(), "%a, %d %b %Y %H:%M:%S", &tm) == nullptr) return -1.0;
  return std::max(0.0, static_cast<double>(timegm(&tm)) - now_epoch);
}

LlmClient::LlmClient(LlmConfig config, JsonSchema schema, std::string system_prompt,
                     std::string api_key, std::function<void(double)> sleep,
                     std::function<void(const std::string&)> log)
    : config_(std::move(config)),
      api_(config_.api),
      dialects_(dialectsToTry(config_.api, config_.dialect)),
      log_(log ? std::move(log) : [](const std::string& m) { std::cerr << m << "\n"; }),
      schema_(std::move(schema)),
      system_prompt_(std::move(system_prompt)),
      api_key_(std::move(api_key)),
      sleep_(sleep ? std::move(sleep) : [](double s) {
        std::this_thread::sleep_for(std::chrono::duration<double>(s));
      }) {
  initCurlOnce();
}

double LlmClient::backoff(int retry) {
  const double cap = std::min(config_.backoff_max, config_.backoff_base * std::pow(2.0, retry - 1));
  return cap / 2 + std::uniform_real_distribution<double>(0.0, cap / 2)(rng_);
}

HttpResponse LlmClient::post(const std::string& url, const std::string& body) const {
  HttpResponse response;
  CURL* curl = curl_easy_init();
  if (curl == nullptr) {
    response.error = "curl_easy_init failed";
    return response;
  }
  curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
  if (!api_key_.empty())
    headers = curl_slist_append(headers, ("Authorization: Bearer " + api_key_).c_str());
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.c_str());
  curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(config_.timeout * 1000));
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, onBody);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &response.body);
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, onHeader);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &response.headers);
  const CURLcode code = curl_easy_perform(curl);
  if (code == CURLE_OK) {
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &response.status);
  } else {
    response.error = curl_easy_strerror(code);
  }
  curl_slist_free_all(headers);
  curl_easy_cleanup(curl);
  return response;
}

json LlmClient::postWithRetries(const json& body, LlmAnswer& answer) {
  const std::string url = endpoint(api_, config_.base_url);
  // Feedback quotes the model and the parser, whose bytes may stop inside a UTF-8 sequence
  // (nlohmann's "last read: '\xe4'"); they go out as U+FFFD instead of throwing.
  const std::string payload = body.dump(-1, ' ', false, json::error_handler_t::replace);
  std::vector<std::string> keys;
  for (const auto& item : body.items()) keys.push_back(item.key());
  const int tries = config_.max_retries + 1;
  std::string last;
  for (int attempt = 1; attempt <= tries; ++attempt) {
    ++answer.posts;
    const HttpResponse r = post(url, payload);
    double wait = -1.0;
    if (r.status == 0) {
      last = "connection error: " + r.error;
    } else if (r.status == 200) {
      try {
        return json::parse(r.body);
      } catch (const json::parse_error&) {
        throw Rejected{Rejection::kTransient, "transport: HTTP 200 with a body that is not JSON"};
      }
    } else {
      const std::string text = r.body.substr(0, 2000);
      last = "HTTP " + std::to_string(r.status) + ": " + text.substr(0, 200);
      const Rejection kind = classifyRejection(api_, r.status, text, keys);
      if (kind == Rejection::kNoResponsesApi) {
        throw Rejected{kind, "no_responses_api: this server has no Responses API (HTTP 404 on " +
                                 url + "); use api chat (backend openai_chat)"};
      }
      if (kind == Rejection::kFormatRejected) throw Rejected{kind, "format_rejected: " + last};
      if (kind == Rejection::kInvalidRequest) throw Rejected{kind, "invalid_request: " + last};
      const auto header = r.headers.find("retry-after");
      if (header != r.headers.end()) {
        wait = retryAfterSeconds(header->second, static_cast<double>(std::time(nullptr)));
      }
    }
    if (attempt == tries) break;
    double delay = backoff(attempt);
    if (wait >= 0.0) delay = std::max(delay, std::min(wait, config_.max_retry_after));
    sleep_(delay);
    ++answer.retries;
  }
  throw Rejected{Rejection::kTransient,
                 "transport: gave up after " + std::to_string(tries) + " attempts, last: " + last};
}

bool LlmClient::switchAfter(const Rejected& rejected) {
  if (config_.dialect != "auto") return false;
  if (rejected.kind == Rejection::kFormatRejected && dialect_index_ + 1 < dialects_.size()) {
    const std::string refused = dialectName(dialect());
    ++dialect_index_;
    log_("llm transport: " + config_.base_url + " refused dialect " + refused + " (" +
         rejected.message + "); trying " + dialectName(dialect()));
    return true;
  }
  if (rejected.kind == Rejection::kNoResponsesApi && api_ == WireApi::kResponses) {
    api_ = WireApi::kChat;
    dialects_ = dialectsToTry(api_, "auto");
    dialect_index_ = 0;
    log_("llm transport: " + config_.base_url +
         " has no Responses API; using chat (--live-api openai_chat skips this probe)");
    return true;
  }
  return false;
}

std::string LlmClient::checkedPlan(const json& answer, const JsonSchema& schema) const {
  const std::string text = planText(api_, answer);
  json plan;
  try {
    plan = json::parse(escapeControlCharactersInStrings(text));
  } catch (const json::exception& e) {  // a syntax error, or a number out of range (1e999)
    throw WireError("malformed_json", std::string("the plan is not JSON (") + e.what() + ")");
  }
  const auto problems = schema.validate(plan);
  if (!problems.empty()) {
    std::string joined;
    for (std::size_t i = 0; i < problems.size() && i < 5; ++i)
      joined += (i ? "; " : "") + problems[i];
    throw WireError("schema_invalid", joined);
  }
  return plan.dump(-1, ' ', false, json::error_handler_t::replace);
}

LlmAnswer LlmClient::requestPlan(const std::string& query, const std::vector<std::string>& feedback,
                                 const JsonSchema* schema) {
  const JsonSchema& judge = schema ? *schema : schema_;
  const auto start = std::chrono::steady_clock::now();
  LlmAnswer answer;
  json reply;
  for (bool asked = false; !asked;) {
    try {
      reply = postWithRetries(requestBody(api_, config_.model, judge.document(), system_prompt_,
                                          query, feedback, config_.max_output_tokens, dialect()),
                              answer);
      asked = true;
    } catch (const Rejected& rejected) {
      answer.errors.push_back(rejected.message);
      if (switchAfter(rejected)) continue;
      answer.failure = rejected.kind == Rejection::kTransient        ? "transport"
                       : rejected.kind == Rejection::kNoResponsesApi ? "no_responses_api"
                                                                     : "invalid_request";
      answer.latency =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return answer;
    }
  }
  if (!confirmed_) {
    confirmed_ = true;
    if (config_.dialect == "auto") {
      log_("llm transport: " + config_.base_url + " accepts api " + apiName(api_) + ", dialect " +
           dialectName(dialect()) + "; using it from now on");
    }
  }
  answer.usage = usageOf(api_, reply);
  try {
    answer.plan_json = checkedPlan(reply, judge);
    answer.success = true;
  } catch (const WireError& e) {
    answer.errors.push_back(e.what());
    answer.failure = e.kind;
  } catch (const json::exception& e) {  // a shape planText did not expect: a list, a number
    answer.errors.push_back(std::string("malformed_answer: unexpected shape: ") + e.what());
    answer.failure = "malformed_answer";
  }
  answer.latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return answer;
}

LlmConfig loadLlmConfig(const std::string& path, LlmConfig config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  const auto positive = [&](const char* key, auto& field) {
    if (!root[key]) return;
    using Field = std::remove_reference_t<decltype(field)>;
    Field value{};
    try {
      value = root[key].as<Field>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(path + ": " + key + " must be a number");
    }
    if (!(value > 0) || !std::isfinite(static_cast<double>(value))) {
      throw std::invalid_argument(path + ": " + key + " must be positive");
    }
    field = value;
  };
  positive("timeout", config.timeout);
  positive("backoff_base", config.backoff_base);
  positive("backoff_max", config.backoff_max);
  positive("max_retry_after", config.max_retry_after);
  positive("max_output_tokens", config.max_output_tokens);
  if (root["max_retries"]) {  // zero retries is a choice
    try {
      config.max_retries = root["max_retries"].as<int>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(path + ": max_retries must be a whole number");
    }
    if (config.max_retries < 0) throw std::invalid_argument(path + ": max_retries must be >= 0");
  }
  return config;
}

}  // namespace adm::planner
