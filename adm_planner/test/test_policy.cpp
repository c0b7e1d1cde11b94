#include <gtest/gtest.h>

#include "adm/planner/policy.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {
using testing::record;
using testing::step;

TEST(Policy, FetchesTheBestScoredAcceptedEntity) {
  const std::vector<MemoryRecord> records{record(1, "red_can", 4, 4, 0.9),
                                          record(2, "blue_can", 1, 0, 0.8)};
  const auto retrieved = retrieve(records, Eigen::Vector3d::Zero(), 0.0, RetrievalConfig{});
  const PolicyResult r = nearestConfidenceWeighted(retrieved, testing::statics(), {});
  const Plan expected{step("navigate", 2), step("approach", 2), step("grasp", 2),
                      step("navigate", 0, "bin_blue"), step("deliver", 0, "bin_blue")};
  EXPECT_EQ(r.plan, expected);
}

TEST(Policy, DeliversWhatIsHeldToTheNearestAcceptingStation) {
  ExecutionState state;
  state.held = 5;
  state.held_class = "red_can";
  const PolicyResult r = nearestConfidenceWeighted({}, testing::statics(), state);
  EXPECT_EQ(r.plan, (Plan{step("navigate", 0, "bin_red"), step("deliver", 0, "bin_red")}));
}

TEST(Policy, SaysWhyThereIsNoPlan) {
  const PolicyResult none = nearestConfidenceWeighted({}, testing::statics(), {});
  EXPECT_TRUE(none.plan.empty());
  EXPECT_NE(none.rationale.find("no retrieved entity"), std::string::npos);
  ExecutionState state;
  state.held = 5;
  state.held_class = "cup";
  EXPECT_TRUE(nearestConfidenceWeighted({}, testing::statics(), state).plan.empty());
}

}  // namespace
}  // namespace adm::planner
