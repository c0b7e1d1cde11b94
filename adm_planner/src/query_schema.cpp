#include "adm/planner/query_schema.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace adm::planner {

using nlohmann::json;

namespace {

const json kNull = {{"type", "null"}};

json poseSchema(const memory::Region* arena) {
  json x = {{"type", "number"}}, y = {{"type", "number"}};
  if (arena && !arena->polygon.empty()) {
    const auto box = boundingBox(arena->polygon);
    x["minimum"] = box[0];
    x["maximum"] = box[2];
    y["minimum"] = box[1];
    y["maximum"] = box[3];
  }
  return {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"x", "y", "yaw"}},
      {"properties",
       {{"x", x}, {"y", y}, {"yaw", {{"type", "number"}, {"minimum", -M_PI}, {"maximum", M_PI}}}}}};
}

json fieldFor(ArgType type, const QueryVocabulary& words) {
  switch (type) {
    case ArgType::kEntity:
      return {{"type", "integer"}, {"enum", words.entities}};
    case ArgType::kStation:
      return {{"type", "string"}, {"enum", words.stations}};
    case ArgType::kPose:
      return poseSchema(words.arena);
  }
  return kNull;
}

const char* fieldName(ArgType type) {
  switch (type) {
    case ArgType::kEntity:
      return "entity_id";
    case ArgType::kStation:
      return "station_id";
    case ArgType::kPose:
      return "pose";
  }
  return "";
}

bool fillable(ArgType type, const QueryVocabulary& words) {
  if (type == ArgType::kEntity) return !words.entities.empty();
  if (type == ArgType::kStation) return !words.stations.empty();
  return true;
}

// Every way to give each argument one type of its own (two arguments never share a field),
// as the validator's checkArguments reads a step.
void assignTypes(const std::vector<ArgSpec>& args, std::size_t next, std::vector<ArgType>& chosen,
                 std::vector<std::vector<ArgType>>& out) {
  if (next == args.size()) {
    out.push_back(chosen);
    return;
  }
  for (const ArgType type : args[next].accepts) {
    if (std::find(chosen.begin(), chosen.end(), type) != chosen.end()) continue;
    chosen.push_back(type);
    assignTypes(args, next + 1, chosen, out);
    chosen.pop_back();
  }
}

}  // namespace

QueryVocabulary vocabularyOf(const Query& query, const memory::StaticMemory& statics,
                             const ExecutionState& state) {
  QueryVocabulary words;
  words.entities = query.exposed_ids;
  for (const auto& station : statics.stations()) words.stations.push_back(station.id);
  words.held = state.held;
  words.arena = statics.arena();
  return words;
}

std::vector<double> boundingBox(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<double> box = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const auto& p : polygon) {
    box[0] = std::min(box[0], p.x());
    box[1] = std::min(box[1], p.y());
    box[2] = std::max(box[2], p.x());
    box[3] = std::max(box[3], p.y());
  }
  return box;
}

std::vector<json> stepForms(const SkillSignature& skill, const QueryVocabulary& words) {
  std::vector<std::vector<ArgType>> assignments;
  std::vector<ArgType> chosen;
  assignTypes(skill.args, 0, chosen, assignments);
  std::vector<json> forms;
  for (const auto& types : assignments) {
    if (!std::all_of(types.begin(), types.end(), [&](ArgType t) { return fillable(t, words); }))
      continue;
    json properties = {{"skill", {{"type", "string"}, {"enum", {skill.name}}}},
                       {"entity_id", kNull},
                       {"station_id", kNull},
                       {"pose", kNull}};
    for (const ArgType type : types) properties[fieldName(type)] = fieldFor(type, words);
    const bool entity_taken =
        std::find(types.begin(), types.end(), ArgType::kEntity) != types.end();
    if (skill.effect == Effect::kPlace && !entity_taken && words.held != 0) {
      properties["entity_id"] = {{"type", {"integer", "null"}}, {"enum", {words.held, nullptr}}};
    }
    forms.push_back({{"type", "object"},
                     {"additionalProperties", false},
                     {"required", {"skill", "entity_id", "station_id", "pose"}},
                     {"properties", properties}});
  }
  return forms;
}

json querySchema(const json& plan_template, const SkillProfile& skills,
                 const QueryVocabulary& words) {
  json forms = json::array();
  for (const auto& skill : skills.skills()) {
    for (auto& form : stepForms(skill, words)) forms.push_back(std::move(form));
  }
  json schema = plan_template;
  if (forms.empty()) return schema;  // nothing can be named: the template, for the validator
  json& items = schema["properties"]["steps"]["items"];
  const std::string description = items.value("description", "");
  items = forms.size() == 1 ? forms[0] : json{{"anyOf", forms}};
  if (!description.empty()) items["description"] = description;
  return schema;
}

}  // namespace adm::planner
