// The verified-absence rule (adm/memory/absence.hpp): the cases shared with the Python
// statement, and the order in which it asks.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>

#include "adm/memory/absence.hpp"

namespace adm::memory {
namespace {

const std::map<std::string, Status> kStatuses = {{"observed", Status::kObserved},
                                                 {"assigned", Status::kAssigned},
                                                 {"grasped", Status::kGrasped},
                                                 {"delivered", Status::kDelivered},
                                                 {"failed", Status::kFailed}};

TEST(Absence, SharedVectors) {
  const YAML::Node root =
      YAML::LoadFile(std::string(ADM_TEST_DIR) + "/fixtures/absence/vectors.yaml");
  const AbsenceRule rule{root["match_radius"].as<double>(), 0.9};
  ASSERT_GE(root["cases"].size(), 10U);
  for (const auto& c : root["cases"]) {
    std::vector<Sighting> seen;
    for (const auto& s : c["sightings"]) {
      seen.push_back({s[0].as<std::string>(),
                      Position(s[1].as<double>(), s[2].as<double>(), s[3].as<double>())});
    }
    const Position spot(c["spot"][0].as<double>(), c["spot"][1].as<double>(), 0.06);
    const bool whole = c["seen_whole"].as<bool>();
    EXPECT_EQ(
        verifiedAbsent(kStatuses.at(c["status"].as<std::string>()), c["class"].as<std::string>(),
                       spot, seen, rule, [&](const Position&) { return whole; }),
        c["absent"].as<bool>())
        << c["name"].as<std::string>();
  }
}

TEST(Absence, TheSensorIsAskedLastAndAboutTheSpot) {
  const AbsenceRule rule{0.15, 0.9};
  int asked = 0;
  const auto whole = [&](const Position& p) {
    ++asked;
    EXPECT_EQ(p, Position(2.0, 1.0, 0.06));
    return true;
  };
  const Position spot(2.0, 1.0, 0.06);
  EXPECT_FALSE(verifiedAbsent(Status::kGrasped, "red_can", spot, {}, rule, whole));
  EXPECT_FALSE(verifiedAbsent(Status::kObserved, "red_can", spot,
                              {{"red_can", Position(2.1, 1.0, 0.06)}}, rule, whole));
  EXPECT_EQ(asked, 0);  // the costly depth check never ran
  EXPECT_TRUE(verifiedAbsent(Status::kObserved, "red_can", spot, {}, rule, whole));
  EXPECT_EQ(asked, 1);
}

TEST(Absence, SightedNearIsStrictlyWithinTheRadius) {
  // Half a cell in the benchmark's cell units: the spot's own cell and no other.
  const std::vector<Sighting> seen = {{"can", Position(3, 4, 0)}};
  EXPECT_TRUE(sightedNear(seen, "can", Position(3, 4, 0), 0.5));
  EXPECT_FALSE(sightedNear(seen, "can", Position(4, 4, 0), 0.5));
  EXPECT_FALSE(sightedNear(seen, "cup", Position(3, 4, 0), 0.5));
  EXPECT_FALSE(sightedNear(seen, "can", Position(3.5, 4, 0), 0.5));  // 0.5 is not < 0.5
}

}  // namespace
}  // namespace adm::memory
