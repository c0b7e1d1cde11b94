// The receding-horizon state machine of Algorithm 1, driven by events without ROS.
#include <gtest/gtest.h>

#include "adm/planner/controller.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::step;
using Action = Decision::Action;

MemoryView view(std::map<EntityId, Status> statuses, double confidence = 0.9) {
  MemoryView v;
  for (const auto& [id, s] : statuses) v.confidence[id] = confidence;
  v.status = std::move(statuses);
  return v;
}

class ControllerTest : public ::testing::Test {
 protected:
  ControllerTest() : profiles_(testing::profiles()), loop_(profiles_.at("default")) {}
  void givePlan() {
    ASSERT_EQ(loop_.decide().action, Action::kReplan);
    loop_.setPlan({step("navigate", 1), step("approach", 1), step("grasp", 1),
                   step("navigate", 0, "bin_red"), step("deliver", 0, "bin_red")});
  }
  std::map<std::string, SkillProfile> profiles_;
  RecedingHorizon loop_;
};

TEST_F(ControllerTest, StartsByPlanningThenDispatchesOneSkillAtATime) {
  const Decision first = loop_.decide();
  EXPECT_EQ(first.action, Action::kReplan);
  EXPECT_EQ(first.reason, ReplanReason::kNoPlan);
  givePlan();
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);
  EXPECT_EQ(loop_.next().skill, "navigate");
  EXPECT_EQ(loop_.decide().action, Action::kWait);  // in flight
  loop_.onOutcome(true, "");
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);
  EXPECT_EQ(loop_.next().skill, "approach");
}

TEST_F(ControllerTest, AFailedSkillReplans) {
  givePlan();
  loop_.decide();
  loop_.onOutcome(false, "navigation aborted");
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kExecutionFailed);
  EXPECT_EQ(d.why, "navigation aborted");
  EXPECT_EQ(loop_.replansByReason().at("execution_failed"), 1);
}

TEST_F(ControllerTest, AChangeUnderTheSkillInFlightPreemptsAndReplans) {
  givePlan();
  loop_.decide();
  loop_.onChanges({{1, Field::kPose}}, view({{1, Status::kAssigned}}));
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
  loop_.onOutcome(false, "preempted");
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kMemoryChange);
}

TEST_F(ControllerTest, ThePickInFlightMovingItsOwnEntityDoesNotPreemptIt) {
  givePlan();
  for (int i = 0; i < 3; ++i) {  // navigate, approach, then grasp is in flight
    ASSERT_EQ(loop_.decide().action, Action::kDispatch);
    if (i < 2) loop_.onOutcome(true, "");
  }
  ASSERT_EQ(loop_.next().skill, "grasp");
  // The can leaves the floor: its pose moves and the camera no longer sees it there.
  loop_.onChanges({{1, Field::kPose}, {1, Field::kConfidence}},
                  view({{1, Status::kAssigned}}, 0.05));
  EXPECT_EQ(loop_.decide().action, Action::kWait);
  // Another entity's change under the plan, or the grasped one's class, still does.
  loop_.onChanges({{1, Field::kClass}}, view({{1, Status::kAssigned}}));
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
}

TEST(IsOwnPickEffect, OnlyPoseAndConfidenceOfThePickedEntityDuringAPick) {
  const auto profiles = testing::profiles();
  const SkillProfile& skills = profiles.at("default");
  const Step grasp = testing::step("grasp", 4);
  EXPECT_TRUE(isOwnPickEffect(grasp, skills, {4, Field::kPose}));
  EXPECT_TRUE(isOwnPickEffect(grasp, skills, {4, Field::kConfidence}));
  EXPECT_FALSE(isOwnPickEffect(grasp, skills, {4, Field::kStatus}));
  EXPECT_FALSE(isOwnPickEffect(grasp, skills, {4, Field::kClass}));
  EXPECT_FALSE(isOwnPickEffect(grasp, skills, {5, Field::kPose}));
  EXPECT_FALSE(isOwnPickEffect(testing::step("approach", 4), skills, {4, Field::kPose}));
}

TEST_F(ControllerTest, UnrelatedAndExpectedChangesDoNotReplan) {
  givePlan();
  loop_.expectStatus(1, Status::kAssigned);
  loop_.onChanges({{2, Field::kPose}, {1, Field::kStatus}}, view({{1, Status::kAssigned}}));
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);
  // The same status change to an unexpected value does.
  loop_.onChanges({{1, Field::kStatus}}, view({{1, Status::kDelivered}}));
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
}

