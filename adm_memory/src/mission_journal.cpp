#include "adm/memory/mission_journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace adm::memory {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Writes `text` to `path` durably: a temporary file, fsync, rename, fsync of the folder.
void writeDurably(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw MemoryError("snapshot: cannot create " + tmp + ": " + std::strerror(errno));
  const std::string why = writeAll(fd, text);
  if (!why.empty()) {
    ::close(fd);
    throw MemoryError("snapshot: write to " + tmp + " failed: " + why);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw MemoryError("snapshot: sync of " + tmp + " failed: " + std::strerror(errno));
  }
  std::error_code error;
  fs::rename(tmp, path, error);
  if (error) throw MemoryError("snapshot: cannot rename " + tmp + ": " + error.message());
  const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

struct Snapshot {
  std::string mission;
  std::uint64_t seq = 0;
  std::string state;
};

std::optional<Snapshot> readSnapshot(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const json j = json::parse(text.str());
    return Snapshot{j.at("mission").get<std::string>(), j.at("seq").get<std::uint64_t>(),
                    j.at("state").dump()};
  } catch (const json::exception& e) {
    throw MemoryError("snapshot " + path + ": malformed: " + e.what());
  }
}

void moveAside(const std::string& from, const std::string& to) {
  std::error_code error;
  if (!fs::exists(from, error)) return;
  fs::rename(from, to, error);
  if (error)
    throw MemoryError("journal: cannot move " + from + " to " + to + ": " + error.message());
}

std::string previousSegmentPath(const std::string& path) {
  const fs::path p(path);
  return ((p.parent_path() / p.stem()).string() + ".previous.jsonl");
}

}  // namespace

const char* toString(Durability durability) {
  switch (durability) {
    case Durability::kNone:
      return "none";
    case Durability::kGroup:
      return "group";
    case Durability::kPerEntry:
      return "per_entry";
  }
  return "unknown";
}

std::optional<Durability> durabilityFromString(const std::string& name) {
  for (const Durability d : {Durability::kNone, Durability::kGroup, Durability::kPerEntry}) {
    if (name == toString(d)) return d;
  }
  return std::nullopt;
}

bool compactionDue(std::uint64_t entries, std::uint64_t compact_every, std::uintmax_t segment_bytes,
                   std::uintmax_t snapshot_bytes) {
  return compact_every > 0 && entries >= compact_every &&
         segment_bytes >= kSegmentToSnapshot * snapshot_bytes;
}

