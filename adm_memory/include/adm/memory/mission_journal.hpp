#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/journal.hpp"

namespace adm::memory {

/// The largest journal segment or snapshot a restart reads (a segment holds at most
/// compact_every entries; a journal from before snapshots may be longer).
constexpr std::uintmax_t kMaxJournalBytes = std::uintmax_t{1} << 30;

/// When appended entries reach the disk (beyond the kernel's page cache, which already
/// survives a crash of the process): what a power cut can lose.
enum class Durability {
  kNone,      ///< never synced by us: a power cut loses what the kernel had not written
  kGroup,     ///< synced at most group_interval after an entry (group commit)
  kPerEntry,  ///< every entry synced before the call that made it returns
};
const char* toString(Durability durability);
std::optional<Durability> durabilityFromString(const std::string& name);

constexpr std::uintmax_t kSegmentToSnapshot = 4;

/// Whether to snapshot now: `entries` since the last snapshot reached `compact_every` (0:
/// never), and the segment is at least kSegmentToSnapshot (4) times the last snapshot.
bool compactionDue(std::uint64_t entries, std::uint64_t compact_every, std::uintmax_t segment_bytes,
                   std::uintmax_t snapshot_bytes);

/// What restoring a mission's journal did (for the log and diagnostics).
struct MissionRestore {
  std::string mission;  ///< the mission memory now belongs to
  JournalStart start = JournalStart::kFresh;
  std::string rotated_to;          ///< where the previous mission's journal went, if rotated
  std::uint64_t snapshot_seq = 0;  ///< 0: no snapshot was loaded
  std::uint64_t replayed = 0;      ///< journal entries replayed after the snapshot
  bool dropped_torn_tail = false;
};

/// The journal of one mission at `path`, kept bounded: after `compact_every` entries, once
/// the segment is also at least kSegmentToSnapshot times the size of the last snapshot, the
/// whole memory is written to `<path>.snapshot` (synced, then renamed into place) and the
/// journal starts over after it; the segment before is kept as `<stem>.previous.jsonl`.
/// (The size rule keeps snapshots of a large memory from costing more than its updates.)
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
                 std::uint64_t compact_every, DynamicMemory& memory,
                 Durability durability = Durability::kGroup, double group_interval = 0.05);
  ~MissionJournal() override;
  MissionJournal(const MissionJournal&) = delete;
  MissionJournal& operator=(const MissionJournal&) = delete;
  /// Throws MemoryError when the entry could not be written (it is then not in the file).
  void append(const JournalEntry& entry) override;
  /// Sync every entry appended so far (an outcome, before it is acknowledged).
  void sync();
  /// For group commit: sync if an entry has waited group_interval (call it periodically).
  void syncIfDue();
  /// Snapshot now and start a new segment.
  void compact();

  const MissionRestore& restored() const { return restored_; }
  const std::string& path() const { return path_; }
  std::string snapshotPath() const { return path_ + ".snapshot"; }
  std::uint64_t compactions() const { return compactions_; }

 private:
  void restore(const std::string& mission, bool resume);
  /// Holds `<path>.lock` for the journal's lifetime: a second memory_server on the same
  /// journal would interleave its entries or move the first one's files aside.
  void lock();

  std::string path_;
  int lock_fd_ = -1;
  std::uint64_t compact_every_;
  DynamicMemory& memory_;
  std::unique_ptr<FileJournal> file_;
  MissionRestore restored_;
  std::uint64_t since_snapshot_ = 0;
  std::uintmax_t snapshot_bytes_ = 0;  ///< size of the last snapshot written or read
  std::uint64_t compactions_ = 0;
  Durability durability_;
  std::chrono::duration<double> group_interval_;
  bool unsynced_ = false;
  std::chrono::steady_clock::time_point last_sync_ = std::chrono::steady_clock::now();
};

}  // namespace adm::memory
