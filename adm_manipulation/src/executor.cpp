#include "adm/manipulation/executor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace adm::manipulation {

std::optional<Primitive> primitiveNamed(const std::string& name) {
  static const std::map<std::string, Primitive> kNamed{
      {"navigate", Primitive::kNavigate},     {"approach", Primitive::kApproach},
      {"grasp", Primitive::kGrasp},           {"deliver", Primitive::kDeliver},
      {"verify", Primitive::kVerify},         {"extend_arm", Primitive::kExtendArm},
      {"retract_arm", Primitive::kRetractArm}};
  const auto found = kNamed.find(name);
  if (found == kNamed.end()) return std::nullopt;
  return found->second;
}

const char* toString(SkillFailure failure) {
  switch (failure) {
    case SkillFailure::kNone:
      return "NONE";
    case SkillFailure::kPreempted:
      return "PREEMPTED";
    case SkillFailure::kRefused:
      return "REFUSED";
    case SkillFailure::kNotLocalized:
      return "NOT_LOCALIZED";
    case SkillFailure::kUnavailable:
      return "UNAVAILABLE";
    case SkillFailure::kNavigationFailed:
      return "NAVIGATION_FAILED";
    case SkillFailure::kTargetNotInView:
      return "TARGET_NOT_IN_VIEW";
    case SkillFailure::kTargetNotCentred:
      return "TARGET_NOT_CENTRED";
    case SkillFailure::kOutOfReach:
      return "OUT_OF_REACH";
    case SkillFailure::kArmFailed:
      return "ARM_FAILED";
    case SkillFailure::kGraspMissed:
      return "GRASP_MISSED";
    case SkillFailure::kLostInTransit:
      return "LOST_IN_TRANSIT";
    case SkillFailure::kPlaceFailed:
      return "PLACE_FAILED";
  }
  return "UNKNOWN";
}

SkillResult succeeded(std::string how, bool verified) {
  SkillResult result;
  result.success = true;
  result.verified = verified;
  result.reason = std::move(how);
  return result;
}

SkillResult failed(SkillFailure kind, std::string why, bool verified) {
  SkillResult result;
  result.verified = verified;
  result.reason = std::move(why);
  result.failure = kind;
  return result;
}

SkillResult failed(const Failure& why, bool verified) {
  return failed(why.kind, why.text, verified);
}

SkillResult checked(bool ok, SkillFailure kind, std::string how, std::string why) {
  return ok ? succeeded(std::move(how), true) : failed(kind, std::move(why), true);
}

SkillRoutes skillRoutes(const std::map<std::string, planner::SkillProfile>& profiles) {
  const auto named = [](const std::string& name, const std::string& where) {
    const auto primitive = primitiveNamed(name);
    if (!primitive) {
      throw memory::MemoryError("skills: " + where + ": unknown primitive '" + name +
                                "' (navigate, approach, grasp, deliver, verify, extend_arm or "
                                "retract_arm)");
    }
    return *primitive;
  };
  SkillRoutes routes;
  std::map<std::string, std::string> routed_in;  // skill -> the profile that routed it first
  for (const auto& [profile, skills] : profiles) {
    for (const auto& skill : skills.skills()) {
      const std::string where = profile + "." + skill.name;
      if (skill.runs.empty()) {
        throw memory::MemoryError("skills: " + where +
                                  ": no `runs`: the executor does not know what it does");
      }
      SkillRoute route{named(skill.runs, where + ".runs"), std::nullopt};
      if (!skill.runs_at_station.empty()) {
        route.at_station = named(skill.runs_at_station, where + ".runs_at_station");
      }
      const auto [known, added] = routes.emplace(skill.name, route);
      if (!added &&
          (known->second.runs != route.runs || known->second.at_station != route.at_station)) {
        throw memory::MemoryError("skills: " + where + " runs other primitives than " +
                                  routed_in[skill.name] + "." + skill.name +
                                  ": a skill's name means one thing");
      }
      routed_in.emplace(skill.name, profile);
    }
  }
  return routes;
}

std::optional<Primitive> primitiveOf(const SkillRoutes& routes, const std::string& skill,
                                     bool has_station) {
  const auto found = routes.find(skill);
  if (found == routes.end()) return std::nullopt;
  return has_station && found->second.at_station ? *found->second.at_station : found->second.runs;
}

