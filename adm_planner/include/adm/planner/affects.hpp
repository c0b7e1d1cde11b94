#pragma once

#include <set>
#include <utility>

#include "adm/planner/skills.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// D(P): the (entity, field) pairs that the arguments and preconditions of the remaining
/// plan read. An entity argument reads its pose, status, confidence and class; a place step
/// reads the status and class of the held entity.
using Dependencies = std::set<std::pair<EntityId, Field>>;

Dependencies dependencies(const Plan& remaining, const SkillProfile& skills, EntityId held);

/// Affects(C_t, P): true exactly when C_t and D(P) intersect (rule 11).
bool affects(const std::vector<FieldChange>& changes, const Dependencies& deps);

}  // namespace adm::planner
