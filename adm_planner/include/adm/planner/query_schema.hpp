#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/query.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// What one query lets a plan name: the records it exposes, M^s's stations, the held
/// entity (0: none) and the arena's bounds.
struct QueryVocabulary {
  std::vector<EntityId> entities;
  std::vector<std::string> stations;
  EntityId held = 0;
  const memory::Region* arena = nullptr;
};

/// The vocabulary of a built query: its exposed records, M^s's stations and arena, x_t's hand.
QueryVocabulary vocabularyOf(const Query& query, const memory::StaticMemory& statics,
                             const ExecutionState& state);

/// The bounding box of a polygon: {min_x, min_y, max_x, max_y}.
std::vector<double> boundingBox(const std::vector<Eigen::Vector2d>& polygon);

/// The JSON Schema of one step of `skill`: one form per way its arguments can be given (a
/// target that takes entity|station|pose has three), each with the skill's name as a
/// one-value enum, entity_id an enum of the exposed records, station_id an enum of M^s's
/// stations, pose within the arena's bounding box, and every argument the skill does not
/// take null. A place skill may also name the held entity, as the validator allows. Forms
/// that cannot be filled (no record exposed for an entity argument) are left out.
std::vector<nlohmann::json> stepForms(const SkillSignature& skill, const QueryVocabulary& words);

/// The plan schema of one query: `plan_template` (config/plan.schema.json) with its steps'
/// items narrowed to the forms of every exposed skill, so that grammar-constrained decoding
/// cannot write an id memory does not hold, an unknown skill or a mistyped argument. Within
/// the subset strict structured outputs accept (anyOf, enum, minimum/maximum). The validator
/// stays the judge: the schema only stops answers it would refuse.
nlohmann::json querySchema(const nlohmann::json& plan_template, const SkillProfile& skills,
                           const QueryVocabulary& words);

}  // namespace adm::planner
