#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/types.hpp"

namespace adm::manipulation {

using planner::EntityId;

/// What a backend does for a skill: each skill of config/skills.yaml names the one it runs.
enum class Primitive { kNavigate, kApproach, kGrasp, kDeliver, kVerify, kExtendArm, kRetractArm };
/// The primitive called `name` in config/skills.yaml (navigate, ..., retract_arm), or nullopt.
std::optional<Primitive> primitiveNamed(const std::string& name);

/// The primitive a skill runs, and the one it runs instead when its target is a station.
struct SkillRoute {
  Primitive runs = Primitive::kNavigate;
  std::optional<Primitive> at_station;
};
using SkillRoutes = std::map<std::string, SkillRoute>;

/// Every skill of every profile to its primitives (`runs`, `runs_at_station`). Throws
/// memory::MemoryError naming a skill with no `runs`, an unknown primitive, or a skill that
/// two profiles route differently.
SkillRoutes skillRoutes(const std::map<std::string, planner::SkillProfile>& profiles);

/// A plan step with its targets resolved against memory and static memory.
struct SkillRequest {
  std::string skill;
  Primitive primitive = Primitive::kNavigate;  ///< what the backend runs for it
  EntityId entity = 0;
  std::string entity_class;
  Eigen::Vector3d entity_position = Eigen::Vector3d::Zero();
  std::string station;
  Eigen::Vector3d station_position = Eigen::Vector3d::Zero();
  double station_yaw = 0.0;
  Eigen::Vector2d station_size = Eigen::Vector2d::Zero();  ///< its footprint; zero: a point
  std::optional<planner::Pose2D> pose;
};

/// Why a skill failed (SkillOutcome.failure carries it, with the same numbers). The planner,
/// the mission report and the tests read the kind; the reason is for a person.
enum class SkillFailure : std::uint8_t {
  kNone = 0,
  kPreempted = 1,         ///< the planner cancelled the goal
  kRefused = 2,           ///< the step could not be resolved against memory and M^s
  kNotLocalized = 3,      ///< no robot pose
  kUnavailable = 4,       ///< a driver or service the skill needs did not answer
  kNavigationFailed = 5,  ///< the base did not get where it was sent, or not in time
  kTargetNotInView = 6,   ///< no container of the target's class in view
  kTargetNotCentred = 7,  ///< the target was seen, but not centred in time
  kOutOfReach = 8,        ///< the arm cannot reach the target from where the base stands
  kArmFailed = 9,         ///< the arm did not reach its pose
  kGraspMissed = 10,      ///< the gripper closed on nothing, or on the wrong container
  kLostInTransit = 11,    ///< the container left the gripper before the bin
  kPlaceFailed = 12,      ///< the container was not put into the bin
};
/// The kind's name in SkillOutcome.msg (PREEMPTED, ...).
const char* toString(SkillFailure failure);

/// What a skill did. `verified` means a sensor confirmed it (gripper servo, camera). A
/// failure always has a kind; a success has none.
struct SkillResult {
  bool success = false;
  bool verified = false;
  std::string reason;
  bool hand_empty = false;  ///< a sensor showed the gripper holds nothing it was thought to
  SkillFailure failure = SkillFailure::kNone;
};
/// Why one step of a skill failed, on its way to the skill's result.
struct Failure {
  SkillFailure kind = SkillFailure::kNone;
  std::string text;
};

/// A skill that did what it was asked: `how` says how that was checked, if `verified`.
SkillResult succeeded(std::string how, bool verified = true);
/// A skill that failed for a reason of kind `kind` (never kNone).
SkillResult failed(SkillFailure kind, std::string why, bool verified = false);
SkillResult failed(const Failure& why, bool verified = false);
/// `how` when `ok`, else a failure of kind `kind` saying `why`; verified either way.
SkillResult checked(bool ok, SkillFailure kind, std::string how, std::string why);

/// Returns true once the goal has been preempted; backends poll it while they work.
using Preempted = std::function<bool()>;

/// One robot's implementation of the exposed skills (nav_core style: an interface only).
class SkillBackend {
 public:
  virtual ~SkillBackend() = default;
  /// Whether the robot can take a skill now (localized, its servos reporting); otherwise
  /// `why` says what it still waits for. The executor takes goals only once it can.
  virtual bool ready(std::string& why) {
    why.clear();
    return true;
  }
  virtual SkillResult navigate(const SkillRequest& request, const Preempted& preempted) = 0;
  virtual SkillResult approach(const SkillRequest& request, const Preempted& preempted) = 0;
  virtual SkillResult grasp(const SkillRequest& request, const Preempted& preempted) = 0;
  virtual SkillResult deliver(const SkillRequest& request, const Preempted& preempted) = 0;
  virtual SkillResult verify(const SkillRequest& request, const Preempted& preempted) = 0;
  /// The arm out to the target: over the container, or over the bin (request.station).
  virtual SkillResult extendArm(const SkillRequest& request, const Preempted& preempted) = 0;
  /// The arm back to its carry pose.
  virtual SkillResult retractArm(const SkillRequest& request, const Preempted& preempted) = 0;
};

/// The primitive of `skill` with these targets (runs_at_station given a station), or
/// nullopt for a skill no profile has.
std::optional<Primitive> primitiveOf(const SkillRoutes& routes, const std::string& skill,
                                     bool has_station);

/// A resolved request, or why the step cannot run.
struct Resolution {
  std::optional<SkillRequest> request;
  std::string error;
};

/// Resolve a plan step: the entity's pose from the latest memory record, the station's from
/// M^s. Unknown skills, entities and stations are refused with a reason.
Resolution resolveStep(const planner::Step& step, const std::vector<planner::MemoryRecord>& records,
                       const memory::StaticMemory& statics, const SkillRoutes& routes);

/// Run a resolved request's primitive on a backend. A preempted skill reports failure
/// kPreempted, whatever the backend said.
SkillResult executeSkill(const SkillRequest& request, SkillBackend& backend,
                         const Preempted& preempted);

/// The navigation goal for reaching `target` from `robot`: `standoff` metres short of it on
/// the line between them, facing the target; from nearer, that means backing off.
planner::Pose2D standoffPose(const Eigen::Vector3d& robot, const Eigen::Vector3d& target,
                             double standoff);

/// A detection in the base frame, as perception/targets carries it.
struct BaseDetection {
  std::string class_name;
  Eigen::Vector2d position;
  /// The yaw of the can's axis in the base frame while it lies on its side; nullopt while it
  /// stands.
  std::optional<double> lying_yaw = std::nullopt;
};
/// The yaw of a can's axis from the orientation of its pose (adm/Observation: the pose's z
/// axis is the can's axis), or nullopt when that axis is nearer vertical than horizontal: the
/// can stands.
std::optional<double> lyingAxisYaw(const Eigen::Quaterniond& orientation);
/// The approach target: the nearest detection of the requested class (of any class when
/// none is requested). nullopt when nothing of that class is in view: a closer can of
/// another class is never taken for it.
std::optional<Eigen::Vector2d> targetOfClass(const std::vector<BaseDetection>& detections,
                                             const std::string& class_name);

/// The detections that may be a container on the floor: those whose map position (the base
/// at `robot`, `robot_yaw` in the map) lies outside every station's footprint. A can seen in a
/// bin was delivered there, and memory refuses it by the same rule (inside_station,
/// StaticMemory::insideStation): the approach and the grasp never take it for their target.
std::vector<BaseDetection> outsideStations(const std::vector<BaseDetection>& detections,
                                           const Eigen::Vector2d& robot, double robot_yaw,
                                           const memory::StaticMemory& statics,
                                           double station_radius);

/// The grasp target from several frames of a standing robot: the mean of the detections of
/// `class_name` within `radius` of the nearest one in the last frame, so that one frame's noise
/// does not put the fingers off the can's axis. nullopt when the last frame has none.
std::optional<Eigen::Vector2d> averagedTarget(const std::vector<std::vector<BaseDetection>>& frames,
                                              const std::string& class_name, double radius);

/// Whether the detections of `class_name` within `radius` of `around` over `frames` show a
/// can lying on its side: when more than half of them lie, the mean yaw of their axes
/// (an axis has no head, so the mean is taken of the doubled angles); otherwise nullopt.
std::optional<double> averagedLyingAxis(const std::vector<std::vector<BaseDetection>>& frames,
                                        const std::string& class_name,
                                        const Eigen::Vector2d& around, double radius);

/// The base's kinematics: an omnidirectional base (the JetRover's mecanum wheels) moves
/// sideways; a differential one (diff_drive_controller's interface) only along its x axis and
/// about z, so it turns to face what it centres on.
enum class BaseKinematics { kOmnidirectional, kDifferential };
/// "omnidirectional" or "differential"; throws std::invalid_argument on anything else.
BaseKinematics baseKinematicsFrom(const std::string& name);

/// One cycle of RGB-D centering so that the target sits `distance` ahead of the base on its x
/// axis, done within `tolerance` on x and y.
struct ApproachCommand {
  double vx = 0.0;
  double vy = 0.0;
  double wz = 0.0;
  bool done = false;
};
/// Omnidirectional: hold yaw and translate; the command is clipped to `max_speed` (m/s).
ApproachCommand approachCommand(const Eigen::Vector2d& target_in_base, double distance, double gain,
                                double max_speed, double tolerance);
/// Differential: turn toward the target at `gain` rad/s per rad of bearing (clipped to
/// `max_turn`), and close the range at `gain` per metre (clipped to `max_speed`) only while the
/// bearing is under kDriveBearing; vy stays 0.
constexpr double kDriveBearing = 0.3;  // rad: beyond it the base turns in place first
ApproachCommand differentialApproachCommand(const Eigen::Vector2d& target_in_base, double distance,
                                            double gain, double max_speed, double max_turn,
                                            double tolerance);

/// A 5-DOF arm of the JetRover's kind: a yaw joint (joint1) at (shoulder_x, 0) in the base
/// frame, three pitch joints (joint2-4) with the shoulder at height shoulder_z, links `upper`
/// and `fore` long, the grasp point `reach` beyond the wrist pitch joint, and a wrist roll
/// (joint5). Every joint within +-joint_limit.
struct ArmGeometry {
  double shoulder_x = 0.10;
  double shoulder_z = 0.16;
  double upper = 0.13;
  double fore = 0.13;
  double reach = 0.08;
  double joint_limit = 2.09;
};

/// Inverse kinematics with the gripper level (pointing away from the base, fingers closing
/// sideways): joint1..joint5 that put the grasp point at `target` (base frame), elbow up.
/// nullopt when the target is out of reach or a joint would pass its limit.
std::optional<std::vector<double>> levelGraspIk(const Eigen::Vector3d& target,
                                                const ArmGeometry& arm);

/// The named arm pose to drive and to look for a can in. A camera on the deck sees past an
/// arm folded back at "carry". A camera on the wrist (the stock JetRover's Dabai) sees only
/// where the arm points it: with the hand empty the arm holds "look" (the gripper pointed at
/// the floor ahead), so the camera sees what the robot drives to, approaches and grasps; with
/// a can in the hand it folds to "carry".
std::string drivingPose(bool camera_on_wrist, bool holding);

/// Inverse kinematics with the gripper pointing straight down, for a can lying on its side:
/// joint1..joint5 that put the grasp point at `target` (base frame), the wrist rolled
/// (joint5) so the fingers close across the can's axis, whose yaw in the base frame is
/// `axis_yaw`. nullopt when the target is out of reach or a joint would pass its limit.
std::optional<std::vector<double>> topGraspIk(const Eigen::Vector3d& target, double axis_yaw,
                                              const ArmGeometry& arm);

/// Where in a bin the next can goes, in map: the slots (x, y in the station's frame, m) are
/// used in turn, so a can is not lowered onto one placed before it. No slots: the centre.
Eigen::Vector2d placeSlot(const std::vector<Eigen::Vector2d>& slots, std::size_t placed_before,
                          const Eigen::Vector2d& station, double station_yaw);

/// How far a ray from `from` along the unit `direction` is still inside the rectangle of
/// half-extents `half` centred on the origin: the exit distance, 0 when it never is.
double lastInside(const Eigen::Vector2d& from, const Eigen::Vector2d& direction,
                  const Eigen::Vector2d& half);

/// The base's front edge as seen from base_frame: `front` m ahead, `width` m across.
struct BaseOutline {
  double front = 0.0;
  double width = 0.0;
};

/// How far ahead of a base facing `base_yaw` the bin's `slot` (map) is placed from: at least
/// `least` (where the arm places best), and far enough that every point of the base's front
/// edge stops `clearance` outside the station's footprint. A slot on the bin's far side
/// would otherwise put the chassis into the near wall.
double placeDistance(const SkillRequest& request, const Eigen::Vector2d& slot, double base_yaw,
                     const BaseOutline& base, double clearance, double least);

/// A map point in the base frame of a robot at `robot` (map) facing `robot_yaw`. The place
/// aligns the base on the slot and aims the arm at it from where the base actually stopped:
/// the navigation goal is met only within its tolerance (3 cm, 0.05 rad in the twin), more
/// than a slot's margin in a bin.
Eigen::Vector2d inBaseFrame(const Eigen::Vector2d& point, const Eigen::Vector2d& robot,
                            double robot_yaw);

/// An occupancy grid as nav_msgs/OccupancyGrid holds it (row-major, -1 unknown, 0-100).
struct OccupancyGrid {
  double resolution = 0.05;
  double origin_x = 0.0;
  double origin_y = 0.0;
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;
};

/// Whether a disc of `radius` around (x, y) touches an occupied (>= threshold) or unknown
/// cell, or leaves the map.
bool discCollides(const OccupancyGrid& grid, double x, double y, double radius,
                  int occupied_threshold = 65);

/// Whether (x, y) is at least `distance` from every point.
bool clearOf(const std::vector<Eigen::Vector2d>& points, double x, double y, double distance);

/// The standoff pose nearest to the direct one whose footprint is free: the direct pose
/// first, then rotated about the target in 30 degree steps. Free is off the map's obstacles
/// and `footprint_radius + container_radius` clear of `containers` (those memory knows on the
/// floor, the target aside: a can lying where the robot would stand stops the base, and
/// move_base plans around it only if the goal is not on it). When no pose is clear of the
/// containers, the map alone decides, as move_base's recovery clears its obstacle layer.
/// nullopt when none is free on the map.
std::optional<planner::Pose2D> freeStandoff(const OccupancyGrid& grid, const Eigen::Vector3d& robot,
                                            const Eigen::Vector3d& target, double standoff,
                                            double footprint_radius,
                                            const std::vector<Eigen::Vector2d>& containers = {},
                                            double container_radius = 0.0);

/// Servo feedback: the latest position of each joint and when it arrived (joint_states).
struct JointReading {
  double position = 0.0;
  double received = 0.0;  ///< when it was measured (its stamp), on the clock of `since`
};
using JointReadings = std::map<std::string, JointReading>;

/// The first joint of `names` that has never reported a position, or nullopt when all have.
std::optional<std::string> firstSilentJoint(const std::vector<std::string>& names,
                                            const JointReadings& readings);

/// Whether every joint of `names` reports a position within `tolerance` of its goal, from a
/// reading received at or after `since` (a reading from before the command proves nothing).
/// Otherwise `why` names the first joint that does not: its position and goal, or that it
/// reported nothing.
bool jointsReached(const std::vector<std::string>& names, const std::vector<double>& goal,
                   const JointReadings& readings, double since, double tolerance, std::string& why);

}  // namespace adm::manipulation
