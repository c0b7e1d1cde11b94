#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/plan_io.hpp"
#include "adm/planner/query.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/validator.hpp"

namespace adm::planner {

/// One ask as its carrier (llm_client's service, or the C++ transport) returns it.
struct AskAnswer {
  bool answered = true;   ///< false: no answer at all (service down, past the deadline)
  bool success = false;   ///< the carrier read a plan out of the answer
  std::string plan_json;  ///< when success
  std::vector<std::string> errors;
  std::string failure;   ///< "" on success, else the last error's kind (reaskableFailure)
  double latency = 0.0;  ///< seconds the carrier took to answer, all its posts
};

/// Ask the LLM once: u_t's text, the reasons the previous answer was refused, and the
/// query's plan schema, built once per session: compiled (for a carrier that checks the
/// answer itself) and as compact JSON (for one that sends it on).
using AskFn =
    std::function<AskAnswer(const std::string& query, const std::vector<std::string>& feedback,
                            const JsonSchema& schema, const std::string& schema_json)>;
/// A caller's own condition on an otherwise valid plan: "" to take it, else the reason it
/// is refused (re-asked like a validator's refusal).
using AcceptFn = std::function<std::string(const Plan& plan)>;

struct SessionOutcome {
  bool accepted = false;
  Plan plan;
  std::string rationale;
  int asks = 0;
  int reasks = 0;
  int rejected_plans = 0;  ///< answers read as plans that the validator (or `accept`) refused
  std::string why;         ///< when not accepted: the last reason
  std::vector<double> ask_latencies;  ///< seconds, one per answered ask

  /// The figure issue 23 asks of a real model: its first answer taken as it came.
  bool acceptedAtFirstAsk() const { return accepted && asks == 1; }
};

/// The nearest-rank percentile: the smallest value with at least q of the values at or below
/// it (q in (0, 1]); 0 for no values.
double nearestRank(std::vector<double> values, double q);

/// A run's planning sessions summed, for the planner's status and adm_bench's CSV: one
/// tally, so both report acceptance and latency the same way.
struct AskTally {
  int sessions = 0;
  int asks = 0;
  int reasks = 0;
  int first_ask_accepted = 0;         ///< sessions whose first answer was accepted
  std::vector<double> ask_latencies;  ///< seconds, one per answered ask of the run

  void add(const SessionOutcome& outcome);
  double latencyAt(double q) const { return nearestRank(ask_latencies, q); }
};

/// What a planning session needs beyond the query and the validation context.
struct SessionSettings {
  const nlohmann::json* plan_template = nullptr;  ///< config/plan.schema.json
  bool query_schema = true;                       ///< narrow it to the query (querySchema)
  int max_reasks = 2;                             ///< the one re-ask budget
};

/// The planning loop, once for the planner node and adm_bench: the query's schema, then up
/// to 1 + max_reasks asks. An answer that cannot be read, or a plan that fails the schema,
/// the validator or `accept`, is re-asked with the reasons; an answer that is not worth a
/// re-ask (reaskableFailure) or no answer at all ends the session. Not accepted: the caller
/// falls back to its policy.
SessionOutcome runPlanningSession(const Query& query, const ValidationContext& context,
                                  const SessionSettings& settings, const AskFn& ask,
                                  const AcceptFn& accept = {});

}  // namespace adm::planner
