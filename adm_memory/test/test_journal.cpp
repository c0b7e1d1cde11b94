// The audit journal: every accepted update and every rejection is recorded, and replaying
// the journal (in memory, through JSON and through a file) rebuilds identical memory.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/mission_journal.hpp"

namespace adm::memory {
namespace {

StaticMemory statics() {
  return StaticMemory(
      {"can", "bottle"},
      {{"bin_a", Position(5, 0, 0), 0.0, {"can"}},
       {"bin_b", Position(0, 5, 0), 1.57, {"bottle"}, Eigen::Vector2d(0.30, 0.20)}});
}

/// A deterministic mixed stream: observations from both sources, absences, rejections of
/// every kind, outcomes, assignments, a reset and a static-memory reload.
void driveMixedStream(DynamicMemory& memory) {
  std::uint32_t state = 12345;
  auto next = [&state]() {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / static_cast<double>(1u << 24);
  };
  for (int step = 0; step < 400; ++step) {
    const Time t = step * 0.5;
    Observation obs;
    obs.class_name = next() < 0.8 ? "can" : "bottle";
    obs.position = Position(std::floor(next() * 6), std::floor(next() * 6), 0) +
                   Position(next() * 0.08, next() * 0.08, 0);
    obs.confidence = next();
    obs.source = next() < 0.6 ? "aerial" : "onboard";
    obs.sensor_id = obs.source == "aerial" ? "tello0" : "d435i";
    obs.absent = obs.source == "onboard" && next() < 0.15;
    obs.stamp = t - next() * 3.0;
    if (step % 37 == 0) obs.class_name = "cup";
    if (step % 41 == 0) obs.position.x() = std::nan("");
    memory.observe(obs, t);
    if (step % 9 == 0 && !memory.records().empty()) {
      const EntityId id = memory.records()[step % memory.records().size()].id;
      SkillOutcome outcome;
      outcome.skill = step % 2 ? "grasp" : "deliver";
      outcome.entity = id;
      outcome.station_id = "bin_a";
      outcome.success = next() < 0.8;
      outcome.verified = next() < 0.9;
      outcome.stamp = t;
      memory.applyOutcome(outcome, t);
      memory.assign({id + 1, next() < 0.7}, t);
    }
    if (step == 150) memory.reset(t);
    if (step == 200) memory.setStaticMemory(statics(), t);
    if (step % 53 == 0) memory.recordExternalRejection({Rejection::kUnknownFrame, "frame cam9"}, t);
  }
}

DynamicMemory replayed(const std::vector<JournalEntry>& entries) {
  DynamicMemory memory(MemoryConfig{}, statics());
  for (const auto& entry : entries) memory.replay(entry);
  return memory;
}

TEST(Journal, RecordsEveryAcceptedUpdateAndEveryRejectionWithItsReason) {
  DynamicMemory memory(MemoryConfig{}, statics());
  VectorJournal journal;
  memory.setJournal(&journal);
  driveMixedStream(memory);
  ASSERT_EQ(journal.entries().size(), memory.seq());
  std::size_t rejected = 0;
  for (const auto& entry : journal.entries()) {
    EXPECT_EQ(entry.accepted, entry.reason.empty());
    rejected += entry.accepted ? 0 : 1;
  }
  EXPECT_EQ(rejected, memory.counters().rejected);
  EXPECT_GT(memory.counters().rejected_by_reason.at("unknown_class"), 0u);
  EXPECT_GT(memory.counters().rejected_by_reason.at("non_finite_pose"), 0u);
  EXPECT_GT(memory.counters().rejected_by_reason.at("below_acceptance_threshold"), 0u);
  EXPECT_GT(memory.counters().rejected_by_reason.at("unknown_frame"), 0u);
}

TEST(Journal, ReplayRebuildsIdenticalMemory) {
  DynamicMemory memory(MemoryConfig{}, statics());
  VectorJournal journal;
  memory.setJournal(&journal);
  driveMixedStream(memory);
  ASSERT_GT(memory.records().size(), 5u);
  EXPECT_TRUE(replayed(journal.entries()).sameStateAs(memory));
}

TEST(Journal, JsonRoundTripIsExact) {
  DynamicMemory memory(MemoryConfig{}, statics());
  VectorJournal journal;
  memory.setJournal(&journal);
  driveMixedStream(memory);
  std::vector<JournalEntry> decoded;
  for (const auto& entry : journal.entries()) decoded.push_back(fromJsonLine(toJsonLine(entry)));
  EXPECT_TRUE(replayed(decoded).sameStateAs(memory));
}

TEST(Journal, ReplayDetectsATamperedResult) {
  DynamicMemory memory(MemoryConfig{}, statics());
  VectorJournal journal;
  memory.setJournal(&journal);
  Observation obs;
  obs.class_name = "can";
  obs.confidence = 0.9;
  obs.source = "aerial";
  memory.observe(obs, 0.0);
  auto entries = journal.entries();
  entries[0].accepted = false;
  entries[0].reason = "unknown_class";
  EXPECT_THROW(replayed(entries), MemoryError);
}

class FileJournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("adm_journal_" + std::to_string(::getpid()) + ".jsonl"))
                .string();
    std::filesystem::remove(path_);
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
};

