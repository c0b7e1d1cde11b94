// Rules 1-6 through the DynamicMemory facade.
#include <gtest/gtest.h>

#include <cmath>

#include "adm/memory/dynamic_memory.hpp"

namespace adm::memory {
namespace {

StaticMemory statics() {
  return StaticMemory({"can", "bottle"}, {{"bin_a", Position(5, 0, 0), 0.0, {"can"}}});
}

Observation seen(const std::string& cls, double x, double y, double confidence, Time t,
                 const std::string& source = "aerial") {
  Observation obs;
  obs.class_name = cls;
  obs.position = Position(x, y, 0);
  obs.confidence = confidence;
  obs.source = source;
  obs.stamp = t;
  return obs;
}

Observation absentAt(double x, double y, Time t) {
  Observation obs = seen("can", x, y, 0.9, t, "onboard");
  obs.absent = true;
  return obs;
}

SkillOutcome outcome(const std::string& skill, EntityId id, bool success, bool verified, Time t,
                     const std::string& station = "") {
  SkillOutcome o;
  o.skill = skill;
  o.entity = id;
  o.success = success;
  o.verified = verified;
  o.station_id = station;
  o.stamp = t;
  return o;
}

class MemoryTest : public ::testing::Test {
 protected:
  DynamicMemory memory{MemoryConfig{}, statics()};
};

TEST(UnfilteredMemoryMode, KeepsEveryReportAsItsOwnRecord) {
  // Two aerial reports 5 cm apart are one record by Eq. 3 and two in the unfiltered mode; an
  // onboard sighting beside them verifies the nearest (the second, at 1.05) and adds none.
  MemoryConfig config;
  config.keep_reports_apart = true;
  DynamicMemory memory(config, statics());
  const UpdateResult first = memory.observe(seen("can", 1.0, 1.0, 0.9, 10.0), 10.0);
  const UpdateResult second = memory.observe(seen("can", 1.05, 1.0, 0.9, 11.0), 11.0);
  ASSERT_TRUE(first.accepted && second.accepted);
  EXPECT_NE(first.entity, second.entity);
  EXPECT_EQ(memory.records().size(), 2u);
  const UpdateResult onboard = memory.observe(seen("can", 1.06, 1.0, 0.95, 12.0, "onboard"), 12.0);
  EXPECT_EQ(onboard.entity, second.entity);
  EXPECT_EQ(memory.records().size(), 2u);

  DynamicMemory associating(MemoryConfig{}, statics());
  associating.observe(seen("can", 1.0, 1.0, 0.9, 10.0), 10.0);
  associating.observe(seen("can", 1.05, 1.0, 0.9, 11.0), 11.0);
  EXPECT_EQ(associating.records().size(), 1u);
}

TEST(StaticMemoryMode, TakesSightingsDuringTheInitialScanOnly) {
  // initial_scan 30 s: the scan begins with the first sighting (t 10) and ends at t 40. A
  // sighting at 40 is inside, one at 40.5 is refused and counted; the can found missing at
  // t 50 still applies, and the state document keeps the scan's start.
  MemoryConfig config;
  config.initial_scan = 30.0;
  DynamicMemory memory(config, statics());
  ASSERT_TRUE(memory.observe(seen("can", 1, 1, 0.9, 10.0), 10.0).accepted);
  ASSERT_TRUE(memory.observe(seen("can", 3, 1, 0.9, 40.0), 40.0).accepted);
  const UpdateResult late = memory.observe(seen("can", 1, 3, 0.9, 40.5, "onboard"), 40.5);
  EXPECT_FALSE(late.accepted);
  EXPECT_EQ(late.rejection, Rejection::kAfterInitialScan);
  EXPECT_EQ(memory.counters().rejected_by_reason.at("after_initial_scan"), 1u);
  EXPECT_EQ(memory.records().size(), 2u);
  EXPECT_TRUE(memory.observe(absentAt(1, 1, 50.0), 50.0).accepted);

  DynamicMemory restored(config);
  restored.restoreState(memory.stateJson());
  EXPECT_TRUE(restored.sameStateAs(memory));
  EXPECT_FALSE(restored.observe(seen("can", 2, 2, 0.9, 60.0), 60.0).accepted);
}

TEST_F(MemoryTest, NewObservationAllocatesARecordWithEveryField) {
  const UpdateResult r = memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  ASSERT_TRUE(r.accepted);
  EXPECT_TRUE(r.created);
  EXPECT_EQ(r.entity, 1u);
  EXPECT_EQ(r.changes, allFields(1));
  const EntityRecord* record = memory.record(1);
  ASSERT_NE(record, nullptr);
  EXPECT_EQ(record->status, Status::kObserved);
  EXPECT_NEAR(record->belief.best()->support, 0.72, 1e-12);  // w(aerial) 0.8 * 0.9
}

TEST_F(MemoryTest, AssociationTakesTheNearestClassCompatibleRecordWithinRadius) {
  memory.observe(seen("can", 0, 0, 0.9, 0.0), 0.0);     // id 1
  memory.observe(seen("can", 0.8, 0, 0.9, 0.0), 0.0);   // 0.8 > r_assoc 0.5: id 2
  memory.observe(seen("bottle", 0, 0, 0.9, 0.0), 0.0);  // other class: id 3
  // 0.35 from id 1 and 0.45 from id 2: nearest wins.
  const UpdateResult r = memory.observe(seen("can", 0.35, 0, 0.9, 1.0), 1.0);
  EXPECT_FALSE(r.created);
  EXPECT_EQ(r.entity, 1u);
  EXPECT_EQ(memory.records().size(), 3u);
}

TEST_F(MemoryTest, AssociationWorksAcrossIndexCellBorders) {
  memory.observe(seen("can", 0.49, 0.49, 0.9, 0.0), 0.0);
  const UpdateResult r = memory.observe(seen("can", 0.51, 0.52, 0.9, 1.0), 1.0);
  EXPECT_EQ(r.entity, 1u);
  EXPECT_FALSE(r.created);
}

TEST_F(MemoryTest, BeliefFollowsEquationFour) {
  memory.observe(seen("can", 2, 2, 0.9, 0.0), 0.0);
  memory.observe(seen("can", 2, 2, 0.7, 5.0), 5.0);
  // exp(-5/18) * 0.8 * 0.9 + 0.8 * 0.7
  EXPECT_NEAR(memory.record(1)->belief.best()->support, 1.105375, 1e-6);
}

TEST_F(MemoryTest, RemoteEvidenceBelowThresholdIsRejectedAndCounted) {
  const UpdateResult r = memory.observe(seen("can", 1, 1, 0.5, 0.0), 0.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.rejection, Rejection::kBelowAcceptanceThreshold);
  EXPECT_TRUE(memory.records().empty());
  EXPECT_EQ(memory.counters().rejected_by_reason.at("below_acceptance_threshold"), 1u);
}

TEST_F(MemoryTest, VerifiedOnboardObservationResetsTheBelief) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  memory.observe(seen("can", 1.3, 1, 0.9, 1.0), 1.0);  // second candidate
  ASSERT_EQ(memory.record(1)->belief.candidates().size(), 2u);
  memory.observe(seen("can", 1.2, 1.1, 0.95, 2.0, "onboard"), 2.0);
  const Belief& belief = memory.record(1)->belief;
  ASSERT_EQ(belief.candidates().size(), 1u);
  EXPECT_EQ(belief.best()->position, Position(1.2, 1.1, 0));
  EXPECT_DOUBLE_EQ(belief.best()->support, 0.95);  // w(onboard) = 1
}

TEST_F(MemoryTest, VerifiedAbsenceDeletesThatCandidate) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  const UpdateResult r = memory.observe(absentAt(1.05, 1, 1.0), 1.0);
  ASSERT_TRUE(r.accepted);
  EXPECT_TRUE(memory.record(1)->belief.empty());
  EXPECT_EQ(r.changes, (ChangeSet{{1, Field::kConfidence}, {1, Field::kSource}}));
  // Nothing left to delete there.
  EXPECT_EQ(memory.observe(absentAt(1.05, 1, 2.0), 2.0).rejection,
            Rejection::kAbsenceWithoutCandidate);
  EXPECT_EQ(memory.observe(absentAt(9, 9, 2.0), 2.0).rejection,
            Rejection::kAbsenceWithoutCandidate);
}