TEST_F(ControllerTest, ADispatchedStepExpectsTheStatusesItMayBring) {
  loop_.expectOutcomesOf(step("navigate", 1), 0);
  EXPECT_EQ(loop_.expectations().at(1), (std::set<Status>{Status::kFailed}));
  loop_.expectOutcomesOf(step("grasp", 1), 0);
  EXPECT_EQ(loop_.expectations().at(1), (std::set<Status>{Status::kFailed, Status::kGrasped}));
  loop_.expectOutcomesOf(step("deliver", 0, "bin_red"), 1);
  EXPECT_EQ(loop_.expectations().at(1),
            (std::set<Status>{Status::kFailed, Status::kGrasped, Status::kDelivered}));
  EXPECT_EQ(loop_.expectations().size(), 1u);                // a station is no entity
  loop_.expectOutcomesOf(step("deliver", 0, "bin_red"), 0);  // nothing held: nothing to deliver
  EXPECT_EQ(loop_.expectations().size(), 1u);
}

TEST_F(ControllerTest, OnlyChangesThePlanReadsOrExpectsNeedFreshValues) {
  EXPECT_FALSE(loop_.needsValues({{1, Field::kPose}}, 0));  // no plan yet
  givePlan();
  EXPECT_TRUE(loop_.needsValues({{1, Field::kConfidence}}, 0));
  EXPECT_FALSE(loop_.needsValues({{2, Field::kConfidence}, {2, Field::kStatus}}, 0));
  loop_.expectStatus(2, Status::kAssigned);
  EXPECT_TRUE(loop_.needsValues({{2, Field::kStatus}}, 0));
  EXPECT_FALSE(loop_.needsValues({{2, Field::kSource}}, 0));
}

TEST_F(ControllerTest, AConfidenceChangeMattersOnlyBelowSigmaMin) {
  givePlan();
  loop_.onChanges({{1, Field::kConfidence}}, view({{1, Status::kObserved}}, 0.7));
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);
  loop_.onChanges({{1, Field::kConfidence}}, view({{1, Status::kObserved}}, 0.05));  // absence
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
}

TEST_F(ControllerTest, AnEmptyOrRejectedPlanWaitsForNewEvidence) {
  loop_.decide();
  loop_.planRejected("no retrieved entity");
  EXPECT_EQ(loop_.decide().action, Action::kWait);
  loop_.onChanges({{9, Field::kClass}}, view({}));
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kMemoryChange);
}

Step lookout() { return Step{"navigate", 0, "", Pose2D{1.0, 2.0, 0.5}}; }

TEST_F(ControllerTest, WhileWaitingForEvidenceALookoutIsExploredAndTheWaitResumes) {
  EXPECT_FALSE(loop_.explore(lookout()));  // planning comes first: nothing to wait for yet
  loop_.decide();
  loop_.planRejected("no retrieved entity");
  EXPECT_TRUE(loop_.waitingForEvidence());
  ASSERT_TRUE(loop_.explore(lookout()));
  EXPECT_FALSE(loop_.explore(lookout()));  // one lookout at a time
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kDispatch);
  EXPECT_EQ(loop_.next().pose->x, 1.0);
  EXPECT_TRUE(loop_.exploring());
  EXPECT_EQ(loop_.decide().action, Action::kWait);  // in flight
  // Arrived and nothing new: still waiting, ready for the next lookout; failing is the same.
  loop_.onOutcome(true, "");
  EXPECT_FALSE(loop_.exploring());
  EXPECT_TRUE(loop_.waitingForEvidence());
  EXPECT_EQ(loop_.decide().action, Action::kWait);
  ASSERT_TRUE(loop_.explore(lookout()));
  loop_.decide();
  loop_.onOutcome(false, "navigate failed: no path");
  EXPECT_TRUE(loop_.waitingForEvidence());
  EXPECT_EQ(loop_.decide().action, Action::kWait);
  // A lookout the dispatch recheck refuses goes back to waiting, not to planning.
  ASSERT_TRUE(loop_.explore(lookout()));
  loop_.decide();
  loop_.dispatchAborted("recheck: pose on an obstacle");
  EXPECT_TRUE(loop_.waitingForEvidence());
  EXPECT_EQ(loop_.decide().action, Action::kWait);
}