TEST_F(FileJournalTest, FileReplayRebuildsIdenticalMemory) {
  DynamicMemory memory(MemoryConfig{}, statics());
  {
    FileJournal file(path_, 0, "m1");
    memory.setJournal(&file);
    driveMixedStream(memory);
    memory.setJournal(nullptr);
  }
  const JournalFile read = readJournalFile(path_);
  EXPECT_EQ(read.dropped_tail_lines, 0u);
  EXPECT_EQ(read.entries.size(), memory.seq());
  EXPECT_TRUE(replayed(read.entries).sameStateAs(memory));
}

TEST_F(FileJournalTest, ATornLastLineIsDroppedAndTrimmed) {
  DynamicMemory memory(MemoryConfig{}, statics());
  {
    FileJournal file(path_, 0, "m1");
    memory.setJournal(&file);
    driveMixedStream(memory);
    memory.setJournal(nullptr);
  }
  {
    std::ofstream out(path_, std::ios::app);
    out << R"({"seq":99999,"now":1.0,"kind":"obs)";  // killed mid-write
  }
  JournalFile read = readJournalFile(path_);
  EXPECT_EQ(read.dropped_tail_lines, 1u);
  EXPECT_TRUE(replayed(read.entries).sameStateAs(memory));
  // Reopening trims the torn tail, so new entries start on a clean line.
  {
    FileJournal file(path_, read.valid_bytes, "m1", 0, read.chain);
    DynamicMemory restored = replayed(read.entries);
    restored.setJournal(&file);
    restored.reset(500.0);
  }
  read = readJournalFile(path_);
  EXPECT_EQ(read.dropped_tail_lines, 0u);
  EXPECT_EQ(read.entries.size(), memory.seq() + 1);
}

TEST_F(FileJournalTest, CorruptionBeforeTheLastLineIsAnError) {
  {
    std::ofstream out(path_);
    out << "not json\n{}\n";
  }
  EXPECT_THROW(readJournalFile(path_), MemoryError);
}

TEST_F(FileJournalTest, AMissingFileIsAnEmptyJournal) {
  const JournalFile read = readJournalFile(path_);
  EXPECT_TRUE(read.entries.empty());
  EXPECT_EQ(read.valid_bytes, 0u);
}

TEST_F(FileJournalTest, AFileStartsWithItsMissionAndAHeaderOnlyFileHasNoEntries) {
  { FileJournal file(path_, 0, "mission-7"); }
  const JournalFile read = readJournalFile(path_);
  EXPECT_EQ(read.mission, "mission-7");
  EXPECT_TRUE(read.entries.empty());
  EXPECT_EQ(read.valid_bytes, missionHeaderLine("mission-7").size() + 1);
}

TEST_F(FileJournalTest, AJournalWithoutHeaderIsAnUnnamedMission) {
  DynamicMemory memory(MemoryConfig{}, statics());
  VectorJournal entries;
  memory.setJournal(&entries);
  memory.reset(1.0);
  {
    std::ofstream out(path_);
    out << toJsonLine(entries.entries().front()) << '\n';
  }
  const JournalFile read = readJournalFile(path_);
  EXPECT_EQ(read.mission, "unnamed");
  EXPECT_EQ(read.entries.size(), 1u);
}

