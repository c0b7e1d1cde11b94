// Rules 4, 5 and 6: screening, status arbitration for every (status, evidence) pair, and
// the change-set filter.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "adm/memory/rules.hpp"
#include "adm/memory/static_memory.hpp"

namespace adm::memory {
namespace {

const StaticMemory kStatics({"can"}, {});

Observation goodObservation() {
  Observation obs;
  obs.class_name = "can";
  obs.position = Position(1, 1, 0);
  obs.confidence = 0.8;
  obs.source = "aerial";
  obs.stamp = 10.0;
  return obs;
}

std::optional<Rejection> screen(const Observation& obs) {
  return screenObservation(obs, MemoryConfig{}, kStatics, 10.0);
}

TEST(ScreenObservation, AcceptsAGoodObservation) { EXPECT_FALSE(screen(goodObservation())); }

TEST(ScreenObservation, NamesEachReason) {
  auto obs = goodObservation();
  obs.position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(screen(obs), Rejection::kNonFinitePose);
  obs = goodObservation();
  obs.position.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(screen(obs), Rejection::kNonFinitePose);
  obs = goodObservation();
  obs.class_name = "bottle";
  EXPECT_EQ(screen(obs), Rejection::kUnknownClass);
  obs = goodObservation();
  obs.source = "satellite";
  EXPECT_EQ(screen(obs), Rejection::kUnknownSource);
  obs = goodObservation();
  obs.confidence = 1.2;
  EXPECT_EQ(screen(obs), Rejection::kConfidenceOutOfRange);
  obs.confidence = -0.1;
  EXPECT_EQ(screen(obs), Rejection::kConfidenceOutOfRange);
  obs.confidence = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(screen(obs), Rejection::kConfidenceOutOfRange);
  obs = goodObservation();
  obs.stamp = 11.5;  // now + 1.0 is the limit
  EXPECT_EQ(screen(obs), Rejection::kStampInFuture);
  obs.stamp = 10.0 - 61.0;  // now - 60 is the limit
  EXPECT_EQ(screen(obs), Rejection::kStampTooOld);
  obs = goodObservation();
  obs.confidence = 0.54;  // remote, below 0.55
  EXPECT_EQ(screen(obs), Rejection::kBelowAcceptanceThreshold);
  obs = goodObservation();
  obs.absent = true;
  EXPECT_EQ(screen(obs), Rejection::kAbsenceFromRemoteSource);
}

TEST(ScreenObservation, AcceptanceThresholdAppliesOnlyToRemoteEvidence) {
  auto obs = goodObservation();
  obs.source = "onboard";
  obs.confidence = 0.3;
  EXPECT_FALSE(screen(obs));
  EXPECT_FALSE(isVerifiedObservation(obs, MemoryConfig{}));
  obs.confidence = 0.55;
  EXPECT_TRUE(isVerifiedObservation(obs, MemoryConfig{}));
  obs.source = "aerial";
  EXPECT_FALSE(isVerifiedObservation(obs, MemoryConfig{}));
}

// Every (current status, evidence) pair, worked out from rule 5.
using Row = std::tuple<Status, Evidence, Status, bool /*rejected*/>;
class Arbitration : public ::testing::TestWithParam<Row> {};

TEST_P(Arbitration, FollowsRuleFive) {
  const auto [current, evidence, expected, rejected] = GetParam();
  const StatusDecision decision = arbitrateStatus(current, evidence);
  EXPECT_EQ(decision.next, expected) << toString(current) << " + " << toString(evidence);
  EXPECT_EQ(decision.rejection.has_value(), rejected)
      << toString(current) << " + " << toString(evidence);
}

constexpr Status O = Status::kObserved, A = Status::kAssigned, G = Status::kGrasped,
                 D = Status::kDelivered, F = Status::kFailed;

INSTANTIATE_TEST_SUITE_P(
    EveryPair, Arbitration,
    ::testing::Values(
        // Observations and absences never change status, and never demote.
        Row{O, Evidence::kObservation, O, false}, Row{A, Evidence::kObservation, A, false},
        Row{G, Evidence::kObservation, G, false}, Row{D, Evidence::kObservation, D, false},
        Row{F, Evidence::kObservation, F, false}, Row{O, Evidence::kAbsence, O, false},
        Row{A, Evidence::kAbsence, A, false}, Row{G, Evidence::kAbsence, G, false},
        Row{D, Evidence::kAbsence, D, false}, Row{F, Evidence::kAbsence, F, false},
        // The planner may select anything not yet held or delivered.
        Row{O, Evidence::kAssign, A, false}, Row{A, Evidence::kAssign, A, false},
        Row{G, Evidence::kAssign, G, true}, Row{D, Evidence::kAssign, D, true},
        Row{F, Evidence::kAssign, A, false}, Row{O, Evidence::kRelease, O, false},
        Row{A, Evidence::kRelease, O, false}, Row{G, Evidence::kRelease, G, true},
        Row{D, Evidence::kRelease, D, true}, Row{F, Evidence::kRelease, F, false},
        // Verified outcomes advance status; a late grasp report cannot undo a delivery.
        Row{O, Evidence::kGraspVerified, G, false}, Row{A, Evidence::kGraspVerified, G, false},
        Row{G, Evidence::kGraspVerified, G, false}, Row{D, Evidence::kGraspVerified, D, false},
        Row{F, Evidence::kGraspVerified, G, false}, Row{O, Evidence::kDeliverVerified, D, false},
        Row{A, Evidence::kDeliverVerified, D, false}, Row{G, Evidence::kDeliverVerified, D, false},
        Row{D, Evidence::kDeliverVerified, D, false}, Row{F, Evidence::kDeliverVerified, D, false},
        Row{O, Evidence::kOtherSkillVerified, O, false},
        Row{A, Evidence::kOtherSkillVerified, A, false},
        Row{G, Evidence::kOtherSkillVerified, G, false},
        Row{D, Evidence::kOtherSkillVerified, D, false},
        Row{F, Evidence::kOtherSkillVerified, F, false},
        // Unverified success advances nothing.
        Row{O, Evidence::kSkillUnverified, O, true}, Row{A, Evidence::kSkillUnverified, A, true},
        Row{G, Evidence::kSkillUnverified, G, true}, Row{D, Evidence::kSkillUnverified, D, true},
        Row{F, Evidence::kSkillUnverified, F, true},
        // A failure marks for reconsideration and keeps completed work.
        Row{O, Evidence::kSkillFailed, F, false}, Row{A, Evidence::kSkillFailed, F, false},
        Row{G, Evidence::kSkillFailed, G, false}, Row{D, Evidence::kSkillFailed, D, false},
        Row{F, Evidence::kSkillFailed, F, false},
        // A verified failed pick: the hand holds nothing, whatever memory thought.
        Row{O, Evidence::kGraspLost, F, false}, Row{A, Evidence::kGraspLost, F, false},
        Row{G, Evidence::kGraspLost, F, false}, Row{D, Evidence::kGraspLost, D, false},
        Row{F, Evidence::kGraspLost, F, false}));

TEST(PerceptionMayRevise, OnlyBeforeGraspOrDelivery) {
  EXPECT_TRUE(perceptionMayRevise(O));
  EXPECT_TRUE(perceptionMayRevise(A));
  EXPECT_TRUE(perceptionMayRevise(F));
  EXPECT_FALSE(perceptionMayRevise(G));
  EXPECT_FALSE(perceptionMayRevise(D));
  // With the station filter on, only a delivered record takes no observation; a held one
  // still does. With it off, the delivered record absorbs what is seen at its bin.
  MemoryConfig filtered;
  filtered.station_radius = 0.15;
  EXPECT_TRUE(associable(O, filtered) && associable(A, filtered) && associable(F, filtered) &&
              associable(G, filtered));
  EXPECT_FALSE(associable(D, filtered));
  EXPECT_TRUE(associable(D, MemoryConfig{}));
}

TEST(ClassifyOutcome, UsesTheConfiguredSkillEffects) {
  const MemoryConfig config;
  SkillOutcome outcome;
  outcome.skill = "grasp";
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kSkillFailed);
  outcome.verified = true;  // the gripper servo saw it empty
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kGraspLost);
  outcome.skill = "deliver";  // a verified failed delivery says nothing about the hand
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kSkillFailed);
  outcome.skill = "grasp";
  outcome.verified = false;
  outcome.success = true;
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kSkillUnverified);
  outcome.verified = true;
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kGraspVerified);
  outcome.skill = "place_inside_bin";
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kDeliverVerified);
  outcome.skill = "navigate";
  EXPECT_EQ(classifyOutcome(outcome, config), Evidence::kOtherSkillVerified);
}

