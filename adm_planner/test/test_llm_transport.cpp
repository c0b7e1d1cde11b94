// The C++ transport against the recorded exchanges the Python client is tested on, and over
// real HTTP against the same loopback server (adm_llm.fake_server, started here).
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "adm/planner/llm_transport.hpp"
#include "fake_llm_process.hpp"

namespace adm::planner {
namespace {

using nlohmann::json;

json fixtures() {
  std::ifstream in(std::string(ADM_SOURCE_DIR) + "/test/fixtures/llm_exchanges.json");
  return json::parse(in);
}
JsonSchema schema() {
  return JsonSchema::load(std::string(ADM_SOURCE_DIR) + "/config/plan.schema.json");
}
std::string prompt() {
  std::ifstream in(std::string(ADM_SOURCE_DIR) + "/config/llm_system_prompt.txt");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.erase(text.find_last_not_of(" \n\r\t") + 1);
  return text;
}

TEST(RecordedExchanges, ReadTheSameAsThePythonClient) {
  const JsonSchema s = schema();
  for (const auto& exchange : fixtures()["exchanges"]) {
    SCOPED_TRACE(exchange["name"].get<std::string>());
    const WireApi api = wireApiFromBackend(exchange["api"].get<std::string>());
    const TokenUsage usage = usageOf(api, exchange["response"]);
    EXPECT_EQ(usage.input, exchange["expect"]["usage"]["input"].get<long>());
    EXPECT_EQ(usage.total, exchange["expect"]["usage"]["total"].get<long>());
    std::string kind = "ok";
    json plan;
    try {
      plan = json::parse(escapeControlCharactersInStrings(planText(api, exchange["response"])));
      if (!s.validate(plan).empty()) kind = "schema_invalid";
    } catch (const WireError& e) {
      kind = e.kind;
    } catch (const json::parse_error&) {
      kind = "malformed_json";
    }
    EXPECT_EQ(kind, exchange["expect"]["kind"].get<std::string>());
    if (kind != "ok") continue;
    std::vector<std::string> skills;
    for (const auto& step : plan["steps"]) skills.push_back(step["skill"].get<std::string>());
    EXPECT_EQ(json(skills), exchange["expect"]["skills"]);
  }
}

TEST(RecordedExchanges, RequestBodiesEqualThePythonOnes) {
  const auto recorded = fixtures()["requests"];
  const std::vector<std::string> feedback{
      "step 1 (grasp): out_of_order: grasp must follow approach"};
  EXPECT_EQ(requestBody(WireApi::kResponses, "gpt-5-mini", schema().document(), prompt(),
                        R"({"records":[]})", feedback, 2000),
            recorded["responses"]);
  EXPECT_EQ(requestBody(WireApi::kChat, "gpt-5-mini", schema().document(), prompt(),
                        R"({"records":[]})", feedback, 2000),
            recorded["chat"]);
}

TEST(RecordedExchanges, ChatDialectBodiesEqualThePythonOnes) {
  const auto recorded = fixtures()["chat_dialects"];
  const std::vector<std::string> feedback{
      "step 1 (grasp): out_of_order: grasp must follow approach"};
  for (const Dialect d : {Dialect::kJsonObjectSchema, Dialect::kJsonObject}) {
    EXPECT_EQ(requestBody(WireApi::kChat, "gpt-5-mini", schema().document(), prompt(),
                          R"({"records":[]})", feedback, 2000, d),
              recorded[dialectName(d)])
        << dialectName(d);
  }
}

TEST(RecordedExchanges, RejectionsAreClassifiedAsThePythonClientDoes) {
  const std::map<std::string, Rejection> names = {{"transient", Rejection::kTransient},
                                                  {"no_responses_api", Rejection::kNoResponsesApi},
                                                  {"format_rejected", Rejection::kFormatRejected},
                                                  {"invalid_request", Rejection::kInvalidRequest}};
  for (const auto& c : fixtures()["rejections"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    EXPECT_EQ(classifyRejection(wireApiFromBackend(c["api"].get<std::string>()),
                                c["status"].get<long>(), c["body"].get<std::string>(),
                                c["request_keys"].get<std::vector<std::string>>()),
              names.at(c["expect"].get<std::string>()));
  }
}

TEST(Dialects, AutoTriesAllForChatAndOnlyOpenaiForResponses) {
  EXPECT_EQ(dialectsToTry(WireApi::kChat, "auto").size(), 3u);
  EXPECT_EQ(dialectsToTry(WireApi::kResponses, "auto"), std::vector<Dialect>{Dialect::kOpenai});
  EXPECT_EQ(dialectsToTry(WireApi::kChat, "json_object"),
            std::vector<Dialect>{Dialect::kJsonObject});
  EXPECT_THROW(dialectsToTry(WireApi::kResponses, "json_object_schema"), memory::MemoryError);
  EXPECT_THROW(dialectsToTry(WireApi::kChat, "grammar"), memory::MemoryError);
  EXPECT_TRUE(reaskableFailure("schema_invalid"));
  EXPECT_FALSE(reaskableFailure("invalid_request"));
  EXPECT_FALSE(reaskableFailure("transport"));
}

TEST(Usage, SaysWhetherTheServerReportedIt) {
  const json with = json::parse(R"({"usage": {"prompt_tokens": 7, "completion_tokens": 2,
                                              "total_tokens": 9}})");
  const TokenUsage reported = usageOf(WireApi::kChat, with);
  EXPECT_TRUE(reported.reported);
  EXPECT_EQ(reported.total, 9);
  EXPECT_FALSE(usageOf(WireApi::kChat, json::parse(R"({"choices": []})")).reported);
  EXPECT_FALSE(usageOf(WireApi::kResponses, json::parse(R"({"usage": 3})")).reported);
  EXPECT_FALSE(usageOf(WireApi::kResponses, json::parse("[1]")).reported);
}

TEST(ControlCharacters, AreEscapedInsideStringsOnly) {
  // A raw tab and newline inside the string, an escaped quote before them, a newline outside.
  EXPECT_EQ(escapeControlCharactersInStrings("{\"a\":\"x\\\"\t\ny\"}\n"),
            "{\"a\":\"x\\\"\\u0009\\u000ay\"}\n");
  EXPECT_EQ(escapeControlCharactersInStrings("\"\\\\\"\x01"), "\"\\\\\"\x01");  // "\\" closes
}

TEST(RetryAfter, ReadsSecondsAndHttpDates) {
  EXPECT_DOUBLE_EQ(retryAfterSeconds("3", 0), 3.0);
  EXPECT_LT(retryAfterSeconds("", 0), 0.0);
  EXPECT_NEAR(retryAfterSeconds("Thu, 01 Jan 1970 00:16:50 GMT", 1000.0), 10.0, 1e-9);
}

constexpr int kPort = 18197;
const std::string kBase = "http://127.0.0.1:" + std::to_string(kPort);
const char* kQuery =
    R"({"robot":{"holding":null},"static":{"stations":[{"id":"bin_red","accepts":["red_can"]}]},)"
    R"("records":[{"id":4,"class":"red_can"}]})";

class LiveServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new testing::FakeLlmProcess(kPort); }
  static void TearDownTestSuite() { delete server_; }
  static LlmConfig config(WireApi api) {
    LlmConfig c;
    c.api = api;
    c.base_url = kBase;
    c.timeout = 1.0;
    c.backoff_base = 0.05;
    return c;
  }
  void script(const std::string& control) { ASSERT_TRUE(server_->control(control)); }
  LlmClient client(WireApi api, int max_retries = 4, const std::string& dialect = "auto") {
    LlmConfig c = config(api);
    c.max_retries = max_retries;
    c.dialect = dialect;
    return LlmClient(
        c, schema(), prompt(), "test-key-not-real", [this](double s) { sleeps_.push_back(s); },
        [this](const std::string& line) { logged_.push_back(line); });
  }
  std::vector<double> sleeps_;
  std::vector<std::string> logged_;
  static testing::FakeLlmProcess* server_;
};
testing::FakeLlmProcess* LiveServer::server_ = nullptr;

