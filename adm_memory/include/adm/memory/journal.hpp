#pragma once

#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "adm/memory/static_memory.hpp"
#include "adm/memory/types.hpp"

namespace adm::memory {

/// The planner marks (or releases) a target.
struct Assignment {
  EntityId entity = 0;
  bool assigned = true;
  bool operator==(const Assignment& o) const {
    return entity == o.entity && assigned == o.assigned;
  }
};

/// The memory was cleared.
struct ResetRequest {
  bool operator==(const ResetRequest&) const { return true; }
};

/// Input that the ROS layer refused before the core saw it (bad frame, missing TF, ...).
struct ExternalRejection {
  Rejection reason = Rejection::kTransformUnavailable;
  std::string detail;
  bool operator==(const ExternalRejection& o) const {
    return reason == o.reason && detail == o.detail;
  }
};

using JournalInput = std::variant<Observation, SkillOutcome, Assignment, ResetRequest, StaticMemory,
                                  ExternalRejection>;

/// One line of the append-only audit journal: an input, when it was applied, and its result.
struct JournalEntry {
  std::uint64_t seq = 0;
  Time now = 0.0;
  JournalInput input;
  bool accepted = false;
  std::string reason;   ///< rejection name, empty when accepted
  EntityId entity = 0;  ///< the entity the input touched, 0 if none
};

/// Receives every journal entry the memory produces, in order.
class JournalSink {
 public:
  virtual ~JournalSink() = default;
  virtual void append(const JournalEntry& entry) = 0;
};

/// Keeps the journal in memory (tests, benchmarks of replay).
class VectorJournal : public JournalSink {
 public:
  void append(const JournalEntry& entry) override { entries_.push_back(entry); }
  const std::vector<JournalEntry>& entries() const { return entries_; }

 private:
  std::vector<JournalEntry> entries_;
};

/// One JSON object per line; doubles round-trip exactly.
std::string toJsonLine(const JournalEntry& entry);
/// M^s as JSON, as the journal writes it, and back (throws MemoryError when malformed).
std::string staticMemoryJson(const StaticMemory& statics);
StaticMemory staticMemoryFromJson(const std::string& text);
/// Throws MemoryError on a malformed line.
JournalEntry fromJsonLine(const std::string& line);

/// Result of reading a journal file.
struct JournalFile {
  /// The mission the file belongs to (its header line); empty for a missing or empty file,
  /// "unnamed" for a file written before journals had missions.
  std::string mission;
  /// The seq of the snapshot this file continues (its first entry is base_seq + 1).
  std::uint64_t base_seq = 0;
  /// The hash chain after the last whole entry (empty for a file without a header): each
  /// entry carries FNV-1a-64 of the previous link and its own text, so an edited, deleted
  /// or inserted line breaks the chain. It detects tampering by accident or by hand, not by
  /// someone who recomputes the chain.
  std::string chain;
  std::vector<JournalEntry> entries;
  /// A torn last line (the writer was killed mid-write) is dropped and counted here.
  std::size_t dropped_tail_lines = 0;
  /// Length of the intact prefix of the file, in bytes.
  std::uintmax_t valid_bytes = 0;
};

/// Read a journal file; a missing file is an empty journal. Throws MemoryError on corruption
/// before the last line.
JournalFile readJournalFile(const std::string& path);
/// The same, one entry at a time without holding the file in memory: `apply` receives each
/// entry with its line number. The returned JournalFile has no entries.
JournalFile readJournalFile(const std::string& path,
                            const std::function<void(const JournalEntry&, std::size_t)>& apply);

/// The header line that opens every journal file: which mission its entries belong to, and
/// the seq of the snapshot it continues (0: none).
std::string missionHeaderLine(const std::string& mission, std::uint64_t base_seq = 0);

/// What memory_server does with the journal it finds at start.
enum class JournalStart {
  kFresh,   ///< no journal, or an empty one: a new mission starts
  kResume,  ///< the same mission (a respawn), or an explicit resume: replay it
  kRotate,  ///< another mission's journal: move it aside for audit, start a new one
};
const char* toString(JournalStart start);

/// A new launch starts a new mission; a respawn inside the launch (same mission id) resumes
/// it; `resume` continues whatever mission the file holds, after a crash of the whole launch.
JournalStart decideJournalStart(const std::string& file_mission, const std::string& mission,
                                bool resume);

/// Where the journal of `old_mission` goes when a new mission starts on `path`:
/// <dir>/<stem>.<old_mission>.jsonl, with characters unsafe in a file name replaced by '_'
/// and a numeric suffix when that name is taken.
std::string rotatedJournalPath(const std::string& path, const std::string& old_mission);

/// Appends entries to a file with one write() each, so a killed process loses nothing it
/// applied; sync() makes them survive a power cut too. The journal is never rewritten; a
/// reset is an entry like any other. A failed write (a full disk) is cut off again, so the
/// file never holds half an entry, and the next append tries afresh.
class FileJournal : public JournalSink {
 public:
  /// Opens path for appending after cutting it to `valid_bytes` (from readJournalFile), which
  /// removes a torn tail left by a crash. A new or empty file gets the header of `mission`.
  /// Throws MemoryError if the file cannot be written.
  FileJournal(const std::string& path, std::uintmax_t valid_bytes, const std::string& mission,
              std::uint64_t base_seq = 0, const std::string& chain = "");
  ~FileJournal() override;
  FileJournal(const FileJournal&) = delete;
  FileJournal& operator=(const FileJournal&) = delete;
  /// Throws MemoryError when the entry could not be written whole.
  void append(const JournalEntry& entry) override;
  /// fdatasync: everything appended so far is on the disk. Throws MemoryError.
  void sync();
  const std::string& path() const { return path_; }
  /// Bytes of whole entries (and the header) in the file.
  std::uintmax_t size() const { return size_; }

 private:
  void writeLine(const std::string& line);

  std::string path_;
  int fd_ = -1;
  std::uintmax_t size_ = 0;  ///< bytes of whole entries
  std::string chain_;        ///< the last link of the hash chain
};

/// Writes all of `text` to `fd`, retrying short writes and EINTR. On failure returns the
/// reason (errno text), with part of `text` possibly written; empty on success.
std::string writeAll(int fd, const std::string& text);

/// The next link of a journal's hash chain: FNV-1a-64 of `previous` and `line`, 16 hex digits.
std::string nextChainLink(const std::string& previous, const std::string& line);

}  // namespace adm::memory