TEST_F(MemoryTest, CandidatesBelowSupportThresholdArePruned) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  // 0.72 * exp(-60/18) = 0.0257 < 0.05 when the next report arrives elsewhere nearby.
  memory.observe(seen("can", 1.3, 1, 0.9, 60.0), 60.0);
  ASSERT_EQ(memory.record(1)->belief.candidates().size(), 1u);
  EXPECT_EQ(memory.record(1)->position, Position(1.3, 1, 0));
}

TEST_F(MemoryTest, ObservationsNeverDemoteGraspedOrDelivered) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  ASSERT_TRUE(memory.applyOutcome(outcome("grasp", 1, true, true, 1.0), 1.0).accepted);
  EXPECT_EQ(memory.record(1)->status, Status::kGrasped);
  const Position held_at = memory.record(1)->position;
  EXPECT_TRUE(memory.observe(seen("can", 1.2, 1, 0.9, 2.0), 2.0).changes.empty());
  EXPECT_TRUE(memory.observe(absentAt(1, 1, 2.5), 2.5).changes.empty());
  EXPECT_EQ(memory.record(1)->status, Status::kGrasped);
  EXPECT_EQ(memory.record(1)->position, held_at);

  const UpdateResult delivered =
      memory.applyOutcome(outcome("deliver", 1, true, true, 3.0, "bin_a"), 3.0);
  EXPECT_EQ(delivered.changes,
            (ChangeSet{{1, Field::kPose}, {1, Field::kStatus}, {1, Field::kConfidence}}));
  EXPECT_EQ(memory.record(1)->status, Status::kDelivered);
  EXPECT_EQ(memory.record(1)->position, Position(5, 0, 0));  // the station
  EXPECT_EQ(memory.record(1)->station_id, "bin_a");
  memory.observe(seen("can", 5, 0, 0.9, 4.0), 4.0);  // seen at the station: absorbed
  EXPECT_EQ(memory.records().size(), 1u);
  EXPECT_EQ(memory.record(1)->status, Status::kDelivered);
}

