#include <gtest/gtest.h>

#include "adm/planner/memory_mirror.hpp"

namespace adm::planner {
namespace {

MemoryRecord record(EntityId id, Status status, double support = 0.8) {
  MemoryRecord r;
  r.id = id;
  r.class_name = "red_can";
  r.status = status;
  r.support = support;
  return r;
}

Records only(const MemoryRecord& r) { return {{r.id, r}}; }

TEST(MemoryMirror, IsStaleUntilItsFirstSnapshot) {
  MemoryMirror mirror;
  EXPECT_TRUE(mirror.stale());
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kObserved)), 4);
  EXPECT_FALSE(mirror.stale());
  EXPECT_EQ(mirror.records().size(), 1u);
}

TEST(MemoryMirror, ChangeSetsInSequenceKeepItCurrent) {
  MemoryMirror mirror;
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kObserved)), 4);
  mirror.takeChangeSet(5, only(record(1, Status::kAssigned)));
  mirror.takeChangeSet(6, only(record(2, Status::kObserved, 0.6)));
  EXPECT_FALSE(mirror.stale());
  EXPECT_EQ(mirror.records().at(1).status, Status::kAssigned);
  EXPECT_DOUBLE_EQ(mirror.records().at(2).support, 0.6);
}

TEST(MemoryMirror, AGapOrARestartedNumberingMakesItStale) {
  MemoryMirror mirror;
  mirror.beginSnapshot();
  mirror.takeSnapshot({}, 4);
  mirror.takeChangeSet(7, only(record(1, Status::kObserved)));  // 5 and 6 lost
  EXPECT_TRUE(mirror.stale());
  EXPECT_EQ(mirror.records().count(1), 1u);  // what came is still taken
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kObserved)), 7);
  EXPECT_FALSE(mirror.stale());
  mirror.takeChangeSet(1, only(record(1, Status::kGrasped)));  // memory_server restarted
  EXPECT_TRUE(mirror.stale());
  // The new server's snapshot: its numbering goes on from 1, not from the old 7.
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kGrasped)), 1);
  mirror.takeChangeSet(2, only(record(1, Status::kDelivered)));
  EXPECT_FALSE(mirror.stale());
}

TEST(MemoryMirror, OnlyChangeSetsNewerThanTheSnapshotAreTakenAgainOverIt) {
  MemoryMirror mirror;
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kObserved)), 4);
  mirror.beginSnapshot();
  // While the snapshot is on its way: change set 5 (which the snapshot includes) says
  // assigned, 6 (newer than the snapshot) says grasped.
  mirror.takeChangeSet(5, only(record(1, Status::kAssigned)));
  mirror.takeChangeSet(6, only(record(1, Status::kGrasped)));
  mirror.takeSnapshot(only(record(1, Status::kAssigned)), 5);
  EXPECT_EQ(mirror.records().at(1).status, Status::kGrasped);
  // A change set the snapshot includes is not taken again over it.
  mirror.beginSnapshot();
  mirror.takeChangeSet(7, only(record(1, Status::kDelivered)));
  mirror.takeSnapshot(only(record(1, Status::kDelivered, 0.9)), 7);
  EXPECT_DOUBLE_EQ(mirror.records().at(1).support, 0.9);
  mirror.takeChangeSet(8, only(record(2, Status::kObserved)));  // the sequence goes on from 7
  EXPECT_FALSE(mirror.stale());
}

TEST(MemoryMirror, AnAbandonedSnapshotLeavesItAsItWas) {
  MemoryMirror mirror;
  mirror.beginSnapshot();
  mirror.abandonSnapshot();
  EXPECT_TRUE(mirror.stale());
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kObserved)), 2);
  mirror.beginSnapshot();
  mirror.takeChangeSet(3, only(record(1, Status::kAssigned)));
  mirror.abandonSnapshot();
  EXPECT_FALSE(mirror.stale());
  EXPECT_EQ(mirror.records().at(1).status, Status::kAssigned);
}

TEST(MemoryMirror, AResultThatDidNotReachMemoryMakesItStale) {
  MemoryMirror mirror;
  mirror.beginSnapshot();
  mirror.takeSnapshot(only(record(1, Status::kAssigned)), 2);
  mirror.takeResult(true, only(record(1, Status::kGrasped)));  // before its change set
  EXPECT_FALSE(mirror.stale());
  EXPECT_EQ(mirror.records().at(1).status, Status::kGrasped);
  mirror.takeResult(true, {});  // a navigation: memory took it, nothing changed
  EXPECT_FALSE(mirror.stale());
  mirror.takeResult(false, {});  // memory_server/apply_outcome did not answer
  EXPECT_TRUE(mirror.stale());
}

TEST(HeldEntity, IsTheGraspedRecordOrNone) {
  MemoryRecord observed, grasped, delivered;
  observed.status = Status::kObserved;
  grasped.status = Status::kGrasped;
  delivered.status = Status::kDelivered;
  EXPECT_EQ(heldEntityOf({{2, observed}, {5, delivered}}), 0U);
  EXPECT_EQ(heldEntityOf({{2, observed}, {4, grasped}, {5, delivered}}), 4U);
  EXPECT_EQ(heldEntityOf({{3, grasped}, {4, grasped}}), 3U);  // never two; the lowest id if so
}

}  // namespace
}  // namespace adm::planner
