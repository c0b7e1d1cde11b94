// skill_executor: the ExecuteSkill action server. It resolves each step against the latest
// memory, runs it on the configured backend (sim or jetrover), writes the outcome to memory
// (verified or not, with a reason) and only then finishes the goal.
#include <actionlib/server/simple_action_server.h>
#include <adm/ApplyOutcome.h>
#include <adm/ExecuteSkillAction.h>
#include <adm/GetSnapshot.h>
#include <ros/ros.h>

#include <cstdint>
#include <iostream>
#include <memory>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/ros/messages.hpp"
#include "backends.hpp"

namespace adm::manipulation {

// SkillOutcome.failure carries SkillFailure's numbers as they are.
static_assert(adm::SkillOutcome::NONE == static_cast<int>(SkillFailure::kNone));
static_assert(adm::SkillOutcome::PREEMPTED == static_cast<int>(SkillFailure::kPreempted));
static_assert(adm::SkillOutcome::REFUSED == static_cast<int>(SkillFailure::kRefused));
static_assert(adm::SkillOutcome::NOT_LOCALIZED == static_cast<int>(SkillFailure::kNotLocalized));
static_assert(adm::SkillOutcome::UNAVAILABLE == static_cast<int>(SkillFailure::kUnavailable));
static_assert(adm::SkillOutcome::NAVIGATION_FAILED ==
              static_cast<int>(SkillFailure::kNavigationFailed));
static_assert(adm::SkillOutcome::TARGET_NOT_IN_VIEW ==
              static_cast<int>(SkillFailure::kTargetNotInView));
static_assert(adm::SkillOutcome::TARGET_NOT_CENTRED ==
              static_cast<int>(SkillFailure::kTargetNotCentred));
static_assert(adm::SkillOutcome::OUT_OF_REACH == static_cast<int>(SkillFailure::kOutOfReach));
static_assert(adm::SkillOutcome::ARM_FAILED == static_cast<int>(SkillFailure::kArmFailed));
static_assert(adm::SkillOutcome::GRASP_MISSED == static_cast<int>(SkillFailure::kGraspMissed));
static_assert(adm::SkillOutcome::LOST_IN_TRANSIT == static_cast<int>(SkillFailure::kLostInTransit));
static_assert(adm::SkillOutcome::PLACE_FAILED == static_cast<int>(SkillFailure::kPlaceFailed));

class SkillExecutorNode {
 public:
  SkillExecutorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        server_(
            nh_, "execute_skill", [this](const auto& goal) { execute(goal); }, false) {
    std::string backend = "sim", static_path;
    pnh.param("backend", backend, backend);
    if (!pnh.getParam("static_memory", static_path)) {
      throw memory::MemoryError(
          "skill_executor: parameter `static_memory` (a YAML path) is missing");
    }
    statics_ = memory::loadStaticMemory(static_path);
    std::string skills_path;
    if (!pnh.getParam("skills_file", skills_path)) {
      throw memory::MemoryError(
          "skill_executor: parameter `skills_file` (config/skills.yaml: what each skill runs) "
          "is missing");
    }
    routes_ = skillRoutes(planner::loadSkillProfiles(skills_path));
    if (backend == "sim") {
      backend_ = std::make_unique<SimBackend>(nh_, pnh, statics_);
    } else if (backend == "jetrover") {
      backend_ = std::make_unique<JetroverBackend>(nh_, pnh, statics_);
    } else {
      throw memory::MemoryError("skill_executor: backend must be sim or jetrover, not " + backend);
    }
    snapshot_ = nh_.serviceClient<adm::GetSnapshot>("memory_server/snapshot");
    apply_ = nh_.serviceClient<adm::ApplyOutcome>("memory_server/apply_outcome");
    // Every outcome also goes on a topic: for logs, rqt and bags (replay.launch feeds it to
    // memory). Memory itself takes it through the service, to confirm it before the goal ends.
    executed_pub_ = nh_.advertise<adm::SkillOutcome>("skill_outcomes/executed", 10);
    backend_name_ = backend;
  }

  /// Takes goals once the backend is ready, as move_base waits for its transform before it
  /// starts: a skill sent before the robot is localized would only fail. In the twin the
  /// graph starts under a clock that already runs at many times real time.
  void startWhenReady() {
    std::string why;
    while (ros::ok() && !backend_->ready(why)) {
      ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "executor", "skill_executor waiting: " << why);
      ros::WallDuration(0.02).sleep();
    }
    server_.start();
    ROS_INFO_STREAM_NAMED("executor",
                          "skill_executor ready with the " << backend_name_ << " backend");
  }

