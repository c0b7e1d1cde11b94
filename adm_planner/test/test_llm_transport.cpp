// The C++ transport against the recorded exchanges the Python client is tested on, and over
// real HTTP against the same loopback server (adm_llm.fake_server, started here).
#include <gtest/gtest.h>

#include <fstream>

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
      plan = json::parse(planText(api, exchange["response"]));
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
  LlmClient client(WireApi api, int max_retries = 4) {
    LlmConfig c = config(api);
    c.max_retries = max_retries;
    return LlmClient(c, schema(), prompt(), "test-key-not-real",
                     [this](double s) { sleeps_.push_back(s); });
  }
  std::vector<double> sleeps_;
  static testing::FakeLlmProcess* server_;
};
testing::FakeLlmProcess* LiveServer::server_ = nullptr;

TEST_F(LiveServer, AValidPlanInBothFormats) {
  for (const WireApi api : {WireApi::kResponses, WireApi::kChat}) {
    script(R"({"script": []})");
    const LlmAnswer a = client(api).requestPlan(kQuery, {});
    ASSERT_TRUE(a.success) << a.errors.front();
    EXPECT_EQ(json::parse(a.plan_json)["steps"][0]["entity_id"], 4);
    EXPECT_EQ(a.attempts, 1);
    EXPECT_GT(a.usage.input, 0);
  }
}

TEST_F(LiveServer, RetriesHonourRetryAfterAndBackOff) {
  script(R"({"script": ["rate_limited", "server_error"], "retry_after": "2"})");
  const LlmAnswer a = client(WireApi::kResponses).requestPlan(kQuery, {});
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.attempts, 3);
  ASSERT_EQ(sleeps_.size(), 2u);
  EXPECT_GE(sleeps_[0], 2.0);
  EXPECT_LE(sleeps_[1], 0.1);  // second retry: base 0.05 * 2
}

TEST_F(LiveServer, AStallPastTheTimeoutIsRetried) {
  script(R"({"script": ["stall"], "stall_seconds": 2.0})");
  const LlmAnswer a = client(WireApi::kChat).requestPlan(kQuery, {});
  EXPECT_TRUE(a.success);
  EXPECT_EQ(a.attempts, 2);
}

TEST_F(LiveServer, UnusableAnswersAreReAskedWithTheReason) {
  for (const char* behaviour : {"malformed", "refusal", "incomplete", "schema_invalid"}) {
    script(std::string(R"({"script": [")") + behaviour + R"("]})");
    const LlmAnswer a = client(WireApi::kResponses).requestPlan(kQuery, {});
    EXPECT_TRUE(a.success) << behaviour;
    ASSERT_EQ(a.errors.size(), 1u) << behaviour;
  }
  script(R"({"script": [], "default": "refusal"})");
  const LlmAnswer a = client(WireApi::kChat).requestPlan(kQuery, {});
  EXPECT_FALSE(a.success);
  EXPECT_EQ(a.errors.size(), 3u);
}

TEST_F(LiveServer, RetriesRunOutAndConnectionErrorsAreReported) {
  script(R"({"script": [], "default": "server_error"})");
  const LlmAnswer a = client(WireApi::kResponses, 2).requestPlan(kQuery, {});
  EXPECT_FALSE(a.success);
  EXPECT_EQ(a.attempts, 3);
  LlmConfig c = config(WireApi::kResponses);
  c.base_url = "http://127.0.0.1:1";
  c.max_retries = 1;
  const LlmAnswer refused =
      LlmClient(c, schema(), prompt(), "", [](double) {}).requestPlan(kQuery, {});
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.errors.front().find("connection error"), std::string::npos);
}

}  // namespace
}  // namespace adm::planner