ReportedFields fields() { return {"can", Position(1, 1, 0), O, 0.8, "aerial"}; }

TEST(DiffFields, NothingChangedGivesAnEmptySet) {
  EXPECT_TRUE(diffFields(7, fields(), fields(), MemoryConfig{}).empty());
}

TEST(DiffFields, JitterBelowTheTolerancesGivesAnEmptySet) {
  auto after = fields();
  after.position += Position(0.06, -0.05, 0);  // 0.078 m < 0.10 m
  after.confidence += 0.04;                    // < 0.05
  EXPECT_TRUE(diffFields(7, fields(), after, MemoryConfig{}).empty());
}

TEST(DiffFields, ARevisedPoseNamesExactlyThePose) {
  auto after = fields();
  after.position += Position(0.3, 0, 0);
  const ChangeSet changes = diffFields(7, fields(), after, MemoryConfig{});
  EXPECT_EQ(changes, (ChangeSet{{7, Field::kPose}}));
}

TEST(DiffFields, NamesEveryChangedField) {
  auto after = fields();
  after.status = G;
  after.confidence = 0.5;
  after.source = "onboard";
  EXPECT_EQ(diffFields(7, fields(), after, MemoryConfig{}),
            (ChangeSet{{7, Field::kStatus}, {7, Field::kConfidence}, {7, Field::kSource}}));
}

