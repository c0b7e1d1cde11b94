#include "adm/memory/belief.hpp"

#include <algorithm>
#include <cmath>

namespace adm::memory {

double decayFactor(Time elapsed, double beta) {
  return elapsed <= 0.0 ? 1.0 : std::exp(-elapsed / beta);
}

void Belief::decayTo(Time t, double beta) {
  if (t <= stamp_) return;
  const double factor = decayFactor(t - stamp_, beta);
  for (auto& candidate : candidates_) candidate.support *= factor;
  stamp_ = t;
}

void Belief::addEvidence(const Position& p, double amount, Time t, double beta, double tolerance) {
  if (candidates_.empty() || t > stamp_) {
    decayTo(t, beta);
    if (candidates_.empty()) stamp_ = t;
  } else {
    // Delayed report: it would have decayed from t to stamp_ like everything else.
    amount *= decayFactor(stamp_ - t, beta);
  }
  Candidate* nearest = nullptr;
  double nearest_distance = tolerance;
  for (auto& candidate : candidates_) {
    const double d = (candidate.position - p).norm();
    if (d <= nearest_distance) {
      nearest = &candidate;
      nearest_distance = d;
    }
  }
  if (nearest == nullptr) {
    candidates_.push_back({p, amount});
    return;
  }
  const double total = nearest->support + amount;
  nearest->position = (nearest->position * nearest->support + p * amount) / total;
  nearest->support = total;
}

void Belief::resetTo(const Position& p, double support, Time t) {
  candidates_.assign(1, Candidate{p, support});
  stamp_ = std::max(stamp_, t);
}

double Belief::supportAt(const Candidate& candidate, Time t, double beta) const {
  return candidate.support * decayFactor(t - stamp_, beta);
}

bool Belief::removeNear(const Position& p, double radius) {
  auto nearest = candidates_.end();
  double nearest_distance = radius;
  for (auto it = candidates_.begin(); it != candidates_.end(); ++it) {
    const double d = (it->position - p).norm();
    if (d < nearest_distance || (d == radius && nearest == candidates_.end())) {
      nearest = it;
      nearest_distance = d;
    }
  }
  if (nearest == candidates_.end()) return false;
  candidates_.erase(nearest);
  return true;
}

void Belief::prune(double threshold, std::size_t max_candidates) {
  candidates_.erase(
      std::remove_if(candidates_.begin(), candidates_.end(),
                     [threshold](const Candidate& c) { return c.support < threshold; }),
      candidates_.end());
  if (candidates_.size() > max_candidates) {
    // Stable so equal supports keep their order: replay must reproduce it exactly.
    std::stable_sort(candidates_.begin(), candidates_.end(),
                     [](const Candidate& a, const Candidate& b) { return a.support > b.support; });
    candidates_.resize(max_candidates);
  }
}

const Candidate* Belief::best() const {
  const Candidate* best = nullptr;
  for (const auto& candidate : candidates_) {
    if (best == nullptr || candidate.support > best->support) best = &candidate;
  }
  return best;
}

}  // namespace adm::memory
