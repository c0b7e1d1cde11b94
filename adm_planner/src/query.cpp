#include "adm/planner/query.hpp"

#include <cmath>

namespace adm::planner {
namespace {

using nlohmann::json;

double centimetres(double v) { return std::round(v * 100.0) / 100.0; }

json xy(const Eigen::Vector3d& p) { return json::array({centimetres(p.x()), centimetres(p.y())}); }

json skillBlock(const SkillProfile& skills) {
  json out = json::array();
  for (const auto& skill : skills.skills()) {
    json args = json::object();
    for (const auto& arg : skill.args) {
      std::string types;
      for (const auto t : arg.accepts)
        types += (types.empty() ? "" : "|") + std::string(toString(t));
      args[arg.name] = types;
    }
    json entry = {{"name", skill.name}, {"args", args}};
    // The validator's preconditions, said in the query so that a model can meet them.
    if (skill.hand != Hand::kAny) entry["hand"] = skill.hand == Hand::kEmpty ? "empty" : "holding";
    if (!skill.after.empty()) entry["after"] = skill.after;
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace

Query buildQuery(const Goal& goal, const ExecutionState& state, const memory::StaticMemory& statics,
                 const SkillProfile& skills, const std::vector<ScoredRecord>& retrieved,
                 const std::vector<MemoryRecord>& terminal) {
  Query query;
  json& u = query.json;
  u["goal"] = {{"text", goal.text}, {"completion", goal.completion}};

  json last = nullptr;
  if (!state.last_skill.empty()) {
    last = {{"skill", state.last_skill}, {"success", state.last_success}};
    if (state.last_entity != 0) last["entity_id"] = state.last_entity;
    if (!state.last_station.empty()) last["station_id"] = state.last_station;
  }
  u["robot"] = {
      {"pose",
       {centimetres(state.robot_position.x()), centimetres(state.robot_position.y()),
        centimetres(state.robot_yaw)}},
      {"holding",
       state.held == 0 ? json(nullptr) : json{{"id", state.held}, {"class", state.held_class}}},
      {"last_outcome", last}};

  json stations = json::array();
  for (const auto& station : statics.stations()) {
    stations.push_back(
        {{"id", station.id}, {"position", xy(station.position)}, {"accepts", station.accepts}});
  }
  u["static"] = {
      {"rules", statics.rules()}, {"stations", stations}, {"skills", skillBlock(skills)}};

  json records = json::array();
  for (const auto& r : retrieved) {
    query.exposed_ids.push_back(r.id);
    records.push_back({{"id", r.id},
                       {"class", r.class_name},
                       {"position", xy(r.position)},
                       {"confidence", centimetres(r.confidence)},
                       {"status", memory::toString(r.status)}});
  }
  u["records"] = records;

  // Counts per class, not ids: the summary stays bounded however long the mission runs, and
  // terminal entities cannot be plan arguments anyway.
  json delivered = json::object();
  std::size_t count = 0;
  for (const auto& r : terminal) {
    if (r.status != Status::kDelivered) continue;
    delivered[r.class_name] = delivered.value(r.class_name, 0) + 1;
    ++count;
  }
  u["terminal"] = {{"delivered", delivered}, {"count", count}};
  query.text = u.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return query;
}

}  // namespace adm::planner
