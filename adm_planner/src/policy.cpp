#include "adm/planner/policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adm::planner {

const memory::Station* nearestAcceptingStation(const memory::StaticMemory& statics,
                                               const std::string& class_name,
                                               const Eigen::Vector3d& from) {
  const memory::Station* best = nullptr;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto& station : statics.stations()) {
    if (std::find(station.accepts.begin(), station.accepts.end(), class_name) ==
        station.accepts.end()) {
      continue;
    }
    const double d = (station.position - from).head<2>().lpNorm<1>();
    if (d < best_distance) {
      best = &station;
      best_distance = d;
    }
  }
  return best;
}

PolicyResult nearestConfidenceWeighted(const std::vector<ScoredRecord>& retrieved,
                                       const memory::StaticMemory& statics,
                                       const ExecutionState& state) {
  if (state.held != 0) {
    const memory::Station* station =
        nearestAcceptingStation(statics, state.held_class, state.robot_position);
    if (station == nullptr) return {{}, "no station accepts the held " + state.held_class};
    Step navigate{"navigate", 0, station->id, std::nullopt};
    Step deliver{"deliver", 0, station->id, std::nullopt};
    return {{navigate, deliver},
            "deliver held entity " + std::to_string(state.held) + " to " + station->id};
  }
  // R_t is ordered by score: the first record some station accepts is the target.
  for (const auto& record : retrieved) {
    const memory::Station* station =
        nearestAcceptingStation(statics, record.class_name, record.position);
    if (station == nullptr) continue;
    const Plan plan{{"navigate", record.id, "", std::nullopt},
                    {"approach", record.id, "", std::nullopt},
                    {"grasp", record.id, "", std::nullopt},
                    {"navigate", 0, station->id, std::nullopt},
                    {"deliver", 0, station->id, std::nullopt}};
    return {plan, "entity " + std::to_string(record.id) + " has the best score " +
                      std::to_string(record.score) + "; " + station->id + " accepts it"};
  }
  return {{}, "no retrieved entity that a station accepts"};
}

}  // namespace adm::planner