 private:
  void execute(const adm::ExecuteSkillGoalConstPtr& goal) {
    const planner::Step step = messages::stepFromMessage(goal->step);

    std::vector<planner::MemoryRecord> records;
    EntityId held = 0;
    adm::GetSnapshot snapshot;
    if (snapshot_.call(snapshot)) {
      const messages::Records snapshot_records =
          messages::recordsFromMessage(snapshot.response.snapshot.records);
      if (snapshot_records.refused > 0) {
        ROS_WARN_THROTTLE(5.0,
                          "skill_executor: ignored %zu memory records with a status "
                          "EntityRecord does not define",
                          snapshot_records.refused);
      }
      for (const auto& [id, r] : snapshot_records.by_id) records.push_back(r);
      held = snapshot_records.held();
    }
    SkillResult result;
    const Resolution resolution = resolveStep(step, records, statics_, routes_);
    if (!resolution.request) {
      result = failed(SkillFailure::kRefused, "refused: " + resolution.error);
    } else {
      adm::ExecuteSkillFeedback feedback;
      feedback.phase = "running";
      server_.publishFeedback(feedback);
      result = executeSkill(*resolution.request, *backend_,
                            [this] { return server_.isPreemptRequested() || !ros::ok(); });
    }
    adm::SkillOutcome outcome;
    outcome.skill = step.skill;
    // A delivery names the bin; the entity it delivers is the one held.
    const bool delivers =
        primitiveOf(routes_, step.skill, !step.station.empty()) == Primitive::kDeliver;
    outcome.entity_id = delivers && step.entity == 0 ? held : step.entity;
    outcome.station_id = step.station;
    outcome.success = result.success;
    outcome.verified = result.verified;
    outcome.failure = static_cast<std::uint8_t>(result.failure);
    outcome.reason = result.reason;
    outcome.stamp = ros::Time::now();
    // Memory first: the planner reads it back as soon as the goal finishes.
    adm::ApplyOutcome apply;
    apply.request.outcome = outcome;
    const bool applied = apply_.call(apply);
    if (!applied) {
      ROS_ERROR_STREAM_NAMED("executor", "memory_server/apply_outcome unavailable: outcome of "
                                             << step.skill << " not written");
    } else if (!apply.response.accepted) {
      ROS_WARN_STREAM_NAMED("executor", "memory refused the outcome of " << step.skill << ": "
                                                                         << apply.response.reason);
    }
    executed_pub_.publish(outcome);
    adm::ExecuteSkillResult action_result;
    action_result.outcome = outcome;
    // The planner takes memory's values from these and the change sets, not from a snapshot.
    action_result.memory_updated = applied;
    action_result.records = apply.response.records;
    if (result.hand_empty && held != 0) {
      action_result.memory_updated &= reportLostGrasp(held, result.reason, action_result.records);
    }
    ROS_INFO_STREAM_NAMED(
        "executor", step.skill << (result.success ? " succeeded: " : " failed: ") << result.reason);
    if (result.failure == SkillFailure::kPreempted) {
      server_.setPreempted(action_result, result.reason);
    } else {
      server_.setSucceeded(action_result, result.reason);
    }
  }

  /// The gripper was found empty while memory holds `held` as grasped: a verified failed
  /// grasp of it tells memory the can is loose again (memory marks it failed). Appends the
  /// records it changed to `records`; false when memory did not take it.
  bool reportLostGrasp(EntityId held, const std::string& why,
                       std::vector<adm::EntityRecord>& records) {
    adm::ApplyOutcome apply;
    apply.request.outcome.skill = "grasp";
    apply.request.outcome.entity_id = held;
    apply.request.outcome.success = false;
    apply.request.outcome.verified = true;
    apply.request.outcome.failure = adm::SkillOutcome::LOST_IN_TRANSIT;
    apply.request.outcome.reason = why;
    apply.request.outcome.stamp = ros::Time::now();
    const bool taken = apply_.call(apply) && apply.response.accepted;
    if (!taken) {
      ROS_ERROR_STREAM_NAMED("executor", "memory did not take the lost grasp of entity " << held);
    }
    executed_pub_.publish(apply.request.outcome);
    records.insert(records.end(), apply.response.records.begin(), apply.response.records.end());
    return taken;
  }

  ros::NodeHandle nh_;
  actionlib::SimpleActionServer<adm::ExecuteSkillAction> server_;
  SkillRoutes routes_;
  memory::StaticMemory statics_;
  std::unique_ptr<SkillBackend> backend_;
  std::string backend_name_;
  ros::ServiceClient snapshot_;
  ros::ServiceClient apply_;
  ros::Publisher executed_pub_;
};

}  // namespace adm::manipulation

int main(int argc, char** argv) {
  ros::init(argc, argv, "skill_executor");
  try {
    adm::manipulation::SkillExecutorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);  // the action callback blocks; subscriptions keep flowing
    spinner.start();
    node.startWhenReady();
    ros::waitForShutdown();
  } catch (const adm::memory::MemoryError& e) {
    ROS_FATAL_STREAM_NAMED("executor", e.what());
    // On the console too, whatever rosconsole is configured to print.
    std::cerr << "skill_executor: refusing to start: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
