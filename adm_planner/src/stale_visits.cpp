#include "adm/planner/stale_visits.hpp"

namespace adm::planner {

bool disprovedOnTheWay(const std::string& primitive, EntityId entity,
                       const std::map<EntityId, MemoryRecord>& records, Time now,
                       const RetrievalConfig& config) {
  if (primitive != "navigate" || entity == 0) return false;
  const auto record = records.find(entity);
  if (record == records.end()) return true;
  return !isRetrievable(record->second.status) ||
         decayedConfidence(record->second, now, config.decay_horizon) < config.sigma_min;
}

}  // namespace adm::planner