TEST(JournalStartTest, NewLaunchRotatesRespawnResumesResumeContinues) {
  EXPECT_EQ(decideJournalStart("", "m2", false), JournalStart::kFresh);
  EXPECT_EQ(decideJournalStart("", "m2", true), JournalStart::kFresh);
  EXPECT_EQ(decideJournalStart("m2", "m2", false), JournalStart::kResume);  // respawn
  EXPECT_EQ(decideJournalStart("m1", "m2", false), JournalStart::kRotate);  // a new launch
  EXPECT_EQ(decideJournalStart("m1", "m2", true), JournalStart::kResume);   // resume:=true
  EXPECT_EQ(decideJournalStart("unnamed", "m2", false), JournalStart::kRotate);
}

TEST_F(FileJournalTest, ARotatedJournalGetsTheOldMissionsNameAndNeverOverwrites) {
  const std::filesystem::path dir = std::filesystem::path(path_).parent_path();
  const std::string stem = std::filesystem::path(path_).stem().string();
  const std::string first = rotatedJournalPath(path_, "run/1 x");
  EXPECT_EQ(first, (dir / (stem + ".run_1_x.jsonl")).string());
  { std::ofstream(first) << "taken\n"; }
  EXPECT_EQ(rotatedJournalPath(path_, "run/1 x"), (dir / (stem + ".run_1_x.1.jsonl")).string());
  std::filesystem::remove(first);
}

TEST(MemoryStateTest, AStateDocumentRestoresIdenticalMemory) {
  DynamicMemory memory(MemoryConfig{}, statics());
  driveMixedStream(memory);
  DynamicMemory restored(MemoryConfig{});
  restored.restoreState(memory.stateJson());
  EXPECT_TRUE(restored.sameStateAs(memory));
  // And it goes on identically: the spatial index was rebuilt.
  memory.observe(Observation{"can", Position(2, 2, 0), 0.9, "aerial", "t", false, 300.0}, 300.0);
  restored.observe(Observation{"can", Position(2, 2, 0), 0.9, "aerial", "t", false, 300.0}, 300.0);
  EXPECT_TRUE(restored.sameStateAs(memory));
  EXPECT_THROW(restored.restoreState("{\"records\": 3}"), MemoryError);
}

class MissionJournalTest : public FileJournalTest {
 protected:
  void TearDown() override {
    const auto dir = std::filesystem::path(path_).parent_path();
    const std::string stem = std::filesystem::path(path_).stem().string();
    for (const auto& file : std::filesystem::directory_iterator(dir)) {
      if (file.path().filename().string().rfind(stem, 0) == 0) std::filesystem::remove(file.path());
    }
  }
  /// A mission of the mixed stream, journaled with a snapshot every `every` entries.
  void runMission(DynamicMemory& memory, std::uint64_t every, const std::string& mission = "m1") {
    MissionJournal journal(path_, mission, false, every, memory);
    memory.setJournal(&journal);
    driveMixedStream(memory);
    memory.setJournal(nullptr);
    compactions_ = journal.compactions();
  }
  std::uint64_t compactions_ = 0;
};

TEST_F(MissionJournalTest, ARestartLoadsTheSnapshotAndReplaysOnlyWhatFollows) {
  DynamicMemory memory(MemoryConfig{}, statics());
  runMission(memory, 50);
  ASSERT_GT(memory.seq(), 400u);
  EXPECT_GE(compactions_, 1u);
  DynamicMemory restarted(MemoryConfig{});
  MissionJournal journal(path_, "m1", false, 50, restarted);  // a respawn: same mission
  EXPECT_EQ(journal.restored().start, JournalStart::kResume);
  EXPECT_GT(journal.restored().snapshot_seq, 0u);
  EXPECT_EQ(journal.restored().snapshot_seq + journal.restored().replayed, memory.seq());
  EXPECT_TRUE(restarted.sameStateAs(memory));
  // The journal holds one segment after the snapshot; the one before is kept for audit.
  EXPECT_EQ(readJournalFile(path_).entries.size(), journal.restored().replayed);
}

TEST(CompactionDue, AfterEnoughEntriesAndASegmentFourTimesTheSnapshot) {
  EXPECT_FALSE(compactionDue(9999, 10000, 1 << 30, 100));  // too few entries
  EXPECT_TRUE(compactionDue(10000, 10000, 400, 100));
  EXPECT_FALSE(compactionDue(10000, 10000, 399, 100));  // a snapshot would cost too much
  EXPECT_TRUE(compactionDue(10000, 10000, 1, 0));       // no snapshot yet
  EXPECT_FALSE(compactionDue(1 << 20, 0, 1 << 30, 0));  // compaction off
}

