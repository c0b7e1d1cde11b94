#include <gtest/gtest.h>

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
  - {name: arena, polygon: [[0, 0], [5, 0], [5, 5]]}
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

TEST(StaticMemory, TheShippedConfigLoads) {
  const StaticMemory s = loadStaticMemory(std::string(ADM_CONFIG_DIR) + "/static_memory.yaml");
  EXPECT_FALSE(s.classes().empty());
  EXPECT_GE(s.stations().size(), 2u);
}

}  // namespace
}  // namespace adm::memory