Resolution resolveStep(const planner::Step& step, const std::vector<planner::MemoryRecord>& records,
                       const memory::StaticMemory& statics, const SkillRoutes& routes) {
  const auto primitive = primitiveOf(routes, step.skill, !step.station.empty());
  if (!primitive) return {std::nullopt, "unknown skill '" + step.skill + "'"};
  SkillRequest request;
  request.skill = step.skill;
  request.primitive = *primitive;
  request.pose = step.pose;
  if (step.entity != 0) {
    const auto record =
        std::find_if(records.begin(), records.end(),
                     [&](const planner::MemoryRecord& r) { return r.id == step.entity; });
    if (record == records.end()) {
      return {std::nullopt, "entity " + std::to_string(step.entity) + " is not in memory"};
    }
    request.entity = record->id;
    request.entity_class = record->class_name;
    request.entity_position = record->position;
  }
  if (!step.station.empty()) {
    const memory::Station* station = statics.station(step.station);
    if (station == nullptr) return {std::nullopt, "station '" + step.station + "' does not exist"};
    request.station = station->id;
    request.station_position = station->position;
    request.station_yaw = station->yaw;
    request.station_size = station->size;
  }
  const bool needs_entity = *primitive == Primitive::kApproach || *primitive == Primitive::kGrasp;
  if (needs_entity && request.entity == 0) return {std::nullopt, step.skill + " needs an entity"};
  if (*primitive == Primitive::kDeliver && request.station.empty())
    return {std::nullopt, step.skill + " needs a station"};
  const bool needs_target = *primitive == Primitive::kNavigate ||
                            *primitive == Primitive::kVerify || *primitive == Primitive::kExtendArm;
  if (needs_target && request.entity == 0 && request.station.empty() && !request.pose) {
    return {std::nullopt, step.skill + " needs a target"};
  }
  return {request, ""};
}

SkillResult executeSkill(const SkillRequest& request, SkillBackend& backend,
                         const Preempted& preempted) {
  using Run = SkillResult (SkillBackend::*)(const SkillRequest&, const Preempted&);
  static const std::map<Primitive, Run> kRun{{Primitive::kNavigate, &SkillBackend::navigate},
                                             {Primitive::kApproach, &SkillBackend::approach},
                                             {Primitive::kGrasp, &SkillBackend::grasp},
                                             {Primitive::kDeliver, &SkillBackend::deliver},
                                             {Primitive::kVerify, &SkillBackend::verify},
                                             {Primitive::kExtendArm, &SkillBackend::extendArm},
                                             {Primitive::kRetractArm, &SkillBackend::retractArm}};
  const SkillResult result = (backend.*kRun.at(request.primitive))(request, preempted);
  if (preempted()) return failed(SkillFailure::kPreempted, "preempted");
  return result;
}

std::optional<Eigen::Vector2d> targetOfClass(const std::vector<BaseDetection>& detections,
                                             const std::string& class_name) {
  std::optional<Eigen::Vector2d> best;
  for (const auto& d : detections) {
    if (!class_name.empty() && d.class_name != class_name) continue;
    if (!best || d.position.norm() < best->norm()) best = d.position;
  }
  return best;
}

std::vector<BaseDetection> outsideStations(const std::vector<BaseDetection>& detections,
                                           const Eigen::Vector2d& robot, double robot_yaw,
                                           const memory::StaticMemory& statics,
                                           double station_radius) {
  const Eigen::Rotation2Dd to_map(robot_yaw);
  std::vector<BaseDetection> kept;
  for (const auto& d : detections) {
    const Eigen::Vector2d in_map = robot + to_map * d.position;
    if (!statics.insideStation(memory::Position(in_map.x(), in_map.y(), 0.0), station_radius)) {
      kept.push_back(d);
    }
  }
  return kept;
}

std::optional<Eigen::Vector2d> averagedTarget(const std::vector<std::vector<BaseDetection>>& frames,
                                              const std::string& class_name, double radius) {
  if (frames.empty()) return std::nullopt;
  const auto latest = targetOfClass(frames.back(), class_name);
  if (!latest) return std::nullopt;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (const auto& frame : frames) {
    for (const auto& d : frame) {
      if (d.class_name != class_name || (d.position - *latest).norm() > radius) continue;
      sum += d.position;
      ++count;
    }
  }
  return sum / count;  // the latest detection itself is among them
}