TEST_F(MemoryTest, FailedSkillMarksForReconsiderationAndKeepsCompletedWork) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  memory.observe(seen("can", 3, 3, 0.9, 0.0), 0.0);
  memory.applyOutcome(outcome("grasp", 1, false, true, 1.0), 1.0);
  EXPECT_EQ(memory.record(1)->status, Status::kFailed);
  memory.applyOutcome(outcome("grasp", 2, true, true, 1.0), 1.0);
  const UpdateResult r = memory.applyOutcome(outcome("deliver", 2, false, true, 2.0), 2.0);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.changes.empty());
  EXPECT_EQ(memory.record(2)->status, Status::kGrasped);
}

TEST_F(MemoryTest, UnverifiedOrUnknownOutcomesAreRejected) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  EXPECT_EQ(memory.applyOutcome(outcome("grasp", 1, true, false, 1.0), 1.0).rejection,
            Rejection::kUnverifiedOutcome);
  EXPECT_EQ(memory.applyOutcome(outcome("grasp", 42, true, true, 1.0), 1.0).rejection,
            Rejection::kUnknownEntity);
  EXPECT_EQ(memory.record(1)->status, Status::kObserved);
}

TEST_F(MemoryTest, AssignmentFollowsArbitration) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  const UpdateResult r = memory.assign({1, true}, 1.0);
  EXPECT_EQ(r.changes, (ChangeSet{{1, Field::kStatus}}));
  EXPECT_EQ(memory.record(1)->status, Status::kAssigned);
  memory.assign({1, false}, 1.5);
  EXPECT_EQ(memory.record(1)->status, Status::kObserved);
  memory.applyOutcome(outcome("grasp", 1, true, true, 2.0), 2.0);
  EXPECT_EQ(memory.assign({1, true}, 3.0).rejection, Rejection::kStatusConflict);
  EXPECT_EQ(memory.assign({9, true}, 3.0).rejection, Rejection::kUnknownEntity);
}

TEST_F(MemoryTest, ChangeSetIsEmptyWhenNothingChanged) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0, "onboard"), 0.0);
  EXPECT_TRUE(memory.observe(seen("can", 1, 1, 0.9, 1.0, "onboard"), 1.0).changes.empty());
}

TEST_F(MemoryTest, ChangeSetIsEmptyForPoseJitterBelowTolerance) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0, "onboard"), 0.0);
  EXPECT_TRUE(memory.observe(seen("can", 1.04, 0.97, 0.9, 1.0, "onboard"), 1.0).changes.empty());
  EXPECT_TRUE(memory.observe(seen("can", 0.97, 1.03, 0.9, 2.0, "onboard"), 2.0).changes.empty());
}

