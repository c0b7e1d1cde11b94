#include "adm/planner/ros/messages.hpp"

#include "adm/planner/memory_mirror.hpp"

namespace adm::messages {

std::optional<planner::MemoryRecord> recordFromMessage(const adm::EntityRecord& msg) {
  const auto status = statusFromMessage(msg.status);
  if (!status) return std::nullopt;
  planner::MemoryRecord r;
  r.id = msg.id;
  r.class_name = msg.class_name;
  r.position = Eigen::Vector3d(msg.pose.position.x, msg.pose.position.y, msg.pose.position.z);
  r.status = *status;
  r.support = msg.support;
  r.stamp = msg.stamp.toSec();
  r.station_id = msg.station_id;
  return r;
}

memory::EntityId Records::held() const { return planner::heldEntityOf(by_id); }

Records recordsFromMessage(const std::vector<adm::EntityRecord>& msgs) {
  Records records;
  for (const auto& msg : msgs) {
    if (auto r = recordFromMessage(msg)) {
      records.by_id[r->id] = std::move(*r);
    } else {
      ++records.refused;
    }
  }
  return records;
}

adm::PlanStep toMessage(const planner::Step& step) {
  adm::PlanStep msg;
  msg.skill = step.skill;
  msg.entity_id = step.entity;
  msg.station_id = step.station;
  msg.has_pose = step.pose.has_value();
  if (step.pose) {
    msg.pose.x = step.pose->x;
    msg.pose.y = step.pose->y;
    msg.pose.theta = step.pose->yaw;
  }
  return msg;
}

planner::Step stepFromMessage(const adm::PlanStep& msg) {
  planner::Step step{msg.skill, msg.entity_id, msg.station_id, std::nullopt};
  if (msg.has_pose) step.pose = planner::Pose2D{msg.pose.x, msg.pose.y, msg.pose.theta};
  return step;
}

}  // namespace adm::messages
