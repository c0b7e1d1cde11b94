#include "backends.hpp"

#include "adm/planner/retrieval.hpp"
#include "adm/planner/ros/messages.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Pose2D.h>
#include <geometry_msgs/Twist.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <trajectory_msgs/JointTrajectory.h>

namespace adm::manipulation {

RosBackendBase::RosBackendBase(ros::NodeHandle& nh, ros::NodeHandle& pnh,
                               memory::StaticMemory statics)
    : nh_(nh), statics_(std::move(statics)), tf_listener_(tf_buffer_) {
  pnh.param("map_frame", map_frame_, map_frame_);
  pnh.param("base_frame", base_frame_, base_frame_);
  pnh.param("entity_standoff", entity_standoff_, entity_standoff_);
  pnh.param("station_standoff", station_standoff_, station_standoff_);
  pnh.param("footprint_radius", footprint_radius_, footprint_radius_);
  pnh.param("grasp_distance", grasp_distance_, grasp_distance_);
  pnh.param("approach_gain", approach_gain_, approach_gain_);
  pnh.param("approach_speed", approach_speed_, approach_speed_);
  pnh.param("approach_timeout", approach_timeout_, approach_timeout_);
  pnh.param("approach_max_turn", approach_max_turn_, approach_max_turn_);
  pnh.param("container_radius", container_radius_, container_radius_);
  // The radius memory judges a point station by: memory_server's own parameter, so that
  // the executor never aims at what memory refuses as inside_station.
  if (!nh_.getParam("memory_server/station_radius", station_radius_)) {
    ROS_WARN_STREAM_NAMED("executor",
                          "no memory_server/station_radius: a point station's "
                          "footprint is taken as "
                              << station_radius_ << " m");
  }
  std::string base = "omnidirectional";
  pnh.param("base", base, base);
  try {
    base_ = baseKinematicsFrom(base);
  } catch (const std::invalid_argument& e) {
    throw memory::MemoryError(std::string("skill_executor: ~") + e.what());
  }
  pnh.param("grasp_average_window", grasp_average_window_, grasp_average_window_);
  pnh.param("target_max_age", target_max_age_, target_max_age_);
  pnh.param("navigation_timeout", navigation_timeout_, navigation_timeout_);
  std::string target_topic = "perception/targets";
  pnh.param("target_topic", target_topic, target_topic);
  map_sub_ = nh_.subscribe("map", 1, &RosBackendBase::onMap, this);
  target_sub_ = nh_.subscribe(target_topic, 10, &RosBackendBase::onTargets, this);
  records_sub_ = nh_.subscribe("memory/records", 1, &RosBackendBase::onRecords, this);
  diagnostics_.setHardwareID("skill_executor");
  diagnostics_.add("inputs", this, &RosBackendBase::fillInputDiagnostics);
  diagnostics_timer_ = nh_.createTimer(ros::Duration(1.0),
                                       [this](const ros::TimerEvent&) { diagnostics_.update(); });
  cmd_vel_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
}

void RosBackendBase::reject(const std::string& reason, const std::string& what) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_["rejected/" + reason];
  }
  ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "executor", what << " (rejected/" << reason << ")");
}

void RosBackendBase::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  const auto& info = msg->info;
  if (!(std::isfinite(info.resolution) && info.resolution > 0.0F) || info.width == 0 ||
      info.height == 0 || !std::isfinite(info.origin.position.x) ||
      !std::isfinite(info.origin.position.y)) {
    reject("bad_map", "map: no positive resolution, no cells or no finite origin; kept the last");
    return;
  }
  if (msg->data.size() != static_cast<std::size_t>(info.width) * info.height) {
    reject("bad_map", "map: " + std::to_string(msg->data.size()) + " cells for " +
                          std::to_string(info.width) + " x " + std::to_string(info.height) +
                          "; kept the last");
    return;
  }
  auto grid = std::make_unique<OccupancyGrid>();
  grid->resolution = info.resolution;
  grid->origin_x = info.origin.position.x;
  grid->origin_y = info.origin.position.y;
  grid->width = static_cast<int>(info.width);
  grid->height = static_cast<int>(info.height);
  grid->data.assign(msg->data.begin(), msg->data.end());
  std::lock_guard<std::mutex> lock(mutex_);
  map_ = std::move(grid);
}

void RosBackendBase::onTargets(const adm::ObservationArray::ConstPtr& msg) {
  std::vector<BaseDetection> detections;
  for (const auto& o : msg->observations) {
    if (o.absent) continue;  // an absence is no target
    const auto& p = o.pose.pose.position;
    const auto& q = o.pose.pose.orientation;
    if (o.pose.header.frame_id != base_frame_) {
      reject("target_frame", "perception/targets: a detection in '" + o.pose.header.frame_id +
                                 "', not " + base_frame_);
      continue;
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(q.w) || !std::isfinite(q.x) ||
        !std::isfinite(q.y) || !std::isfinite(q.z)) {
      reject("target_not_finite", "perception/targets: a detection with a non-finite pose");
      continue;
    }
    detections.push_back({o.class_name, Eigen::Vector2d(p.x, p.y),
                          lyingAxisYaw(Eigen::Quaterniond(q.w, q.x, q.y, q.z))});
  }
  // A can in a bin is never a target: the frame is placed in the map where it was taken.
  Eigen::Vector2d robot;
  double yaw = 0.0;
  const std::size_t seen = detections.size();
  if (robotPoseAt(msg->header.stamp, robot, yaw)) {
    detections = outsideStations(detections, robot, yaw, statics_, station_radius_);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  counters_["targets/in_station"] += seen - detections.size();
  recent_detections_.emplace_back(msg->header.stamp, std::move(detections));
  while (!recent_detections_.empty() &&
         (msg->header.stamp - recent_detections_.front().first).toSec() > grasp_average_window_) {
    recent_detections_.pop_front();
  }
}

void RosBackendBase::onRecords(const adm::MemorySnapshot::ConstPtr& msg) {
  std::vector<std::pair<memory::EntityId, Eigen::Vector2d>> on_the_floor;
  for (const auto& r : msg->records) {
    const auto record = messages::recordFromMessage(r);
    if (!record) {
      reject("record_status", "memory/records: entity " + std::to_string(r.id) +
                                  " has an unknown status " +
                                  std::to_string(static_cast<int>(r.status)) + ": not avoided");
      continue;
    }
    if (planner::isRetrievable(record->status) && r.num_candidates > 0) {
      on_the_floor.emplace_back(record->id, record->position.head<2>());
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  containers_ = std::move(on_the_floor);
}

void RosBackendBase::fillInputDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t rejected = 0;
  for (const auto& [key, n] : counters_) {
    status.add(key, n);
    if (key.rfind("rejected/", 0) == 0) rejected += n;
  }
  if (rejected > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   std::to_string(rejected) + " inputs rejected (rejected/*)");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "every input taken");
  }
}

