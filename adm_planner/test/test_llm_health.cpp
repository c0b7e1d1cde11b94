#include <gtest/gtest.h>

#include "adm/planner/llm_health.hpp"

namespace adm::planner {
namespace {

using Level = LlmHealth::Level;

TEST(LlmHealth, IdleWithoutCallsErrorWhenEveryCallInTheWindowFellBack) {
  LlmHealth health(/*window=*/60.0, /*warn_period=*/10.0);
  EXPECT_EQ(health.level(0.0), Level::kIdle);
  health.record(1.0, false);
  EXPECT_EQ(health.level(1.0), Level::kOk);
  health.record(2.0, true);
  EXPECT_EQ(health.level(2.0), Level::kWarn);  // 1 of 2 fell back
  health.record(30.0, true);
  EXPECT_EQ(health.fallbacksInWindow(30.0), 2u);
  // At 61.5 the call at 1.0 (the only success) has left the window (61.5 - 60 = 1.5 > 1.0).
  EXPECT_EQ(health.callsInWindow(61.5), 2u);
  EXPECT_EQ(health.level(61.5), Level::kError);
  // At 90.5 only the call at 30.0 is left; at 100 none.
  EXPECT_EQ(health.callsInWindow(90.5), 0u);
  EXPECT_EQ(health.level(100.0), Level::kIdle);
}

TEST(LlmHealth, WarnsOnTheFirstFallbackThenOncePerPeriodCountingTheRest) {
  LlmHealth health(60.0, 10.0);
  EXPECT_FALSE(health.record(0.0, false));  // a success never warns
  EXPECT_TRUE(health.record(1.0, true));
  EXPECT_EQ(health.suppressedBefore(), 0u);
  EXPECT_FALSE(health.record(2.0, true));   // 1 s after the warning
  EXPECT_FALSE(health.record(10.9, true));  // 9.9 s after
  EXPECT_TRUE(health.record(11.0, true));   // 10 s after: due, two suppressed before it
  EXPECT_EQ(health.suppressedBefore(), 2u);
  EXPECT_TRUE(health.record(25.0, true));
  EXPECT_EQ(health.suppressedBefore(), 0u);
}

}  // namespace
}  // namespace adm::planner
