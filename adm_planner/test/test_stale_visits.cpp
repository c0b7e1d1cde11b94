// Stale-target visits of the second kind, on hand-worked records (beta 18, sigma_min 0.1).
#include <gtest/gtest.h>

#include <cmath>

#include "adm/planner/stale_visits.hpp"

namespace adm::planner {
namespace {

TEST(StaleVisits, ANavigationTowardATargetMemoryNoLongerOffersWasCutShortByADisproof) {
  RetrievalConfig config;
  config.sigma_min = 0.1;
  config.decay_horizon = 18.0;
  MemoryRecord can;
  can.id = 7;
  can.support = 0.5;  // at stamp 0
  std::map<EntityId, MemoryRecord> records{{7, can}};
  // At t 18, sigma-bar = 0.5 e^-1 = 0.184 >= 0.1: still offered, so a preempt is no disproof.
  EXPECT_FALSE(disprovedOnTheWay("navigate", 7, records, 18.0, config));
  // At t 36, 0.5 e^-2 = 0.068 < 0.1: no longer offered.
  EXPECT_TRUE(disprovedOnTheWay("navigate", 7, records, 36.0, config));
  records[7].status = Status::kDelivered;  // not retrievable
  EXPECT_TRUE(disprovedOnTheWay("navigate", 7, records, 0.0, config));
  EXPECT_TRUE(disprovedOnTheWay("navigate", 8, records, 0.0, config));  // no record at all
}

TEST(StaleVisits, OnlyADriveTowardAnEntityCounts) {
  RetrievalConfig config;
  const std::map<EntityId, MemoryRecord> none;
  EXPECT_FALSE(disprovedOnTheWay("approach", 7, none, 0.0, config));  // arrived: the other kind
  EXPECT_FALSE(disprovedOnTheWay("navigate", 0, none, 0.0, config));  // toward a pose or a bin
}

}  // namespace
}  // namespace adm::planner
