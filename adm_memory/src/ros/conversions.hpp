#pragma once

#include <string>

#include <adm/EntityRecord.h>
#include <adm/MemoryChange.h>
#include <adm/MemorySnapshot.h>
#include <adm/Observation.h>
#include <adm/SkillOutcome.h>
#include <ros/time.h>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/ros/status.hpp"

namespace adm::memory::ros_conversions {

/// A map-frame observation message to the core type (position only: containers are upright).
Observation fromMessage(const adm::Observation& msg, const geometry_msgs::Point& map_position);
SkillOutcome fromMessage(const adm::SkillOutcome& msg, double stamp);

/// A record as published: supports decayed to its stamp tau (Eq. 5's decay origin).
adm::EntityRecord toMessage(const EntityRecord& record, double beta);
adm::MemorySnapshot toMessage(const DynamicMemory& memory, const std::string& frame,
                              const ros::Time& stamp);
/// The change set, with the record of each entity it changed as `memory` holds it now.
adm::MemoryChange toMessage(const ChangeSet& changes, const DynamicMemory& memory,
                            std::uint64_t seq, const ros::Time& evidence_stamp,
                            const ros::Time& stamp);
/// The records of the entities `changes` touched, each once, in the order first touched.
std::vector<adm::EntityRecord> changedRecords(const ChangeSet& changes,
                                              const DynamicMemory& memory);

/// A short human-readable description of an observation, for the journal and logs.
std::string describe(const adm::Observation& msg);

}  // namespace adm::memory::ros_conversions
