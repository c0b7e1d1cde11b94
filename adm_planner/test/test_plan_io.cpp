#include <gtest/gtest.h>

#include <functional>

#include "adm/planner/plan_io.hpp"
#include "fixtures.hpp"

namespace adm::planner {
namespace {

const JsonSchema& schema() {
  static const JsonSchema s = JsonSchema::load(std::string(ADM_CONFIG_DIR) + "/plan.schema.json");
  return s;
}

TEST(PlanSchema, IsStrictCompatible) {
  // Structured outputs in strict mode: every object closes its keys and requires them all.
  std::function<void(const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& node, const std::string& path) {
        if (!node.is_object()) return;
        if (node.contains("properties")) {
          EXPECT_EQ(node.value("additionalProperties", true), false) << path;
          EXPECT_EQ(node["required"].size(), node["properties"].size()) << path;
          for (const auto& [key, child] : node["properties"].items()) walk(child, path + "." + key);
        }
        if (node.contains("items")) walk(node["items"], path + "[]");
        if (node.contains("anyOf")) {
          for (const auto& option : node["anyOf"]) walk(option, path + "|");
        }
      };
  walk(schema().document(), "$");
}

TEST(ParsePlan, ReadsAValidPlan) {
  const ParsedPlan parsed = parsePlan(
      R"({"rationale": "nearest", "steps": [
           {"skill": "navigate", "entity_id": 3, "station_id": null, "pose": null},
           {"skill": "navigate", "entity_id": null, "station_id": null,
            "pose": {"x": 1.5, "y": -2, "yaw": 0.5}},
           {"skill": "deliver", "entity_id": null, "station_id": "bin_red", "pose": null}]})",
      schema());
  ASSERT_TRUE(parsed.ok()) << parsed.errors.front();
  ASSERT_EQ(parsed.plan.size(), 3u);
  EXPECT_EQ(parsed.plan[0], (Step{"navigate", 3, "", std::nullopt}));
  EXPECT_EQ(parsed.plan[1].pose, (Pose2D{1.5, -2.0, 0.5}));
  EXPECT_EQ(parsed.plan[2].station, "bin_red");
  EXPECT_EQ(parsed.rationale, "nearest");
  // planToJson writes what parsePlan reads.
  EXPECT_EQ(parsePlan(planToJson(parsed.plan, "r").dump(), schema()).plan, parsed.plan);
}

void expectError(const std::string& text, const std::string& fragment) {
  const ParsedPlan parsed = parsePlan(text, schema());
  ASSERT_FALSE(parsed.ok()) << text;
  bool found = false;
  for (const auto& e : parsed.errors) found = found || e.find(fragment) != std::string::npos;
  EXPECT_TRUE(found) << text << " -> " << parsed.errors.front();
}

TEST(ParsePlan, NamesEveryKindOfMalformedOutput) {
  expectError(R"({"steps": [)", "malformed JSON");
  expectError(R"(I cannot help with that.)", "malformed JSON");
  expectError(R"({"steps": []})", "missing required key 'rationale'");
  expectError(R"({"rationale": "", "steps": []})", "fewer than 1 items");
  expectError(
      R"({"rationale": "", "steps": [{"skill": "grasp", "entity_id": 1, "station_id": null}]})",
      "missing required key 'pose'");
  expectError(
      R"({"rationale": "", "extra": 1, "steps": [{"skill": "grasp", "entity_id": 1, "station_id": null, "pose": null}]})",
      "unexpected key 'extra'");
  expectError(
      R"({"rationale": "", "steps": [{"skill": "grasp", "entity_id": "one", "station_id": null, "pose": null}]})",
      "$.steps[0].entity_id: expected");
  expectError(
      R"({"rationale": "", "steps": [{"skill": "grasp", "entity_id": 1, "station_id": null, "pose": {"x": 1}}]})",
      "matches none");
  expectError(
      R"({"rationale": "", "steps": [{"skill": "grasp", "entity_id": -4, "station_id": null, "pose": null}]})",
      "not a memory id");
}

}  // namespace
}  // namespace adm::planner
