#pragma once

#include <string>
#include <vector>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/retrieval.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// The result of a planning backend.
struct PolicyResult {
  Plan plan;
  std::string rationale;  ///< which target and why, or why there is no plan
};

/// The deterministic nearest confidence-weighted policy (the paper's surrogate planner):
/// deliver what is held to the nearest accepting station; otherwise take the best-scored
/// retrieved record that some station accepts, through navigate, approach, grasp, navigate
/// and deliver. Plans only from R_t and M^s, like the LLM.
PolicyResult nearestConfidenceWeighted(const std::vector<ScoredRecord>& retrieved,
                                       const memory::StaticMemory& statics,
                                       const ExecutionState& state);

/// The station nearest to `from` that accepts `class_name`, or nullptr.
const memory::Station* nearestAcceptingStation(const memory::StaticMemory& statics,
                                               const std::string& class_name,
                                               const Eigen::Vector3d& from);

}  // namespace adm::planner
