// Rule 10: every kind of violation, each with its reason.
#include <gtest/gtest.h>

#include <cmath>

#include "adm/planner/validator.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::record;
using testing::step;

class ValidatorTest : public ::testing::Test {
 protected:
  ValidatorTest() : profiles_(testing::profiles()), statics_(testing::statics()) {
    context_.skills = &profiles_.at("default");
    context_.statics = &statics_;
    for (const auto& r :
         {record(1, "red_can", 1, 0), record(2, "blue_can", 2, 0),
          record(3, "red_can", 3, 1, 1.0, Status::kDelivered), record(4, "red_can", 0, 2, 0.05)}) {
      context_.records[r.id] = r;
    }
  }

  std::vector<ViolationCode> codes(const Plan& plan) const {
    std::vector<ViolationCode> out;
    for (const auto& v : validatePlan(plan, context_)) out.push_back(v.code);
    return out;
  }

  std::map<std::string, SkillProfile> profiles_;
  memory::StaticMemory statics_;
  ValidationContext context_;
};

const Plan kFetchRed{step("navigate", 1), step("approach", 1), step("grasp", 1),
                     step("navigate", 0, "bin_red"), step("deliver", 0, "bin_red")};

TEST_F(ValidatorTest, TheCanonicalPlanIsValid) { EXPECT_TRUE(codes(kFetchRed).empty()); }

TEST_F(ValidatorTest, AHeldEntityNeedsOnlyTheDeliverySuffix) {
  context_.state.held = 2;
  context_.records[2].status = Status::kGrasped;
  EXPECT_TRUE(codes({step("navigate", 0, "bin_blue"), step("deliver", 0, "bin_blue")}).empty());
}

TEST_F(ValidatorTest, TheLastCompletedSkillSatisfiesOrder) {
  context_.state.last_skill = "approach";
  context_.state.last_entity = 1;
  EXPECT_TRUE(codes({step("grasp", 1)}).empty());
  context_.state.last_success = false;
  EXPECT_EQ(codes({step("grasp", 1)}), std::vector<ViolationCode>{ViolationCode::kOutOfOrder});
}

TEST_F(ValidatorTest, NamesEachViolation) {
  using V = ViolationCode;
  EXPECT_EQ(codes({}), std::vector<V>{V::kEmptyPlan});
  EXPECT_EQ(codes({step("teleport", 1)}), std::vector<V>{V::kUnknownSkill});
  EXPECT_EQ(codes({step("navigate")}), std::vector<V>{V::kMissingArgument});
  EXPECT_EQ(codes({step("navigate", 1, "bin_red")}), std::vector<V>{V::kMistypedArgument});
  EXPECT_EQ(codes({step("navigate", 1), step("approach", 1, "bin_red")}),
            std::vector<V>{V::kMistypedArgument});
  EXPECT_EQ(codes({step("navigate", 42)}), std::vector<V>{V::kUnknownEntity});
  EXPECT_EQ(codes({step("navigate", 3)}), std::vector<V>{V::kInactiveEntity});  // delivered
  EXPECT_EQ(codes({step("navigate", 4)}), std::vector<V>{V::kInactiveEntity});  // 0.05 < 0.1
  EXPECT_EQ(codes({step("navigate", 0, "bin_green")}), std::vector<V>{V::kUnknownStation});
  EXPECT_EQ(codes({step("navigate", 1), step("approach", 1), step("grasp", 1), step("navigate", 2),
                   step("approach", 2), step("grasp", 2)}),
            (std::vector<V>{V::kGraspWhileHolding, V::kGraspWhileHolding}));
  EXPECT_EQ(codes({step("navigate", 0, "bin_red"), step("deliver", 0, "bin_red")}),
            std::vector<V>{V::kDeliverWhileNotHolding});
  EXPECT_EQ(codes({step("navigate", 1), step("approach", 1), step("grasp", 1),
                   step("navigate", 0, "bin_blue"), step("deliver", 0, "bin_blue")}),
            std::vector<V>{V::kIncompatibleStation});
  EXPECT_EQ(codes({step("grasp", 1)}), std::vector<V>{V::kOutOfOrder});
  EXPECT_EQ(codes({step("navigate", 1), step("grasp", 1)}), std::vector<V>{V::kOutOfOrder});
  context_.records[2].status = Status::kGrasped;
  context_.state.held = 0;  // memory says grasped, but the hand is empty: a stale record
  EXPECT_EQ(codes({step("navigate", 2), step("approach", 2)}), std::vector<V>{V::kWrongStatus});
}

