#include "adm/sim/llm_chooser.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "adm/planner/planning_session.hpp"
#include "adm/planner/query.hpp"
#include "adm/planner/validator.hpp"

namespace adm::sim {
namespace {
using memory::EntityId;
const char* const* const kClass = kClassNames;

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

LlmChooser::LlmChooser(planner::LlmClient& client, const planner::JsonSchema& schema,
                       const planner::SkillProfile& skills, const Tape& tape, int max_reasks,
                       planner::LlmHealth& health, bool query_schema)
    : client_(client),
      schema_(schema),
      skills_(skills),
      statics_(arenaStatics(tape)),
      max_reasks_(max_reasks),
      health_(health),
      query_schema_(query_schema) {}

TargetChooser::Answer LlmChooser::choose(const std::vector<Candidate>& candidates,
                                         const Cell& robot, int step) {
  auto policy = [&]() {
    const int best = policyChoice(candidates, statics_, robot);
    if (best < 0) return Answer{};
    return Answer{fetchPlan({candidates[static_cast<std::size_t>(best)]}, statics_, robot), false};
  };
  if (candidates.empty()) return {};  // nothing to plan over: explore without asking
  // Memory ids start at 1; baseline keys may start at 0.
  std::vector<planner::ScoredRecord> retrieved;
  planner::ValidationContext context;
  context.skills = &skills_;
  context.statics = &statics_;
  context.now = step;
  context.sigma_min = 0.0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& c = candidates[i];
    const EntityId id = entityOf(c.key);
    retrieved.push_back({id, kClass[c.cls], Eigen::Vector3d(c.cell.x, c.cell.y, 0),
                         memory::Status::kObserved, c.confidence, c.score});
    context.records[id] = {id,
                           kClass[c.cls],
                           Eigen::Vector3d(c.cell.x, c.cell.y, 0),
                           memory::Status::kObserved,
                           c.confidence,
                           static_cast<double>(step),
                           ""};
  }
  planner::ExecutionState state;
  state.robot_position = Eigen::Vector3d(robot.x, robot.y, 0);
  context.state = state;
  const planner::Query query =
      planner::buildQuery(planner::Goal{}, state, statics_, skills_, retrieved, {});
  planner::SessionSettings settings;
  settings.plan_template = &schema_.document();
  settings.query_schema = query_schema_;
  settings.max_reasks = max_reasks_;
  const planner::AskFn ask = [&](const std::string& query_text,
                                 const std::vector<std::string>& feedback,
                                 const planner::JsonSchema& query_schema, const std::string&) {
    const planner::LlmAnswer answer = client_.requestPlan(query_text, feedback, &query_schema);
    totals_.posts += answer.posts;
    totals_.retries += answer.retries;
    totals_.input_tokens += answer.usage.input;
    totals_.output_tokens += answer.usage.output;
    totals_.total_tokens += answer.usage.total;
    if (!answer.usage.reported && answer.failure != "transport" &&
        answer.failure != "invalid_request" && answer.failure != "no_responses_api") {
      ++totals_.asks_without_usage;
    }
    totals_.latency += answer.latency;
    planner::AskAnswer asked;
    asked.success = answer.success;
    asked.plan_json = answer.plan_json;
    asked.errors = answer.errors;
    asked.failure = answer.failure;
    asked.latency = answer.latency;
    return asked;
  };
  // The grid executes every skill of the profile: any plan the validator accepts is run.
  const planner::SessionOutcome outcome =
      planner::runPlanningSession(query, context, settings, ask);
  totals_.sessions.add(outcome);
  if (outcome.accepted) {
    health_.record(wallSeconds(), false);
    return {outcome.plan, true};
  }
  const std::string& why = outcome.why;
  ++totals_.fallbacks;
  if (health_.record(wallSeconds(), true)) {
    std::fprintf(stderr,
                 "adm_bench: LLM call fell back to the policy (%zu more since the last "
                 "warning): %s\n",
                 health_.suppressedBefore(), why.c_str());
  }
  return policy();
}

}  // namespace adm::sim
