#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/retrieval.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// The mission goal g and its completion condition.
struct Goal {
  std::string text = "Deliver every container to a station that accepts its class.";
  std::string completion = "Every known container is delivered; none is held.";
};

/// The query u_t and its size.
struct Query {
  nlohmann::json json;
  std::string text;                   ///< compact, deterministic serialization sent to the planner
  std::vector<EntityId> exposed_ids;  ///< the ids of the retrieved records, in query order
  /// n_t, the number of retrieved records in u_t.
  std::size_t exposed() const { return exposed_ids.size(); }
  /// The paper's context proxy 48 + 18 n_t.
  std::size_t proxy() const { return 48 + 18 * exposed(); }
};

/// Rule 9: the five blocks of u_t. Static rules and the terminal summary (delivered counts
/// per class) take no retrieval slots. Ids and poses are copied from memory; coordinates are
/// rounded to centimetres.
Query buildQuery(const Goal& goal, const ExecutionState& state, const memory::StaticMemory& statics,
                 const SkillProfile& skills, const std::vector<ScoredRecord>& retrieved,
                 const std::vector<MemoryRecord>& terminal);

}  // namespace adm::planner
