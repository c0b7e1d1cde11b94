#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/journal.hpp"

namespace adm::memory {

/// What restoring a mission's journal did (for the log and diagnostics).
struct MissionRestore {
  std::string mission;  ///< the mission memory now belongs to
  JournalStart start = JournalStart::kFresh;
  std::string rotated_to;          ///< where the previous mission's journal went, if rotated
  std::uint64_t snapshot_seq = 0;  ///< 0: no snapshot was loaded
  std::uint64_t replayed = 0;      ///< journal entries replayed after the snapshot
  bool dropped_torn_tail = false;
};

/// The journal of one mission at `path`, kept bounded: every `compact_every` entries the
/// whole memory is written to `<path>.snapshot` (synced, then renamed into place) and the
/// journal starts over after it; the segment before is kept as `<stem>.previous.jsonl`.
/// A restart loads the snapshot and replays only the entries after it, so its time and
/// memory do not grow with the mission's length.
///
/// Files of another mission (a new launch) are moved aside, named after that mission.
class MissionJournal : public JournalSink {
 public:
  /// Restores `memory` (which must be fresh) from the files at `path`, then appends to them.
  /// Throws MemoryError with the file and line on corruption, a gap in seq, or a snapshot
  /// that does not match its journal.
  MissionJournal(const std::string& path, const std::string& mission, bool resume,
                 std::uint64_t compact_every, DynamicMemory& memory);
  void append(const JournalEntry& entry) override;
  /// Snapshot now and start a new segment.
  void compact();

  const MissionRestore& restored() const { return restored_; }
  const std::string& path() const { return path_; }
  std::string snapshotPath() const { return path_ + ".snapshot"; }
  std::uint64_t compactions() const { return compactions_; }

 private:
  void restore(const std::string& mission, bool resume);

  std::string path_;
  std::uint64_t compact_every_;
  DynamicMemory& memory_;
  std::unique_ptr<FileJournal> file_;
  MissionRestore restored_;
  std::uint64_t since_snapshot_ = 0;
  std::uint64_t compactions_ = 0;
};

}  // namespace adm::memory