bool RosBackendBase::robotPose(Eigen::Vector3d& position, double& yaw) {
  try {
    const auto t =
        tf_buffer_.lookupTransform(map_frame_, base_frame_, ros::Time(0), ros::Duration(0.5));
    position = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, 0.0);
    yaw = tf2::getYaw(t.transform.rotation);
    return true;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "executor", "no robot pose: " << e.what());
    return false;
  }
}

bool RosBackendBase::robotPoseAt(const ros::Time& stamp, Eigen::Vector2d& position, double& yaw) {
  for (const ros::Time& when : {stamp, ros::Time(0)}) {
    try {
      const auto t = tf_buffer_.lookupTransform(map_frame_, base_frame_, when);
      position = Eigen::Vector2d(t.transform.translation.x, t.transform.translation.y);
      yaw = tf2::getYaw(t.transform.rotation);
      return true;
    } catch (const tf2::TransformException&) {
      // Not for the frame's stamp (not yet, or too old): the latest pose, then none.
    }
  }
  return false;
}

bool RosBackendBase::ready(std::string& why) {
  std::string error;
  if (tf_buffer_.canTransform(map_frame_, base_frame_, ros::Time(0), &error)) return true;
  why = "no robot pose (" + map_frame_ + " -> " + base_frame_ + "): " + error;
  return false;
}

std::optional<planner::Pose2D> RosBackendBase::goalFor(const SkillRequest& request, Failure& why) {
  if (request.pose) return *request.pose;
  Eigen::Vector3d robot;
  double yaw = 0.0;
  if (!robotPose(robot, yaw)) {
    why = {SkillFailure::kNotLocalized,
           "no robot pose (" + map_frame_ + " -> " + base_frame_ + ")"};
    return std::nullopt;
  }
  const bool to_entity = request.entity != 0 && request.station.empty();
  const Eigen::Vector3d target = to_entity ? request.entity_position : request.station_position;
  const double standoff = to_entity ? entity_standoff_ : station_standoff_;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!map_) return standoffPose(robot, target, standoff);  // no map yet: trust the planner's pose
  std::vector<Eigen::Vector2d> others;  // the containers on the floor, the target aside
  for (const auto& [id, position] : containers_) {
    if (!to_entity || id != request.entity) others.push_back(position);
  }
  const auto goal =
      freeStandoff(*map_, robot, target, standoff, footprint_radius_, others, container_radius_);
  if (!goal) {
    why = {SkillFailure::kNavigationFailed,
           "every standoff pose around the target collides with the map"};
  }
  return goal;
}

Eigen::Vector2d RosBackendBase::targetNow(const Eigen::Vector2d& seen, const ros::Time& stamp) {
  try {
    const auto moved = tf_buffer_.lookupTransform(base_frame_, ros::Time(0), base_frame_, stamp,
                                                  map_frame_, ros::Duration(0.05));
    geometry_msgs::PointStamped then, now;
    then.point.x = seen.x();
    then.point.y = seen.y();
    tf2::doTransform(then, now, moved);
    return {now.point.x, now.point.y};
  } catch (const tf2::TransformException& e) {
    ROS_WARN_STREAM_THROTTLE_NAMED(
        5.0, "executor", "steering on the target as seen (no base motion since): " << e.what());
    return seen;
  }
}

ApproachCommand RosBackendBase::approachOn(const Eigen::Vector2d& target_in_base, double distance,
                                           double tolerance) const {
  if (base_ == BaseKinematics::kDifferential) {
    return differentialApproachCommand(target_in_base, distance, approach_gain_, approach_speed_,
                                       approach_max_turn_, tolerance);
  }
  return approachCommand(target_in_base, distance, approach_gain_, approach_speed_, tolerance);
}

void RosBackendBase::drive(const ApproachCommand& command) {
  geometry_msgs::Twist cmd;  // zero once done
  cmd.linear.x = command.vx;
  cmd.linear.y = command.vy;
  cmd.angular.z = command.wz;
  cmd_vel_pub_.publish(cmd);
}

bool RosBackendBase::latestIsFresh() const {
  return !recent_detections_.empty() &&
         (ros::Time::now() - recent_detections_.back().first).toSec() <= target_max_age_;
}