TEST_F(LiveServer, AValidPlanInBothFormats) {
  for (const WireApi api : {WireApi::kResponses, WireApi::kChat}) {
    script(R"({"script": []})");
    const LlmAnswer a = client(api).requestPlan(kQuery, {});
    ASSERT_TRUE(a.success) << a.errors.front();
    EXPECT_EQ(json::parse(a.plan_json)["steps"][0]["entity_id"], 4);
    EXPECT_EQ(a.posts, 1);
    EXPECT_EQ(a.failure, "");
    EXPECT_GT(a.usage.input, 0);
  }
}

TEST_F(LiveServer, RetriesHonourRetryAfterAndBackOff) {
  script(R"({"script": ["rate_limited", "server_error"], "retry_after": "2"})");
  const LlmAnswer a = client(WireApi::kResponses).requestPlan(kQuery, {});
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.posts, 3);
  EXPECT_EQ(a.retries, 2);
  ASSERT_EQ(sleeps_.size(), 2u);
  EXPECT_GE(sleeps_[0], 2.0);
  EXPECT_LE(sleeps_[1], 0.1);  // second retry: base 0.05 * 2
}

TEST_F(LiveServer, AStallPastTheTimeoutIsRetried) {
  script(R"({"script": ["stall"], "stall_seconds": 2.0})");
  const LlmAnswer a = client(WireApi::kChat).requestPlan(kQuery, {});
  EXPECT_TRUE(a.success);
  EXPECT_EQ(a.posts, 2);
}

