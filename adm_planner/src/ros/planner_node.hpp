#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <adm/AerialSweep.h>
#include <adm/ExecuteSkillAction.h>
#include <adm/MemoryChange.h>
#include <adm/MemorySnapshot.h>
#include <adm/PlannerConfig.h>
#include <adm/RequestPlan.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/completion.hpp"
#include "adm/planner/controller.hpp"
#include "adm/planner/exploration.hpp"
#include "adm/planner/give_up.hpp"
#include "adm/planner/llm_health.hpp"
#include "adm/planner/memory_mirror.hpp"
#include "adm/planner/plan_io.hpp"
#include "adm/planner/planning_session.hpp"
#include "adm/planner/policy.hpp"
#include "adm/planner/query.hpp"
#include "adm/planner/retrieval.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/validator.hpp"

namespace adm::planner {

/// The planning side of Algorithm 1 on ROS: retrieval, query, backend, validation, and
/// dispatch of one skill at a time to the executor's action server.
class PlannerNode {
 public:
  /// Reads parameters and starts all interfaces. Throws memory::MemoryError on bad config.
  PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

 private:
  using ActionClient = actionlib::SimpleActionClient<adm::ExecuteSkillAction>;

  /// The outcome of one planning event.
  struct PlanningResult {
    Plan plan;
    std::string why;
    std::string backend;
  };

  /// A skill's result as actionlib delivered it, waiting for the tick to apply it.
  struct FinishedSkill {
    actionlib::SimpleClientGoalState state{actionlib::SimpleClientGoalState::LOST};
    adm::ExecuteSkillResultConstPtr result;
    Step step;
    std::uint64_t goal_id = 0;
  };

  bool readParameters();
  /// The LiDAR's map (`map`) or what the depth camera saw below the LiDAR's plane
  /// (`perception/low_obstacles`), each kept for the validator's pose check.
  /// Takes a grid in, and its header and info into `meta` if given; one whose data does not
  /// fit its size is refused, and said.
  void onGrid(const nav_msgs::OccupancyGrid::ConstPtr& msg, std::shared_ptr<const FloorMap>* into,
              nav_msgs::OccupancyGrid* meta = nullptr);
  void onChanges(const adm::MemoryChange::ConstPtr& msg);
  void onSweep(const adm::AerialSweep::ConstPtr& msg);
  void onReconfigure(adm::PlannerConfig& config, std::uint32_t level);
  void tick(const ros::TimerEvent& event);
  void publishStatus(const ros::TimerEvent& event);

  /// A snapshot's records through the message layer; counts and warns of those refused.
  /// Call with mutex_ held.
  std::map<EntityId, MemoryRecord> recordsOf(const std::vector<adm::EntityRecord>& msgs);
  /// A snapshot from memory_server into the mirror; releases `lock` during the call. False
  /// (with a log line) when memory_server did not answer.
  bool refreshRecords(std::unique_lock<std::mutex>& lock);
  std::map<EntityId, Status> memoryStatuses() const;
  /// Whether the goal in flight is to be given up: the executor has been gone for
  /// executor_lost_timeout_. The loop is told; the caller stops tracking it without the lock.
  bool abandonLostGoal();
  /// Applies the results actionlib delivered since the last tick, with the records each
  /// carries (a result without them leaves records_ stale).
  void applyFinishedSkills();
  void applyOutcome(const FinishedSkill& finished);
  /// Memory and retrieval's parameters as the completion rule reads them (mutex_ held).
  CompletionInputs completionInputs() const;
  /// The completion rule on the current records (mutex_ held).
  CompletionVerdict judgeCompletion();
  /// Tells the tick monitor what the tick is doing now.
  void setTickPhase(const char* phase);
  void monitorTicks();
  bool robotPose(Eigen::Vector3d& position, double& yaw);
  ExecutionState executionState();
  ValidationContext validationContext(const ExecutionState& state);
  PlanningResult plan(const ExecutionState& state);
  PlanningResult planWithLlm(const Query& query, const ValidationContext& context,
                             const PolicyResult& fallback);
  void markAssigned(EntityId entity, std::unique_lock<std::mutex>& lock);
  enum class LlmCall { kAnswered, kUnavailable, kTimedOut };
  /// llm_client's service, given at most llm_deadline_ seconds. Called without the lock.
  LlmCall callLlm(adm::RequestPlan& srv);
  /// Prepares `step` for the executor (mutex_ held): expectations, counters, goal id.
  adm::ExecuteSkillGoal prepareDispatch(const Step& step);
  /// Sends the goal; called without mutex_ (actionlib's own lock is taken inside).
  void sendGoal(const adm::ExecuteSkillGoal& goal, const Step& step, std::uint64_t goal_id);
  /// actionlib's done callback: it only posts the result. It runs with actionlib's goal
  /// lock held, so taking mutex_ here while the tick holds mutex_ and calls into actionlib
  /// (cancel, send) would deadlock both.
  void onSkillDone(const actionlib::SimpleClientGoalState& state,
                   const adm::ExecuteSkillResultConstPtr& result, const Step& step,
                   std::uint64_t goal_id);
  std::size_t deliveredCount() const;
  /// Records a planning call that asked the LLM; a fallback gets a throttled warning.
  void recordLlmCall(bool fell_back, const std::string& why);
  void fillLlmDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// What holds the mission open, the sweeps counted, and the sweeps refused by reason.
  void fillCompletionDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// (mutex_ held.) The lookout that shows the most floor nobody has seen, from the map and
  /// the camera's and the drone's floor grids; publishes planner/unknown_floor.
  void searchLookout(const Eigen::Vector3d& robot, double now);
  /// (mutex_ held.) While the loop waits for evidence: send the robot to the open lookout.
  void exploreIfWaiting();

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;