SkillResult RosBackendBase::centreOnTarget(const SkillRequest& request,
                                           const Preempted& preempted) {
  const ros::Time deadline = ros::Time::now() + ros::Duration(approach_timeout_);
  ros::Rate rate(20.0);
  geometry_msgs::Twist stop;
  bool seen_class = false;
  while (ros::ok() && !preempted() && ros::Time::now() < deadline) {
    std::optional<Eigen::Vector2d> target;
    ros::Time stamp;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (latestIsFresh()) {
        stamp = recent_detections_.back().first;
        target = targetOfClass(recent_detections_.back().second, request.entity_class);
      }
    }
    if (target) target = targetNow(*target, stamp);
    if (!target) {
      cmd_vel_pub_.publish(stop);  // lost sight of the requested class: wait in place
    } else {
      seen_class = true;
      const ApproachCommand c = approachOn(*target, grasp_distance_, 0.02);
      drive(c);
      if (c.done) {
        return succeeded("target centred " + std::to_string(grasp_distance_) + " m ahead");
      }
    }
    rate.sleep();
  }
  cmd_vel_pub_.publish(stop);
  if (preempted()) return failed(SkillFailure::kPreempted, "preempted");
  if (seen_class) return failed(SkillFailure::kTargetNotCentred, "target not centred in time");
  return failed(SkillFailure::kTargetNotInView,
                "no " + request.entity_class + " in view to approach");
}

// ---------------------------------------------------------------------------------------
SimBackend::SimBackend(ros::NodeHandle& nh, ros::NodeHandle& pnh, memory::StaticMemory statics)
    : RosBackendBase(nh, pnh, std::move(statics)) {
  goal_pub_ = nh_.advertise<geometry_msgs::Pose2D>("sim_world/goal", 1);
  stop_pub_ = nh_.advertise<std_msgs::Empty>("sim_world/stop", 1);
  grasp_client_ = nh_.serviceClient<std_srvs::Trigger>("sim_world/grasp");
  release_client_ = nh_.serviceClient<std_srvs::Trigger>("sim_world/release");
  place_client_ = nh_.serviceClient<std_srvs::Trigger>("sim_world/place");
}

SkillResult SimBackend::driveTo(const planner::Pose2D& goal, const Preempted& preempted) {
  geometry_msgs::Pose2D msg;
  msg.x = goal.x;
  msg.y = goal.y;
  msg.theta = goal.yaw;
  const ros::Time deadline = ros::Time::now() + ros::Duration(navigation_timeout_);
  ros::Rate rate(20.0);
  while (ros::ok() && !preempted() && ros::Time::now() < deadline) {
    goal_pub_.publish(msg);
    Eigen::Vector3d p;
    double yaw = 0.0;
    if (robotPose(p, yaw) && std::hypot(p.x() - goal.x, p.y() - goal.y) < 0.05 &&
        std::abs(std::remainder(yaw - goal.yaw, 2 * M_PI)) < 0.08) {
      return succeeded("reached the goal");
    }
    rate.sleep();
  }
  stop_pub_.publish(std_msgs::Empty());
  if (preempted()) return failed(SkillFailure::kPreempted, "preempted");
  return failed(SkillFailure::kNavigationFailed, "navigation timed out");
}

SkillResult SimBackend::navigate(const SkillRequest& request, const Preempted& preempted) {
  Failure why;
  const auto goal = goalFor(request, why);
  if (!goal) return failed(why);
  return driveTo(*goal, preempted);
}

SkillResult SimBackend::approach(const SkillRequest& request, const Preempted& preempted) {
  stop_pub_.publish(std_msgs::Empty());  // hand the base over to cmd_vel
  return centreOnTarget(request, preempted);
}

SkillResult SimBackend::grasp(const SkillRequest& request, const Preempted&) {
  std_srvs::Trigger srv;
  if (!grasp_client_.call(srv))
    return failed(SkillFailure::kUnavailable, "sim_world/grasp unavailable");
  if (!srv.response.success) return failed(SkillFailure::kGraspMissed, srv.response.message, true);
  if (srv.response.message != request.entity_class) {
    release_client_.call(srv);
    return failed(SkillFailure::kGraspMissed,
                  "grasped a " + srv.response.message + ", expected " + request.entity_class, true);
  }
  return succeeded("gripper closed on a " + request.entity_class);
}

SkillResult SimBackend::deliver(const SkillRequest& request, const Preempted& preempted) {
  const SkillResult reached = navigate(request, preempted);
  if (!reached.success) return reached;
  std_srvs::Trigger srv;
  if (!place_client_.call(srv))
    return failed(SkillFailure::kUnavailable, "sim_world/place unavailable");
  return checked(srv.response.success, SkillFailure::kPlaceFailed, srv.response.message,
                 srv.response.message);
}

SkillResult SimBackend::verify(const SkillRequest& request, const Preempted&) {
  Eigen::Vector3d p;
  double yaw = 0.0;
  if (!robotPose(p, yaw)) return failed(SkillFailure::kNotLocalized, "no robot pose");
  const Eigen::Vector3d target =
      request.entity != 0 ? request.entity_position : request.station_position;
  const bool near = (target - p).head<2>().norm() < 1.0;
  return checked(near, SkillFailure::kTargetNotInView, "target in view", "target not in view");
}

SkillResult SimBackend::extendArm(const SkillRequest& request, const Preempted&) {
  return succeeded(
      "sim_world models no arm: extended over " +
          (request.station.empty() ? "entity " + std::to_string(request.entity) : request.station),
      false);
}

SkillResult SimBackend::retractArm(const SkillRequest&, const Preempted&) {
  return succeeded("sim_world models no arm: retracted", false);
}

