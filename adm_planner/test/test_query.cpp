#include <gtest/gtest.h>

#include "adm/planner/query.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::record;

std::vector<MemoryRecord> manyRecords(int n) {
  std::vector<MemoryRecord> out;
  for (int i = 1; i <= n; ++i)
    out.push_back(record(i, i % 2 ? "red_can" : "blue_can", i % 13, i % 7));
  return out;
}

TEST(Query, HasFiveBlocksAndCountsItsSize) {
  const auto profiles = testing::profiles();
  ExecutionState state;
  state.robot_position = Eigen::Vector3d(0.123, -0.456, 0);
  state.held = 4;
  state.held_class = "blue_can";
  state.last_skill = "grasp";
  state.last_entity = 4;
  const auto retrieved = retrieve(manyRecords(20), state.robot_position, 0.0, RetrievalConfig{});
  const Query q = buildQuery(Goal{}, state, testing::statics(), profiles.at("default"), retrieved,
                             {record(9, "red_can", 3, 1, 1.0, Status::kDelivered)});
  for (const char* block : {"goal", "robot", "static", "records", "terminal"}) {
    EXPECT_TRUE(q.json.contains(block)) << block;
  }
  EXPECT_EQ(q.exposed(), 8u);
  EXPECT_EQ(q.proxy(), 48u + 18u * 8u);
  EXPECT_EQ(q.text.size(), q.json.dump().size());
  EXPECT_EQ(q.json["robot"]["pose"][0], 0.12);  // centimetres
  EXPECT_EQ(q.json["robot"]["holding"], (nlohmann::json{{"id", 4}, {"class", "blue_can"}}));
  EXPECT_EQ(q.json["terminal"]["delivered"], (nlohmann::json{{"red_can", 1}}));
  EXPECT_EQ(q.json["terminal"]["count"], 1);
  EXPECT_EQ(q.json["static"]["skills"].size(), 5u);
  EXPECT_EQ(q.json["static"]["skills"][0]["name"], "navigate");  // the order of skills.yaml
}

TEST(Query, SaysEachSkillsPreconditionsAsTheValidatorChecksThem) {
  // The default profile: grasp needs an empty gripper and follows approach to the same
  // target; navigate takes any hand and follows nothing, so it says neither.
  const Query q = buildQuery(Goal{}, ExecutionState{}, testing::statics(),
                             testing::profiles().at("default"), {}, {});
  nlohmann::json grasp, navigate;
  for (const auto& skill : q.json["static"]["skills"]) {
    if (skill["name"] == "grasp") grasp = skill;
    if (skill["name"] == "navigate") navigate = skill;
  }
  EXPECT_EQ(grasp["hand"], "empty");
  EXPECT_EQ(grasp["after"], "approach");
  EXPECT_FALSE(navigate.contains("hand"));
  EXPECT_FALSE(navigate.contains("after"));
}

TEST(Query, IsDeterministicAndBoundedByK) {
  const auto profiles = testing::profiles();
  ExecutionState state;
  auto build = [&](int n) {
    const auto retrieved = retrieve(manyRecords(n), state.robot_position, 0.0, RetrievalConfig{});
    return buildQuery(Goal{}, state, testing::statics(), profiles.at("default"), retrieved, {});
  };
  EXPECT_EQ(build(50).text, build(50).text);
  const std::size_t small = build(10).text.size();
  const std::size_t large = build(10000).text.size();
  EXPECT_EQ(build(10000).exposed(), 8u);
  EXPECT_LT(large, small + 100);  // the same eight slots, only the values differ
}

}  // namespace
}  // namespace adm::planner
