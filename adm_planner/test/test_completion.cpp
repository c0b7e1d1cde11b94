// The mission's completion rule: state, not a count. Confidences worked by hand with Eq. 5,
// sigma-bar = min(1, support * exp(-(t - tau) / beta)), beta = 18 s.
#include <gtest/gtest.h>

#include "adm/planner/completion.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::record;

CompletionInputs swept(std::vector<MemoryRecord> records) {
  CompletionInputs in;
  in.records = std::move(records);
  in.now = 100.0;
  in.settled_since = 60.0;
  in.sweep_starts = {40.0, 70.0, 80.0, 90.0};  // three began once memory showed no work left
  return in;
}

TEST(Completion, EverythingDeliveredNothingHeldAndSweptIsComplete) {
  const auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0),
                         record(2, "blue_can", 3, -1, 0.9, Status::kDelivered, 60.0)});
  const CompletionVerdict v = missionCompletion(in, testing::statics());
  EXPECT_TRUE(v.complete) << v.why;
}

TEST(Completion, ACanStillOnTheFloorKeepsTheMissionOpen) {
  // Seen at t = 90 with support 0.9: sigma-bar(100) = 0.9 * exp(-10/18) = 0.516 >= 0.1.
  const auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0),
                         record(6, "red_can", 1, 1, 0.9, Status::kObserved, 90.0)});
  const CompletionVerdict v = missionCompletion(in, testing::statics());
  EXPECT_FALSE(v.complete);
  EXPECT_EQ(v.why, "entity 6 (red_can) still needs delivering");
}

TEST(Completion, FloorNobodyHasSeenInReachKeepsTheMissionOpen) {
  auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0)});
  in.unexplored = "floor nobody has seen: 40 cells in view of a lookout at (2.60, -1.20)";
  const CompletionVerdict v = missionCompletion(in, testing::statics());
  EXPECT_FALSE(v.complete);
  EXPECT_EQ(v.why, in.unexplored);
}

TEST(Completion, WhatTheRobotGaveUpEndsTheMissionNotCompleteOnceTheRestIsDone) {
  auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0),
                   record(6, "red_can", 1, 1, 0.9, Status::kFailed, 90.0)});
  in.given_up = {{6, "3 failures, the last: approach failed: no red_can in view"}};
  const CompletionVerdict v = missionCompletion(in, testing::statics());
  EXPECT_FALSE(v.complete);
  EXPECT_TRUE(v.ended);
  EXPECT_EQ(v.why,
            "ended without delivering what the robot gave up: entity 6 (3 failures, the last: "
            "approach failed: no red_can in view)");
  // Until the sweeps vouch that nothing else is left, the mission stays open.
  in.sweep_starts = {40.0, 70.0};
  const CompletionVerdict open = missionCompletion(in, testing::statics());
  EXPECT_FALSE(open.complete);
  EXPECT_FALSE(open.ended);
}

TEST(Completion, AFailedCanStillNeedsDelivering) {
  const auto in = swept({record(4, "blue_can", 1, 1, 0.9, Status::kFailed, 95.0)});
  EXPECT_FALSE(missionCompletion(in, testing::statics()).complete);
}

TEST(Completion, ARecordDecayedBelowSigmaMinIsNoEvidence) {
  // A false report last seen at t = 40 with support 0.5: 0.5 * exp(-60/18) = 0.0178 < 0.1.
  const auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0),
                         record(9, "red_can", 2, 0, 0.5, Status::kObserved, 40.0)});
  EXPECT_TRUE(missionCompletion(in, testing::statics()).complete);
}

TEST(Completion, AClassNoStationAcceptsIsNotToDeliver) {
  const auto in = swept({record(3, "brown_cup", 1, 1, 0.9, Status::kObserved, 99.0)});
  EXPECT_TRUE(missionCompletion(in, testing::statics()).complete);
}

TEST(Completion, AHeldCanKeepsTheMissionOpen) {
  const auto in = swept({record(2, "blue_can", 1, 1, 0.9, Status::kGrasped, 99.0)});
  const CompletionVerdict v = missionCompletion(in, testing::statics());
  EXPECT_FALSE(v.complete);
  EXPECT_EQ(v.why, "holding entity 2 (blue_can)");
}

TEST(Completion, ThreeSweepsMustBeginOnceNoWorkIsLeft) {
  auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0)});
  in.sweep_starts = {59.9, 70.0, 80.0};  // the first began 0.1 s before memory settled
  EXPECT_EQ(missionCompletion(in, testing::statics()).why,
            "aerial sweeps since memory showed no work left: 2 of 3");
  in.sweep_starts = {60.0, 70.0, 80.0};
  EXPECT_TRUE(missionCompletion(in, testing::statics()).complete);
  in.sweep_starts.clear();
  EXPECT_FALSE(missionCompletion(in, testing::statics()).complete);
  in.sweeps_required = 1;  // a detector that never misses
  in.sweep_starts = {60.0};
  EXPECT_TRUE(missionCompletion(in, testing::statics()).complete);
}

TEST(Completion, WorkLeftNamesWhatHoldsTheMissionOpen) {
  auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0)});
  EXPECT_EQ(workLeft(in, testing::statics()), "");
  in.records.push_back(record(2, "blue_can", 1, 1, 0.9, Status::kObserved, 99.0));
  EXPECT_EQ(workLeft(in, testing::statics()), "entity 2 (blue_can) still needs delivering");
}

TEST(Completion, AKnownCountIsALowerBoundNeverTheEnd) {
  auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0),
                   record(2, "red_can", 1, 1, 0.9, Status::kObserved, 99.0)});
  in.expected_entities = 1;  // reached, but a can is still on the floor
  EXPECT_FALSE(missionCompletion(in, testing::statics()).complete);
  in.records.pop_back();
  in.expected_entities = 2;  // one delivered, two expected
  EXPECT_EQ(missionCompletion(in, testing::statics()).why, "delivered 1 of the 2 expected");
}

TEST(Completion, MoreContainersThanExpectedIsSaid) {
  auto in = swept({record(1, "red_can", 3, 1, 0.9, Status::kDelivered, 50.0),
                   record(2, "red_can", 1, 1, 0.9, Status::kGrasped, 99.0),
                   record(3, "blue_can", 1, 2, 0.9, Status::kObserved, 99.0)});
  EXPECT_EQ(unexpectedCountWarning(in, testing::statics()), "");  // count unknown
  in.expected_entities = 2;
  EXPECT_EQ(unexpectedCountWarning(in, testing::statics()),
            "memory has 3 containers to deliver or delivered, more than expected_entities 2: "
            "the world holds more than the count said");
  in.expected_entities = 3;
  EXPECT_EQ(unexpectedCountWarning(in, testing::statics()), "");
}

}  // namespace
}  // namespace adm::planner