  // Configuration (fixed at start).
  std::string map_frame_ = "map";
  std::string robot_frame_ = "base_link";
  std::string llm_service_ = "llm_client/request_plan";
  int expected_entities_ = 0;  ///< a known count, checked against memory, never trusted
  double min_sweep_coverage_ = 0.9;
  bool dry_run_ = false;  ///< replay: plan and decide, but dispatch nothing
  Goal goal_;
  memory::StaticMemory statics_;
  SkillProfile skills_;
  std::unique_ptr<JsonSchema> schema_;  ///< config/plan.schema.json, the template
  bool query_schema_ = true;            ///< send each query's own schema (querySchema) with the ask

  std::mutex mutex_;  // guards everything below
  RetrievalConfig retrieval_;
  std::string backend_ = "policy";
  int max_reasks_ = 2;
  /// Memory's records: a snapshot at each planning decision (and whenever the copy may miss
  /// a change), kept current between them by the records change sets and results carry.
  MemoryMirror mirror_;
  const Records& records_ = mirror_.records();  ///< what the mirror holds, for its readers
  std::unique_ptr<RecedingHorizon> loop_;
  bool planning_ = false;
  bool refreshing_ = false;    ///< a tick's snapshot is on its way (the lock is released)
  std::uint64_t goal_id_ = 0;  ///< the goal whose result we wait for
  ros::Time executor_lost_since_;
  double executor_lost_timeout_ = 5.0;
  double llm_deadline_ = 150.0;  ///< longer than llm_client's own deadline (120 s)
  EntityId assigned_ = 0;
  std::string current_skill_;
  std::string last_decision_;
  ExecutionState last_outcome_;
  std::size_t announced_delivered_ = 0;
  double settled_since_ = 0.0;        ///< since when memory has shown no work left (0: not started)
  std::vector<double> sweep_starts_;  ///< of the complete sweeps since settled_since_
  int sweeps_required_ = 3;
  std::map<std::string, std::uint32_t> rejected_sweeps_;  ///< by reason
  CompletionVerdict completion_{false, "not judged yet"};
  FailureTally failures_{3};  ///< ~max_failures failed skills on one entity give it up
  bool count_warned_ = false;
  // Counters for the status topic.
  std::uint32_t skills_executed_ = 0, planner_calls_ = 0, backend_calls_ = 0, fallbacks_ = 0,
                rejected_plans_ = 0;
  std::uint32_t http_posts_ = 0, http_retries_ = 0;
  std::uint32_t refused_records_ = 0;  ///< memory records with a status we do not know
  std::uint32_t snapshot_calls_ = 0;   ///< memory_server/snapshot calls made
  std::string llm_dialect_;            ///< api and dialect of llm_client's last answer
  std::string last_fallback_reason_;
  LlmHealth llm_health_{/*window=*/60.0, /*warn_period=*/10.0};
  AskTally llm_sessions_;  ///< the LLM's planning sessions: re-asks, first asks taken, latencies
  std::uint32_t last_query_bytes_ = 0, last_exposed_ = 0;
  std::uint64_t context_proxy_total_ = 0, input_tokens_ = 0, output_tokens_ = 0, total_tokens_ = 0;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<ActionClient> executor_;
  std::unique_ptr<dynamic_reconfigure::Server<adm::PlannerConfig>> reconfigure_;
  // Exploration toward the floor nobody has seen (adm/planner/exploration.hpp).
  bool explore_ = true;
  LookoutConfig lookout_config_;
  double lookout_period_ = 2.0;  ///< s between lookout searches
  double next_lookout_search_ = 0.0;
  std::optional<Lookout> open_lookout_;  ///< the last search's, if one is worth the drive
  std::size_t unknown_cells_ = 0;        ///< of the last search
  std::vector<Pose2D> visited_lookouts_;
  std::size_t lookouts_sent_ = 0;
  std::uint32_t disproved_on_the_way_ = 0;  ///< navigations preempted: target disproved
  // The grids, each taken in once per message (onGrid); null until one has come. The
  // validator's pose check holds the map and the low grid of the moment it was made.
  using Grid = std::shared_ptr<const FloorMap>;
  Grid floor_seen_;  ///< perception/floor_seen
  Grid drone_seen_;  ///< aerial/floor_seen
  ros::Subscriber floor_seen_sub_, drone_seen_sub_;
  ros::Publisher unknown_floor_pub_;
  ros::Subscriber map_sub_, low_obstacles_sub_;
  Grid map_;                          ///< /map, the LiDAR's
  nav_msgs::OccupancyGrid map_meta_;  ///< its header and info, no data: planner/unknown_floor's
  Grid low_obstacles_;                ///< what the depth camera saw below the LiDAR's plane
  ros::Subscriber changes_sub_;
  ros::Subscriber sweep_sub_;
  ros::Publisher status_pub_;
  ros::Publisher query_pub_;
  ros::Publisher plan_pub_;
  ros::ServiceClient snapshot_client_;
  ros::ServiceClient assign_client_;
  ros::ServiceClient llm_client_;
  ros::Timer tick_timer_;
  ros::Timer status_timer_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diagnostics_timer_;

  std::mutex finished_mutex_;  ///< a leaf lock: guards finished_ only
  std::vector<FinishedSkill> finished_;

  // The tick monitor: a thread of its own, so that it sees a tick loop that stopped.
  std::atomic<const char*> tick_phase_{"not started"};
  std::atomic<std::int64_t> tick_beat_ns_{0};  ///< steady clock at the last phase change
  double tick_stall_timeout_ = 180.0;          ///< s of wall time in one phase
  std::atomic<bool> stopping_{false};
  std::thread tick_monitor_;
};

}  // namespace adm::planner
