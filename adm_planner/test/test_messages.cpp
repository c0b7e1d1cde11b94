#include <gtest/gtest.h>

#include "adm/planner/ros/messages.hpp"

namespace adm::messages {
namespace {

using memory::Status;

TEST(Messages, EveryStatusMapsBothWaysAndAnUnknownOneIsRefused) {
  for (const Status s : {Status::kObserved, Status::kAssigned, Status::kGrasped, Status::kDelivered,
                         Status::kFailed}) {
    EXPECT_EQ(statusFromMessage(statusToMessage(s)), s);
  }
  EXPECT_EQ(statusToMessage(Status::kDelivered), adm::EntityRecord::DELIVERED);  // 3
  EXPECT_FALSE(statusFromMessage(5).has_value());                                // one past FAILED
  adm::EntityRecord msg;
  msg.status = 42;
  EXPECT_FALSE(recordFromMessage(msg).has_value());
}

TEST(Messages, ARecordKeepsWhatThePlannerReads) {
  adm::EntityRecord msg;
  msg.id = 7;
  msg.class_name = "red_can";
  msg.pose.position.x = 1.5;
  msg.pose.position.y = -0.25;
  msg.pose.position.z = 0.06;
  msg.status = adm::EntityRecord::DELIVERED;
  msg.support = 1.25F;  // unclamped
  msg.stamp = ros::Time(12, 500000000);
  msg.station_id = "bin_red";
  const auto r = recordFromMessage(msg);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->id, 7u);
  EXPECT_EQ(r->class_name, "red_can");
  EXPECT_EQ(r->position, Eigen::Vector3d(1.5, -0.25, 0.06));
  EXPECT_EQ(r->status, Status::kDelivered);
  EXPECT_DOUBLE_EQ(r->support, 1.25);
  EXPECT_DOUBLE_EQ(r->stamp, 12.5);
  EXPECT_EQ(r->station_id, "bin_red");
}

TEST(Messages, ASnapshotsRecordsAreKeyedByIdWithTheRefusedCounted) {
  std::vector<adm::EntityRecord> msgs(3);
  msgs[0].id = 4;
  msgs[0].status = adm::EntityRecord::OBSERVED;
  msgs[1].id = 9;
  msgs[1].status = adm::EntityRecord::GRASPED;
  msgs[2].id = 11;
  msgs[2].status = 7;  // no such status
  const Records records = recordsFromMessage(msgs);
  EXPECT_EQ(records.by_id.size(), 2u);
  EXPECT_EQ(records.refused, 1u);
  EXPECT_EQ(records.held(), 9u);
  EXPECT_EQ(recordsFromMessage({}).held(), 0u);
}

TEST(Messages, AStepRoundTripsWithAndWithoutAPose) {
  const planner::Step fetch{"grasp", 3, "", std::nullopt};
  const planner::Step go{"navigate", 0, "", planner::Pose2D{1.0, -2.0, 0.5}};
  const planner::Step place{"deliver", 3, "bin_blue", std::nullopt};
  for (const auto& step : {fetch, go, place}) EXPECT_EQ(stepFromMessage(toMessage(step)), step);
  EXPECT_FALSE(toMessage(fetch).has_pose);
  EXPECT_DOUBLE_EQ(toMessage(go).pose.theta, 0.5);
}

}  // namespace
}  // namespace adm::messages

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
