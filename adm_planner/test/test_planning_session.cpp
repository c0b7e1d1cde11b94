#include <gtest/gtest.h>

#include <deque>

#include "adm/planner/planning_session.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {

using testing::record;

// One red can (#1) in memory and in the query; the default skills.
struct Session : ::testing::Test {
  memory::StaticMemory statics = testing::statics();
  SkillProfile skills = testing::profiles().at("default");
  nlohmann::json plan_template =
      JsonSchema::load(std::string(ADM_CONFIG_DIR) + "/plan.schema.json").document();
  ValidationContext context;
  Query query;
  std::deque<AskAnswer> script;
  std::vector<std::vector<std::string>> feedbacks;
  std::vector<std::string> schemas;

  void SetUp() override {
    context.skills = &skills;
    context.statics = &statics;
    context.records[1] = record(1, "red_can", 1.0, 0.0);
    query = buildQuery(Goal{}, ExecutionState{}, statics, skills,
                       {{1, "red_can", Eigen::Vector3d(1, 0, 0), Status::kObserved, 0.9, 1.0}}, {});
  }
  AskFn ask() {
    return [this](const std::string&, const std::vector<std::string>& feedback,
                  const JsonSchema& schema, const std::string& schema_json) {
      // The compiled schema and the wire text are the same document.
      EXPECT_EQ(schema.document().dump(), schema_json);
      feedbacks.push_back(feedback);
      schemas.push_back(schema_json);
      AskAnswer answer = script.front();
      script.pop_front();
      return answer;
    };
  }
  SessionOutcome run(bool query_schema = true, const AcceptFn& accept = {}) {
    SessionSettings settings;
    settings.plan_template = &plan_template;
    settings.query_schema = query_schema;
    settings.max_reasks = 2;
    return runPlanningSession(query, context, settings, ask(), accept);
  }
};

AskAnswer plan(const std::string& steps) {
  AskAnswer a;
  a.success = true;
  a.plan_json = R"({"rationale": "r", "steps": [)" + steps + "]}";
  return a;
}
const std::string kFetch =
    R"({"skill": "navigate", "entity_id": 1, "station_id": null, "pose": null},)"
    R"({"skill": "approach", "entity_id": 1, "station_id": null, "pose": null},)"
    R"({"skill": "grasp", "entity_id": 1, "station_id": null, "pose": null})";
const std::string kHallucinated =
    R"({"skill": "navigate", "entity_id": 999, "station_id": null, "pose": null})";
const std::string kOutOfOrder =
    R"({"skill": "grasp", "entity_id": 1, "station_id": null, "pose": null})";

TEST_F(Session, AcceptsAValidPlanAtTheFirstAsk) {
  script = {plan(kFetch)};
  const SessionOutcome outcome = run();
  EXPECT_TRUE(outcome.accepted);
  EXPECT_EQ(outcome.plan.size(), 3u);
  EXPECT_EQ(outcome.asks, 1);
  EXPECT_EQ(outcome.reasks, 0);
  // The ask carries the query's own schema: entity ids are the exposed records, here #1.
  EXPECT_NE(schemas[0].find(R"("enum":[1])"), std::string::npos) << schemas[0];
}

TEST_F(Session, ReasksAnIdMemoryDoesNotHoldWithTheReason) {
  script = {plan(kHallucinated), plan(kFetch)};
  const SessionOutcome outcome = run();
  EXPECT_TRUE(outcome.accepted);
  EXPECT_EQ(outcome.asks, 2);
  EXPECT_EQ(outcome.reasks, 1);
  EXPECT_EQ(outcome.rejected_plans, 0);  // refused by the schema, not the validator
  ASSERT_EQ(feedbacks[1].size(), 1u);
  EXPECT_NE(feedbacks[1][0].find("999 is not one of [1]"), std::string::npos) << feedbacks[1][0];
}

TEST_F(Session, WithoutTheQuerySchemaTheValidatorRefusesTheSameId) {
  script = {plan(kHallucinated), plan(kFetch)};
  const SessionOutcome outcome = run(false);
  EXPECT_TRUE(outcome.accepted);
  EXPECT_EQ(outcome.rejected_plans, 1);
  EXPECT_EQ(schemas[0], plan_template.dump());
  EXPECT_NE(feedbacks[1][0].find("unknown_entity"), std::string::npos) << feedbacks[1][0];
}

