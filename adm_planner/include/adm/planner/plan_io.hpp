#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adm/planner/types.hpp"

namespace adm::planner {

/// The subset of JSON Schema that strict structured outputs use: type (or a list of types),
/// properties, required, additionalProperties false, items, minItems, maxItems, anyOf, enum,
/// minimum, maximum. Loaded from config/plan.schema.json, or built per query (querySchema).
class JsonSchema {
 public:
  explicit JsonSchema(nlohmann::json schema);
  /// Throws memory::MemoryError if the file is missing or not JSON.
  static JsonSchema load(const std::string& path);
  /// Every violation, as "path: problem"; empty when the document conforms.
  std::vector<std::string> validate(const nlohmann::json& document) const;
  const nlohmann::json& document() const { return schema_; }

 private:
  void check(const nlohmann::json& schema, const nlohmann::json& value, const std::string& path,
             std::vector<std::string>& errors) const;
  nlohmann::json schema_;
};

/// A plan read from LLM output, or why it could not be read.
struct ParsedPlan {
  Plan plan;
  std::string rationale;
  std::vector<std::string> errors;
  bool ok() const { return errors.empty(); }
};

/// Parse plan JSON text: malformed JSON and schema violations become errors.
ParsedPlan parsePlan(const std::string& text, const JsonSchema& schema);

/// Reasons on one line, "; "-separated, as logs and re-ask summaries show them.
std::string joinReasons(const std::vector<std::string>& reasons);

/// The plan JSON of the schema (null for unused arguments).
nlohmann::json planToJson(const Plan& plan, const std::string& rationale);

}  // namespace adm::planner