// ---------------------------------------------------------------------------------------
JetroverBackend::JetroverBackend(ros::NodeHandle& nh, ros::NodeHandle& pnh,
                                 memory::StaticMemory statics)
    : RosBackendBase(nh, pnh, std::move(statics)) {
  std::string move_base = "move_base", arm_topic = "arm_controller/command",
              gripper_topic = "gripper_controller/command";
  pnh.param("move_base_action", move_base, move_base);
  pnh.param("arm_command_topic", arm_topic, arm_topic);
  pnh.param("gripper_command_topic", gripper_topic, gripper_topic);
  pnh.param("arm_joints", arm_joints_, arm_joints_);
  pnh.param("gripper_joint", gripper_joint_, gripper_joint_);
  pnh.param("gripper_open", gripper_open_, gripper_open_);
  pnh.param("gripper_closed", gripper_closed_, gripper_closed_);
  pnh.param("capture_min", capture_min_, capture_min_);
  pnh.param("camera/on_wrist", camera_on_wrist_, camera_on_wrist_);
  pnh.param("capture_max", capture_max_, capture_max_);
  pnh.param("arm_move_time", arm_move_time_, arm_move_time_);
  pnh.param("arm_settle_time", arm_settle_time_, arm_settle_time_);
  pnh.param("joint_tolerance", joint_tolerance_, joint_tolerance_);
  pnh.param("release_tolerance", release_tolerance_, release_tolerance_);
  XmlRpc::XmlRpcValue slots;
  if (pnh.getParam("place_slots", slots)) place_slots_ = readSlots(slots);
  place_distance_ = station_standoff_;
  pnh.param("place_distance", place_distance_, place_distance_);
  pnh.param("base_outline/front", base_outline_.front, base_outline_.front);
  pnh.param("base_outline/width", base_outline_.width, base_outline_.width);
  pnh.param("place_clearance", place_clearance_, place_clearance_);
  pnh.param("grasp_height", grasp_height_, grasp_height_);
  pnh.param("lying_grasp_height", lying_grasp_height_, lying_grasp_height_);
  pnh.param("lying_grasp_distance", lying_grasp_distance_, lying_grasp_distance_);
  pnh.param("grasp_settle", grasp_settle_, grasp_settle_);
  pnh.param("place_height", place_height_, place_height_);
  pnh.param("pre_place_lift", pre_place_lift_, pre_place_lift_);
  pnh.param("pre_grasp_back", pre_grasp_back_, pre_grasp_back_);
  pnh.param("pre_grasp_lift", pre_grasp_lift_, pre_grasp_lift_);
  if (pnh.hasParam("arm_geometry")) {
    ArmGeometry arm;
    pnh.param("arm_geometry/shoulder_x", arm.shoulder_x, arm.shoulder_x);
    pnh.param("arm_geometry/shoulder_z", arm.shoulder_z, arm.shoulder_z);
    pnh.param("arm_geometry/upper", arm.upper, arm.upper);
    pnh.param("arm_geometry/fore", arm.fore, arm.fore);
    pnh.param("arm_geometry/reach", arm.reach, arm.reach);
    pnh.param("arm_geometry/joint_limit", arm.joint_limit, arm.joint_limit);
    arm_geometry_ = arm;
  }
  XmlRpc::XmlRpcValue poses;
  if (pnh.getParam("arm_poses", poses) && poses.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto& [name, values] : poses) {
      std::vector<double> joints;
      for (int i = 0; i < values.size(); ++i) joints.push_back(static_cast<double>(values[i]));
      arm_poses_[name] = joints;
    }
  }
  if (camera_on_wrist_ && !arm_poses_.count(drivingPose(true, false))) {
    throw memory::MemoryError(
        "skill_executor: a camera on the wrist (~camera/on_wrist) needs the arm pose `look` in "
        "~arm_poses: the pose "
        "that points the wrist camera at the floor ahead");
  }
  move_base_ = std::make_unique<actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>>(
      nh_, move_base, true);
  arm_pub_ = nh_.advertise<trajectory_msgs::JointTrajectory>(arm_topic, 1);
  gripper_pub_ = nh_.advertise<std_msgs::Float64>(gripper_topic, 1);
  joint_sub_ = nh_.subscribe<sensor_msgs::JointState>(
      "joint_states", 10, [this](const sensor_msgs::JointState::ConstPtr& msg) {
        // The reading's own stamp, so that one measured before a command, however late it
        // arrives, never confirms that command; the receipt time for an unstamped message.
        const double received = msg->header.stamp.isZero() ? now() : msg->header.stamp.toSec();
        std::lock_guard<std::mutex> lock(mutex_);
        for (std::size_t i = 0; i < msg->name.size() && i < msg->position.size(); ++i) {
          joints_[msg->name[i]] = {msg->position[i], received};
        }
      });
}

bool JetroverBackend::ready(std::string& why) {
  if (!RosBackendBase::ready(why)) return false;
  std::vector<std::string> servos = arm_joints_;
  servos.push_back(gripper_joint_);
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto silent = firstSilentJoint(servos, joints_)) {
    why = "no servo state of " + *silent + " in joint_states";
    return false;
  }
  return true;
}