std::optional<double> lyingAxisYaw(const Eigen::Quaterniond& orientation) {
  const Eigen::Vector3d axis = orientation.normalized() * Eigen::Vector3d::UnitZ();
  if (std::abs(axis.z()) >= std::sqrt(0.5)) return std::nullopt;  // within 45 deg of vertical
  return std::atan2(axis.y(), axis.x());
}

std::optional<double> averagedLyingAxis(const std::vector<std::vector<BaseDetection>>& frames,
                                        const std::string& class_name,
                                        const Eigen::Vector2d& around, double radius) {
  int seen = 0, lying = 0;
  Eigen::Vector2d doubled = Eigen::Vector2d::Zero();
  for (const auto& frame : frames) {
    for (const auto& d : frame) {
      if (d.class_name != class_name || (d.position - around).norm() > radius) continue;
      ++seen;
      if (!d.lying_yaw) continue;
      ++lying;
      doubled += Eigen::Vector2d(std::cos(2.0 * *d.lying_yaw), std::sin(2.0 * *d.lying_yaw));
    }
  }
  if (2 * lying <= seen) return std::nullopt;
  return std::atan2(doubled.y(), doubled.x()) / 2.0;
}

planner::Pose2D standoffPose(const Eigen::Vector3d& robot, const Eigen::Vector3d& target,
                             double standoff) {
  const Eigen::Vector2d delta = (target - robot).head<2>();
  const double distance = delta.norm();
  const double yaw = distance > 1e-9 ? std::atan2(delta.y(), delta.x()) : 0.0;
  if (distance <= 1e-9) return {robot.x(), robot.y(), yaw};
  // Closer than the standoff, the base backs off to it: from nearer, the camera may not see the
  // target at all (the D435i sees nothing nearer than 0.15 m), and approach would never start.
  const Eigen::Vector2d goal = target.head<2>() - delta / distance * standoff;
  return {goal.x(), goal.y(), yaw};
}

bool discCollides(const OccupancyGrid& grid, double x, double y, double radius,
                  int occupied_threshold) {
  if (grid.width <= 0 || grid.height <= 0 || grid.resolution <= 0.0) return true;
  const int cells = static_cast<int>(std::ceil(radius / grid.resolution));
  const int cx = static_cast<int>(std::floor((x - grid.origin_x) / grid.resolution));
  const int cy = static_cast<int>(std::floor((y - grid.origin_y) / grid.resolution));
  for (int dy = -cells; dy <= cells; ++dy) {
    for (int dx = -cells; dx <= cells; ++dx) {
      if (std::hypot(dx, dy) * grid.resolution > radius + grid.resolution) continue;
      const int gx = cx + dx, gy = cy + dy;
      if (gx < 0 || gy < 0 || gx >= grid.width || gy >= grid.height) return true;
      const std::int8_t v = grid.data[static_cast<std::size_t>(gy * grid.width + gx)];
      if (v < 0 || v >= occupied_threshold) return true;
    }
  }
  return false;
}

namespace {

/// The arm's joints when its wrist pitch joint is `a` ahead of and `b` above the shoulder in
/// the arm's vertical plane (elbow up), the three pitches summing to `pitch_sum` (pitch angles
/// count from straight up towards the front: pi/2 is level, pi points down), with `yaw` and
/// `roll`; nullopt out of reach or past a joint limit.
std::optional<std::vector<double>> armJoints(double yaw, double a, double b, double pitch_sum,
                                             double roll, const ArmGeometry& arm) {
  const double cos_elbow =
      (a * a + b * b - arm.upper * arm.upper - arm.fore * arm.fore) / (2.0 * arm.upper * arm.fore);
  if (std::abs(cos_elbow) > 1.0) return std::nullopt;
  const double elbow = std::acos(cos_elbow);
  const double shoulder = std::atan2(a, b) - std::atan2(arm.fore * std::sin(elbow),
                                                        arm.upper + arm.fore * std::cos(elbow));
  std::vector<double> joints = {yaw, shoulder, elbow, pitch_sum - shoulder - elbow, roll};
  for (const double q : joints)
    if (std::abs(q) > arm.joint_limit) return std::nullopt;
  return joints;
}

}  // namespace

