#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "adm/planner/plan_io.hpp"
#include "adm/planner/query_schema.hpp"

namespace adm::planner {
namespace {

using nlohmann::json;

const json& planTemplate() {
  static const json t =
      JsonSchema::load(std::string(ADM_CONFIG_DIR) + "/plan.schema.json").document();
  return t;
}

SkillProfile profile() {
  return parseSkillProfiles(R"(p:
  navigate: {args: {target: entity|station|pose}}
  approach: {args: {entity: entity}, hand: empty}
  deliver: {args: {station: station}, hand: holding, effect: place}
  retract_arm: {args: {}})")
      .at("p");
}

QueryVocabulary words(const memory::Region* arena) {
  return {{7, 12}, {"bin_red", "bin_blue"}, 0, arena};
}

const memory::Region kArena{"arena", {{-1.0, -2.0}, {3.0, -2.0}, {3.0, 2.0}, {-1.0, 2.0}}};

std::string step(const std::string& skill, const std::string& entity, const std::string& station,
                 const std::string& pose) {
  return R"({"skill": ")" + skill + R"(", "entity_id": )" + entity + R"(, "station_id": )" +
         station + R"(, "pose": )" + pose + "}";
}

std::vector<std::string> problems(const json& schema, const std::string& steps) {
  return parsePlan(R"({"rationale": "r", "steps": [)" + steps + "]}", JsonSchema(schema)).errors;
}

TEST(BoundingBox, SpansThePolygon) {
  EXPECT_EQ(boundingBox(kArena.polygon), (std::vector<double>{-1.0, -2.0, 3.0, 2.0}));
}

TEST(StepForms, OneFormPerWayTheArgumentsCanBeGiven) {
  const SkillProfile skills = profile();
  // navigate's target takes entity|station|pose: three forms, each naming one field.
  const auto navigate = stepForms(*skills.find("navigate"), words(&kArena));
  ASSERT_EQ(navigate.size(), 3u);
  EXPECT_EQ(navigate[0]["properties"]["skill"]["enum"], json({"navigate"}));
  EXPECT_EQ(navigate[0]["properties"]["entity_id"]["enum"], json({7, 12}));
  EXPECT_EQ(navigate[0]["properties"]["station_id"], json({{"type", "null"}}));
  EXPECT_EQ(navigate[1]["properties"]["station_id"]["enum"], json({"bin_red", "bin_blue"}));
  EXPECT_EQ(navigate[1]["properties"]["entity_id"], json({{"type", "null"}}));
  const json& x = navigate[2]["properties"]["pose"]["properties"]["x"];
  EXPECT_EQ(x["minimum"], -1.0);
  EXPECT_EQ(x["maximum"], 3.0);
  EXPECT_EQ(navigate[2]["properties"]["pose"]["properties"]["y"]["maximum"], 2.0);
  // A skill without arguments has one form, every argument null.
  const auto retract = stepForms(*skills.find("retract_arm"), words(&kArena));
  ASSERT_EQ(retract.size(), 1u);
  EXPECT_EQ(retract[0]["properties"]["pose"], json({{"type", "null"}}));
  // No record exposed: nothing to approach, and navigate keeps its station and pose forms.
  QueryVocabulary empty = words(&kArena);
  empty.entities.clear();
  EXPECT_TRUE(stepForms(*skills.find("approach"), empty).empty());
  EXPECT_EQ(stepForms(*skills.find("navigate"), empty).size(), 2u);
  // A place may also name the held entity (the validator allows it), and no other.
  QueryVocabulary holding = words(&kArena);
  holding.held = 12;
  const auto deliver = stepForms(*skills.find("deliver"), holding);
  ASSERT_EQ(deliver.size(), 1u);
  EXPECT_EQ(deliver[0]["properties"]["entity_id"]["enum"], json({12, nullptr}));
}

TEST(QuerySchema, StopsWhatTheValidatorWouldRefuse) {
  const json schema = querySchema(planTemplate(), profile(), words(&kArena));
  // 3 navigate + 1 approach + 1 deliver + 1 retract_arm forms; the template's frame kept.
  EXPECT_EQ(schema["properties"]["steps"]["items"]["anyOf"].size(), 6u);
  EXPECT_EQ(schema["properties"]["steps"]["maxItems"],
            planTemplate()["properties"]["steps"]["maxItems"]);
  EXPECT_EQ(schema["required"], planTemplate()["required"]);
  EXPECT_TRUE(problems(schema, step("navigate", "7", "null", "null") + "," +
                                   step("approach", "7", "null", "null") + "," +
                                   step("navigate", "null", "\"bin_red\"", "null") + "," +
                                   step("deliver", "null", "\"bin_red\"", "null"))
                  .empty());
  // The three mistakes SmolLM2-135M made under the template: an id memory does not hold, a
  // skill that does not exist, an argument the skill does not take.
  for (const auto& bad :
       {step("approach", "10931742685", "null", "null"), step("complete", "null", "null", "null"),
        step("deliver", "7", "\"bin_red\"", "null"),
        step("navigate", "null", "null", R"({"x": 5.0, "y": 0.0, "yaw": 0.0})")}) {
    const auto errors = problems(schema, bad);
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_NE(errors[0].find("matches none of the allowed forms (nearest: "), std::string::npos)
        << errors[0];
  }
  EXPECT_NE(
      problems(schema, step("navigate", "null", "null", R"({"x": 5.0, "y": 0.0, "yaw": 0.0})"))[0]
          .find("above the maximum 3.0"),
      std::string::npos);
}

TEST(QuerySchema, StaysWithinStrictStructuredOutputs) {
  // Strict mode: every object closes its keys and requires them all; no root anyOf.
  const json schema = querySchema(planTemplate(), profile(), words(&kArena));
  EXPECT_FALSE(schema.contains("anyOf"));
  std::function<void(const json&)> walk = [&](const json& node) {
    if (!node.is_object()) return;
    if (node.contains("properties")) {
      EXPECT_EQ(node.value("additionalProperties", true), false);
      EXPECT_EQ(node["required"].size(), node["properties"].size());
      for (const auto& [key, child] : node["properties"].items()) walk(child);
    }
    if (node.contains("items")) walk(node["items"]);
    if (node.contains("anyOf"))
      for (const auto& option : node["anyOf"]) walk(option);
  };
  walk(schema);
}

}  // namespace
}  // namespace adm::planner