SkillResult JetroverBackend::moveBase(const planner::Pose2D& goal, const Preempted& preempted) {
  if (!move_base_->waitForServer(ros::Duration(2.0)))
    return failed(SkillFailure::kUnavailable, "move_base is not running");
  move_base_msgs::MoveBaseGoal msg;
  msg.target_pose.header.frame_id = map_frame_;
  msg.target_pose.header.stamp = ros::Time::now();
  msg.target_pose.pose.position.x = goal.x;
  msg.target_pose.pose.position.y = goal.y;
  msg.target_pose.pose.orientation.z = std::sin(goal.yaw / 2);
  msg.target_pose.pose.orientation.w = std::cos(goal.yaw / 2);
  move_base_->sendGoal(msg);
  const ros::Time deadline = ros::Time::now() + ros::Duration(navigation_timeout_);
  while (ros::ok() && !move_base_->waitForResult(ros::Duration(0.1))) {
    if (preempted() || ros::Time::now() > deadline) {
      move_base_->cancelGoal();
      if (preempted()) return failed(SkillFailure::kPreempted, "preempted");
      return failed(SkillFailure::kNavigationFailed, "move_base timed out");
    }
  }
  const auto state = move_base_->getState();
  if (state == actionlib::SimpleClientGoalState::SUCCEEDED)
    return succeeded("move_base reached the goal");
  return failed(SkillFailure::kNavigationFailed,
                "move_base: " + state.toString() + " " + state.getText(), true);
}

SkillResult JetroverBackend::navigate(const SkillRequest& request, const Preempted& preempted) {
  Failure why;
  const auto goal = goalFor(request, why);
  if (!goal) return failed(why);
  // Drive with the arm stowed: a grasp that failed or was preempted may have left it
  // reaching out in front of the base, where it would sweep the floor.
  const std::string stow = drivingPose(camera_on_wrist_, holding());
  if (arm_pose_ != stow && !armTo(stow, preempted, why)) return failed(why, true);
  return moveBase(*goal, preempted);
}

SkillResult JetroverBackend::approach(const SkillRequest& request, const Preempted& preempted) {
  Failure why;
  const std::string look = drivingPose(camera_on_wrist_, false);
  if (camera_on_wrist_ && arm_pose_ != look && !armTo(look, preempted, why)) {
    return failed(why, true);
  }
  return centreOnTarget(request, preempted);
}

bool JetroverBackend::holding() {
  const double servo = gripperPosition();
  return servo > capture_min_ && servo < capture_max_;
}

bool JetroverBackend::armTo(const std::string& pose, const Preempted& preempted, Failure& why) {
  const auto joints = arm_poses_.find(pose);
  if (joints == arm_poses_.end()) {
    why = {SkillFailure::kArmFailed, "arm pose `" + pose + "` is missing"};
    return false;
  }
  return armToJoints(pose, joints->second, preempted, why);
}

bool JetroverBackend::armToJoints(const std::string& pose, const std::vector<double>& goal,
                                  const Preempted& preempted, Failure& why) {
  if (goal.size() != arm_joints_.size()) {
    why = {SkillFailure::kArmFailed, "arm pose `" + pose + "` has the wrong size"};
    return false;
  }
  trajectory_msgs::JointTrajectory trajectory;
  trajectory.joint_names = arm_joints_;
  trajectory_msgs::JointTrajectoryPoint point;
  point.positions = goal;
  point.time_from_start = ros::Duration(arm_move_time_);
  trajectory.points.push_back(point);
  const double since = now();
  arm_pose_.clear();  // unknown until the joints report the new pose
  arm_pub_.publish(trajectory);
  const double deadline = since + arm_move_time_ + arm_settle_time_;
  while (ros::ok()) {
    if (preempted()) {
      why = {SkillFailure::kPreempted, "preempted"};
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (jointsReached(arm_joints_, goal, joints_, since, joint_tolerance_, why.text)) {
        arm_pose_ = pose;
        return true;
      }
    }
    if (now() > deadline) break;
    ros::Duration(0.05).sleep();
  }
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.1f", arm_move_time_ + arm_settle_time_);
  why = {SkillFailure::kArmFailed,
         "arm did not reach " + pose + " within " + limit + " s: " + why.text};
  return false;
}

double JetroverBackend::gripperPosition() {
  std::lock_guard<std::mutex> lock(mutex_);
  return joints_[gripper_joint_].position;
}

bool JetroverBackend::settle(double seconds, const Preempted& preempted, Failure& why) {
  const ros::Time until = ros::Time::now() + ros::Duration(seconds);
  while (ros::ok() && ros::Time::now() < until) {
    if (preempted()) {
      why = {SkillFailure::kPreempted, "preempted"};
      return false;
    }
    ros::Duration(0.05).sleep();
  }
  return true;
}

bool JetroverBackend::gripperReaches(double goal, double tolerance, const Preempted& preempted) {
  // A servo's state arrives with the latency of its driver; give it ~arm_settle_time more.
  const ros::Time until = ros::Time::now() + ros::Duration(arm_settle_time_);
  Failure why;
  while (std::abs(gripperPosition() - goal) >= tolerance) {
    if (ros::Time::now() > until || !settle(0.05, preempted, why)) return false;
  }
  return true;
}

bool JetroverBackend::gripper(bool close, const Preempted& preempted, Failure& why) {
  std_msgs::Float64 command;
  command.data = close ? gripper_closed_ : gripper_open_;
  const double since = now();
  gripper_pub_.publish(command);
  if (!settle(1.0, preempted, why)) return false;  // the servo's travel time
  std::lock_guard<std::mutex> lock(mutex_);
  const auto reading = joints_.find(gripper_joint_);
  if (reading == joints_.end() || reading->second.received < since) {
    why = {SkillFailure::kUnavailable,
           "no gripper servo state (" + gripper_joint_ + " in joint_states) since the command"};
    return false;
  }
  return true;
}

