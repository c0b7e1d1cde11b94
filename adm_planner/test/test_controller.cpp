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

TEST_F(ControllerTest, UnrelatedAndExpectedChangesDoNotReplan) {
  givePlan();
  loop_.expectStatus(1, Status::kAssigned);
  loop_.onChanges({{2, Field::kPose}, {1, Field::kStatus}}, view({{1, Status::kAssigned}}));
  EXPECT_EQ(loop_.decide().action, Action::kDispatch);
  // The same status change to an unexpected value does.
  loop_.onChanges({{1, Field::kStatus}}, view({{1, Status::kDelivered}}));
  EXPECT_EQ(loop_.decide().action, Action::kPreempt);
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

}  // namespace
}  // namespace adm::planner