TEST_F(LiveServer, AnUnusableAnswerIsOneAskWithAReaskableFailure) {
  const std::map<std::string, std::string> kind = {{"malformed", "malformed_json"},
                                                   {"refusal", "refusal"},
                                                   {"incomplete", "incomplete"},
                                                   {"schema_invalid", "schema_invalid"}};
  for (const auto& [behaviour, failure] : kind) {
    script(R"({"script": [")" + behaviour + R"("]})");
    const LlmAnswer a = client(WireApi::kResponses).requestPlan(kQuery, {});
    EXPECT_FALSE(a.success) << behaviour;
    EXPECT_EQ(a.failure, failure);
    EXPECT_TRUE(reaskableFailure(a.failure));
    EXPECT_EQ(a.posts, 1) << behaviour;  // the caller owns the re-asks
    ASSERT_EQ(a.errors.size(), 1u) << behaviour;
  }
}

TEST_F(LiveServer, FeedbackThatIsNotUtf8IsSentAsReplacementCharacters) {
  // A parser message that quotes half of a UTF-8 sequence, as nlohmann's do ("last read").
  script(R"({"script": []})");
  const LlmAnswer a =
      client(WireApi::kChat).requestPlan(kQuery, {"malformed_json: last read: '\xe4'"});
  ASSERT_TRUE(a.success) << a.errors.front();
  EXPECT_EQ(a.posts, 1);
}

TEST_F(LiveServer, AutoFindsTheDialectOfLlamaCppPythonAndKeepsIt) {
  script(R"({"script": [], "profile": "llama_cpp_python"})");
  LlmClient c = client(WireApi::kResponses);
  const LlmAnswer first = c.requestPlan(kQuery, {});
  ASSERT_TRUE(first.success) << first.errors.front();
  // 404 on /v1/responses, json_schema refused on chat (HTTP 500), json_object_schema answered
  EXPECT_EQ(first.posts, 3);
  EXPECT_EQ(first.retries, 0);
  EXPECT_TRUE(sleeps_.empty());
  EXPECT_EQ(c.api(), WireApi::kChat);
  EXPECT_EQ(c.dialect(), Dialect::kJsonObjectSchema);
  EXPECT_EQ(c.requestPlan(kQuery, {}).posts, 1);
  ASSERT_EQ(logged_.size(), 3u);
  EXPECT_NE(logged_[0].find("has no Responses API"), std::string::npos);
  EXPECT_NE(logged_[1].find("refused dialect openai"), std::string::npos);
  EXPECT_NE(logged_[2].find("using it from now on"), std::string::npos);
}

