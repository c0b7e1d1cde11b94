#pragma once

#include <vector>

#include "adm/planner/types.hpp"

namespace adm::planner {

/// Parameters of attention retrieval (Eq. 6-7).
struct RetrievalConfig {
  std::size_t k = 8;            ///< K, the bound on exposed records
  double sigma_min = 0.1;       ///< sigma_min of Eq. 7
  double decay_horizon = 18.0;  ///< beta, to decay record support to planning time
  bool use_distance = true;     ///< ablation: false scores by confidence alone
};

/// A record as the planner sees it at time t (Eq. 5) with its attention score (Eq. 6).
struct ScoredRecord {
  EntityId id = 0;
  std::string class_name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Status status = Status::kObserved;
  double confidence = 0.0;  ///< sigma-bar(t)
  double score = 0.0;       ///< s(t)
};

/// Eq. 5: sigma-bar(t) = min(1, support * exp(-(t - tau) / beta)).
double decayedConfidence(const MemoryRecord& record, Time t, double beta);

/// Eq. 6: s = sigma-bar / (1 + ||p_robot - p-hat||_1), over the map plane (x, y).
double attentionScore(double confidence, const Eigen::Vector3d& robot,
                      const Eigen::Vector3d& position);

/// Delivered and carried entities take no part in retrieval.
bool isRetrievable(Status status);

/// Eq. 7: the top-K retrievable records with sigma-bar >= sigma_min, best score first (ties
/// to the lower id). Cost O(N log K).
std::vector<ScoredRecord> retrieve(const std::vector<MemoryRecord>& records,
                                   const Eigen::Vector3d& robot, Time t,
                                   const RetrievalConfig& config);

}  // namespace adm::planner
