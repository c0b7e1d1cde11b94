#include "adm/planner/affects.hpp"

namespace adm::planner {

Dependencies dependencies(const Plan& remaining, const SkillProfile& skills, EntityId held) {
  Dependencies deps;
  auto readsEntity = [&deps](EntityId id) {
    for (const Field field : {Field::kPose, Field::kStatus, Field::kConfidence, Field::kClass}) {
      deps.insert({id, field});
    }
  };
  for (const auto& step : remaining) {
    const SkillSignature* skill = skills.find(step.skill);
    if (step.entity != 0) readsEntity(step.entity);
    if (skill == nullptr) continue;
    if ((skill->effect == Effect::kPlace || skill->hand == Hand::kHolding) && held != 0) {
      deps.insert({held, Field::kStatus});  // still held?
      deps.insert({held, Field::kClass});   // still compatible with the station?
    }
    if (skill->effect == Effect::kPick && step.entity != 0) held = step.entity;
    if (skill->effect == Effect::kPlace) held = 0;
  }
  return deps;
}

bool affects(const std::vector<FieldChange>& changes, const Dependencies& deps,
             const ConfidenceOf& confidence, double sigma_min) {
  for (const auto& change : changes) {
    if (!deps.count({change.entity, change.field})) continue;
    if (change.field == Field::kConfidence && confidence(change.entity) >= sigma_min) continue;
    return true;
  }
  return false;
}

}  // namespace adm::planner
