#include "conversions.hpp"

#include <algorithm>
#include <set>
#include <sstream>

namespace adm::memory::ros_conversions {

Observation fromMessage(const adm::Observation& msg, const geometry_msgs::Point& map_position) {
  Observation obs;
  obs.class_name = msg.class_name;
  obs.position = Position(map_position.x, map_position.y, map_position.z);
  obs.confidence = msg.confidence;
  obs.source = msg.source;
  obs.sensor_id = msg.sensor_id;
  obs.absent = msg.absent;
  obs.stamp = msg.pose.header.stamp.toSec();
  return obs;
}

SkillOutcome fromMessage(const adm::SkillOutcome& msg, double stamp) {
  SkillOutcome outcome;
  outcome.skill = msg.skill;
  outcome.entity = msg.entity_id;
  outcome.station_id = msg.station_id;
  outcome.success = msg.success;
  outcome.verified = msg.verified;
  outcome.reason = msg.reason;
  outcome.stamp = stamp;
  return outcome;
}

namespace {
geometry_msgs::Point pointOf(const Position& p) {
  geometry_msgs::Point point;
  point.x = p.x();
  point.y = p.y();
  point.z = p.z();
  return point;
}
}  // namespace

adm::EntityRecord toMessage(const EntityRecord& record, double beta) {
  adm::EntityRecord msg;
  msg.id = record.id;
  msg.class_name = record.class_name;
  msg.pose.position = pointOf(record.position);
  msg.pose.orientation.w = 1.0;
  msg.status = messages::statusToMessage(record.status);
  const Candidate* best = record.belief.best();
  // Supports are published at tau, so that decaying them from tau (as the planner and the
  // validator do) gives the core's sigma-bar, whatever evidence last moved tau.
  const Time tau = std::max(record.stamp, record.belief.stamp());
  msg.support =
      best == nullptr ? 0.0F : static_cast<float>(record.belief.supportAt(*best, tau, beta));
  msg.confidence = std::min(1.0F, msg.support);
  msg.stamp = ros::Time(std::max(0.0, tau));
  msg.source = record.source;
  msg.station_id = record.station_id;
  msg.num_candidates = static_cast<std::uint32_t>(record.belief.candidates().size());
  for (const auto& candidate : record.belief.candidates()) {
    adm::Candidate c;
    c.position = pointOf(candidate.position);
    c.support = static_cast<float>(record.belief.supportAt(candidate, tau, beta));
    msg.candidates.push_back(c);
  }
  return msg;
}

adm::MemorySnapshot toMessage(const DynamicMemory& memory, const std::string& frame,
                              const ros::Time& stamp) {
  adm::MemorySnapshot msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.seq = memory.seq();
  msg.records.reserve(memory.records().size());
  for (const auto& record : memory.records()) {
    msg.records.push_back(toMessage(record, memory.config().decay_horizon));
  }
  return msg;
}

std::vector<adm::EntityRecord> changedRecords(const ChangeSet& changes,
                                              const DynamicMemory& memory) {
  std::vector<adm::EntityRecord> records;
  std::set<EntityId> seen;
  for (const auto& change : changes) {
    if (!seen.insert(change.entity).second) continue;
    if (const EntityRecord* record = memory.record(change.entity)) {
      records.push_back(toMessage(*record, memory.config().decay_horizon));
    }
  }
  return records;
}

adm::MemoryChange toMessage(const ChangeSet& changes, const DynamicMemory& memory,
                            std::uint64_t seq, const ros::Time& evidence_stamp,
                            const ros::Time& stamp) {
  adm::MemoryChange msg;
  msg.header.stamp = stamp;
  msg.seq = seq;
  msg.evidence_stamp = evidence_stamp;
  msg.changes.reserve(changes.size());
  for (const auto& change : changes) {
    adm::FieldChange field;
    field.entity_id = change.entity;
    field.field = toString(change.field);
    msg.changes.push_back(field);
  }
  msg.records = changedRecords(changes, memory);
  return msg;
}

std::string describe(const adm::Observation& msg) {
  std::ostringstream out;
  out << "class '" << escapeInvalidUtf8(msg.class_name) << "' source '"
      << escapeInvalidUtf8(msg.source) << "' sensor '" << escapeInvalidUtf8(msg.sensor_id)
      << "' frame '" << escapeInvalidUtf8(msg.pose.header.frame_id) << "' stamp "
      << msg.pose.header.stamp.toSec();
  return out.str();
}

}  // namespace adm::memory::ros_conversions