std::optional<std::vector<double>> levelGraspIk(const Eigen::Vector3d& target,
                                                const ArmGeometry& arm) {
  const double yaw = std::atan2(target.y(), target.x() - arm.shoulder_x);
  // Level, the wrist pitch joint is `reach` nearer the shoulder than the grasp point.
  const double a = std::hypot(target.x() - arm.shoulder_x, target.y()) - arm.reach;
  return armJoints(yaw, a, target.z() - arm.shoulder_z, M_PI / 2.0, 0.0, arm);
}

std::string drivingPose(bool camera_on_wrist, bool holding) {
  return camera_on_wrist && !holding ? "look" : "carry";
}

std::optional<std::vector<double>> topGraspIk(const Eigen::Vector3d& target, double axis_yaw,
                                              const ArmGeometry& arm) {
  const double yaw = std::atan2(target.y(), target.x() - arm.shoulder_x);
  // Pointing down, the wrist pitch joint is `reach` straight above the grasp point.
  const double a = std::hypot(target.x() - arm.shoulder_x, target.y());
  // The fingers then close along yaw + pi/2 - roll; across the axis means along
  // axis_yaw + pi/2. An axis has no head: the roll is taken within +-pi/2.
  double roll = std::remainder(yaw - axis_yaw, M_PI);
  if (roll <= -M_PI / 2.0) roll += M_PI;
  return armJoints(yaw, a, target.z() + arm.reach - arm.shoulder_z, M_PI, roll, arm);
}

Eigen::Vector2d placeSlot(const std::vector<Eigen::Vector2d>& slots, std::size_t placed_before,
                          const Eigen::Vector2d& station, double station_yaw) {
  if (slots.empty()) return station;
  return station + Eigen::Rotation2Dd(station_yaw) * slots[placed_before % slots.size()];
}

double lastInside(const Eigen::Vector2d& from, const Eigen::Vector2d& direction,
                  const Eigen::Vector2d& half) {
  // The slab method: the ray is inside on [enter, leave] of each axis' slab.
  double enter = -std::numeric_limits<double>::infinity();
  double leave = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(direction[axis]) < 1e-12) {
      if (std::abs(from[axis]) > half[axis]) return 0.0;  // parallel to the slab, outside it
      continue;
    }
    const double a = (-half[axis] - from[axis]) / direction[axis];
    const double b = (half[axis] - from[axis]) / direction[axis];
    enter = std::max(enter, std::min(a, b));
    leave = std::min(leave, std::max(a, b));
  }
  return enter > leave ? 0.0 : std::max(0.0, leave);
}

double placeDistance(const SkillRequest& request, const Eigen::Vector2d& slot, double base_yaw,
                     const BaseOutline& base, double clearance, double least) {
  const Eigen::Vector2d heading(std::cos(base_yaw), std::sin(base_yaw));
  const Eigen::Vector2d across(-heading.y(), heading.x());
  const Eigen::Rotation2Dd to_station(-request.station_yaw);
  const Eigen::Vector2d back = to_station * -heading;
  double inside = 0.0;  // how far behind the slot the footprint still reaches, edge and centre
  for (const double offset : {-base.width / 2.0, 0.0, base.width / 2.0}) {
    const Eigen::Vector2d point =
        to_station * (slot + offset * across - request.station_position.head<2>());
    inside = std::max(inside, lastInside(point, back, request.station_size / 2.0));
  }
  return std::max(least, inside + base.front + clearance);
}

Eigen::Vector2d inBaseFrame(const Eigen::Vector2d& point, const Eigen::Vector2d& robot,
                            double robot_yaw) {
  return Eigen::Rotation2Dd(-robot_yaw) * (point - robot);
}

ApproachCommand approachCommand(const Eigen::Vector2d& target_in_base, double distance, double gain,
                                double max_speed, double tolerance) {
  const Eigen::Vector2d error(target_in_base.x() - distance, target_in_base.y());
  if (std::abs(error.x()) < tolerance && std::abs(error.y()) < tolerance) {
    return {0.0, 0.0, 0.0, true};
  }
  Eigen::Vector2d v = gain * error;
  if (v.norm() > max_speed) v *= max_speed / v.norm();
  return {v.x(), v.y(), 0.0, false};
}

