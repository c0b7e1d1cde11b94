#include "adm/planner/give_up.hpp"

namespace adm::planner {

bool FailureTally::countsAgainstTheEntity(const std::string& primitive) {
  return primitive == "approach" || primitive == "grasp";
}

bool FailureTally::record(EntityId entity, bool success, bool picked, const std::string& why) {
  if (entity == 0 || given_up_.count(entity)) return false;
  if (success) {
    if (picked) failures_.erase(entity);  // in the hand: what failed before is behind it
    return false;
  }
  if (max_failures_ <= 0 || ++failures_[entity] < max_failures_) return false;
  given_up_[entity] = std::to_string(max_failures_) + " failures, the last: " + why;
  return true;
}

int FailureTally::failures(EntityId entity) const {
  const auto found = failures_.find(entity);
  return found == failures_.end() ? 0 : found->second;
}

}  // namespace adm::planner
