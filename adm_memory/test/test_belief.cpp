// Rule 3 (Eq. 4) and rule 7 (Eq. 5) on numbers worked out by hand.
#include <gtest/gtest.h>

#include "adm/memory/belief.hpp"
#include "adm/memory/rules.hpp"

namespace adm::memory {
namespace {

constexpr double kBeta = 18.0;
constexpr double kTolerance = 0.1;

TEST(DecayFactor, IsExpOfMinusElapsedOverBeta) {
  EXPECT_NEAR(decayFactor(5.0, kBeta), 0.757465, 1e-6);   // exp(-5/18)
  EXPECT_NEAR(decayFactor(18.0, kBeta), 0.367879, 1e-6);  // exp(-1)
  EXPECT_DOUBLE_EQ(decayFactor(0.0, kBeta), 1.0);
  EXPECT_DOUBLE_EQ(decayFactor(-3.0, kBeta), 1.0);  // never amplifies
}

TEST(Belief, TwoObservationsFiveStepsApartAccumulateAtSharedCandidate) {
  // w(aerial) = 0.8, sigma1 = 0.9 at t = 0, sigma2 = 0.7 at t = 5, same place.
  // b = exp(-5/18) * 0.8 * 0.9 + 0.8 * 0.7 = 0.757465 * 0.72 + 0.56 = 1.105375
  Belief belief;
  belief.addEvidence(Position(1, 2, 0), 0.8 * 0.9, 0.0, kBeta, kTolerance);
  belief.addEvidence(Position(1, 2, 0), 0.8 * 0.7, 5.0, kBeta, kTolerance);
  ASSERT_EQ(belief.candidates().size(), 1u);
  EXPECT_NEAR(belief.best()->support, 1.105375, 1e-6);
  EXPECT_DOUBLE_EQ(belief.stamp(), 5.0);
}

TEST(Belief, DistinctPoseStartsNewCandidateAndOldOneDecays) {
  // 0.9 at (0,0) at t = 0, then 0.6 at (1,0) at t = 18: old 0.9 * exp(-1) = 0.331091.
  Belief belief;
  belief.addEvidence(Position(0, 0, 0), 0.9, 0.0, kBeta, kTolerance);
  belief.addEvidence(Position(1, 0, 0), 0.6, 18.0, kBeta, kTolerance);
  ASSERT_EQ(belief.candidates().size(), 2u);
  EXPECT_NEAR(belief.candidates()[0].support, 0.331091, 1e-6);
  EXPECT_DOUBLE_EQ(belief.candidates()[1].support, 0.6);
  EXPECT_EQ(belief.best()->position, Position(1, 0, 0));
}

TEST(Belief, ObservationWithinToleranceMergesToWeightedMean) {
  // (0,0) with 1.0, then (0.06,0) with 0.5 at the same time: mean x = 0.06*0.5/1.5 = 0.02.
  Belief belief;
  belief.addEvidence(Position(0, 0, 0), 1.0, 0.0, kBeta, kTolerance);
  belief.addEvidence(Position(0.06, 0, 0), 0.5, 0.0, kBeta, kTolerance);
  ASSERT_EQ(belief.candidates().size(), 1u);
  EXPECT_NEAR(belief.best()->position.x(), 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(belief.best()->support, 1.5);
}

TEST(Belief, DelayedReportIsDiscountedToTheBeliefStamp) {
  // Belief at t = 10 with 1.0; a report stamped t = 4 adds 0.5 * exp(-6/18) = 0.358266.
  Belief belief;
  belief.addEvidence(Position(0, 0, 0), 1.0, 10.0, kBeta, kTolerance);
  belief.addEvidence(Position(0, 0, 0), 0.5, 4.0, kBeta, kTolerance);
  EXPECT_NEAR(belief.best()->support, 1.358266, 1e-6);
  EXPECT_DOUBLE_EQ(belief.stamp(), 10.0);
}

TEST(Belief, ResetKeepsOnlyTheVerifiedPose) {
  Belief belief;
  belief.addEvidence(Position(0, 0, 0), 0.9, 0.0, kBeta, kTolerance);
  belief.addEvidence(Position(2, 0, 0), 0.9, 1.0, kBeta, kTolerance);
  belief.resetTo(Position(3, 0, 0), 0.95, 2.0);
  ASSERT_EQ(belief.candidates().size(), 1u);
  EXPECT_EQ(belief.best()->position, Position(3, 0, 0));
  EXPECT_DOUBLE_EQ(belief.best()->support, 0.95);
}

TEST(Belief, RemoveNearDeletesOnlyTheNearestCandidateInRadius) {
  Belief belief;
  belief.addEvidence(Position(0, 0, 0), 0.9, 0.0, kBeta, kTolerance);
  belief.addEvidence(Position(1, 0, 0), 0.7, 0.0, kBeta, kTolerance);
  EXPECT_FALSE(belief.removeNear(Position(5, 0, 0), 0.5));
  EXPECT_TRUE(belief.removeNear(Position(0.2, 0, 0), 0.5));
  ASSERT_EQ(belief.candidates().size(), 1u);
  EXPECT_EQ(belief.best()->position, Position(1, 0, 0));
}

TEST(Belief, PruneDropsWeakCandidatesAndBoundsTheCount) {
  Belief belief;
  for (int i = 0; i < 5; ++i) {
    belief.addEvidence(Position(i, 0, 0), 0.1 * (i + 1), 0.0, kBeta, kTolerance);
  }
  belief.addEvidence(Position(9, 0, 0), 0.04, 0.0, kBeta, kTolerance);
  belief.prune(0.05, 3);
  ASSERT_EQ(belief.candidates().size(), 3u);
  EXPECT_DOUBLE_EQ(belief.candidates()[0].support, 0.5);
  EXPECT_DOUBLE_EQ(belief.candidates()[2].support, 0.3);
}

TEST(PlannerEstimate, IsArgmaxAndClampedDecayedMax) {
  // Support 1.2 at t = 0; at t = 18 it is 1.2 * exp(-1) = 0.441455.
  Belief belief;
  belief.addEvidence(Position(4, 4, 0), 1.2, 0.0, kBeta, kTolerance);
  belief.addEvidence(Position(0, 0, 0), 0.3, 0.0, kBeta, kTolerance);
  EXPECT_DOUBLE_EQ(plannerEstimate(belief, 0.0, kBeta).confidence, 1.0);
  const PlannerEstimate later = plannerEstimate(belief, 18.0, kBeta);
  EXPECT_NEAR(later.confidence, 0.441455, 1e-6);
  EXPECT_EQ(later.position, Position(4, 4, 0));
  EXPECT_DOUBLE_EQ(plannerEstimate(Belief{}, 3.0, kBeta).confidence, 0.0);
}

}  // namespace
}  // namespace adm::memory