TEST(MemoryConfig, ReportsEveryProblem) {
  MemoryConfig config;
  EXPECT_TRUE(config.problems().empty());
  config.association_radius = 0.05;  // below pose_tolerance too
  config.decay_horizon = 0.0;
  config.sources["aerial"].weight = 1.5;
  EXPECT_EQ(config.problems().size(), 3u);
}

TEST(SeqGap, CountsTheMessagesBetweenTwoSeqsOfOnePublisher) {
  EXPECT_EQ(seqGap(std::nullopt, 17), 0u);  // the first message from a publisher
  EXPECT_EQ(seqGap(17u, 18), 0u);
  EXPECT_EQ(seqGap(18u, 25), 6u);  // 19..24 lost
  EXPECT_EQ(seqGap(25u, 3), 0u);   // the publisher restarted
  EXPECT_EQ(seqGap(0u, 0), 0u);    // a publisher that leaves seq at 0
  EXPECT_EQ(seqGap(0u, 4294967295u), 4294967294u);
}

TEST(ScreenStamp, BoundsAStampByMaxFutureAndMaxAge) {
  const MemoryConfig config;  // max_stamp_future 1 s, max_stamp_age 60 s
  EXPECT_EQ(screenStamp(101.0, config, 100.0), std::nullopt);
  EXPECT_EQ(screenStamp(101.5, config, 100.0), Rejection::kStampInFuture);
  EXPECT_EQ(screenStamp(40.0, config, 100.0), std::nullopt);
  EXPECT_EQ(screenStamp(39.5, config, 100.0), Rejection::kStampTooOld);
}

TEST(StartsOwnRecord, OnlyRemoteReportsInTheUnfilteredMode) {
  MemoryConfig config;  // aerial is remote, onboard local
  Observation obs;
  obs.source = "aerial";
  EXPECT_FALSE(startsOwnRecord(obs, config));  // the mode is off: Eq. 3 associates
  config.keep_reports_apart = true;
  EXPECT_TRUE(startsOwnRecord(obs, config));
  obs.source = "onboard";
  EXPECT_FALSE(startsOwnRecord(obs, config));  // the robot's own view verifies the nearest
  obs.source = "aerial";
  obs.absent = true;
  EXPECT_FALSE(startsOwnRecord(obs, config));  // an absence removes, it never creates
}

TEST(AfterInitialScan, RefusesSightingsPastTheScanOnly) {
  MemoryConfig config;
  Observation obs;
  obs.stamp = 45.0;
  EXPECT_FALSE(afterInitialScan(obs, 10.0, config));  // initial_scan 0: the mode is off
  config.initial_scan = 30.0;
  EXPECT_FALSE(afterInitialScan(obs, std::nullopt, config));  // the first sighting begins it
  EXPECT_TRUE(afterInitialScan(obs, 10.0, config));           // 45 > 10 + 30
  obs.stamp = 40.0;
  EXPECT_FALSE(afterInitialScan(obs, 10.0, config));  // the scan's last instant
  obs.stamp = 45.0;
  obs.absent = true;
  EXPECT_FALSE(afterInitialScan(obs, 10.0, config));  // found missing: progress, not revision
}

}  // namespace
}  // namespace adm::memory
