#pragma once

#include <map>
#include <string>

#include "adm/planner/types.hpp"

namespace adm::planner {

/// The entities the robot stops trying: a skill that fails on the same entity again and again
/// (a can the camera cannot see from any standoff, a grasp that slips every time) would
/// otherwise be planned forever, since memory keeps the entity retrievable and the drone
/// keeps reporting it. Failures count per entity until it is picked up.
class FailureTally {
 public:
  /// Whether a failure of the executor's `primitive` counts against its entity: an approach
  /// that finds no can or a grasp that closes on nothing says something about the can; a
  /// navigation or an arm move that fails says more about the robot or the way (a blocked
  /// joint in the twin's faults scenario failed three navigations to one can in a row).
  static bool countsAgainstTheEntity(const std::string& primitive);

  explicit FailureTally(int max_failures) : max_failures_(max_failures) {}

  /// A skill on `entity` (0: none) ended; a preempted skill is not an outcome. Returns true
  /// when this failure is the one that gives the entity up.
  bool record(EntityId entity, bool success, bool picked, const std::string& why);
  bool givenUp(EntityId entity) const { return given_up_.count(entity) > 0; }
  /// The entities given up, each with the reason of its last failure.
  const std::map<EntityId, std::string>& givenUp() const { return given_up_; }
  int failures(EntityId entity) const;

 private:
  int max_failures_;
  std::map<EntityId, int> failures_;
  std::map<EntityId, std::string> given_up_;
};

}  // namespace adm::planner
