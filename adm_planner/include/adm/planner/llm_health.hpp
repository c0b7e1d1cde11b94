#pragma once

#include <cstddef>
#include <deque>

namespace adm::planner {

/// How the LLM backend is doing, from the planning calls that asked it: which ended in the
/// policy fallback over a sliding window (for /diagnostics), and a throttle for the warning
/// that every fallback deserves. Times are seconds on any clock that does not go back.
class LlmHealth {
 public:
  enum class Level { kIdle, kOk, kWarn, kError };

  LlmHealth(double window, double warn_period) : window_(window), warn_period_(warn_period) {}

  /// Records one planning call that asked the LLM. True when a fallback warning is due now:
  /// the first fallback, then at most one per warn_period; the others are counted.
  bool record(double now, bool fell_back);
  /// Idle: no call in the window; error: every call in it fell back; warn: some did.
  Level level(double now);
  std::size_t callsInWindow(double now);
  std::size_t fallbacksInWindow(double now);
  /// When record returned true: the fallbacks not warned about since the warning before.
  std::size_t suppressedBefore() const { return suppressed_before_; }

 private:
  struct Call {
    double time;
    bool fell_back;
  };
  void expire(double now);

  double window_;
  double warn_period_;
  std::deque<Call> calls_;
  bool warned_ = false;
  double last_warning_ = 0.0;
  std::size_t suppressed_ = 0;
  std::size_t suppressed_before_ = 0;
};

}  // namespace adm::planner
