#pragma once

#include <string>
#include <vector>

#include "adm/memory/rules.hpp"
#include "adm/memory/types.hpp"

namespace adm::memory {

/// The verified absence: one rule for every sensor that reports one (onboard_detector, the
/// synthetic sensors of sim_world and bullet_world, the benchmark's camera). A sensor reports
/// a class absent at a candidate's spot when
///  1. memory may still revise the candidate's record (neither grasped nor delivered),
///  2. nothing of its class was sighted within `match_radius` of the spot (in x and y), and
///     a sighting inside a station does not count (onboard_detector leaves it out: memory
///     refuses it as inside_station, so a can delivered to a bin holds off no absence beside
///     the bin), and
///  3. a container standing there would have been seen whole.
/// What "seen whole" means is the sensor's: the depth camera sees through the can's whole
/// silhouette; the synthetic camera has the spot in its field of view and range; the
/// benchmark's view covers its cell. So the caller answers 3, and is asked only when 1 and 2
/// hold, because it is the costly part. adm_sim/absence.py states the same rule for the Python
/// sensors; both pass the cases of test/fixtures/absence/vectors.yaml.
struct AbsenceRule {
  double match_radius = 0.15;  ///< metres (config/perception_classes.yaml)
  double confidence = 0.9;     ///< of the absence report
};

/// What a sensor sighted in the frame that judges the absences.
struct Sighting {
  std::string class_name;
  Position position = Position::Zero();
};

/// Rule 2's test: a container of `class_name` sighted within `radius` of `spot`, in x and y.
bool sightedNear(const std::vector<Sighting>& seen, const std::string& class_name,
                 const Position& spot, double radius);

/// The rule for one spot of a record of `status` and `class_name`.
template <class SeenWhole>
bool verifiedAbsent(Status status, const std::string& class_name, const Position& spot,
                    const std::vector<Sighting>& seen, const AbsenceRule& rule,
                    SeenWhole&& seen_whole) {
  return perceptionMayRevise(status) && !sightedNear(seen, class_name, spot, rule.match_radius) &&
         seen_whole(spot);
}

}  // namespace adm::memory
