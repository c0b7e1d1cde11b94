#pragma once

#include <map>
#include <string>

#include "adm/planner/retrieval.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// Table III's stale-target visits come in two kinds. An arrival where memory put the target
/// and no container of its class is in view is the executor's (TARGET_NOT_IN_VIEW). The other
/// is a drive toward the target cut short because memory disproved it on the way: whether a
/// preempted skill running `primitive` toward `entity` is one. It is when the skill navigates
/// toward an entity that memory no longer offers: no record, one no longer retrievable, or
/// sigma-bar below sigma_min. A target seen elsewhere on the way is found, not disproved.
bool disprovedOnTheWay(const std::string& primitive, EntityId entity,
                       const std::map<EntityId, MemoryRecord>& records, Time now,
                       const RetrievalConfig& config);

}  // namespace adm::planner