TEST_F(ControllerTest, EvidenceDuringTheLookoutsDrivePreemptsItAndPlans) {
  loop_.decide();
  loop_.planRejected("no retrieved entity");
  ASSERT_TRUE(loop_.explore(lookout()));
  ASSERT_EQ(loop_.decide().action, Action::kDispatch);
  loop_.onChanges({{9, Field::kClass}}, view({}));  // the camera saw a can on the way
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
  EXPECT_EQ(loop_.decide().action, Action::kWait);  // until the cancel's outcome
  loop_.onOutcome(false, "preempted");
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kMemoryChange);
  // Evidence before the lookout went out: no drive, a plan.
  loop_.planRejected("no retrieved entity");
  ASSERT_TRUE(loop_.explore(lookout()));
  loop_.onChanges({{9, Field::kClass}}, view({}));
  EXPECT_FALSE(loop_.exploring());
  EXPECT_EQ(loop_.decide().action, Action::kReplan);
}

TEST_F(ControllerTest, EvidenceThatArrivesWhilePlanningIsNotLost) {
  ASSERT_EQ(loop_.decide().action, Action::kReplan);
  loop_.onChanges({{3, Field::kClass}}, view({}));  // a new entity while the backend thinks
  loop_.planRejected("no retrieved entity");
  EXPECT_EQ(loop_.decide().action, Action::kReplan);
  // A change under the new plan that arrived during planning invalidates it at once.
  loop_.onChanges({{1, Field::kPose}}, view({}));
  loop_.setPlan({step("navigate", 1), step("approach", 1)});
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kMemoryChange);
}

TEST_F(ControllerTest, CompletingThePlanAsksForTheNextOneAndCompletionStops) {
  givePlan();
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(loop_.decide().action, Action::kDispatch);
    loop_.onOutcome(true, "");
  }
  EXPECT_EQ(loop_.decide().action, Action::kReplan);
  loop_.setComplete(true);
  EXPECT_EQ(loop_.decide().action, Action::kDone);
}

TEST_F(ControllerTest, AnAbortedDispatchPlansAgainInsteadOfWaitingForever) {
  // The reset reproduction: the head of the plan fails its recheck, so no goal is sent.
  givePlan();
  ASSERT_EQ(loop_.decide().action, Action::kDispatch);
  EXPECT_TRUE(loop_.inFlight());
  loop_.dispatchAborted("recheck: unknown_entity 1");
  EXPECT_FALSE(loop_.inFlight());
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kMemoryChange);
  EXPECT_EQ(d.why, "recheck: unknown_entity 1");
}

TEST_F(ControllerTest, AnAbortedDispatchAfterADroppedPlanKeepsTheFirstReason) {
  givePlan();
  ASSERT_EQ(loop_.decide().action, Action::kDispatch);
  loop_.onChanges({{1, Field::kPose}}, view({{1, Status::kObserved}}));  // drops the plan
  loop_.dispatchAborted("plan dropped during the recheck");
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.why, "entity 1 pose changed under the plan");
}

TEST_F(ControllerTest, TheWatchdogReplansAfterIdleTimeOnly) {
  loop_.setWatchdog(10.0);
  ASSERT_EQ(loop_.decide(0.0).action, Action::kReplan);
  // Planning itself takes 30 s: that is not idle time.
  loop_.planRejected("no retrievable entity");
  EXPECT_EQ(loop_.decide(30.0).action, Action::kWait);
  EXPECT_EQ(loop_.decide(40.0).action, Action::kWait);  // idle 10 s: not more than 10
  const Decision d = loop_.decide(40.5);
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kWatchdog);
  EXPECT_EQ(loop_.replansByReason().at("watchdog"), 1);
}

TEST_F(ControllerTest, TheWatchdogLeavesASkillInFlightAlone) {
  loop_.setWatchdog(10.0);
  ASSERT_EQ(loop_.decide(0.0).action, Action::kReplan);
  loop_.setPlan({step("navigate", 1)});
  ASSERT_EQ(loop_.decide(0.0).action, Action::kDispatch);
  EXPECT_EQ(loop_.decide(100.0).action, Action::kWait);  // a long skill
  loop_.setComplete(true);
  loop_.onOutcome(true, "");
  EXPECT_EQ(loop_.decide(200.0).action, Action::kDone);
  EXPECT_EQ(loop_.replansByReason().count("watchdog"), 0u);
}

