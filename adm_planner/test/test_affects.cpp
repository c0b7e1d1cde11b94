// Rule 11: D(P) and Affects(C_t, P), with change sets produced by the real memory.
#include <gtest/gtest.h>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/planner/affects.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::step;

class AffectsTest : public ::testing::Test {
 protected:
  AffectsTest()
      : profiles_(testing::profiles()), memory_(memory::MemoryConfig{}, testing::statics()) {
    target_ = memory_.observe(onboard("red_can", 1.0, 1.0, 0.0), 0.0).entity;
    other_ = memory_.observe(onboard("blue_can", 3.0, 3.0, 0.0), 0.0).entity;
    plan_ = {step("navigate", target_), step("approach", target_), step("grasp", target_),
             step("navigate", 0, "bin_red"), step("deliver", 0, "bin_red")};
  }

  static memory::Observation onboard(const std::string& cls, double x, double y, Time t) {
    memory::Observation obs;
    obs.class_name = cls;
    obs.position = Eigen::Vector3d(x, y, 0);
    obs.confidence = 0.9;
    obs.source = "onboard";
    obs.stamp = t;
    return obs;
  }

  bool affectsPlan(const memory::Observation& obs) {
    const auto changes = memory_.observe(obs, obs.stamp).changes;
    const auto confidence = [this](EntityId id) { return plannerEstimateOf(id); };
    return affects(changes, dependencies(plan_, profiles_.at("default"), 0), confidence, 0.1);
  }

  double plannerEstimateOf(EntityId id) const {
    const memory::EntityRecord* r = memory_.record(id);
    return r == nullptr ? 0.0 : memory::plannerEstimate(r->belief, 1.0, 18.0).confidence;
  }

  std::map<std::string, SkillProfile> profiles_;
  memory::DynamicMemory memory_;
  EntityId target_ = 0;
  EntityId other_ = 0;
  Plan plan_;
};

TEST_F(AffectsTest, ARevisedTargetPoseInvalidatesThePlan) {
  EXPECT_TRUE(affectsPlan(onboard("red_can", 1.3, 1.0, 1.0)));
}

TEST_F(AffectsTest, AnUnrelatedDetectionDoesNot) {
  EXPECT_FALSE(affectsPlan(onboard("blue_can", 3.3, 3.0, 1.0)));   // another entity moved
  EXPECT_FALSE(affectsPlan(onboard("red_can", -2.0, -2.0, 1.0)));  // a new entity
}

TEST_F(AffectsTest, APoseChangeInsideTheToleranceDoesNot) {
  EXPECT_FALSE(affectsPlan(onboard("red_can", 1.05, 0.96, 1.0)));
}

TEST_F(AffectsTest, AVerifiedAbsenceOfTheTargetInvalidatesThePlan) {
  memory::Observation absent = onboard("red_can", 1.0, 1.0, 1.0);
  absent.absent = true;
  EXPECT_TRUE(affectsPlan(absent));  // confidence 0 < sigma_min
}

TEST_F(AffectsTest, DependenciesFollowTheHeldEntityIntoThePlaceStep) {
  const Plan suffix{step("navigate", 0, "bin_red"), step("deliver", 0, "bin_red")};
  const Dependencies deps = dependencies(suffix, profiles_.at("default"), 7);
  EXPECT_TRUE(deps.count({7, Field::kStatus}));
  EXPECT_TRUE(deps.count({7, Field::kClass}));
  EXPECT_FALSE(deps.count({7, Field::kPose}));  // it is in the gripper
  EXPECT_TRUE(dependencies({}, profiles_.at("default"), 7).empty());
}

}  // namespace
}  // namespace adm::planner