TEST_F(ValidatorTest, DescribesViolationsForTheLlm) {
  const Plan plan{step("navigate", 1), step("grasp", 1)};
  const auto lines = describe(validatePlan(plan, context_), plan);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "step 2 (grasp): out_of_order: grasp must follow approach to the same target");
}

TEST_F(ValidatorTest, TheLivePilotProfileAcceptsThePapersExamplePlan) {
  // The ten actions of the paper's abbreviated exchange ("Live LLM Planning").
  context_.skills = &profiles_.at("live_pilot");
  const Plan paper{step("navigate_to_container", 1),
                   step("align_base", 1),
                   step("extend_arm", 1),
                   step("grasp", 1),
                   step("retract_arm"),
                   step("navigate_to_bin", 0, "bin_red"),
                   step("align_base", 0, "bin_red"),
                   step("extend_arm", 0, "bin_red"),
                   step("place_inside_bin", 0, "bin_red"),
                   step("retract_arm")};
  EXPECT_TRUE(codes(paper).empty()) << describe(validatePlan(paper, context_), paper).front();
  // The order still holds: placing without extending the arm to the bin is refused.
  const Plan unextended{step("navigate_to_container", 1),
                        step("align_base", 1),
                        step("extend_arm", 1),
                        step("grasp", 1),
                        step("navigate_to_bin", 0, "bin_red"),
                        step("place_inside_bin", 0, "bin_red")};
  EXPECT_EQ(codes(unextended), std::vector<ViolationCode>{ViolationCode::kOutOfOrder});
  EXPECT_EQ(codes({step("navigate", 1)}), std::vector<ViolationCode>{ViolationCode::kUnknownSkill});
}

TEST(SkillProfiles, ConfigErrorsNameTheKey) {
  EXPECT_THROW(parseSkillProfiles("p: {s: {args: {a: thing}}}"), memory::MemoryError);
  EXPECT_THROW(parseSkillProfiles("p: {s: {hand: full}}"), memory::MemoryError);
  EXPECT_THROW(parseSkillProfiles("p: {s: {effect: pick}}"), memory::MemoryError);
  EXPECT_THROW(parseSkillProfiles("p: {s: {after: nothing}}"), memory::MemoryError);
  EXPECT_EQ(testing::profiles().at("live_pilot").skills().size(), 7u);
}

TEST_F(ValidatorTest, APoseMustBeFiniteInsideTheArenaAndFreeOnTheMap) {
  memory::StaticMemory arena({"red_can", "blue_can"},
                             {{"bin_red", Eigen::Vector3d(3, 1, 0), 0.0, {"red_can"}}},
                             {{"arena", {{-1, -2}, {4, -2}, {4, 2}, {-1, 2}}}});
  context_.statics = &arena;
  const auto navigateTo = [](double x, double y) {
    Step s = step("navigate");
    s.pose = Pose2D{x, y, 0.0};
    return Plan{s};
  };
  EXPECT_TRUE(codes(navigateTo(1.0, 1.0)).empty());
  EXPECT_EQ(codes(navigateTo(1e308, -1e308)), std::vector{ViolationCode::kImplausiblePose});
  EXPECT_EQ(codes(navigateTo(1e6, 1e6)), std::vector{ViolationCode::kImplausiblePose});
  EXPECT_EQ(codes(navigateTo(std::nan(""), 0.0)), std::vector{ViolationCode::kImplausiblePose});
  // With a map: (2, 0) is a pillar.
  context_.traversable = [](double x, double y) { return std::hypot(x - 2.0, y) > 0.3; };
  EXPECT_EQ(codes(navigateTo(2.0, 0.1)), std::vector{ViolationCode::kImplausiblePose});
  EXPECT_TRUE(codes(navigateTo(1.0, 1.0)).empty());
  EXPECT_NE(describe(validatePlan(navigateTo(1e6, 1e6), context_), navigateTo(1e6, 1e6))[0].find(
                "implausible_pose: the pose lies outside the arena"),
            std::string::npos);
}

}  // namespace
}  // namespace adm::planner
