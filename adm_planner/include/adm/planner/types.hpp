#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "adm/memory/types.hpp"

namespace adm::planner {

using memory::EntityId;
using memory::Field;
using memory::FieldChange;
using memory::Status;
using memory::Time;

/// One record of the dynamic memory as the planner receives it (adm/EntityRecord).
struct MemoryRecord {
  EntityId id = 0;
  std::string class_name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Status status = Status::kObserved;
  double support = 0.0;  ///< max belief support at `stamp`, unclamped
  Time stamp = 0.0;
  std::string station_id;
};

/// A 2-D pose argument in map.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  bool operator==(const Pose2D& o) const { return x == o.x && y == o.y && yaw == o.yaw; }
};

/// One typed skill call a = (l, theta). Unused arguments stay empty.
struct Step {
  std::string skill;
  EntityId entity = 0;
  std::string station;
  std::optional<Pose2D> pose;
  bool operator==(const Step& o) const {
    return skill == o.skill && entity == o.entity && station == o.station && pose == o.pose;
  }
};

using Plan = std::vector<Step>;

/// What the robot holds and where it last acted: x_t of the paper.
struct ExecutionState {
  Eigen::Vector3d robot_position = Eigen::Vector3d::Zero();
  double robot_yaw = 0.0;
  EntityId held = 0;
  std::string held_class;  ///< class of the held entity, for station choice
  /// The last completed skill and its target ("" / 0 when none), for `after` preconditions.
  std::string last_skill;
  EntityId last_entity = 0;
  std::string last_station;
  bool last_success = true;
};

}  // namespace adm::planner
