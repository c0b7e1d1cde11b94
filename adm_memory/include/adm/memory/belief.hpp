#pragma once

#include <cstddef>
#include <vector>

#include "adm/memory/types.hpp"

namespace adm::memory {

/// exp(-elapsed / beta), the discount of Eq. 4. Negative elapsed time counts as none.
double decayFactor(Time elapsed, double beta);

/// One candidate pose p of an entity's belief and its support b(p).
struct Candidate {
  Position position = Position::Zero();
  double support = 0.0;
  bool operator==(const Candidate& other) const {
    return position == other.position && support == other.support;
  }
};

/// The belief b_j over candidate poses of one entity (Eq. 4), valid at stamp().
class Belief {
 public:
  /// Discount every candidate from stamp() to t (Eq. 4, first line). Never goes back in time.
  void decayTo(Time t, double beta);

  /// Add `amount` = w(o) * sigma-hat at p, observed at time t (Eq. 4, second line). An
  /// observation within `tolerance` of a candidate is that candidate: its support grows and
  /// its position moves to the support-weighted mean. Delayed evidence (t < stamp()) is
  /// discounted to stamp() instead of the older candidates being inflated.
  void addEvidence(const Position& p, double amount, Time t, double beta, double tolerance);

  /// A verified observation: the belief becomes the single candidate p with `support`.
  void resetTo(const Position& p, double support, Time t);

  /// A verified absence: delete the candidate nearest to p within radius; of two at the
  /// same distance, the first (the older) goes. False if none is that close.
  bool removeNear(const Position& p, double radius);
  /// The support of `candidate` decayed from stamp() to t: sigma-bar of Eq. 5, the one
  /// definition that memory, its messages, the planner and the validator share.
  double supportAt(const Candidate& candidate, Time t, double beta) const;

  /// Drop candidates below threshold, then keep at most max_candidates strongest.
  void prune(double threshold, std::size_t max_candidates);

  /// A belief as it was saved (a journal snapshot).
  static Belief restored(std::vector<Candidate> candidates, Time stamp) {
    Belief belief;
    belief.candidates_ = std::move(candidates);
    belief.stamp_ = stamp;
    return belief;
  }
  /// The argmax candidate (Eq. 5), or nullptr when the belief is empty.
  const Candidate* best() const;

  const std::vector<Candidate>& candidates() const { return candidates_; }
  Time stamp() const { return stamp_; }
  bool empty() const { return candidates_.empty(); }

  bool operator==(const Belief& other) const {
    return stamp_ == other.stamp_ && candidates_ == other.candidates_;
  }

 private:
  std::vector<Candidate> candidates_;
  Time stamp_ = 0.0;
};

}  // namespace adm::memory
