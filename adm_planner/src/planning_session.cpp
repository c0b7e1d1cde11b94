#include "adm/planner/planning_session.hpp"

#include <algorithm>
#include <cmath>

#include "adm/planner/llm_transport.hpp"
#include "adm/planner/query_schema.hpp"

namespace adm::planner {

SessionOutcome runPlanningSession(const Query& query, const ValidationContext& context,
                                  const SessionSettings& settings, const AskFn& ask,
                                  const AcceptFn& accept) {
  const nlohmann::json schema_document =
      settings.query_schema ? querySchema(*settings.plan_template, *context.skills,
                                          vocabularyOf(query, *context.statics, context.state))
                            : *settings.plan_template;
  const JsonSchema schema(schema_document);
  const std::string schema_json = schema_document.dump();
  SessionOutcome outcome;
  std::vector<std::string> feedback;
  for (int attempt = 0; attempt <= settings.max_reasks; ++attempt) {
    ++outcome.asks;
    if (attempt > 0) ++outcome.reasks;
    const AskAnswer answer = ask(query.text, feedback, schema, schema_json);
    if (!answer.answered) {
      outcome.why = answer.errors.empty() ? "no answer" : answer.errors.back();
      return outcome;
    }
    outcome.ask_latencies.push_back(answer.latency);
    if (!answer.success) {
      outcome.why = "LLM answer unusable (" + answer.failure + "): " + joinReasons(answer.errors);
      if (!reaskableFailure(answer.failure)) return outcome;  // retried already, or hopeless
      feedback = {answer.errors.empty() ? answer.failure : answer.errors.back()};
      continue;
    }
    const ParsedPlan parsed = parsePlan(answer.plan_json, schema);
    if (!parsed.ok()) {
      feedback = parsed.errors;
    } else {
      const auto violations = validatePlan(parsed.plan, context);
      const std::string refusal = violations.empty() && accept ? accept(parsed.plan) : "";
      if (violations.empty() && refusal.empty()) {
        outcome.accepted = true;
        outcome.plan = parsed.plan;
        outcome.rationale = parsed.rationale;
        return outcome;
      }
      ++outcome.rejected_plans;
      feedback = violations.empty() ? std::vector<std::string>{refusal}
                                    : describe(violations, parsed.plan);
    }
    outcome.why = "plan rejected: " + joinReasons(feedback);
  }
  return outcome;
}

double nearestRank(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

void AskTally::add(const SessionOutcome& outcome) {
  ++sessions;
  asks += outcome.asks;
  reasks += outcome.reasks;
  first_ask_accepted += outcome.acceptedAtFirstAsk();
  ask_latencies.insert(ask_latencies.end(), outcome.ask_latencies.begin(),
                       outcome.ask_latencies.end());
}

}  // namespace adm::planner