std::optional<BaseDetection> JetroverBackend::seenTarget(const SkillRequest& request,
                                                         const ros::Time& since, Failure& why) {
  std::optional<BaseDetection> target;
  {
    // The frames since `since`: the base stands still while the gripper opens.
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::vector<BaseDetection>> frames;
    for (const auto& [stamp, detections] : recent_detections_)
      if (stamp >= since) frames.push_back(detections);
    const auto position =
        latestIsFresh() ? averagedTarget(frames, request.entity_class, 0.05) : std::nullopt;
    if (position) {
      target = BaseDetection{request.entity_class, *position,
                             averagedLyingAxis(frames, request.entity_class, *position, 0.05)};
    }
  }
  if (!target)
    why = {SkillFailure::kTargetNotInView, "no " + request.entity_class + " in view to grasp"};
  return target;
}

bool JetroverBackend::graspJoints(const BaseDetection& target, GraspJoints& joints,
                                  bool& out_of_reach, Failure& why) {
  out_of_reach = false;
  if (!arm_geometry_) {
    const auto fixed_pre = arm_poses_.find("pre_grasp"), fixed_at = arm_poses_.find("grasp");
    if (fixed_pre == arm_poses_.end() || fixed_at == arm_poses_.end()) {
      why = {SkillFailure::kArmFailed,
             "arm poses `pre_grasp` and `grasp` are missing, and there is no ~arm_geometry"};
      return false;
    }
    joints = {fixed_pre->second, fixed_at->second, false};
    return true;
  }
  std::optional<std::vector<double>> pre_joints, at_joints;
  Eigen::Vector3d grasp_point;
  if (target.lying_yaw) {
    // A can on its side is too low and too long for the level grasp: the fingers come down
    // on it from straight above and close across its axis.
    grasp_point = Eigen::Vector3d(target.position.x(), target.position.y(), lying_grasp_height_);
    pre_joints = topGraspIk(grasp_point + Eigen::Vector3d(0.0, 0.0, pre_grasp_lift_),
                            *target.lying_yaw, *arm_geometry_);
    at_joints = topGraspIk(grasp_point, *target.lying_yaw, *arm_geometry_);
  } else {
    grasp_point = Eigen::Vector3d(target.position.x(), target.position.y(), grasp_height_);
    const Eigen::Vector2d outward =
        (target.position - Eigen::Vector2d(arm_geometry_->shoulder_x, 0.0)).normalized();
    const Eigen::Vector3d pre_point(grasp_point.x() - pre_grasp_back_ * outward.x(),
                                    grasp_point.y() - pre_grasp_back_ * outward.y(),
                                    grasp_point.z() + pre_grasp_lift_);
    pre_joints = levelGraspIk(pre_point, *arm_geometry_);
    at_joints = levelGraspIk(grasp_point, *arm_geometry_);
  }
  if (!pre_joints || !at_joints) {
    char where[64];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", grasp_point.x(), grasp_point.y(),
                  grasp_point.z());
    why = {SkillFailure::kOutOfReach,
           "the " + target.class_name + " at " + where + " is out of the arm's reach"};
    out_of_reach = true;
    return false;
  }
  joints = {*pre_joints, *at_joints, target.lying_yaw.has_value()};
  return true;
}

bool JetroverBackend::closeInOnLyingCan(BaseDetection& target, const Preempted& preempted,
                                        Failure& why) {
  Eigen::Vector3d robot;
  double yaw = 0.0;
  if (!robotPose(robot, yaw)) {
    why = {SkillFailure::kNotLocalized,
           "no robot pose (" + map_frame_ + " -> " + base_frame_ + ") to close in on the can"};
    return false;
  }
  const Eigen::Vector2d in_map = robot.head<2>() + Eigen::Rotation2Dd(yaw) * target.position;
  const double axis_in_map = *target.lying_yaw + yaw;
  // The pose is read once the base has come to rest: it coasts on after the last command.
  if (!alignOn(in_map, lying_grasp_distance_, preempted, why) || !settle(0.3, preempted, why) ||
      !robotPose(robot, yaw)) {
    why.text = "closing in on the lying " + target.class_name + ": " + why.text;
    return false;
  }
  target.position = inBaseFrame(in_map, robot.head<2>(), yaw);
  target.lying_yaw = axis_in_map - yaw;
  return true;
}

std::vector<Eigen::Vector2d> JetroverBackend::readSlots(XmlRpc::XmlRpcValue& slots) {
  const auto number = [](XmlRpc::XmlRpcValue& v) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      return static_cast<double>(static_cast<int>(v));
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
    throw memory::MemoryError("skill_executor: ~place_slots holds a value that is not a number");
  };
  if (slots.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    throw memory::MemoryError("skill_executor: ~place_slots must be a list of [x, y] pairs");
  }
  std::vector<Eigen::Vector2d> read;
  for (int i = 0; i < slots.size(); ++i) {
    if (slots[i].getType() != XmlRpc::XmlRpcValue::TypeArray || slots[i].size() != 2) {
      throw memory::MemoryError("skill_executor: ~place_slots entry " + std::to_string(i) +
                                " is not an [x, y] pair");
    }
    const Eigen::Vector2d slot(number(slots[i][0]), number(slots[i][1]));
    if (!slot.allFinite()) {
      throw memory::MemoryError("skill_executor: ~place_slots entry " + std::to_string(i) +
                                " is not finite");
    }
    read.push_back(slot);
  }
  return read;
}