TEST_F(MissionJournalTest, AMissingOrRepeatedLineRefusesToStart) {
  DynamicMemory memory(MemoryConfig{}, statics());
  runMission(memory, 0);  // no snapshots: the whole mission in one file
  std::ifstream in(path_);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  lines.erase(lines.begin() + 100);  // a deleted middle line
  {
    std::ofstream out(path_, std::ios::trunc);
    for (const auto& line : lines) out << line << '\n';
  }
  DynamicMemory restarted(MemoryConfig{}, statics());  // M^s from its file, as at start
  try {
    MissionJournal journal(path_, "m1", false, 0, restarted);
    FAIL() << "a gap in seq was loaded";
  } catch (const MemoryError& e) {
    // The hash chain sees it first; the seq check stands behind it.
    EXPECT_NE(std::string(e.what()).find(":101: journal: chain link"), std::string::npos)
        << e.what();
  }
}

TEST_F(MissionJournalTest, ANewMissionMovesTheOldFilesAsideAndStartsEmpty) {
  DynamicMemory memory(MemoryConfig{}, statics());
  runMission(memory, 50, "first");
  DynamicMemory second(MemoryConfig{});
  MissionJournal journal(path_, "second", false, 50, second);
  EXPECT_EQ(journal.restored().start, JournalStart::kRotate);
  EXPECT_EQ(second.seq(), 0u);
  const std::string aside = journal.restored().rotated_to;
  EXPECT_TRUE(std::filesystem::exists(aside));
  EXPECT_TRUE(std::filesystem::exists(aside.substr(0, aside.size() - 6) + ".snapshot"));
  EXPECT_EQ(readJournalFile(path_).mission, "second");
  // The old mission stays readable: its snapshot plus its last segment rebuild it.
  EXPECT_EQ(readJournalFile(aside).mission, "first");
}

/// The lines of a file, and a writer of them.
std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void writeLines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path, std::ios::trunc);
  for (const auto& line : lines) out << line << '\n';
}

std::string restartError(const std::string& path) {
  DynamicMemory restarted(MemoryConfig{}, statics());
  try {
    MissionJournal journal(path, "m1", false, 0, restarted);
  } catch (const MemoryError& e) {
    return e.what();
  }
  return "";
}

TEST_F(MissionJournalTest, AnEditedOrDuplicatedLineBreaksTheChainAndRefusesToStart) {
  DynamicMemory memory(MemoryConfig{}, statics());
  runMission(memory, 0);
  const std::vector<std::string> lines = linesOf(path_);
  EXPECT_EQ(restartError(path_), "");
  // An edited but valid line: the delivery "moves" to another bin.
  std::vector<std::string> edited = lines;
  const std::size_t at = edited[200].find("\"now\":");
  ASSERT_NE(at, std::string::npos) << edited[200];
  edited[200].insert(at + 6, "1");  // still valid JSON: another time
  writeLines(path_, edited);
  EXPECT_NE(restartError(path_).find(":201: journal: chain link"), std::string::npos)
      << restartError(path_);
  // A duplicated line.
  std::vector<std::string> duplicated = lines;
  duplicated.insert(duplicated.begin() + 50, lines[49]);
  writeLines(path_, duplicated);
  EXPECT_NE(restartError(path_).find(":51: journal: chain link"), std::string::npos)
      << restartError(path_);
  // The untouched file still loads.
  writeLines(path_, lines);
  EXPECT_EQ(restartError(path_), "");
}

TEST_F(MissionJournalTest, ASecondWriterOfTheSameJournalIsRefused) {
  DynamicMemory first_memory(MemoryConfig{}, statics());
  MissionJournal first(path_, "m1", false, 0, first_memory);
  DynamicMemory second_memory(MemoryConfig{}, statics());
  try {
    MissionJournal second(path_, "m2", false, 0, second_memory);
    FAIL() << "two writers of one journal";
  } catch (const MemoryError& e) {
    EXPECT_NE(std::string(e.what()).find("is in use by another memory_server"), std::string::npos);
  }
  EXPECT_EQ(readJournalFile(path_).mission, "m1");  // the first one's files were not moved
}

}  // namespace
}  // namespace adm::memory
