#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <adm/EntityRecord.h>
#include <adm/PlanStep.h>

#include "adm/memory/ros/status.hpp"
#include "adm/memory/types.hpp"
#include "adm/planner/types.hpp"

/// The one conversion layer between adm's messages and the cores' types, for every node that
/// reads or writes them (memory_server, planner, skill_executor): a status, a record, a plan
/// step each have one mapping, so no node can map a subset of them. The nodes' side (ros/):
/// the cores never include it. Its Python side is adm_msgs/adm_messages.
namespace adm::messages {

/// A record as the planner's rules read it; nullopt when its status is not one of
/// EntityRecord's.
std::optional<planner::MemoryRecord> recordFromMessage(const adm::EntityRecord& msg);

/// A snapshot's records by id, and how many were refused for a status EntityRecord does not
/// define (the caller says so: none is dropped silently).
struct Records {
  std::map<memory::EntityId, planner::MemoryRecord> by_id;
  std::size_t refused = 0;
  /// The entity in the gripper (status grasped), 0 for none.
  memory::EntityId held() const;
};
Records recordsFromMessage(const std::vector<adm::EntityRecord>& msgs);

adm::PlanStep toMessage(const planner::Step& step);
planner::Step stepFromMessage(const adm::PlanStep& msg);

}  // namespace adm::messages