bool JetroverBackend::alignOn(const Eigen::Vector2d& point, double distance,
                              const Preempted& preempted, Failure& why) {
  const ros::Time deadline = ros::Time::now() + ros::Duration(approach_timeout_);
  ros::Rate rate(20.0);
  geometry_msgs::Twist stop;
  Eigen::Vector2d seen = Eigen::Vector2d::Constant(std::nan(""));  // the point, base frame
  while (ros::ok() && ros::Time::now() < deadline) {
    if (preempted()) {
      cmd_vel_pub_.publish(stop);
      why = {SkillFailure::kPreempted, "preempted"};
      return false;
    }
    Eigen::Vector3d robot;
    double yaw = 0.0;
    if (!robotPose(robot, yaw)) {
      cmd_vel_pub_.publish(stop);
      why = {SkillFailure::kNotLocalized,
             "no robot pose (" + map_frame_ + " -> " + base_frame_ + ") to align on"};
      return false;
    }
    seen = inBaseFrame(point, robot.head<2>(), yaw);
    const ApproachCommand c = approachOn(seen, distance, 0.01);
    drive(c);
    if (c.done) return true;
    rate.sleep();
  }
  cmd_vel_pub_.publish(stop);
  char text[160];
  std::snprintf(text, sizeof text,
                "the base did not align in time: the point last at (%.3f, %.3f) in the base "
                "frame, wanted (%.3f, 0) within 0.01",
                seen.x(), seen.y(), distance);
  why = {SkillFailure::kNavigationFailed, text};
  return false;
}

bool JetroverBackend::placeJoints(const Eigen::Vector2d& slot, std::vector<double>& above,
                                  std::vector<double>& at, Failure& why) {
  if (!arm_geometry_) {
    const auto fixed = arm_poses_.find("place");
    if (fixed == arm_poses_.end()) {
      why = {SkillFailure::kArmFailed,
             "arm pose `place` is missing, and there is no ~arm_geometry"};
      return false;
    }
    above = at = fixed->second;
    return true;
  }
  Eigen::Vector3d robot;
  double yaw = 0.0;
  if (!robotPose(robot, yaw)) {
    why = {SkillFailure::kNotLocalized,
           "no robot pose (" + map_frame_ + " -> " + base_frame_ + ") to place from"};
    return false;
  }
  const Eigen::Vector2d in_base = inBaseFrame(slot, robot.head<2>(), yaw);
  ROS_INFO_STREAM_NAMED("executor", "deliver: the slot is at ("
                                        << in_base.x() << ", " << in_base.y()
                                        << ") in the base frame, the base at (" << robot.x() << ", "
                                        << robot.y() << ", yaw " << yaw << ")");
  const auto over = levelGraspIk(
      Eigen::Vector3d(in_base.x(), in_base.y(), place_height_ + pre_place_lift_), *arm_geometry_);
  const auto solved =
      levelGraspIk(Eigen::Vector3d(in_base.x(), in_base.y(), place_height_), *arm_geometry_);
  if (!over || !solved) {
    char where[64];
    std::snprintf(where, sizeof where, "(%.3f, %.3f)", in_base.x(), in_base.y());
    why = {SkillFailure::kOutOfReach, std::string("the bin's slot at ") + where +
                                          " in the base frame is out of the arm's reach"};
    return false;
  }
  above = *over;
  at = *solved;
  return true;
}

SkillResult JetroverBackend::grasp(const SkillRequest& request, const Preempted& preempted) {
  Failure why;
  GraspJoints joints;
  bool out_of_reach = false;
  const ros::Time since = ros::Time::now();
  if (!gripper(false, preempted, why)) return failed(why);
  // The fixed poses of an arm without ~arm_geometry aim at no detection.
  BaseDetection target{request.entity_class, Eigen::Vector2d::Zero()};
  if (arm_geometry_) {
    const auto seen = seenTarget(request, since, why);
    if (!seen) return failed(why);
    target = *seen;
  }
  if (target.lying_yaw) {
    // From above the arm reaches less far than level, and nearer than the camera sees the
    // floor: the base closes in on the can's seen position by odometry, yaw held.
    ROS_INFO_STREAM_NAMED("executor", "grasp: the " << request.entity_class
                                                    << " lies on its side, axis at yaw "
                                                    << *target.lying_yaw
                                                    << " in the base frame; grasping from above");
    if (!closeInOnLyingCan(target, preempted, why)) return failed(why);
  }
  if (!graspJoints(target, joints, out_of_reach, why)) {
    if (!out_of_reach || target.lying_yaw) return failed(why);
    // The base came to rest nearer or farther than the arm reaches (it coasts on after the
    // approach's last command): centre on the can once more and solve from the new frames.
    ROS_INFO_STREAM_NAMED("executor", "grasp: " << why.text << "; centring on it again");
    const SkillResult centred = centreOnTarget(request, preempted);
    if (!centred.success) {
      return failed(centred.failure, why.text + "; centring again: " + centred.reason);
    }
    const ros::Time again = ros::Time::now();
    if (!settle(grasp_average_window_, preempted, why)) return failed(why);
    const auto seen = seenTarget(request, again, why);
    if (!seen) return failed(why);
    target = *seen;
    if (!graspJoints(target, joints, out_of_reach, why)) return failed(why);
  }
  // The arm counts as there within ~joint_tolerance; it closes that last gap before the
  // fingers close, or they close off the can's axis.
  if (!armToJoints("pre_grasp", joints.pre, preempted, why) ||
      !armToJoints("grasp", joints.at, preempted, why) || !settle(grasp_settle_, preempted, why) ||
      !gripper(true, preempted, why)) {
    return failed(why);
  }
  // The servo, read at the lift's end, says whether the can came along. A lift that stops
  // short fails the skill only when the hand is empty: with the can held, the next navigation
  // stows the arm first (and fails if it cannot).
  // A can taken from above comes straight up first: swung towards carry from the floor, the
  // wrist would drive its end into the floor and twist it in the fingers.
  const bool lifted = (!joints.from_above || armToJoints("lift", joints.pre, preempted, why)) &&
                      armTo("carry", preempted, why);
  const double servo = gripperPosition();
  const bool captured = servo > capture_min_ && servo < capture_max_;
  if (!lifted && !captured) return failed(why);
  char aimed[96] = "";
  if (arm_geometry_) {
    std::snprintf(aimed, sizeof aimed, " (aimed at (%.3f, %.3f) in the base frame%s)",
                  target.position.x(), target.position.y(),
                  joints.from_above ? ", from above: it lay on its side" : "");
  }
  const std::string after = lifted ? "" : "; the lift stopped short: " + why.text;
  return checked(captured, SkillFailure::kGraspMissed,
                 "gripper servo stopped on the can" + std::string(aimed) + after,
                 "gripper closed on nothing" + std::string(aimed) + after);
}