MissionJournal::MissionJournal(const std::string& path, const std::string& mission, bool resume,
                               std::uint64_t compact_every, DynamicMemory& memory,
                               Durability durability, double group_interval)
    : path_(path),
      compact_every_(compact_every),
      memory_(memory),
      durability_(durability),
      group_interval_(group_interval) {
  if (memory_.seq() != 0) throw MemoryError("journal: restore needs a fresh memory");
  lock();
  try {
    restore(mission, resume);
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

MissionJournal::~MissionJournal() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void MissionJournal::lock() {
  std::error_code error;
  if (fs::path(path_).has_parent_path())
    fs::create_directories(fs::path(path_).parent_path(), error);
  const std::string lock_path = path_ + ".lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw MemoryError("journal: cannot open " + lock_path + ": " + std::strerror(errno));
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    throw MemoryError("journal: " + path_ + " is in use by another memory_server (" + lock_path +
                      " is locked)");
  }
}

void MissionJournal::restore(const std::string& mission, bool resume) {
  std::error_code error;
  if (fs::path(path_).has_parent_path())
    fs::create_directories(fs::path(path_).parent_path(), error);
  // Which mission the files hold: the journal's header, or the snapshot's when a crash came
  // between writing the snapshot and starting the new segment.
  checkInputFile(path_, kMaxJournalBytes, "journal");
  checkInputFile(snapshotPath(), kMaxJournalBytes, "journal snapshot");
  JournalFile header = readJournalFile(path_, [](const JournalEntry&, std::size_t) {});
  std::optional<Snapshot> snapshot = readSnapshot(snapshotPath());
  std::string file_mission = header.mission;
  if (file_mission.empty() && snapshot) file_mission = snapshot->mission;

  restored_.start = decideJournalStart(file_mission, mission, resume);
  restored_.mission = mission;
  if (restored_.start == JournalStart::kRotate) {
    restored_.rotated_to = rotatedJournalPath(path_, file_mission);
    const std::string base = restored_.rotated_to.substr(0, restored_.rotated_to.size() - 6);
    moveAside(snapshotPath(), base + ".snapshot");
    moveAside(previousSegmentPath(path_), base + ".previous.jsonl");
    moveAside(path_, restored_.rotated_to);
    header = JournalFile{};
    snapshot.reset();
  }
  if (restored_.start == JournalStart::kResume) restored_.mission = file_mission;

  if (snapshot && snapshot->mission != restored_.mission) {
    throw MemoryError("snapshot " + snapshotPath() + " is of mission " + snapshot->mission +
                      ", the journal of " + restored_.mission);
  }
  const std::uint64_t snapshot_seq = snapshot ? snapshot->seq : 0;
  if (header.base_seq > snapshot_seq) {
    throw MemoryError("journal " + path_ + " continues the snapshot at seq " +
                      std::to_string(header.base_seq) + ", but " + snapshotPath() +
                      (snapshot ? " is at seq " + std::to_string(snapshot_seq) : " is missing"));
  }
  if (snapshot) {
    memory_.restoreState(snapshot->state);
    restored_.snapshot_seq = snapshot->seq;
    snapshot_bytes_ = snapshot->state.size();
  }
  // Entries up to the snapshot are already in it (a crash right after writing it); every
  // later one must follow without a gap.
  const JournalFile file = readJournalFile(path_, [this](const JournalEntry& entry, std::size_t) {
    if (entry.seq <= memory_.seq()) return;
    if (entry.seq != memory_.seq() + 1) {
      throw MemoryError("seq " + std::to_string(entry.seq) + " follows seq " +
                        std::to_string(memory_.seq()) + ": an entry is missing or repeated");
    }
    memory_.replay(entry);
    ++restored_.replayed;
  });
  restored_.dropped_torn_tail = file.dropped_tail_lines > 0;
  since_snapshot_ = restored_.replayed;
  file_ = std::make_unique<FileJournal>(path_, file.valid_bytes, restored_.mission, file.base_seq,
                                        file.chain);
}

void MissionJournal::append(const JournalEntry& entry) {
  file_->append(entry);
  unsynced_ = true;
  if (durability_ == Durability::kPerEntry) sync();
  if (durability_ == Durability::kGroup) syncIfDue();
  if (compactionDue(++since_snapshot_, compact_every_, file_->size(), snapshot_bytes_)) compact();
}

void MissionJournal::sync() {
  if (!unsynced_) return;
  file_->sync();
  unsynced_ = false;
  last_sync_ = std::chrono::steady_clock::now();
}

void MissionJournal::syncIfDue() {
  if (unsynced_ && std::chrono::steady_clock::now() - last_sync_ >= group_interval_) sync();
}

void MissionJournal::compact() {
  const json snapshot{{"mission", restored_.mission},
                      {"seq", memory_.seq()},
                      {"state", json::parse(memory_.stateJson())}};
  const std::string text = snapshot.dump();
  writeDurably(snapshotPath(), text);
  snapshot_bytes_ = text.size();
  // The snapshot holds everything so far: the segment before it is kept one round for audit.
  sync();
  file_.reset();
  moveAside(path_, previousSegmentPath(path_));
  file_ = std::make_unique<FileJournal>(path_, 0, restored_.mission, memory_.seq());
  since_snapshot_ = 0;
  ++compactions_;
}

}  // namespace adm::memory
