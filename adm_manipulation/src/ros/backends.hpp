#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <adm/MemorySnapshot.h>
#include <adm/ObservationArray.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "adm/manipulation/executor.hpp"

namespace adm::manipulation {

/// What both ROS backends share: the robot pose from tf, the map for standoff checks, and
/// RGB-D centering on the perception target topic through cmd_vel.
class RosBackendBase : public SkillBackend {
 public:
  /// `statics`: the stations, whose insides the approach and the grasp never aim at.
  RosBackendBase(ros::NodeHandle& nh, ros::NodeHandle& pnh, memory::StaticMemory statics);
  /// Ready once tf has the robot's pose (map -> base).
  bool ready(std::string& why) override;

 protected:
  bool robotPose(Eigen::Vector3d& position, double& yaw);
  /// The inputs: each malformed one is refused, counted by `reason` and logged with `what`.
  void reject(const std::string& reason, const std::string& what);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onTargets(const adm::ObservationArray::ConstPtr& msg);
  void onRecords(const adm::MemorySnapshot::ConstPtr& msg);
  void fillInputDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// The robot's pose when a frame was taken at `stamp` (the latest one when tf has none
  /// for then); false when tf has none at all.
  bool robotPoseAt(const ros::Time& stamp, Eigen::Vector2d& position, double& yaw);
  /// A collision-free standoff goal for the request's target (entity, station or pose), clear
  /// of the map and of the other containers memory knows on the floor.
  std::optional<planner::Pose2D> goalFor(const SkillRequest& request, Failure& why);
  /// Centre the nearest detection of the requested entity's class `grasp_distance_` ahead:
  /// an omnidirectional base holds its yaw, a differential one turns (approach skill).
  SkillResult centreOnTarget(const SkillRequest& request, const Preempted& preempted);
  /// A target seen in the base frame at `stamp`, in the base frame now: the base moved while
  /// the frame was rendered and processed, and steering on the old position overshoots.
  Eigen::Vector2d targetNow(const Eigen::Vector2d& seen, const ros::Time& stamp);
  /// One cycle of centring `target_in_base` `distance` ahead, for this base's kinematics.
  ApproachCommand approachOn(const Eigen::Vector2d& target_in_base, double distance,
                             double tolerance) const;
  /// One base command on cmd_vel (zero once the approach is done).
  void drive(const ApproachCommand& command);
  /// Whether the latest perception/targets is at most ~target_max_age old. Call under mutex_.
  bool latestIsFresh() const;

  ros::NodeHandle nh_;
  std::string map_frame_ = "map";
  std::string base_frame_ = "base_link";
  double entity_standoff_ = 0.45;
  double station_standoff_ = 0.35;
  double footprint_radius_ = 0.2;
  double grasp_distance_ = 0.35;
  double approach_gain_ = 1.5;
  double approach_speed_ = 0.25;
  double approach_timeout_ = 15.0;
  double approach_max_turn_ = 1.0;  // rad/s, a differential base's turn while centring
  double container_radius_ =
      0.06;  // m a container reaches from its centre: a lying can's half-length
  BaseKinematics base_ = BaseKinematics::kOmnidirectional;
  double target_max_age_ = 0.5;
  double navigation_timeout_ = 60.0;