TEST_F(ControllerTest, ASkillInFlightPastItsTimeoutIsAbandonedOnce) {
  loop_.setInFlightTimeout(150.0);
  ASSERT_EQ(loop_.decide(0.0).action, Action::kReplan);
  loop_.setPlan({step("navigate", 1), step("approach", 1)});
  ASSERT_EQ(loop_.decide(10.0).action, Action::kDispatch);
  EXPECT_EQ(loop_.decide(160.0).action, Action::kWait);  // 150 s in flight: not more than 150
  const Decision d = loop_.decide(160.5);
  EXPECT_EQ(d.action, Action::kAbandon);
  EXPECT_EQ(d.why.rfind("navigate in flight for 150.5", 0), 0u) << d.why;
  EXPECT_EQ(loop_.decide(161.0).action, Action::kWait);  // said once, until the node reports
  loop_.onOutcome(false, "navigate given up");
  const Decision replan = loop_.decide(161.0);
  EXPECT_EQ(replan.action, Action::kReplan);
  EXPECT_EQ(replan.reason, ReplanReason::kExecutionFailed);
}

TEST_F(ControllerTest, APreemptRacingTheSkillsOwnSuccessEndsInOneReplan) {
  // The change arrives as the skill finishes: the node cancels a goal that is already done,
  // and its result is the one outcome. The plan stays dropped; the loop plans once.
  givePlan();
  ASSERT_EQ(loop_.decide().action, Action::kDispatch);
  loop_.onChanges({{1, Field::kConfidence}}, view({{1, Status::kAssigned}}, 0.05));
  ASSERT_EQ(loop_.decide().action, Action::kPreempt);
  loop_.onOutcome(true, "");  // the result of the finished navigate, not a cancel
  const Decision d = loop_.decide();
  EXPECT_EQ(d.action, Action::kReplan);
  EXPECT_EQ(d.reason, ReplanReason::kMemoryChange);
  EXPECT_EQ(loop_.replansByReason().at("memory_change"), 1);
  EXPECT_FALSE(loop_.inFlight());
}

TEST_F(ControllerTest, AnExpectationIsConsumedOnceAndRetiredWhenItsStepEnds) {
  givePlan();
  loop_.expectStatus(1, Status::kAssigned);
  loop_.expectStatus(1, Status::kFailed);
  loop_.onChanges({{1, Field::kStatus}}, view({{1, Status::kAssigned}}));
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);  // expected: no replan
  EXPECT_EQ(loop_.expectations().at(1), std::set<Status>{Status::kFailed});
  // The navigate succeeded; memory shows assigned, so "failed" can no longer be ours.
  loop_.onOutcome(true, "");
  loop_.retireExpectations({{1, Status::kAssigned}});
  EXPECT_TRUE(loop_.expectations().empty());
  ASSERT_EQ(loop_.decide().action, Action::kDispatch);
  loop_.onChanges({{1, Field::kStatus}}, view({{1, Status::kFailed}}));
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
}

TEST_F(ControllerTest, AnExpectationStillInTransitSurvivesItsStep) {
  givePlan();
  loop_.expectStatus(1, Status::kGrasped);
  loop_.expectStatus(1, Status::kFailed);
  // The grasp's outcome is read back before its change set arrives.
  loop_.retireExpectations({{1, Status::kGrasped}});
  EXPECT_EQ(loop_.expectations().at(1), std::set<Status>{Status::kGrasped});
  loop_.onChanges({{1, Field::kStatus}}, view({{1, Status::kGrasped}}));
  EXPECT_TRUE(loop_.expectations().empty());
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);
}

TEST(BoundToHeld, APlaceStepWithoutAnEntityActsOnTheHeldOne) {
  // config/skills.yaml: deliver's effect is place; navigate's none.
  const SkillProfile skills = testing::profiles().at("default");
  EXPECT_EQ(boundToHeld(step("deliver", 0, "bin_red"), skills, 7).entity, 7U);
  EXPECT_EQ(boundToHeld(step("deliver", 0, "bin_red"), skills, 7).station, "bin_red");
  // Nothing held: it stays 0, and the executor refuses or resolves it as before.
  EXPECT_EQ(boundToHeld(step("deliver", 0, "bin_red"), skills, 0).entity, 0U);
  EXPECT_EQ(boundToHeld(step("deliver", 3, "bin_red"), skills, 7).entity, 3U);  // as validated
  EXPECT_EQ(boundToHeld(step("navigate", 0, "bin_red"), skills, 7).entity, 0U);
  EXPECT_EQ(boundToHeld(step("no_such_skill", 0, "bin_red"), skills, 7).entity, 0U);
}

}  // namespace
}  // namespace adm::planner
