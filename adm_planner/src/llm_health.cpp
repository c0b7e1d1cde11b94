#include "adm/planner/llm_health.hpp"

#include <algorithm>

namespace adm::planner {

void LlmHealth::expire(double now) {
  while (!calls_.empty() && calls_.front().time <= now - window_) calls_.pop_front();
}

bool LlmHealth::record(double now, bool fell_back) {
  calls_.push_back({now, fell_back});
  expire(now);
  if (!fell_back) return false;
  if (warned_ && now - last_warning_ < warn_period_) {
    ++suppressed_;
    return false;
  }
  warned_ = true;
  last_warning_ = now;
  suppressed_before_ = suppressed_;
  suppressed_ = 0;
  return true;
}

std::size_t LlmHealth::callsInWindow(double now) {
  expire(now);
  return calls_.size();
}

std::size_t LlmHealth::fallbacksInWindow(double now) {
  expire(now);
  return static_cast<std::size_t>(
      std::count_if(calls_.begin(), calls_.end(), [](const Call& c) { return c.fell_back; }));
}

LlmHealth::Level LlmHealth::level(double now) {
  const std::size_t calls = callsInWindow(now);
  const std::size_t fallbacks = fallbacksInWindow(now);
  if (calls == 0) return Level::kIdle;
  if (fallbacks == calls) return Level::kError;
  return fallbacks > 0 ? Level::kWarn : Level::kOk;
}

}  // namespace adm::planner
