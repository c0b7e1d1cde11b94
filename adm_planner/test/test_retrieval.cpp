// Eq. 5-7 on numbers worked out by hand.
#include <gtest/gtest.h>

#include "adm/planner/retrieval.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::record;

TEST(AttentionScore, IsConfidenceOverOnePlusL1Distance) {
  // |0 - 1| + |0 - 2| = 3: 0.9 / 4 = 0.225
  EXPECT_DOUBLE_EQ(attentionScore(0.9, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 0)), 0.225);
  // |1 - (-1)| + |1 - 0.5| = 2.5: 0.7 / 3.5 = 0.2; height does not count
  EXPECT_DOUBLE_EQ(attentionScore(0.7, Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(-1, 0.5, 3)), 0.2);
}

TEST(DecayedConfidence, IsClampedDecayedSupport) {
  // 1.2 * exp(-18/18) = 0.441455; at its own stamp min(1, 1.2) = 1
  EXPECT_NEAR(decayedConfidence(record(1, "red_can", 0, 0, 1.2), 18.0, 18.0), 0.441455, 1e-6);
  EXPECT_DOUBLE_EQ(decayedConfidence(record(1, "red_can", 0, 0, 1.2), 0.0, 18.0), 1.0);
}

TEST(Retrieve, TopKOfActiveRecordsAboveSigmaMinByScore) {
  const std::vector<MemoryRecord> records{
      record(1, "red_can", 1, 0, 0.9),                      // 0.9 / 2 = 0.45
      record(2, "red_can", 3, 0, 0.9),                      // 0.9 / 4 = 0.225
      record(3, "blue_can", 0, 1, 0.6),                     // 0.6 / 2 = 0.30
      record(4, "red_can", 0, 0, 0.05),                     // below sigma_min 0.1
      record(5, "red_can", 0, 0, 1.0, Status::kDelivered),  // terminal
      record(6, "red_can", 0, 0, 1.0, Status::kGrasped),    // carried
  };
  RetrievalConfig config;
  config.k = 2;
  const auto top = retrieve(records, Eigen::Vector3d::Zero(), 0.0, config);
  ASSERT_EQ(top.size(), 2u);
  EXPECT_EQ(top[0].id, 1u);
  EXPECT_DOUBLE_EQ(top[0].score, 0.45);
  EXPECT_EQ(top[1].id, 3u);
  EXPECT_DOUBLE_EQ(top[1].score, 0.3);
  config.k = 8;
  EXPECT_EQ(retrieve(records, Eigen::Vector3d::Zero(), 0.0, config).size(), 3u);
}

TEST(Retrieve, DecayToPlanningTimeCanDropARecordBelowSigmaMin) {
  // 0.9 * exp(-30/18) = 0.170 >= 0.1 at t = 30; 0.9 * exp(-45/18) = 0.0739 < 0.1 at t = 45
  const std::vector<MemoryRecord> records{record(1, "red_can", 1, 0, 0.9)};
  EXPECT_EQ(retrieve(records, Eigen::Vector3d::Zero(), 30.0, RetrievalConfig{}).size(), 1u);
  EXPECT_TRUE(retrieve(records, Eigen::Vector3d::Zero(), 45.0, RetrievalConfig{}).empty());
}

TEST(Retrieve, AnEmptyBeliefIsNeverRetrievedEvenWithSigmaMinZero) {
  // A record whose candidates were all disproved has support 0 at its last position.
  const std::vector<MemoryRecord> records{record(1, "red_can", 1, 0, 0.0),
                                          record(2, "red_can", 2, 0, 0.3)};
  RetrievalConfig config;
  config.sigma_min = 0.0;
  const auto top = retrieve(records, Eigen::Vector3d::Zero(), 0.0, config);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0].id, 2u);
}

TEST(Retrieve, TiesGoToTheLowerIdAndTheDistanceTermCanBeAblated) {
  const std::vector<MemoryRecord> records{record(7, "red_can", 1, 0, 0.8),
                                          record(3, "red_can", 0, 1, 0.8),
                                          record(5, "red_can", 9, 9, 0.9)};
  RetrievalConfig config;
  config.k = 1;
  EXPECT_EQ(retrieve(records, Eigen::Vector3d::Zero(), 0.0, config)[0].id, 3u);
  config.use_distance = false;
  EXPECT_EQ(retrieve(records, Eigen::Vector3d::Zero(), 0.0, config)[0].id, 5u);
  config.k = 0;
  EXPECT_TRUE(retrieve(records, Eigen::Vector3d::Zero(), 0.0, config).empty());
}

}  // namespace
}  // namespace adm::planner
