#include "adm/planner/plan_io.hpp"

#include <fstream>

#include "adm/memory/types.hpp"

namespace adm::planner {

using nlohmann::json;

namespace {

bool hasType(const json& value, const std::string& type) {
  if (type == "object") return value.is_object();
  if (type == "array") return value.is_array();
  if (type == "string") return value.is_string();
  if (type == "integer") return value.is_number_integer();
  if (type == "number") return value.is_number();
  if (type == "boolean") return value.is_boolean();
  if (type == "null") return value.is_null();
  return false;
}

}  // namespace

JsonSchema::JsonSchema(json schema) : schema_(std::move(schema)) {}

JsonSchema JsonSchema::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw memory::MemoryError("plan schema: cannot read " + path);
  try {
    return JsonSchema(json::parse(in));
  } catch (const json::exception& e) {
    throw memory::MemoryError("plan schema: " + path + ": " + e.what());
  }
}

std::vector<std::string> JsonSchema::validate(const json& document) const {
  std::vector<std::string> errors;
  check(schema_, document, "$", errors);
  return errors;
}

void JsonSchema::check(const json& schema, const json& value, const std::string& path,
                       std::vector<std::string>& errors) const {
  if (schema.contains("anyOf")) {
    // The nearest form's problems say what to change (a query schema has one form per
    // way a skill takes its arguments).
    std::vector<std::string> nearest;
    for (const auto& option : schema["anyOf"]) {
      std::vector<std::string> option_errors;
      check(option, value, path, option_errors);
      if (option_errors.empty()) return;
      if (nearest.empty() || option_errors.size() < nearest.size()) nearest = option_errors;
    }
    std::string message = path + ": matches none of the allowed forms";
    if (!nearest.empty()) message += " (nearest: " + nearest.front() + ")";
    errors.push_back(message);
    return;
  }
  if (schema.contains("type")) {
    const json& type = schema["type"];
    bool matches = false;
    if (type.is_string()) {
      matches = hasType(value, type.get<std::string>());
    } else {
      for (const auto& t : type) matches = matches || hasType(value, t.get<std::string>());
    }
    if (!matches) {
      errors.push_back(path + ": expected " + type.dump() + ", got " + value.type_name());
      return;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& allowed : schema["enum"]) found = found || allowed == value;
    if (!found)
      errors.push_back(path + ": " + value.dump() + " is not one of " + schema["enum"].dump());
  }
  if (value.is_number()) {
    if (schema.contains("minimum") && value.get<double>() < schema["minimum"].get<double>())
      errors.push_back(path + ": " + value.dump() + " is below the minimum " +
                       schema["minimum"].dump());
    if (schema.contains("maximum") && value.get<double>() > schema["maximum"].get<double>())
      errors.push_back(path + ": " + value.dump() + " is above the maximum " +
                       schema["maximum"].dump());
  }
  if (value.is_object()) {
    const json properties = schema.value("properties", json::object());
    for (const auto& key : schema.value("required", json::array())) {
      if (!value.contains(key.get<std::string>())) {
        errors.push_back(path + ": missing required key '" + key.get<std::string>() + "'");
      }
    }
    for (const auto& [key, item] : value.items()) {
      if (properties.contains(key)) {
        check(properties[key], item, path + "." + key, errors);
      } else if (schema.value("additionalProperties", true) == false) {
        errors.push_back(path + ": unexpected key '" + key + "'");
      }
    }
  }
  if (value.is_array()) {
    if (schema.contains("minItems") && value.size() < schema["minItems"].get<std::size_t>()) {
      errors.push_back(path + ": fewer than " + schema["minItems"].dump() + " items");
    }
    if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<std::size_t>()) {
      errors.push_back(path + ": more than " + schema["maxItems"].dump() + " items");
    }
    if (schema.contains("items")) {
      for (std::size_t i = 0; i < value.size(); ++i) {
        check(schema["items"], value[i], path + "[" + std::to_string(i) + "]", errors);
      }
    }
  }
}

ParsedPlan parsePlan(const std::string& text, const JsonSchema& schema) {
  ParsedPlan parsed;
  json document;
  try {
    document = json::parse(text);
  } catch (const json::parse_error& e) {
    parsed.errors.push_back(std::string("malformed JSON: ") + e.what());
    return parsed;
  }
  parsed.errors = schema.validate(document);
  if (!parsed.ok()) return parsed;
  parsed.rationale = document["rationale"].get<std::string>();
  for (const auto& item : document["steps"]) {
    Step step;
    step.skill = item["skill"].get<std::string>();
    if (!item["entity_id"].is_null()) {
      const auto id = item["entity_id"].get<std::int64_t>();
      if (id <= 0 || id > static_cast<std::int64_t>(UINT32_MAX)) {
        parsed.errors.push_back("entity_id " + std::to_string(id) + " is not a memory id");
        continue;
      }
      step.entity = static_cast<EntityId>(id);
    }
    if (!item["station_id"].is_null()) step.station = item["station_id"].get<std::string>();
    if (!item["pose"].is_null()) {
      const json& p = item["pose"];
      step.pose = Pose2D{p["x"].get<double>(), p["y"].get<double>(), p["yaw"].get<double>()};
    }
    parsed.plan.push_back(step);
  }
  return parsed;
}

std::string joinReasons(const std::vector<std::string>& reasons) {
  std::string out;
  for (const auto& reason : reasons) out += (out.empty() ? "" : "; ") + reason;
  return out;
}

json planToJson(const Plan& plan, const std::string& rationale) {
  json steps = json::array();
  for (const auto& step : plan) {
    json pose = nullptr;
    if (step.pose) pose = {{"x", step.pose->x}, {"y", step.pose->y}, {"yaw", step.pose->yaw}};
    steps.push_back({{"skill", step.skill},
                     {"entity_id", step.entity == 0 ? json(nullptr) : json(step.entity)},
                     {"station_id", step.station.empty() ? json(nullptr) : json(step.station)},
                     {"pose", pose}});
  }
  return {{"steps", steps}, {"rationale", rationale}};
}

}  // namespace adm::planner