SkillResult JetroverBackend::extendArm(const SkillRequest& request, const Preempted& preempted) {
  const std::string pose = request.station.empty() ? "pre_grasp" : "place";
  Failure why;
  if (!armTo(pose, preempted, why)) return failed(why, true);
  return succeeded("arm at " + pose);
}

SkillResult JetroverBackend::retractArm(const SkillRequest&, const Preempted& preempted) {
  Failure why;
  if (!armTo("carry", preempted, why)) return failed(why, true);
  return succeeded("arm at carry");
}

SkillResult JetroverBackend::deliver(const SkillRequest& request, const Preempted& preempted) {
  // The can goes to the bin's next slot: the base stands off from the bin, then moves so the
  // slot is ~place_distance ahead, and the arm aims at the slot from where the base stopped.
  const Eigen::Vector2d slot = placeSlot(place_slots_, placed_[request.station],
                                         request.station_position.head<2>(), request.station_yaw);
  ROS_INFO_STREAM_NAMED("executor", "deliver: can " << placed_[request.station] + 1 << " of "
                                                    << request.station << " at (" << slot.x()
                                                    << ", " << slot.y() << ")");
  if (unconfirmed_release_ == request.station &&
      std::abs(gripperPosition() - gripper_open_) < release_tolerance_) {
    // The servo's state came late: it shows now that the last release over this bin opened.
    unconfirmed_release_.reset();
    ++placed_[request.station];
    return succeeded("the gripper servo shows that it opened over " + request.station +
                     " at the last delivery: the can went in then");
  }
  const SkillResult reached = navigate(request, preempted);
  if (!reached.success) return reached;
  Failure why;
  // The can goes in over the walls, then down to ~place_height: swung in at that height
  // straight from carry, the can would brush the near wall and shift in the fingers.
  std::vector<double> above, place;
  // The base faces the slot from outside the bin's footprint: a far slot is placed from
  // further back than place_distance (placeDistance).
  Eigen::Vector3d robot;
  double yaw = 0.0;
  if (!robotPose(robot, yaw)) {
    return failed(SkillFailure::kNotLocalized,
                  "no robot pose (" + map_frame_ + " -> " + base_frame_ + ") to place from");
  }
  const double distance =
      placeDistance(request, slot, yaw, base_outline_, place_clearance_, place_distance_);
  // The pose for the IK is read once the base has come to rest (as for a lying can).
  if (!alignOn(slot, distance, preempted, why) || !settle(0.3, preempted, why) ||
      !placeJoints(slot, above, place, why) ||
      !armToJoints("over the bin", above, preempted, why)) {
    return failed(why);
  }
  std::string lowered;
  if (!armToJoints("place", place, preempted, why)) {
    if (preempted()) return failed(why);
    // Something in the bin (a can that did not land on its slot) stops this one on its way
    // down. It is over the bin's inside already: it is let go of from where it stopped.
    lowered = "; let go of where it stopped on its way down (" + why.text + ")";
  }
  // The servo stops short of closed only while a can is between the fingers.
  const double servo = gripperPosition();
  if (!(servo > capture_min_ && servo < capture_max_)) {
    SkillResult lost = failed(SkillFailure::kLostInTransit,
                              "the can was lost in transit (gripper servo at " +
                                  std::to_string(servo) + ", closed on nothing)",
                              true);
    lost.hand_empty = true;
    return lost;
  }
  if (!gripper(false, preempted, why)) return failed(why);
  // Once the servo shows the gripper open over the bin, the can is in: an arm that then does
  // not get back to carry fails the next navigation (which stows it first), not this delivery.
  const bool released = gripperReaches(gripper_open_, release_tolerance_, preempted);
  if (released) {
    ++placed_[request.station];
    unconfirmed_release_.reset();
  } else {
    unconfirmed_release_ = request.station;
  }
  // Straight up out of the bin first: swung back from low in the bin, the open fingers would
  // catch the top of the can they let go of and tip it out over the near wall.
  const bool back =
      armToJoints("over the bin", above, preempted, why) && armTo("carry", preempted, why);
  const std::string after = back ? "" : "; the arm did not get back to carry: " + why.text;
  return checked(released, SkillFailure::kPlaceFailed,
                 "gripper opened over the bin" + lowered + after,
                 "gripper did not open" + lowered + after);
}

SkillResult JetroverBackend::verify(const SkillRequest& request, const Preempted& preempted) {
  const SkillResult seen = centreOnTarget(request, preempted);
  if (!seen.success) return failed(seen.failure, seen.reason, true);
  return succeeded("target seen by the RGB-D camera");
}

}  // namespace adm::manipulation
