#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "adm/planner/types.hpp"

namespace adm::planner {

using Records = std::map<EntityId, MemoryRecord>;

/// The entity in the gripper: the grasped record (memory holds one at most; of several, the
/// lowest id), or 0. The one lookup for the planner node's decisions, its dispatch, and the
/// executor's snapshot.
EntityId heldEntityOf(const Records& records);

/// The planner's copy of memory's records. A snapshot starts it; between snapshots, the
/// records that each change set and each skill result carry keep it current, so a decision
/// needs no snapshot unless the copy may miss a change:
/// - before the first snapshot;
/// - after a gap in the change sets' seq, which memory numbers one by one (a change set lost
///   from a full queue, or a memory_server restarted with its numbering);
/// - after a skill result whose outcome did not reach memory (then what memory holds is not
///   known).
/// A change set that comes while a snapshot is on its way may be older than the snapshot or
/// newer: only the newer ones are taken again over it.
class MemoryMirror {
 public:
  const Records& records() const { return records_; }
  /// Whether the next decision must read a snapshot first.
  bool stale() const { return stale_; }

  /// A snapshot has been asked for: keep the change sets that come until it arrives.
  void beginSnapshot();
  /// The snapshot, which includes the change sets up to `change_seq`.
  void takeSnapshot(Records records, std::uint64_t change_seq);
  /// The snapshot did not come: the copy stays as it was (and as stale as it was).
  void abandonSnapshot();
  /// Change set `seq` and the records of the entities it changed, after it.
  void takeChangeSet(std::uint64_t seq, const Records& changed);
  /// A skill's result: the records its outcome changed, if the outcome reached memory.
  void takeResult(bool memory_updated, const Records& changed);

 private:
  void merge(const Records& changed);

  Records records_;
  bool stale_ = true;
  std::uint64_t last_seq_ = 0;  ///< of the last change set taken (0: none yet)
  /// While a snapshot is on its way: the change sets that came meanwhile.
  std::optional<std::vector<std::pair<std::uint64_t, Records>>> meanwhile_;
};

}  // namespace adm::planner