TEST_F(MemoryTest, SlowDriftIsAnnouncedOnceItExceedsTheTolerance) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0, "onboard"), 0.0);
  EXPECT_TRUE(memory.observe(seen("can", 1.06, 1, 0.9, 1.0, "onboard"), 1.0).changes.empty());
  // 0.12 from the announced pose, though only 0.06 from the previous one.
  EXPECT_EQ(memory.observe(seen("can", 1.12, 1, 0.9, 2.0, "onboard"), 2.0).changes,
            (ChangeSet{{1, Field::kPose}}));
}

TEST_F(MemoryTest, ARevisedTargetPoseNamesExactlyEntityAndPose) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0, "onboard"), 0.0);
  memory.observe(seen("can", 3, 3, 0.9, 0.0, "onboard"), 0.0);
  const UpdateResult r = memory.observe(seen("can", 1.3, 1.1, 0.9, 1.0, "onboard"), 1.0);
  EXPECT_EQ(r.changes, (ChangeSet{{1, Field::kPose}}));
}

TEST_F(MemoryTest, ResetForgetsEntitiesButNeverReusesIds) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  memory.reset(1.0);
  EXPECT_TRUE(memory.records().empty());
  EXPECT_EQ(memory.record(1), nullptr);
  EXPECT_EQ(memory.observe(seen("can", 1, 1, 0.9, 2.0), 2.0).entity, 2u);
}

TEST(DynamicMemory, RejectsAnInconsistentConfig) {
  MemoryConfig config;
  config.decay_horizon = -1.0;
  EXPECT_THROW(DynamicMemory memory(config), MemoryError);
}

TEST_F(MemoryTest, SigmaBarDecaysFromTheBeliefNotFromAnOutcomesStamp) {
  // Issue reproduction: red at (1, 0) t=0, blue at (0.5, 0) t=1, a failed grasp of #1 at 30.
  memory.observe(seen("can", 1, 0, 0.9, 0.0), 0.0);
  memory.observe(seen("bottle", 0.5, 0, 0.9, 1.0), 1.0);
  ASSERT_TRUE(memory.applyOutcome(outcome("grasp", 1, false, true, 30.0), 30.0).accepted);
  const EntityRecord& red = *memory.record(1);
  EXPECT_EQ(red.stamp, 30.0);          // tau moved with the outcome ...
  EXPECT_EQ(red.belief.stamp(), 0.0);  // ... but the support is still that of t = 0
  // sigma-bar(31) = 0.72 exp(-31/18) = 0.128641.
  EXPECT_NEAR(red.belief.supportAt(*red.belief.best(), 31.0, 18.0), 0.128641, 1e-6);
  // Published at tau: 0.72 exp(-30/18) = 0.135990; decayed from tau it is the same value.
  const double at_tau = red.belief.supportAt(*red.belief.best(), red.stamp, 18.0);
  EXPECT_NEAR(at_tau, 0.135990, 1e-6);
  EXPECT_NEAR(at_tau * std::exp(-(31.0 - red.stamp) / 18.0), 0.128641, 1e-6);
}

TEST_F(MemoryTest, ADelayedAbsenceCannotDeleteNewerSupport) {
  memory.observe(seen("can", 1, 1, 0.9, 5.0), 5.0);
  const UpdateResult r = memory.observe(absentAt(1, 1, 1.0), 6.0);  // stamped 1, arrives at 6
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.rejection, Rejection::kAbsenceOlderThanSupport);
  EXPECT_EQ(memory.record(1)->belief.candidates().size(), 1u);
  EXPECT_EQ(memory.counters().rejected_by_reason.at("absence_older_than_support"), 1u);
}

TEST_F(MemoryTest, AReportTooWeakToBeACandidateCreatesNoRecord) {
  // onboard weight 1.0 * 0.03 < prune threshold 0.05
  const UpdateResult r = memory.observe(seen("can", 1, 1, 0.03, 0.0, "onboard"), 0.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.rejection, Rejection::kBelowPruneThreshold);
  EXPECT_TRUE(memory.records().empty());
  EXPECT_TRUE(memory.observe(seen("can", 1, 1, 0.05, 0.0, "onboard"), 0.0).accepted);
}

