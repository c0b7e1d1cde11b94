#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "adm/memory/config.hpp"
#include "adm/memory/static_memory.hpp"

namespace adm::memory {
namespace {

TEST(StaticMemory, ParsesClassesStationsRegionsAndRules) {
  const StaticMemory s = parseStaticMemory(R"(
classes: [can_red, can_blue]
stations:
  - {id: bin_red, position: [4.0, 1.0], yaw: 1.57, accepts: [can_red]}
  - {id: bin_blue, position: [4.0, -1.0, 0.1], accepts: [can_blue]}
regions:
  - {name: arena, polygon: [[0, -2], [5, -2], [5, 5]]}
rules: ["Carry one object at a time."]
)");
  EXPECT_TRUE(s.knowsClass("can_red"));
  EXPECT_FALSE(s.knowsClass("cup"));
  ASSERT_NE(s.station("bin_blue"), nullptr);
  EXPECT_EQ(s.station("bin_blue")->position, Position(4, -1, 0.1));
  EXPECT_DOUBLE_EQ(s.station("bin_red")->yaw, 1.57);
  EXPECT_EQ(s.station("nope"), nullptr);
  EXPECT_EQ(s.regions().at(0).polygon.size(), 3u);
  EXPECT_EQ(s.rules().size(), 1u);
}

void expectError(const std::string& yaml, const std::string& fragment) {
  try {
    parseStaticMemory(yaml);
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const MemoryError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(StaticMemory, NamesTheOffendingKey) {
  expectError("stations: []", "classes");
  expectError("classes: [a, a]", "duplicate");
  expectError("classes: [a]\nstations: [{id: s, position: [1], accepts: [a]}]",
              "stations[0].position");
  expectError("classes: [a]\nstations: [{id: s, position: [1, x], accepts: [a]}]",
              "must be a number");
  expectError("classes: [a]\nstations: [{id: s, position: [1, 2], accepts: [b]}]",
              "unknown class 'b'");
  expectError("classes: [a]\nregions: [{name: r, polygon: [[0, 0]]}]", "regions[0].polygon");
  expectError("classes: [a\n", "YAML");
  EXPECT_THROW(loadStaticMemory("/nonexistent/static.yaml"), MemoryError);
}

TEST(InsideFootprint, ABinsFootprintTellsACanInItsCornerFromOneAgainstItsWall) {
  // The twin's bin: 0.31 m square at (2.65, 1.3). A can seen in its corner, 0.14 and 0.125
  // off the centre (0.19 m away), is in it; one standing against its wall outside, its
  // centre 0.155 + 0.033 = 0.188 m off along x, is not, though it is nearer the centre.
  Station bin{"bin_red", Position(2.65, 1.3, 0), 0.0, {"red_can"}, Eigen::Vector2d(0.31, 0.31)};
  EXPECT_TRUE(insideFootprint(bin, Position(2.79, 1.175, 0), 0.15));
  EXPECT_FALSE(insideFootprint(bin, Position(2.65 + 0.188, 1.3, 0), 0.15));
  // Turned a quarter, a 0.4 x 0.2 footprint reaches 0.2 along the map's y and 0.1 along x.
  bin.size = Eigen::Vector2d(0.4, 0.2);
  bin.yaw = M_PI / 2;
  EXPECT_TRUE(insideFootprint(bin, Position(2.65, 1.3 + 0.19, 0), 0.0));
  EXPECT_FALSE(insideFootprint(bin, Position(2.65 + 0.11, 1.3, 0), 0.0));
  // Without a size, a station is a point and the radius decides.
  bin.size = Eigen::Vector2d::Zero();
  EXPECT_TRUE(insideFootprint(bin, Position(2.65 + 0.15, 1.3, 0), 0.15));
  EXPECT_FALSE(insideFootprint(bin, Position(2.65 + 0.16, 1.3, 0), 0.15));
}

TEST(StaticMemory, ParsesAStationsSizeAndRefusesABadOne) {
  const StaticMemory s = parseStaticMemory(
      "classes: [a]\nstations: [{id: s, position: [1, 2], size: [0.31, 0.29], accepts: [a]}]");
  EXPECT_EQ(s.station("s")->size, Eigen::Vector2d(0.31, 0.29));
  expectError("classes: [a]\nstations: [{id: s, position: [1, 2], size: [0.3], accepts: [a]}]",
              "stations[0].size");
  expectError("classes: [a]\nstations: [{id: s, position: [1, 2], size: [0.3, 0], accepts: [a]}]",
              "must be positive");
}

TEST(StaticMemory, TheShippedConfigLoads) {
  const StaticMemory s = loadStaticMemory(std::string(ADM_CONFIG_DIR) + "/static_memory.yaml");
  EXPECT_FALSE(s.classes().empty());
  EXPECT_GE(s.stations().size(), 2u);
}

TEST(StaticMemory, NonFiniteNumbersAndStationsOutsideTheArenaAreRefused) {
  expectError("classes: [a]\nstations:\n  - {id: s, position: [1, 1], yaw: .nan, accepts: [a]}\n",
              "stations[0].yaw: must be a finite number");
  expectError("classes: [a]\nstations:\n  - {id: s, position: [.nan, 1e308], accepts: [a]}\n",
              "must be a finite number");
  expectError(
      "classes: [a]\nstations:\n  - {id: s, position: [1e6, 0], accepts: [a]}\n"
      "regions:\n  - {name: arena, polygon: [[0, 0], [4, 0], [4, 4], [0, 4]]}\n",
      "stations[0].position: lies outside the arena region");
}

TEST(StaticMemory, TheArenaPolygonBoundsPosesAndItsEdgeCountsAsInside) {
  const StaticMemory s({"a"}, {}, {{"arena", {{0, 0}, {4, 0}, {4, 2}, {0, 2}}}});
  EXPECT_TRUE(s.insideArena(Position(1, 1, 0)));
  EXPECT_TRUE(s.insideArena(Position(4, 1, 0)));  // on the edge
  EXPECT_TRUE(s.insideArena(Position(0, 0, 0)));  // a corner
  EXPECT_FALSE(s.insideArena(Position(4.01, 1, 0)));
  EXPECT_FALSE(s.insideArena(Position(1e19, 1e19, 0)));
  EXPECT_TRUE(StaticMemory({"a"}, {}).insideArena(Position(1e19, 0, 0)));  // no arena
}

TEST(StaticMemory, OnlyRegularFilesOfBoundedSizeAreRead) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("adm_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto refused = [](const std::string& path, const std::string& fragment) {
    try {
      loadStaticMemory(path);
      ADD_FAILURE() << "read " << path;
    } catch (const MemoryError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  refused(fifo, "is not a regular file");  // returns at once instead of blocking
  refused("/dev/zero", "is not a regular file");
  refused(dir.string(), "is not a regular file");
  refused((dir / "missing.yaml").string(), "cannot read");
  const std::string big = (dir / "big.yaml").string();
  std::ofstream(big) << std::string(kMaxStaticMemoryBytes + 1, '#');
  refused(big, "more than the limit of 1048576");
  EXPECT_FALSE(checkInputFile((dir / "missing").string(), 10, "x"));
  std::filesystem::remove_all(dir);
}

TEST(StatusSkills, ComeFromTheSkillsEffects) {
  const auto statuses = statusSkillsOf(
      "default:\n"
      "  grasp: {runs: grasp, effect: pick}\n"
      "  navigate: {runs: navigate}\n"
      "  drop_in_bin: {runs: deliver, effect: place}\n"
      "pilot:\n"
      "  grasp: {runs: grasp, effect: pick}\n"
      "  place_inside_bin: {runs: deliver, effect: place}\n");
  const std::map<std::string, Status> expected{{"grasp", Status::kGrasped},
                                               {"drop_in_bin", Status::kDelivered},
                                               {"place_inside_bin", Status::kDelivered}};
  EXPECT_EQ(statuses, expected);
  EXPECT_THROW(statusSkillsOf("a: {grasp: {effect: pick}}\nb: {grasp: {effect: place}}\n"),
               MemoryError);
  EXPECT_THROW(statusSkillsOf("a: {grasp: {effect: squeeze}}\n"), MemoryError);
  EXPECT_THROW(statusSkillsOf("- not profiles\n"), MemoryError);
  EXPECT_THROW(loadStatusSkills("/nonexistent/skills.yaml"), MemoryError);
}

TEST(StatusSkills, TheShippedFileGivesTheCoresDefaults) {
  // The benchmark's memory reads no file: its defaults are config/skills.yaml's effects.
  EXPECT_EQ(loadStatusSkills(std::string(ADM_CONFIG_DIR) + "/skills.yaml"),
            MemoryConfig().status_skills);
}

}  // namespace
}  // namespace adm::memory
