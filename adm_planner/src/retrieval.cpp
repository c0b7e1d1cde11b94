#include "adm/planner/retrieval.hpp"

#include <algorithm>
#include <cmath>

#include "adm/memory/belief.hpp"

namespace adm::planner {

double decayedConfidence(const MemoryRecord& record, Time t, double beta) {
  return std::min(1.0, record.support * memory::decayFactor(t - record.stamp, beta));
}

double attentionScore(double confidence, const Eigen::Vector3d& robot,
                      const Eigen::Vector3d& position) {
  const double l1 = std::abs(robot.x() - position.x()) + std::abs(robot.y() - position.y());
  return confidence / (1.0 + l1);
}

bool isRetrievable(Status status) {
  return status != Status::kDelivered && status != Status::kGrasped;
}

std::vector<ScoredRecord> retrieve(const std::vector<MemoryRecord>& records,
                                   const Eigen::Vector3d& robot, Time t,
                                   const RetrievalConfig& config) {
  auto better = [](const ScoredRecord& a, const ScoredRecord& b) {
    return a.score > b.score || (a.score == b.score && a.id < b.id);
  };
  if (config.k == 0) return {};
  // A bounded heap of the K best so far: the worst of them on top.
  std::vector<ScoredRecord> heap;
  heap.reserve(config.k + 1);
  for (const auto& record : records) {
    if (!isRetrievable(record.status)) continue;
    const double confidence = decayedConfidence(record, t, config.decay_horizon);
    // An empty belief (support 0) is never retrieved, even with sigma_min = 0.
    if (confidence <= 0.0 || confidence < config.sigma_min) continue;
    const double score =
        config.use_distance ? attentionScore(confidence, robot, record.position) : confidence;
    if (heap.size() == config.k &&
        !better(ScoredRecord{record.id, {}, {}, {}, 0.0, score}, heap.front())) {
      continue;
    }
    heap.push_back(
        {record.id, record.class_name, record.position, record.status, confidence, score});
    std::push_heap(heap.begin(), heap.end(), better);
    if (heap.size() > config.k) {
      std::pop_heap(heap.begin(), heap.end(), better);
      heap.pop_back();
    }
  }
  std::sort(heap.begin(), heap.end(), better);
  return heap;
}

}  // namespace adm::planner