TEST_F(MemoryTest, AnAbsenceDeletesOnlyACandidateWithinThePoseTolerance) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);
  // 0.25 m away is inside r_assoc (0.5 m) but the robot did not look there.
  for (int i = 1; i <= 3; ++i) {
    const UpdateResult r = memory.observe(absentAt(1.25, 1, i), i);
    EXPECT_EQ(r.rejection, Rejection::kAbsenceWithoutCandidate);
  }
  EXPECT_FALSE(memory.record(1)->belief.empty());
  EXPECT_TRUE(memory.observe(absentAt(1.05, 1, 4.0), 4.0).accepted);  // 0.05 m: deleted
  EXPECT_TRUE(memory.record(1)->belief.empty());
}

TEST(BeliefTest, OfTwoEquidistantCandidatesAnAbsenceRemovesTheFirst) {
  Belief belief;
  belief.resetTo(Position(0, 0, 0), 0.5, 0.0);
  belief.addEvidence(Position(0.2, 0, 0), 0.4, 0.0, 18.0, 0.1);
  ASSERT_EQ(belief.candidates().size(), 2u);
  EXPECT_TRUE(belief.removeNear(Position(0.1, 0, 0), 0.15));
  ASSERT_EQ(belief.candidates().size(), 1u);
  EXPECT_EQ(belief.candidates().front().position, Position(0.2, 0, 0));
}

