// The entities the robot stops trying, on a hand-played sequence of outcomes.
#include <gtest/gtest.h>

#include "adm/planner/give_up.hpp"

namespace adm::planner {
namespace {

TEST(FailureTally, TheThirdFailureOnOneEntityGivesItUp) {
  FailureTally tally(3);
  EXPECT_FALSE(tally.record(7, false, false, "approach failed: no red_can in view"));
  EXPECT_FALSE(tally.record(7, true, false, ""));  // the navigate that follows succeeds
  EXPECT_FALSE(tally.record(7, false, false, "approach failed: no red_can in view"));
  EXPECT_EQ(tally.failures(7), 2);
  EXPECT_FALSE(tally.givenUp(7));
  EXPECT_TRUE(tally.record(7, false, false, "approach failed: no red_can in view"));
  EXPECT_TRUE(tally.givenUp(7));
  EXPECT_EQ(tally.givenUp().at(7), "3 failures, the last: approach failed: no red_can in view");
  EXPECT_FALSE(tally.record(7, false, false, "again"));  // given up once, said once
}

TEST(FailureTally, APickUpClearsTheCountAndOthersCountApart) {
  FailureTally tally(3);
  tally.record(7, false, false, "grasp failed");
  tally.record(7, false, false, "grasp failed");
  tally.record(8, false, false, "approach failed");
  EXPECT_FALSE(tally.record(7, true, /*picked=*/true, ""));
  EXPECT_EQ(tally.failures(7), 0);
  EXPECT_EQ(tally.failures(8), 1);
  EXPECT_FALSE(tally.record(0, false, false, "a skill on no entity"));
  EXPECT_TRUE(tally.givenUp().empty());
}

TEST(FailureTally, OnlyTheSkillsThatActOnTheCanCountAgainstIt) {
  EXPECT_TRUE(FailureTally::countsAgainstTheEntity("approach"));
  EXPECT_TRUE(FailureTally::countsAgainstTheEntity("grasp"));
  EXPECT_FALSE(FailureTally::countsAgainstTheEntity("navigate"));
  EXPECT_FALSE(FailureTally::countsAgainstTheEntity("extend_arm"));
  EXPECT_FALSE(FailureTally::countsAgainstTheEntity("verify"));
}

TEST(FailureTally, NoLimitNeverGivesUp) {
  FailureTally tally(0);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(tally.record(7, false, false, "failed"));
  EXPECT_FALSE(tally.givenUp(7));
}

}  // namespace
}  // namespace adm::planner
