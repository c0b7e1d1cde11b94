#pragma once

#include <functional>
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

/// The current decayed confidence of an entity, for the precondition sigma-bar >= sigma_min.
using ConfidenceOf = std::function<double(EntityId)>;

/// Affects(C_t, P), rule 11: true exactly when C_t meets D(P). An entity's confidence enters
/// D(P) through the precondition sigma-bar >= sigma_min, so a confidence change affects the
/// plan only when that precondition no longer holds; any other field in D(P) always does.
bool affects(const std::vector<FieldChange>& changes, const Dependencies& deps,
             const ConfidenceOf& confidence, double sigma_min);

}  // namespace adm::planner