TEST(Utf8Test, WellFormedUtf8IsAcceptedAndEveryMalformedFormRefused) {
  EXPECT_TRUE(isValidUtf8(""));
  EXPECT_TRUE(isValidUtf8("red_can"));
  EXPECT_TRUE(isValidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa5\xab"));  // 2, 3 and 4 bytes
  EXPECT_FALSE(isValidUtf8("\xff"));
  EXPECT_FALSE(isValidUtf8("\xc3"));              // truncated
  EXPECT_FALSE(isValidUtf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(isValidUtf8("\xe0\x80\xaf"));      // overlong, 3 bytes
  EXPECT_FALSE(isValidUtf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(isValidUtf8("\xf4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_EQ(escapeInvalidUtf8("a\xff"
                              "b\xc3\xa9"),
            "a\\xffb\xc3\xa9");
}

TEST_F(MemoryTest, APoseOutsideTheArenaIsRefused) {
  DynamicMemory bounded(MemoryConfig{},
                        StaticMemory({"can"}, {}, {{"arena", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}}}));
  EXPECT_EQ(bounded.observe(seen("can", 1e308, -1e308, 0.9, 0.0), 0.0).rejection,
            Rejection::kOutsideArena);
  EXPECT_EQ(bounded.observe(seen("can", 1e19, 2, 0.9, 0.0), 0.0).rejection,
            Rejection::kOutsideArena);
  EXPECT_TRUE(bounded.observe(seen("can", 2, 2, 0.9, 0.0), 0.0).accepted);
  EXPECT_EQ(bounded.counters().rejected_by_reason.at("outside_arena"), 2u);
}

TEST_F(MemoryTest, AContainerSeenInAStationIsDeliveredNotACandidate) {
  MemoryConfig config;
  config.station_radius = 0.15;
  Station bin;
  bin.id = "bin";
  bin.position = Position(3.0, 1.0, 0.0);
  bin.accepts = {"can"};
  DynamicMemory memory(config, StaticMemory({"can"}, {bin}, {}));
  // 0.1 m from the bin's centre (inside its 0.20 m square), then 0.2 m away (outside).
  EXPECT_EQ(memory.observe(seen("can", 3.1, 1.0, 0.9, 0.0), 0.0).rejection,
            Rejection::kInsideStation);
  EXPECT_TRUE(memory.observe(seen("can", 3.0, 1.2, 0.9, 0.0), 0.0).accepted);
  EXPECT_EQ(memory.counters().rejected_by_reason.at("inside_station"), 1u);
  // Off (the default 0): the same sighting becomes a candidate.
  DynamicMemory unchecked(MemoryConfig{}, StaticMemory({"can"}, {bin}, {}));
  EXPECT_TRUE(unchecked.observe(seen("can", 3.1, 1.0, 0.9, 0.0), 0.0).accepted);
}

TEST_F(MemoryTest, ACanBesideABinIsNotTheCanDeliveredIntoIt) {
  // Seed 22 of the twin's random worlds: a can dropped 0.265 m from a bin's centre, outside
  // station_radius but within association_radius (0.5) of the can delivered there, was
  // swallowed by the delivered record and never fetched.
  MemoryConfig config;
  config.station_radius = 0.15;
  Station bin;
  bin.id = "bin_blue";
  bin.position = Position(2.65, -1.3, 0.0);
  bin.accepts = {"blue_can"};
  DynamicMemory memory(config, StaticMemory({"blue_can"}, {bin}, {}));
  ASSERT_TRUE(memory.observe(seen("blue_can", 2.0, -1.0, 0.9, 0.0), 0.0).accepted);  // #1
  ASSERT_TRUE(memory.applyOutcome(outcome("grasp", 1, true, true, 1.0), 1.0).accepted);
  ASSERT_TRUE(
      memory.applyOutcome(outcome("deliver", 1, true, true, 2.0, "bin_blue"), 2.0).accepted);
  const UpdateResult beside = memory.observe(seen("blue_can", 2.437, -1.142, 0.9, 3.0), 3.0);
  ASSERT_TRUE(beside.accepted);
  EXPECT_TRUE(beside.created);  // a record of its own, to be fetched
  EXPECT_EQ(beside.entity, 2u);
  EXPECT_EQ(memory.records().size(), 2u);
  EXPECT_EQ(memory.records()[0].status, Status::kDelivered);
}

TEST_F(MemoryTest, TheEntityLimitRefusesNewRecordsButNotNewEvidence) {
  MemoryConfig config;
  config.max_entities = 2;
  DynamicMemory small(config, statics());
  EXPECT_TRUE(small.observe(seen("can", 0, 0, 0.9, 0.0), 0.0).accepted);
  EXPECT_TRUE(small.observe(seen("can", 2, 0, 0.9, 0.0), 0.0).accepted);
  EXPECT_EQ(small.observe(seen("can", 4, 0, 0.9, 0.0), 0.0).rejection, Rejection::kEntityLimit);
  EXPECT_TRUE(small.observe(seen("can", 2.05, 0, 0.9, 1.0), 1.0).accepted);  // known entity
  EXPECT_EQ(small.records().size(), 2u);
}

TEST_F(MemoryTest, AnOutcomesLifecycleMustBePlausible) {
  memory.observe(seen("can", 1, 1, 0.9, 0.0), 0.0);     // #1
  memory.observe(seen("can", 3, 3, 0.9, 0.0), 0.0);     // #2
  memory.observe(seen("bottle", 2, 0, 0.9, 0.0), 0.0);  // #3
  // A delivery of an entity never grasped.
  EXPECT_EQ(memory.applyOutcome(outcome("deliver", 1, true, true, 1.0, "bin_a"), 1.0).rejection,
            Rejection::kNotGrasped);
  ASSERT_TRUE(memory.applyOutcome(outcome("grasp", 1, true, true, 2.0), 2.0).accepted);
  // A second grasp while one is held.
  EXPECT_EQ(memory.applyOutcome(outcome("grasp", 2, true, true, 3.0), 3.0).rejection,
            Rejection::kAlreadyHolding);
  EXPECT_EQ(memory.record(2)->status, Status::kObserved);
  // To nowhere, and to a station that does not take cans (bin_a takes cans only).
  EXPECT_EQ(memory.applyOutcome(outcome("deliver", 1, true, true, 4.0, "nowhere"), 4.0).rejection,
            Rejection::kUnknownStation);
  // An outcome from the future.
  EXPECT_EQ(memory.applyOutcome(outcome("deliver", 1, true, true, 1e6, "bin_a"), 5.0).rejection,
            Rejection::kStampInFuture);
  EXPECT_TRUE(memory.applyOutcome(outcome("deliver", 1, true, true, 5.0, "bin_a"), 5.0).accepted);
  EXPECT_EQ(memory.record(1)->status, Status::kDelivered);
  EXPECT_EQ(memory.record(1)->stamp, 5.0);
  ASSERT_TRUE(memory.applyOutcome(outcome("grasp", 3, true, true, 6.0), 6.0).accepted);
  EXPECT_EQ(memory.applyOutcome(outcome("deliver", 3, true, true, 7.0, "bin_a"), 7.0).rejection,
            Rejection::kWrongStation);  // a bottle into the can bin
}

}  // namespace
}  // namespace adm::memory