  memory::StaticMemory statics_;
  /// memory_server's ~station_radius (config/memory.yaml): a point station's footprint.
  double station_radius_ = 0.15;
  /// Inputs refused, by reason (rejected/*), and detections dropped because they lay inside a
  /// station (targets/in_station): on /diagnostics as "skill_executor: inputs". Under mutex_.
  std::map<std::string, std::uint64_t> counters_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diagnostics_timer_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::mutex mutex_;  // guards the latest map and detections
  std::unique_ptr<OccupancyGrid> map_;
  /// Where memory/records puts each container on the floor (retrievable, with a candidate).
  std::vector<std::pair<memory::EntityId, Eigen::Vector2d>> containers_;
  /// perception/targets of the last ~grasp_average_window seconds, oldest first; the latest
  /// is at the back.
  std::deque<std::pair<ros::Time, std::vector<BaseDetection>>> recent_detections_;
  double grasp_average_window_ = 1.0;
  ros::Subscriber map_sub_;
  ros::Subscriber target_sub_;
  ros::Subscriber records_sub_;
  ros::Publisher cmd_vel_pub_;
};

/// Executes against sim_world: goals on sim_world/goal, grasp and place through its services.
class SimBackend : public RosBackendBase {
 public:
  SimBackend(ros::NodeHandle& nh, ros::NodeHandle& pnh, memory::StaticMemory statics);
  SkillResult navigate(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult approach(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult grasp(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult deliver(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult verify(const SkillRequest& request, const Preempted& preempted) override;
  /// sim_world models no arm: these succeed, unverified, and say so.
  SkillResult extendArm(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult retractArm(const SkillRequest& request, const Preempted& preempted) override;

 private:
  SkillResult driveTo(const planner::Pose2D& goal, const Preempted& preempted);
  ros::Publisher goal_pub_;
  ros::Publisher stop_pub_;
  ros::ServiceClient grasp_client_, release_client_, place_client_;
};

/// The arm's way to a can: pre-grasp, then grasp.
struct GraspJoints {
  std::vector<double> pre, at;
  bool from_above = false;  ///< the can lies on its side
};

/// The JetRover: move_base (TEB) for navigation, RGB-D centering for approach, and the
/// arm's joint-trajectory controller and gripper servo for grasp and place.
class JetroverBackend : public RosBackendBase {
 public:
  JetroverBackend(ros::NodeHandle& nh, ros::NodeHandle& pnh, memory::StaticMemory statics);
  /// Ready once localized and every arm joint and the gripper servo have reported.
  bool ready(std::string& why) override;
  SkillResult navigate(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult approach(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult grasp(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult deliver(const SkillRequest& request, const Preempted& preempted) override;
  SkillResult verify(const SkillRequest& request, const Preempted& preempted) override;
  /// ~arm_poses pre_grasp over a container, place over a bin.
  SkillResult extendArm(const SkillRequest& request, const Preempted& preempted) override;
  /// ~arm_poses carry.
  SkillResult retractArm(const SkillRequest& request, const Preempted& preempted) override;

 private:
  SkillResult moveBase(const planner::Pose2D& goal, const Preempted& preempted);
  /// Send one named arm pose from ~arm_poses and wait until joint_states report every arm
  /// joint within ~joint_tolerance of it (~arm_move_time + ~arm_settle_time at most). False
  /// with `why` when a joint does not get there or reports nothing.
  bool armTo(const std::string& pose, const Preempted& preempted, Failure& why);
  /// The same for joint goals computed at run time; `label` names them in `why`.
  bool armToJoints(const std::string& label, const std::vector<double>& goal,
                   const Preempted& preempted, Failure& why);
  /// The requested class's detection (back-projected by onboard_detector, base frame),
  /// averaged over the frames since `since`, and whether it lies on its side; nullopt with
  /// `why` when none is in view.
  std::optional<BaseDetection> seenTarget(const SkillRequest& request, const ros::Time& since,
                                          Failure& why);
  /// The pre-grasp and grasp joints for `target`: with ~arm_geometry, inverse kinematics to
  /// it at ~grasp_height, the pre-grasp ~pre_grasp_back nearer and ~pre_grasp_lift above; a
  /// can that lies on its side from straight above at ~lying_grasp_height (topGraspIk), the
  /// pre-grasp ~pre_grasp_lift above it; without, the fixed ~arm_poses pre_grasp and grasp.
  /// `out_of_reach`: the target was seen, but the arm cannot reach it from here.
  bool graspJoints(const BaseDetection& target, GraspJoints& joints, bool& out_of_reach,
                   Failure& why);
  /// Translate the base, yaw held, until a lying can seen at `target` is
  /// ~lying_grasp_distance ahead, and bring `target` into the base frame where it stopped.
  bool closeInOnLyingCan(BaseDetection& target, const Preempted& preempted, Failure& why);
  /// ~place_slots: a list of [x, y] pairs; anything else refuses the start with a reason.
  static std::vector<Eigen::Vector2d> readSlots(XmlRpc::XmlRpcValue& slots);
  /// Translate the base, yaw held, until `point` (map) is `distance` ahead (within 1 cm).
  bool alignOn(const Eigen::Vector2d& point, double distance, const Preempted& preempted,
               Failure& why);
  /// The place poses: with ~arm_geometry, IK to `slot` (map) from the base's pose now,
  /// ~pre_place_lift above ~place_height and at it; else the fixed `place` pose for both.
  bool placeJoints(const Eigen::Vector2d& slot, std::vector<double>& above, std::vector<double>& at,
                   Failure& why);
  /// Wait `seconds` of ROS time, standing still; false when preempted.
  bool settle(double seconds, const Preempted& preempted, Failure& why);
  /// Command the gripper and give the servo time to move; false with `why` when the servo
  /// has reported no position since the command.
  bool gripper(bool close, const Preempted& preempted, Failure& why);
  double gripperPosition();
  /// Whether the gripper servo reports `goal` within `tolerance`, waiting ~arm_settle_time
  /// for it at most.
  bool gripperReaches(double goal, double tolerance, const Preempted& preempted);
  double now() const { return ros::Time::now().toSec(); }

  std::unique_ptr<actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>> move_base_;
  ros::Publisher arm_pub_;
  ros::Publisher gripper_pub_;
  ros::Subscriber joint_sub_;
  std::vector<std::string> arm_joints_;
  std::map<std::string, std::vector<double>> arm_poses_;
  std::string gripper_joint_ = "r_joint";
  double gripper_open_ = 0.0, gripper_closed_ = 1.5;
  double capture_min_ = 0.3, capture_max_ = 1.3;  ///< servo range that means "closed on a can"
  double arm_move_time_ = 1.5;
  double arm_settle_time_ = 2.0;    ///< after arm_move_time, for the joints to get there
  double joint_tolerance_ = 0.05;   ///< rad
  double release_tolerance_ = 0.2;  ///< servo units from gripper_open_ that count as open
  std::string arm_pose_;            ///< the named pose the joints last reached; empty: unknown
  bool camera_on_wrist_ = false;    ///< ~camera/on_wrist: the grasp camera rides on link4
  /// Whether the gripper servo reads "closed on a can" (within capture_min..capture_max).
  bool holding();
  std::vector<Eigen::Vector2d> place_slots_;  ///< ~place_slots, see placeSlot
  double place_distance_ = 0.35;  ///< m ahead of the base a slot is placed (~station_standoff)
  BaseOutline base_outline_{0.15, 0.22};     ///< the chassis' front edge, for placeDistance
  double place_clearance_ = 0.02;            ///< m between that edge and a bin's footprint
  std::optional<ArmGeometry> arm_geometry_;  ///< ~arm_geometry: run-time IK for the grasp
  double grasp_height_ = 0.06;               ///< m: a standing can's centre
  double lying_grasp_height_ = 0.033;        ///< m: the axis of a can on its side
  double lying_grasp_distance_ = 0.30;       ///< m ahead: the arm reaches 0.36 from above
  double place_height_ = 0.15;               ///< m: the grasp point over a bin (IK place)
  double pre_place_lift_ = 0.08;             ///< m above place_height on the way in
  /// The bin over which the gripper was last told to open without the servo showing it
  /// open in time; the next delivery there reads the servo again before anything else.
  std::optional<std::string> unconfirmed_release_;
  double grasp_settle_ = 0.3;                  ///< s the arm settles at the grasp before closing
  double pre_grasp_back_ = 0.02;               ///< m nearer the base than the grasp point
  double pre_grasp_lift_ = 0.08;               ///< m above it
  std::map<std::string, std::size_t> placed_;  ///< cans this executor released, by station
  JointReadings joints_;                       ///< from joint_states, guarded by mutex_
};

}  // namespace adm::manipulation
