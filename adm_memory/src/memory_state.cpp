// The whole DynamicMemory as one JSON document: what a journal snapshot stores, so that a
// restart replays only the entries written after it.
#include <nlohmann/json.hpp>

#include "adm/memory/dynamic_memory.hpp"

namespace adm::memory {
namespace {

using nlohmann::json;

json positionJson(const Position& p) { return json::array({p.x(), p.y(), p.z()}); }

Position positionFrom(const json& j) {
  return Position(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

Status statusFrom(const json& j) {
  const auto status = statusFromString(j.get<std::string>());
  if (!status) throw MemoryError("memory state: unknown status " + j.dump());
  return *status;
}

json beliefJson(const Belief& belief) {
  json candidates = json::array();
  for (const auto& c : belief.candidates()) {
    candidates.push_back({{"position", positionJson(c.position)}, {"support", c.support}});
  }
  return {{"stamp", belief.stamp()}, {"candidates", candidates}};
}

Belief beliefFrom(const json& j) {
  std::vector<Candidate> candidates;
  for (const auto& c : j.at("candidates")) {
    candidates.push_back({positionFrom(c.at("position")), c.at("support").get<double>()});
  }
  return Belief::restored(std::move(candidates), j.at("stamp").get<double>());
}

}  // namespace

std::string DynamicMemory::stateJson() const {
  json records = json::array();
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const EntityRecord& r = records_[i];
    const ReportedFields& reported = reported_[i];
    records.push_back({{"id", r.id},
                       {"class", r.class_name},
                       {"status", toString(r.status)},
                       {"belief", beliefJson(r.belief)},
                       {"position", positionJson(r.position)},
                       {"stamp", r.stamp},
                       {"source", r.source},
                       {"station", r.station_id},
                       {"reported",
                        {{"class", reported.class_name},
                         {"position", positionJson(reported.position)},
                         {"status", toString(reported.status)},
                         {"confidence", reported.confidence},
                         {"source", reported.source}}}});
  }
  return json{{"statics", json::parse(staticMemoryJson(statics_))},
              {"records", records},
              {"first_id", first_id_},
              {"next_id", next_id_},
              {"scan_start", scan_start_ ? json(*scan_start_) : json(nullptr)},
              {"seq", seq_},
              {"accepted", counters_.accepted},
              {"rejected", counters_.rejected},
              {"rejected_by_reason", counters_.rejected_by_reason}}
      .dump();
}

void DynamicMemory::restoreState(const std::string& state_json) {
  try {
    const json j = json::parse(state_json);
    StaticMemory statics = staticMemoryFromJson(j.at("statics").dump());
    std::vector<EntityRecord> records;
    std::vector<ReportedFields> reported;
    for (const auto& r : j.at("records")) {
      EntityRecord record;
      record.id = r.at("id").get<EntityId>();
      record.class_name = r.at("class").get<std::string>();
      record.status = statusFrom(r.at("status"));
      record.belief = beliefFrom(r.at("belief"));
      record.position = positionFrom(r.at("position"));
      record.stamp = r.at("stamp").get<double>();
      record.source = r.at("source").get<std::string>();
      record.station_id = r.at("station").get<std::string>();
      const json& f = r.at("reported");
      reported.push_back({f.at("class").get<std::string>(), positionFrom(f.at("position")),
                          statusFrom(f.at("status")), f.at("confidence").get<double>(),
                          f.at("source").get<std::string>()});
      records.push_back(std::move(record));
    }
    const auto first_id = j.at("first_id").get<EntityId>();
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (records[i].id != first_id + i) throw MemoryError("memory state: record ids not dense");
    }
    statics_ = std::move(statics);
    records_ = std::move(records);
    reported_ = std::move(reported);
    first_id_ = first_id;
    next_id_ = j.at("next_id").get<EntityId>();
    // Snapshots written before the static-memory mode have no scan_start: none began.
    const auto scan = j.find("scan_start");
    scan_start_ = scan == j.end() || scan->is_null() ? std::nullopt
                                                     : std::optional<Time>(scan->get<double>());
    seq_ = j.at("seq").get<std::uint64_t>();
    counters_.accepted = j.at("accepted").get<std::uint64_t>();
    counters_.rejected = j.at("rejected").get<std::uint64_t>();
    counters_.rejected_by_reason =
        j.at("rejected_by_reason").get<std::map<std::string, std::uint64_t>>();
    index_by_class_.clear();
    for (const auto& record : records_)
      indexFor(record.class_name).insert(record.id, record.position);
  } catch (const json::exception& e) {
    throw MemoryError(std::string("memory state: malformed: ") + e.what());
  }
}

}  // namespace adm::memory