TEST_F(LiveServer, AChosenDialectOrApiTheServerLacksIsNotRetried) {
  script(R"({"script": [], "profile": "llama_cpp_python"})");
  const LlmAnswer chat = client(WireApi::kChat, 4, "openai").requestPlan(kQuery, {});
  EXPECT_FALSE(chat.success);
  EXPECT_EQ(chat.failure, "invalid_request");
  EXPECT_EQ(chat.posts, 1);
  const LlmAnswer responses = client(WireApi::kResponses, 4, "openai").requestPlan(kQuery, {});
  EXPECT_EQ(responses.failure, "no_responses_api");
  EXPECT_EQ(responses.posts, 1);
  EXPECT_NE(responses.errors.front().find("use api chat"), std::string::npos);
  EXPECT_TRUE(sleeps_.empty());
}

TEST_F(LiveServer, RetriesRunOutAndConnectionErrorsAreReported) {
  script(R"({"script": [], "default": "server_error"})");
  const LlmAnswer a = client(WireApi::kResponses, 2).requestPlan(kQuery, {});
  EXPECT_FALSE(a.success);
  EXPECT_EQ(a.failure, "transport");
  EXPECT_EQ(a.posts, 3);
  LlmConfig c = config(WireApi::kResponses);
  c.base_url = "http://127.0.0.1:1";
  c.max_retries = 1;
  const LlmAnswer refused =
      LlmClient(c, schema(), prompt(), "", [](double) {}).requestPlan(kQuery, {});
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.errors.front().find("connection error"), std::string::npos);
}

TEST(LoadLlmConfig, ReadsTheTransportsKeysFromLlmClientsFile) {
  // config/llm_client.yaml is the one home of these settings; the struct's defaults agree
  // with it, so a client built without the file behaves the same.
  const LlmConfig shipped = loadLlmConfig(std::string(ADM_CONFIG_DIR) + "/llm_client.yaml");
  const LlmConfig defaults;
  EXPECT_DOUBLE_EQ(shipped.max_retry_after, 5.0);
  EXPECT_DOUBLE_EQ(shipped.max_retry_after, defaults.max_retry_after);
  EXPECT_DOUBLE_EQ(shipped.timeout, defaults.timeout);
  EXPECT_EQ(shipped.max_retries, defaults.max_retries);
  EXPECT_DOUBLE_EQ(shipped.backoff_base, defaults.backoff_base);
  EXPECT_DOUBLE_EQ(shipped.backoff_max, defaults.backoff_max);
  EXPECT_EQ(shipped.max_output_tokens, defaults.max_output_tokens);

  const std::string path = ::testing::TempDir() + "/llm_client_bad.yaml";
  const auto refused = [&](const std::string& text) -> std::string {
    std::ofstream(path) << text;
    try {
      loadLlmConfig(path);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(refused("max_retry_after: soon\n").find("max_retry_after must be a number"),
            std::string::npos);
  EXPECT_NE(refused("timeout: -1\n").find("timeout must be positive"), std::string::npos);
  EXPECT_NE(refused("max_retries: -2\n").find("max_retries must be >= 0"), std::string::npos);
  std::ofstream(path) << "max_retries: 0\ntimeout: 2.5\n";
  const LlmConfig read = loadLlmConfig(path);
  EXPECT_EQ(read.max_retries, 0);
  EXPECT_DOUBLE_EQ(read.timeout, 2.5);
}

}  // namespace
}  // namespace adm::planner
