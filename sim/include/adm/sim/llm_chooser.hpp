#pragma once

#include <string>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/llm_health.hpp"
#include "adm/planner/llm_transport.hpp"
#include "adm/planner/planning_session.hpp"
#include "adm/planner/skills.hpp"
#include "adm/sim/episode.hpp"

namespace adm::sim {

/// Live-LLM mode: at each planning call the query u_t is built from the presented records
/// with the product's query builder and planned in the product's planning session
/// (planner::runPlanningSession) over the C++ transport, under the query's own schema. The
/// accepted plan is executed as the model wrote it, step by step, on the grid. An invalid plan
/// is re-asked with the reasons, within the one budget max_reasks (the transport never
/// re-asks by itself); then the policy answers, and its plan is counted as the policy's. At
/// most (max_reasks + 1) x (max_retries + 1) posts per planning call, plus the dialect probes
/// of the client's first ask (up to 3 more).
class LlmChooser : public TargetChooser {
 public:
  struct Totals {
    planner::AskTally sessions;  ///< planning calls that asked the LLM: asks, re-asks,
                                 ///< first asks taken, each answered ask's latency
    int posts = 0;               ///< HTTP POSTs, retries and dialect probes included
    int retries = 0;
    int fallbacks = 0;
    long input_tokens = 0;  ///< from the servers' usage fields, never estimated
    long output_tokens = 0;
    long total_tokens = 0;
    int asks_without_usage =
        0;                 ///< answered asks that carried no usage: the sums are then lower bounds
    double latency = 0.0;  ///< seconds, every ask's posts
  };

  /// `health` is shared across episodes: it throttles the fallback warnings on stderr.
  LlmChooser(planner::LlmClient& client, const planner::JsonSchema& schema,
             const planner::SkillProfile& skills, const Tape& tape, int max_reasks,
             planner::LlmHealth& health, bool query_schema = true);
  Answer choose(const std::vector<Candidate>& candidates, const Cell& robot, int step) override;
  const Totals& totals() const { return totals_; }

 private:
  planner::LlmClient& client_;
  const planner::JsonSchema& schema_;
  const planner::SkillProfile& skills_;
  memory::StaticMemory statics_;
  int max_reasks_;
  planner::LlmHealth& health_;
  bool query_schema_;  ///< each ask under its query's own schema (planner::querySchema)
  Totals totals_;
};

}  // namespace adm::sim