TEST_F(Session, SpendsOneBudgetThenFallsBack) {
  script = {plan(kOutOfOrder), plan(kOutOfOrder), plan(kOutOfOrder)};
  const SessionOutcome outcome = run();
  EXPECT_FALSE(outcome.accepted);
  EXPECT_EQ(outcome.asks, 3);  // 1 + max_reasks
  EXPECT_EQ(outcome.reasks, 2);
  EXPECT_EQ(outcome.rejected_plans, 3);
  EXPECT_NE(outcome.why.find("plan rejected: step 1 (grasp): out_of_order"), std::string::npos)
      << outcome.why;
}

TEST_F(Session, AnAnswerNotWorthAReaskOrNoAnswerEndsIt) {
  AskAnswer transport;
  transport.failure = "transport";
  transport.errors = {"transport: connection refused"};
  script = {transport};
  SessionOutcome outcome = run();
  EXPECT_FALSE(outcome.accepted);
  EXPECT_EQ(outcome.asks, 1);
  EXPECT_NE(outcome.why.find("connection refused"), std::string::npos);
  AskAnswer silent;
  silent.answered = false;
  silent.errors = {"llm_client unavailable"};
  script = {silent};
  outcome = run();
  EXPECT_EQ(outcome.asks, 1);
  EXPECT_EQ(outcome.why, "llm_client unavailable");
  // A refusal is worth a re-ask.
  AskAnswer refusal;
  refusal.failure = "refusal";
  refusal.errors = {"refusal: no"};
  script = {refusal, plan(kFetch)};
  outcome = run();
  EXPECT_TRUE(outcome.accepted);
  EXPECT_EQ(feedbacks.back(), (std::vector<std::string>{"refusal: no"}));
}

TEST_F(Session, TheCallersOwnConditionIsReaskedLikeARefusal) {
  script = {plan(kFetch), plan(kFetch)};
  int calls = 0;
  const SessionOutcome outcome =
      run(true, [&](const Plan&) { return ++calls == 1 ? std::string("fetch another") : ""; });
  EXPECT_TRUE(outcome.accepted);
  EXPECT_EQ(outcome.asks, 2);
  EXPECT_EQ(outcome.rejected_plans, 1);
  EXPECT_EQ(feedbacks[1], (std::vector<std::string>{"fetch another"}));
}

TEST(NearestRank, IsTheSmallestValueWithQAtOrBelowIt) {
  // 10 asks of 1..10 s in any order: p50 ranks ceil(5) = 5th, 5 s; p95 ranks ceil(9.5) = 10th.
  const std::vector<double> latencies = {7, 3, 10, 1, 5, 9, 2, 8, 4, 6};
  EXPECT_DOUBLE_EQ(nearestRank(latencies, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(nearestRank(latencies, 0.95), 10.0);
  EXPECT_DOUBLE_EQ(nearestRank({2.5}, 0.95), 2.5);  // one ask is every percentile
  EXPECT_DOUBLE_EQ(nearestRank({}, 0.5), 0.0);
}

TEST_F(Session, TheTallyCountsFirstAsksTakenAndEveryAnsweredAsksLatency) {
  // Session 1: accepted at its first ask (2 s). Session 2: a hallucinated id (1 s), then
  // accepted at the re-ask (4 s). Session 3: no answer at all, which has no latency.
  AskAnswer first = plan(kFetch), wrong = plan(kHallucinated), second = plan(kFetch), silent;
  first.latency = 2.0;
  wrong.latency = 1.0;
  second.latency = 4.0;
  silent.answered = false;
  script = {first, wrong, second, silent};
  AskTally tally;
  for (int session = 0; session < 3; ++session) tally.add(run());
  EXPECT_EQ(tally.sessions, 3);
  EXPECT_EQ(tally.asks, 4);
  EXPECT_EQ(tally.reasks, 1);
  EXPECT_EQ(tally.first_ask_accepted, 1);
  EXPECT_EQ(tally.ask_latencies, (std::vector<double>{2.0, 1.0, 4.0}));
  EXPECT_DOUBLE_EQ(tally.latencyAt(0.5), 2.0);   // rank ceil(1.5) = 2nd of {1, 2, 4}
  EXPECT_DOUBLE_EQ(tally.latencyAt(0.95), 4.0);  // rank ceil(2.85) = 3rd
}

}  // namespace
}  // namespace adm::planner