BaseKinematics baseKinematicsFrom(const std::string& name) {
  if (name == "omnidirectional") return BaseKinematics::kOmnidirectional;
  if (name == "differential") return BaseKinematics::kDifferential;
  throw std::invalid_argument("base must be omnidirectional or differential, not '" + name + "'");
}

ApproachCommand differentialApproachCommand(const Eigen::Vector2d& target_in_base, double distance,
                                            double gain, double max_speed, double max_turn,
                                            double tolerance) {
  const double range_error = target_in_base.x() - distance;
  if (std::abs(range_error) < tolerance && std::abs(target_in_base.y()) < tolerance) {
    return {0.0, 0.0, 0.0, true};
  }
  // Facing the target moves it onto the x axis; a target behind the base is turned toward.
  const double bearing = std::atan2(target_in_base.y(), target_in_base.x());
  ApproachCommand command;
  command.wz = std::clamp(gain * bearing, -max_turn, max_turn);
  if (std::abs(bearing) < kDriveBearing) {
    command.vx = std::clamp(gain * range_error, -max_speed, max_speed);
  }
  return command;
}

namespace {

/// The first standoff pose around `target` where `free(x, y)`: the direct one, then rotated
/// about the target in 30 degree steps, alternating sides.
std::optional<planner::Pose2D> firstStandoff(const Eigen::Vector3d& robot,
                                             const Eigen::Vector3d& target, double standoff,
                                             const std::function<bool(double, double)>& free) {
  const planner::Pose2D direct = standoffPose(robot, target, standoff);
  if (free(direct.x, direct.y)) return direct;
  const double base = std::atan2(direct.y - target.y(), direct.x - target.x());
  for (int k = 1; k <= 6; ++k) {
    for (const int sign : {1, -1}) {
      const double angle = base + sign * k * M_PI / 6.0;
      const double x = target.x() + standoff * std::cos(angle);
      const double y = target.y() + standoff * std::sin(angle);
      if (free(x, y)) return planner::Pose2D{x, y, std::atan2(target.y() - y, target.x() - x)};
    }
  }
  return std::nullopt;
}

}  // namespace

bool clearOf(const std::vector<Eigen::Vector2d>& points, double x, double y, double distance) {
  for (const auto& p : points) {
    if ((p - Eigen::Vector2d(x, y)).squaredNorm() < distance * distance) return false;
  }
  return true;
}

std::optional<planner::Pose2D> freeStandoff(const OccupancyGrid& grid, const Eigen::Vector3d& robot,
                                            const Eigen::Vector3d& target, double standoff,
                                            double footprint_radius,
                                            const std::vector<Eigen::Vector2d>& containers,
                                            double container_radius) {
  const auto on_the_map = [&](double x, double y) {
    return !discCollides(grid, x, y, footprint_radius);
  };
  const auto clear = [&](double x, double y) {
    return on_the_map(x, y) && clearOf(containers, x, y, footprint_radius + container_radius);
  };
  if (auto pose = firstStandoff(robot, target, standoff, clear)) return pose;
  return firstStandoff(robot, target, standoff, on_the_map);
}

std::optional<std::string> firstSilentJoint(const std::vector<std::string>& names,
                                            const JointReadings& readings) {
  for (const auto& name : names) {
    if (readings.count(name) == 0) return name;
  }
  return std::nullopt;
}

bool jointsReached(const std::vector<std::string>& names, const std::vector<double>& goal,
                   const JointReadings& readings, double since, double tolerance,
                   std::string& why) {
  for (std::size_t i = 0; i < names.size() && i < goal.size(); ++i) {
    const auto reading = readings.find(names[i]);
    if (reading == readings.end() || reading->second.received < since) {
      why = names[i] + " reported no position since the command";
      return false;
    }
    if (std::abs(reading->second.position - goal[i]) > tolerance) {
      char text[128];
      std::snprintf(text, sizeof text, "%s at %.3f, goal %.3f", names[i].c_str(),
                    reading->second.position, goal[i]);
      why = text;
      return false;
    }
  }
  why.clear();
  return true;
}

}  // namespace adm::manipulation
