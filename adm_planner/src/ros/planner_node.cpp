#include "planner_node.hpp"

#include <adm/GetSnapshot.h>
#include <adm/MarkAssigned.h>
#include <adm/Plan.h>
#include <adm/PlannerStatus.h>
#include <adm/RequestPlan.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <thread>

#include "adm/planner/llm_transport.hpp"
#include "adm/planner/planning_session.hpp"
#include "adm/planner/policy.hpp"
#include "adm/planner/ros/messages.hpp"
#include "adm/planner/stale_visits.hpp"

namespace adm::planner {
namespace {

std::optional<Field> fieldFromName(const std::string& name) {
  for (const Field f :
       {Field::kClass, Field::kPose, Field::kStatus, Field::kConfidence, Field::kSource}) {
    if (name == memory::toString(f)) return f;
  }
  return std::nullopt;
}

/// A grid, or no grid (empty) before one has come.
const FloorMap& gridOrNone(const std::shared_ptr<const FloorMap>& grid) {
  static const FloorMap none;
  return grid ? *grid : none;
}

std::int64_t steadyNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Marks the tick as between ticks when it returns, whichever way it returns.
class TickPhaseGuard {
 public:
  explicit TickPhaseGuard(std::function<void(const char*)> set) : set_(std::move(set)) {}
  ~TickPhaseGuard() { set_("between ticks"); }
  TickPhaseGuard(const TickPhaseGuard&) = delete;
  TickPhaseGuard& operator=(const TickPhaseGuard&) = delete;

 private:
  std::function<void(const char*)> set_;
};

}  // namespace

PlannerNode::PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  if (!readParameters()) throw memory::MemoryError("planner: invalid parameters (see log)");
  loop_ = std::make_unique<RecedingHorizon>(skills_);
  double watchdog = 15.0;
  pnh_.param("watchdog_timeout", watchdog, watchdog);
  loop_->setWatchdog(watchdog);
  double in_flight_timeout = 150.0;
  pnh_.param("in_flight_timeout", in_flight_timeout, in_flight_timeout);
  loop_->setInFlightTimeout(in_flight_timeout);
  pnh_.param("executor_lost_timeout", executor_lost_timeout_, executor_lost_timeout_);
  pnh_.param("llm_deadline", llm_deadline_, llm_deadline_);
  tick_stall_timeout_ = llm_deadline_ + 30.0;  // planning may hold the tick for llm_deadline_
  pnh_.param("tick_stall_timeout", tick_stall_timeout_, tick_stall_timeout_);

  executor_ = std::make_unique<ActionClient>(nh_, "execute_skill", true);
  map_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
      "map", 1,
      [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) { onGrid(msg, &map_, &map_meta_); });
  low_obstacles_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
      "perception/low_obstacles", 1,
      [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) { onGrid(msg, &low_obstacles_); });
  floor_seen_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
      "perception/floor_seen", 1,
      [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) { onGrid(msg, &floor_seen_); });
  drone_seen_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
      "aerial/floor_seen", 1,
      [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) { onGrid(msg, &drone_seen_); });
  unknown_floor_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("planner/unknown_floor", 1, true);
  changes_sub_ = nh_.subscribe("memory/changes", 100, &PlannerNode::onChanges, this);
  sweep_sub_ = nh_.subscribe("aerial/sweeps", 10, &PlannerNode::onSweep, this);
  status_pub_ = nh_.advertise<adm::PlannerStatus>("planner/status", 10, true);
  query_pub_ = nh_.advertise<std_msgs::String>("planner/query", 1, true);
  plan_pub_ = nh_.advertise<adm::Plan>("planner/plan", 1, true);
  snapshot_client_ = nh_.serviceClient<adm::GetSnapshot>("memory_server/snapshot");
  assign_client_ = nh_.serviceClient<adm::MarkAssigned>("memory_server/mark_assigned");
  llm_client_ = nh_.serviceClient<adm::RequestPlan>(llm_service_);

  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<adm::PlannerConfig>>(pnh_);
  reconfigure_->setCallback(
      [this](adm::PlannerConfig& config, std::uint32_t level) { onReconfigure(config, level); });

  double rate = 10.0;
  pnh_.param("tick_rate", rate, rate);
  tick_timer_ = nh_.createTimer(ros::Duration(1.0 / rate), &PlannerNode::tick, this);
  status_timer_ = nh_.createTimer(ros::Duration(1.0), &PlannerNode::publishStatus, this);
  diagnostics_.setHardwareID("adm_planner");
  diagnostics_.add("llm", this, &PlannerNode::fillLlmDiagnostics);
  diagnostics_.add("completion", this, &PlannerNode::fillCompletionDiagnostics);
  diagnostics_timer_ = nh_.createTimer(ros::Duration(1.0),
                                       [this](const ros::TimerEvent&) { diagnostics_.update(); });
  tick_beat_ns_ = steadyNanoseconds();
  tick_monitor_ = std::thread([this] { monitorTicks(); });
  ROS_INFO_STREAM_NAMED("planner", "planner ready: backend " << backend_ << ", K " << retrieval_.k
                                                             << ", skills " << skills_.name());
}

PlannerNode::~PlannerNode() {
  stopping_ = true;
  if (tick_monitor_.joinable()) tick_monitor_.join();
}

void PlannerNode::setTickPhase(const char* phase) {
  tick_phase_ = phase;
  tick_beat_ns_ = steadyNanoseconds();
}

void PlannerNode::monitorTicks() {
  // Wall time: a tick loop that stopped stops ROS timers too, diagnostics among them, so
  // this thread says it itself.
  while (!stopping_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const double stuck = static_cast<double>(steadyNanoseconds() - tick_beat_ns_) * 1e-9;
    if (stuck > tick_stall_timeout_) {
      ROS_ERROR_STREAM_THROTTLE_NAMED(10.0, "planner",
                                      "watchdog: the tick loop has not moved for "
                                          << stuck << " s (last: " << tick_phase_ << ")");
    }
  }
}

bool PlannerNode::readParameters() {
  std::string static_path, skills_path, schema_path, profile = "default";
  bool ok = true;
  if (!pnh_.getParam("static_memory", static_path)) {
    ROS_ERROR_NAMED("planner", "Could not read parameter `static_memory` (a YAML path).");
    ok = false;
  }
  if (!pnh_.getParam("skills_file", skills_path)) {
    ROS_ERROR_NAMED("planner", "Could not read parameter `skills_file` (config/skills.yaml).");
    ok = false;
  }
  if (!pnh_.getParam("plan_schema", schema_path)) {
    ROS_ERROR_NAMED("planner", "Could not read parameter `plan_schema` (config/plan.schema.json).");
    ok = false;
  }
  if (!ok) return false;
  pnh_.param("skill_profile", profile, profile);
  pnh_.param("map_frame", map_frame_, map_frame_);
  pnh_.param("robot_frame", robot_frame_, robot_frame_);
  pnh_.param("llm_service", llm_service_, llm_service_);
  pnh_.param("expected_entities", expected_entities_, expected_entities_);
  pnh_.param("min_sweep_coverage", min_sweep_coverage_, min_sweep_coverage_);
  pnh_.param("sweeps_required", sweeps_required_, sweeps_required_);
  pnh_.param("dry_run", dry_run_, dry_run_);
  int max_failures = 3;
  pnh_.param("max_failures", max_failures, max_failures);
  failures_ = FailureTally(max_failures);
  pnh_.param("explore", explore_, explore_);
  pnh_.param("explore/period", lookout_period_, lookout_period_);
  pnh_.param("explore/footprint_radius", lookout_config_.footprint_radius,
             lookout_config_.footprint_radius);
  pnh_.param("explore/view_near", lookout_config_.view_near, lookout_config_.view_near);
  pnh_.param("explore/view_far", lookout_config_.view_far, lookout_config_.view_far);
  pnh_.param("explore/half_fov", lookout_config_.half_fov, lookout_config_.half_fov);
  pnh_.param("explore/candidate_step", lookout_config_.candidate_step,
             lookout_config_.candidate_step);
  pnh_.param("explore/min_unknown_cells", lookout_config_.min_unknown_cells,
             lookout_config_.min_unknown_cells);
  pnh_.param("query_schema", query_schema_, query_schema_);
  // Beta is the memory's own: the planner decays memory_server's records with the horizon
  // memory_server decays them with (config/memory.yaml), read from its namespace.
  if (!nh_.getParam("memory_server/decay_horizon", retrieval_.decay_horizon) ||
      !(retrieval_.decay_horizon > 0.0)) {
    ROS_ERROR_STREAM_NAMED(
        "planner",
        "memory_server/decay_horizon is "
            << (nh_.hasParam("memory_server/decay_horizon") ? "not a positive number" : "not set")
            << ": the planner decays the records with the "
               "memory's own horizon (launch memory.launch first)");
    return false;
  }
  pnh_.param("use_distance", retrieval_.use_distance, retrieval_.use_distance);
  pnh_.param("goal", goal_.text, goal_.text);
  pnh_.param("completion", goal_.completion, goal_.completion);

  statics_ = memory::loadStaticMemory(static_path);
  const auto profiles = loadSkillProfiles(skills_path);
  const auto found = profiles.find(profile);
  if (found == profiles.end()) {
    ROS_ERROR_STREAM_NAMED("planner",
                           "skill_profile `" << profile << "` is not in " << skills_path);
    return false;
  }
  skills_ = found->second;
  schema_ = std::make_unique<JsonSchema>(JsonSchema::load(schema_path));
  return true;
}

void PlannerNode::onReconfigure(adm::PlannerConfig& config, std::uint32_t) {
  std::lock_guard<std::mutex> lock(mutex_);
  retrieval_.k = static_cast<std::size_t>(config.k);
  retrieval_.sigma_min = config.sigma_min;
  backend_ = config.backend;
  max_reasks_ = config.max_reasks;
  ROS_INFO_STREAM_NAMED("planner", "reconfigured: backend " << backend_ << ", K " << config.k
                                                            << ", sigma_min " << config.sigma_min);
}

void PlannerNode::onGrid(const nav_msgs::OccupancyGrid::ConstPtr& msg, Grid* into,
                         nav_msgs::OccupancyGrid* meta) {
  if (msg->data.size() != static_cast<std::size_t>(msg->info.width) * msg->info.height ||
      !(msg->info.resolution > 0.0)) {
    ROS_WARN_THROTTLE_NAMED(5.0, "planner", "ignoring a map whose size does not match its data");
    return;
  }
  auto grid = std::make_shared<FloorMap>();
  grid->resolution = msg->info.resolution;
  grid->origin = Eigen::Vector2d(msg->info.origin.position.x, msg->info.origin.position.y);
  grid->width = static_cast<int>(msg->info.width);
  grid->height = static_cast<int>(msg->info.height);
  grid->data = msg->data;
  std::lock_guard<std::mutex> lock(mutex_);
  *into = std::move(grid);
  if (meta != nullptr) {
    meta->header = msg->header;
    meta->info = msg->info;
  }
}

std::map<EntityId, MemoryRecord> PlannerNode::recordsOf(
    const std::vector<adm::EntityRecord>& msgs) {
  messages::Records records = messages::recordsFromMessage(msgs);
  if (records.refused > 0) {
    refused_records_ += records.refused;
    ROS_WARN_THROTTLE_NAMED(5.0, "planner",
                            "ignored %zu memory records with a status EntityRecord does not "
                            "define (a memory_server of another version?)",
                            records.refused);
  }
  return std::move(records.by_id);
}

bool PlannerNode::refreshRecords(std::unique_lock<std::mutex>& lock) {
  ++snapshot_calls_;
  mirror_.beginSnapshot();
  adm::GetSnapshot srv;
  lock.unlock();  // a slow memory_server must not freeze the status or the callbacks
  const bool answered = snapshot_client_.call(srv);
  lock.lock();
  if (!answered) {
    mirror_.abandonSnapshot();
    ROS_WARN_THROTTLE_NAMED(5.0, "planner", "memory_server/snapshot unavailable");
    return false;
  }
  mirror_.takeSnapshot(recordsOf(srv.response.snapshot.records), srv.response.snapshot.change_seq);
  return true;
}

std::map<EntityId, Status> PlannerNode::memoryStatuses() const {
  std::map<EntityId, Status> statuses;
  for (const auto& [id, r] : records_) statuses[id] = r.status;
  return statuses;
}

void PlannerNode::onChanges(const adm::MemoryChange::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<FieldChange> changes;
  for (const auto& c : msg->changes) {
    if (const auto field = fieldFromName(c.field)) changes.push_back({c.entity_id, *field});
  }
  // The change set carries the values it changed to: the plan is judged on them. A gap in
  // the numbering (a lost change set) makes the mirror stale.
  const bool was_stale = mirror_.stale();
  mirror_.takeChangeSet(msg->seq, recordsOf(msg->records));
  if (mirror_.stale() && !was_stale) {
    ROS_WARN_STREAM_NAMED("planner", "memory change set " << msg->seq
                                                          << " does not follow the last one: the "
                                                             "next decision reads a snapshot");
  }
  MemoryView view;
  view.sigma_min = retrieval_.sigma_min;
  const double now = ros::Time::now().toSec();
  for (const auto& [id, r] : records_) {
    view.status[id] = r.status;
    view.confidence[id] = decayedConfidence(r, now, retrieval_.decay_horizon);
  }
  view.held = heldEntityOf(records_);
  loop_->onChanges(changes, view);
}

void PlannerNode::onSweep(const adm::AerialSweep::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string rejected;
  if (!std::isfinite(msg->coverage) || msg->coverage < 0.0f || msg->coverage > 1.0f) {
    rejected = "coverage_out_of_range";
  } else if (msg->started.isZero() || msg->started > msg->header.stamp) {
    rejected = "bad_times";
  }
  if (!rejected.empty()) {
    ++rejected_sweeps_[rejected];
    ROS_WARN_STREAM_THROTTLE_NAMED(
        5.0, "planner", "aerial sweep refused (" << rejected << "): coverage " << msg->coverage);
    return;
  }
  if (msg->coverage < min_sweep_coverage_) return;  // a partial sweep proves no absence
  sweep_starts_.push_back(msg->started.toSec());
}

CompletionInputs PlannerNode::completionInputs() const {
  CompletionInputs in;
  for (const auto& [id, r] : records_) in.records.push_back(r);
  in.now = ros::Time::now().toSec();
  in.sigma_min = retrieval_.sigma_min;
  in.decay_horizon = retrieval_.decay_horizon;
  return in;
}

CompletionVerdict PlannerNode::judgeCompletion() {
  CompletionInputs in = completionInputs();
  in.settled_since = settled_since_;
  in.sweep_starts = sweep_starts_;
  in.sweeps_required = sweeps_required_;
  in.expected_entities = expected_entities_;
  for (const auto& [id, why] : failures_.givenUp()) {
    const auto record = records_.find(id);
    if (record != records_.end() && record->second.status != Status::kDelivered) {
      in.given_up[id] = why;
    }
  }
  if (open_lookout_) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "floor nobody has seen: %d cells in view of a lookout at (%.2f, %.2f)",
                  open_lookout_->unknown_cells, open_lookout_->pose.x, open_lookout_->pose.y);
    in.unexplored = text;
  }
  const std::string warning = unexpectedCountWarning(in, statics_);
  if (!warning.empty() && !count_warned_) {
    count_warned_ = true;
    ROS_WARN_STREAM_NAMED("planner", warning);
  }
  if (!workLeft(in, statics_).empty()) {
    // Work left now: only sweeps begun after this moment can vouch that none is left.
    settled_since_ = in.now;
    sweep_starts_.clear();
  }
  return missionCompletion(in, statics_);
}

bool PlannerNode::robotPose(Eigen::Vector3d& position, double& yaw) {
  try {
    const auto t = tf_buffer_.lookupTransform(map_frame_, robot_frame_, ros::Time(0));
    position = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y,
                               t.transform.translation.z);
    yaw = tf2::getYaw(t.transform.rotation);
    return true;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_STREAM_THROTTLE_NAMED(
        5.0, "planner",
        "No robot pose (" << map_frame_ << " -> " << robot_frame_ << "): " << e.what());
    return false;
  }
}

ExecutionState PlannerNode::executionState() {
  ExecutionState state = last_outcome_;
  robotPose(state.robot_position, state.robot_yaw);
  state.held = heldEntityOf(records_);
  const auto held = records_.find(state.held);
  state.held_class = held != records_.end() ? held->second.class_name : "";
  return state;
}

ValidationContext PlannerNode::validationContext(const ExecutionState& state) {
  ValidationContext context;
  context.skills = &skills_;
  context.statics = &statics_;
  context.records = records_;
  context.state = state;
  context.now = ros::Time::now().toSec();
  context.sigma_min = retrieval_.sigma_min;
  context.decay_horizon = retrieval_.decay_horizon;
  if (map_ || low_obstacles_) {
    // A pose the robot cannot stand on (standableAt) is not a place to drive to.
    context.traversable = [map = map_, low = low_obstacles_](double x, double y) {
      return standableAt(gridOrNone(map), gridOrNone(low), x, y);
    };
  }
  return context;
}

std::size_t PlannerNode::deliveredCount() const {
  std::size_t n = 0;
  for (const auto& [id, r] : records_) n += r.status == Status::kDelivered ? 1 : 0;
  return n;
}

// Lock order: the tick never calls into actionlib with mutex_ held, and actionlib's
// callbacks never take mutex_ (onSkillDone), so neither waits on the other.
void PlannerNode::tick(const ros::TimerEvent&) {
  TickPhaseGuard guard([this](const char* phase) { setTickPhase(phase); });
  setTickPhase("applying skill results");
  applyFinishedSkills();
  setTickPhase("deciding");
  const bool connected = dry_run_ || executor_->isServerConnected();
  std::unique_lock<std::mutex> lock(mutex_);
  if (planning_ || refreshing_) return;
  Eigen::Vector3d position;
  double yaw = 0.0;
  if (!robotPose(position, yaw)) return;
  const double now = ros::Time::now().toSec();
  if (settled_since_ == 0.0) settled_since_ = now;  // the mission's start
  if (!connected) {
    ROS_WARN_THROTTLE_NAMED(5.0, "planner", "Waiting for the execute_skill action server");
    if (abandonLostGoal()) {
      lock.unlock();
      executor_->stopTrackingGoal();
    }
    return;
  }
  executor_lost_since_ = ros::Time();
  if (mirror_.stale()) {
    refreshing_ = true;
    setTickPhase("reading a memory snapshot");
    const bool fresh = refreshRecords(lock);
    refreshing_ = false;
    if (!fresh) return;  // no decision on records that may miss a change
  }
  // The search goes over the map's cells: only while exploring is what the robot would do.
  if (explore_ && now >= next_lookout_search_ && loop_->waitingForEvidence()) {
    searchLookout(position, now);
  }
  completion_ = judgeCompletion();
  loop_->setComplete(completion_.complete || completion_.ended);
  exploreIfWaiting();
  const Decision decision = loop_->decide(now);
  if (decision.action == Decision::Action::kReplan && decision.reason == ReplanReason::kWatchdog) {
    ROS_WARN_STREAM_NAMED("planner", "watchdog: " << decision.why);
  }
  if (decision.action != Decision::Action::kWait) {
    last_decision_ = std::string(toString(decision.action)) + ": " + decision.why;
  }
  switch (decision.action) {
    case Decision::Action::kWait:
      return;
    case Decision::Action::kDone:
      current_skill_.clear();
      if (completion_.complete) {
        ROS_INFO_STREAM_ONCE_NAMED("planner", "mission complete: " << completion_.why);
      } else {
        ROS_WARN_STREAM_ONCE_NAMED("planner", "mission ended: " << completion_.why);
      }
      return;
    case Decision::Action::kPreempt: {
      ROS_INFO_STREAM_NAMED("planner", "preempting " << current_skill_ << ": " << decision.why);
      const SkillSignature* skill = skills_.find(loop_->next().skill);
      if (skill != nullptr && disprovedOnTheWay(skill->runs, loop_->next().entity, records_,
                                                ros::Time::now().toSec(), retrieval_)) {
        ++disproved_on_the_way_;
      }
      if (dry_run_) {
        loop_->onOutcome(false, "preempted (dry run)");
        return;
      }
      // The goal may have finished already: then its result is the one outcome, and the
      // cancel is a no-op on the server.
      lock.unlock();
      setTickPhase("cancelling the goal in flight");
      executor_->cancelGoal();
      return;
    }
    case Decision::Action::kAbandon: {
      ROS_WARN_STREAM_NAMED("planner", "watchdog: " << decision.why << " (in_flight_timeout): "
                                                    << current_skill_ << " given up");
      ++goal_id_;  // a result that comes after all is ignored
      current_skill_.clear();
      loop_->onOutcome(false, decision.why);
      loop_->retireExpectations(memoryStatuses());
      if (dry_run_) return;
      lock.unlock();
      setTickPhase("giving up the goal in flight");
      executor_->cancelGoal();
      executor_->stopTrackingGoal();
      return;
    }
    case Decision::Action::kDispatch: {
      // Recheck the remaining plan against the latest memory before committing its head.
      // Every way out either sends the goal or tells the loop that nothing is in flight.
      if (loop_->remaining().empty()) {
        loop_->dispatchAborted("the plan was dropped during the recheck");
        loop_->retireExpectations(memoryStatuses());
        return;
      }
      const auto violations = validatePlan(loop_->remaining(), validationContext(executionState()));
      if (!violations.empty()) {
        const std::string why = "recheck: " + joinReasons(describe(violations, loop_->remaining()));
        ROS_WARN_STREAM_NAMED("planner", "not dispatching " << loop_->next().skill << ": " << why);
        loop_->dispatchAborted(why);
        loop_->retireExpectations(memoryStatuses());
        return;
      }
      const Step step = loop_->next();
      const adm::ExecuteSkillGoal goal = prepareDispatch(step);
      if (dry_run_) return;  // the step stays in flight until a change preempts it
      const std::uint64_t goal_id = goal_id_;
      lock.unlock();
      setTickPhase("sending a goal");
      sendGoal(goal, step, goal_id);
      return;
    }
    case Decision::Action::kReplan:
      break;
  }

  ROS_INFO_STREAM_NAMED("planner",
                        "planning (" << toString(decision.reason) << "): " << decision.why);
  ++planner_calls_;
  planning_ = true;
  setTickPhase("planning");
  refreshRecords(lock);
  const ExecutionState state = executionState();
  lock.unlock();  // the backend may take seconds; memory updates keep flowing meanwhile
  PlanningResult result = plan(state);
  lock.lock();
  planning_ = false;
  if (result.plan.empty()) {
    ROS_WARN_STREAM_NAMED("planner", "no plan: " << result.why);
    loop_->planRejected(result.why);
    return;
  }
  adm::Plan msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = map_frame_;
  msg.backend = result.backend;
  for (const auto& step : result.plan) msg.steps.push_back(messages::toMessage(step));
  plan_pub_.publish(msg);
  ROS_INFO_STREAM_NAMED("planner", "plan of " << result.plan.size() << " steps from "
                                              << result.backend << ": " << result.why);
  loop_->setPlan(result.plan);
  for (const auto& step : result.plan) {
    const SkillSignature* skill = skills_.find(step.skill);
    if (skill != nullptr && skill->effect == Effect::kPick) {
      planning_ = true;  // no dispatch before memory shows the assignment
      markAssigned(step.entity, lock);
      planning_ = false;
      break;
    }
  }
}

PlannerNode::PlanningResult PlannerNode::plan(const ExecutionState& state) {
  std::vector<MemoryRecord> all, terminal;
  ValidationContext context;
  RetrievalConfig retrieval;
  std::string backend;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, r] : records_) {
      if (!failures_.givenUp(id)) all.push_back(r);  // never planned again
      if (r.status == Status::kDelivered) terminal.push_back(r);
    }
    context = validationContext(state);
    retrieval = retrieval_;
    backend = backend_;
  }
  const auto retrieved = retrieve(all, state.robot_position, context.now, retrieval);
  const Query query = buildQuery(goal_, state, statics_, skills_, retrieved, terminal);
  std_msgs::String debug;
  debug.data = query.text;
  query_pub_.publish(debug);
  const PolicyResult policy = nearestConfidenceWeighted(retrieved, statics_, state);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_query_bytes_ = static_cast<std::uint32_t>(query.text.size());
    last_exposed_ = static_cast<std::uint32_t>(query.exposed());
    context_proxy_total_ += query.proxy();
  }
  if (retrieved.empty() && state.held == 0) {
    // Nothing to plan over: asking a backend would only cost tokens. Wait for evidence.
    return {{}, "no retrievable entity and nothing held", backend};
  }
  if (backend == "policy") {
    std::lock_guard<std::mutex> lock(mutex_);
    ++backend_calls_;
    if (policy.plan.empty()) return {{}, policy.rationale, "policy"};
    const auto violations = validatePlan(policy.plan, context);
    if (!violations.empty()) {
      ++rejected_plans_;
      return {
          {}, "policy plan rejected: " + joinReasons(describe(violations, policy.plan)), "policy"};
    }
    return {policy.plan, policy.rationale, "policy"};
  }
  return planWithLlm(query, context, policy);
}

PlannerNode::PlanningResult PlannerNode::planWithLlm(const Query& query,
                                                     const ValidationContext& context,
                                                     const PolicyResult& fallback) {
  SessionSettings settings;
  settings.plan_template = &schema_->document();
  settings.query_schema = query_schema_;
  std::string backend;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    settings.max_reasks = max_reasks_;
    backend = backend_;
  }
  // One ask through llm_client, which asks once per call: the session owns the re-ask budget.
  const AskFn ask = [&](const std::string& query_text, const std::vector<std::string>& feedback,
                        const JsonSchema&, const std::string& schema_json) {
    adm::RequestPlan srv;
    srv.request.backend = backend;
    srv.request.query_json = query_text;
    srv.request.feedback = feedback;
    if (query_schema_) srv.request.schema_json = schema_json;
    const LlmCall called = callLlm(srv);
    std::lock_guard<std::mutex> lock(mutex_);
    ++backend_calls_;
    AskAnswer answer;
    if (called != LlmCall::kAnswered) {
      answer.answered = false;
      answer.errors = {called == LlmCall::kTimedOut
                           ? llm_service_ + " did not answer within llm_deadline " +
                                 std::to_string(llm_deadline_) + " s"
                           : llm_service_ + " unavailable"};
      return answer;
    }
    input_tokens_ += srv.response.input_tokens;
    output_tokens_ += srv.response.output_tokens;
    total_tokens_ += srv.response.total_tokens;
    http_posts_ += srv.response.posts;
    http_retries_ += srv.response.retries;
    if (!srv.response.api.empty()) llm_dialect_ = srv.response.api + " " + srv.response.dialect;
    answer.success = srv.response.success;
    answer.plan_json = srv.response.plan_json;
    answer.errors = srv.response.errors;
    answer.failure = srv.response.failure;
    answer.latency = srv.response.latency;
    return answer;
  };
  const SessionOutcome outcome = runPlanningSession(query, context, settings, ask);
  std::lock_guard<std::mutex> lock(mutex_);
  llm_sessions_.add(outcome);
  rejected_plans_ += outcome.rejected_plans;
  if (outcome.accepted) {
    recordLlmCall(false, "");
    return {outcome.plan, outcome.rationale, backend};
  }
  const std::string& why = outcome.why;
  ROS_DEBUG_STREAM_NAMED("planner", "LLM planning call fell back: " << why);
  ++fallbacks_;
  recordLlmCall(true, why);
  if (fallback.plan.empty()) return {{}, "fallback: " + fallback.rationale, "policy (fallback)"};
  const auto violations = validatePlan(fallback.plan, context);
  if (!violations.empty()) {
    return {{},
            "fallback rejected: " + joinReasons(describe(violations, fallback.plan)),
            "policy (fallback)"};
  }
  return {fallback.plan, "fallback after: " + why, "policy (fallback)"};
}

void PlannerNode::searchLookout(const Eigen::Vector3d& robot, double now) {
  next_lookout_search_ = now + lookout_period_;
  open_lookout_.reset();
  unknown_cells_ = 0;
  // Only where the camera maps the floor: without its grid, nothing is known to be unseen.
  if (!map_ || !floor_seen_) return;
  const FloorMap unknown = lookedAt(unknownFloor(*map_, *floor_seen_, gridOrNone(drone_seen_)),
                                    visited_lookouts_, lookout_config_);
  unknown_cells_ =
      static_cast<std::size_t>(std::count(unknown.data.begin(), unknown.data.end(), -1));
  // Where the low obstacles are, the robot cannot stand either.
  open_lookout_ = chooseLookout(withLowObstacles(*map_, gridOrNone(low_obstacles_)), unknown,
                                robot.head<2>(), lookout_config_);
  if (unknown_floor_pub_.getNumSubscribers() > 0) {
    nav_msgs::OccupancyGrid msg = map_meta_;  // unknownFloor is on the map's own cells
    msg.header.stamp = ros::Time::now();
    msg.data = unknown.data;
    unknown_floor_pub_.publish(msg);
  }
}

void PlannerNode::exploreIfWaiting() {
  if (!explore_ || !open_lookout_ || !loop_->waitingForEvidence() || completion_.complete) return;
  if (executionState().held != 0) return;  // what is held goes to its bin, not exploring
  const Step lookout{"navigate", 0, "", open_lookout_->pose};
  const auto violations = validatePlan({lookout}, validationContext(executionState()));
  if (!violations.empty()) {
    ROS_WARN_STREAM_NAMED("planner",
                          "lookout refused: " << joinReasons(describe(violations, {lookout})));
    visited_lookouts_.push_back(open_lookout_->pose);
    open_lookout_.reset();
    next_lookout_search_ = 0.0;
    return;
  }
  if (!loop_->explore(lookout)) return;
  ++lookouts_sent_;
  ROS_INFO_NAMED("planner",
                 "exploring: the lookout (%.2f, %.2f, %.2f rad) shows %d cells of floor nobody "
                 "has seen, %.2f m away",
                 open_lookout_->pose.x, open_lookout_->pose.y, open_lookout_->pose.yaw,
                 open_lookout_->unknown_cells, open_lookout_->distance);
}

void PlannerNode::recordLlmCall(bool fell_back, const std::string& why) {
  if (fell_back) last_fallback_reason_ = why;
  if (llm_health_.record(ros::WallTime::now().toSec(), fell_back)) {
    ROS_WARN_STREAM_NAMED("planner", "LLM call fell back to the policy ("
                                         << llm_health_.suppressedBefore()
                                         << " more since the last warning): " << why);
  }
}

void PlannerNode::fillCompletionDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool refused = !rejected_sweeps_.empty();
  status.summary(
      refused ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK,
      (completion_.complete ? "complete: " : "open: ") + completion_.why);
  status.add("sweeps since memory showed no work left", sweep_starts_.size());
  status.add("sweeps required", sweeps_required_);
  status.add("entities given up", failures_.givenUp().size());
  status.add("lookouts sent", lookouts_sent_);
  status.add("lookouts visited", visited_lookouts_.size());
  status.add("unknown floor cells", unknown_cells_);
  status.add("memory records refused (unknown status)", refused_records_);
  status.add("memory snapshots", snapshot_calls_);
  for (const auto& [reason, count] : rejected_sweeps_) {
    status.add("rejected sweeps/" + reason, count);
  }
}

void PlannerNode::fillLlmDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::WallTime::now().toSec();
  const std::size_t calls = llm_health_.callsInWindow(now);
  const std::size_t fallbacks = llm_health_.fallbacksInWindow(now);
  switch (llm_health_.level(now)) {
    case LlmHealth::Level::kIdle:
      status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     backend_ == "policy" ? "backend policy: no LLM" : "no LLM call in 60 s");
      break;
    case LlmHealth::Level::kOk:
      status.summaryf(diagnostic_msgs::DiagnosticStatus::OK,
                      "%zu LLM calls in 60 s, none fell back", calls);
      break;
    case LlmHealth::Level::kWarn:
      status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                      "%zu of %zu LLM calls in 60 s fell back to the policy", fallbacks, calls);
      break;
    case LlmHealth::Level::kError:
      status.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                      "every LLM call in 60 s (%zu) fell back to the policy: %s", calls,
                      last_fallback_reason_.c_str());
      break;
  }
  status.add("backend", backend_);
  status.add("api and dialect", llm_dialect_.empty() ? "(none yet)" : llm_dialect_);
  status.add("planner calls", planner_calls_);
  status.add("asks", backend_calls_);
  status.add("re-asks", llm_sessions_.reasks);
  status.add("http posts", http_posts_);
  status.add("http retries", http_retries_);
  status.add("fallbacks", fallbacks_);
  status.add("LLM sessions", llm_sessions_.sessions);
  status.add("first asks accepted", llm_sessions_.first_ask_accepted);
  status.add("ask latency p50 [s]", llm_sessions_.latencyAt(0.5));
  status.add("ask latency p95 [s]", llm_sessions_.latencyAt(0.95));
  status.add("last fallback reason", last_fallback_reason_);
}

PlannerNode::LlmCall PlannerNode::callLlm(adm::RequestPlan& srv) {
  // roscpp service calls have no timeout: the call runs on a thread of its own, which is
  // left to finish by itself if the deadline passes (llm_client's own deadline ends it).
  struct Shared {
    std::mutex mutex;
    std::condition_variable done;
    bool finished = false;
    bool ok = false;
    adm::RequestPlan srv;
  };
  auto shared = std::make_shared<Shared>();
  shared->srv = srv;
  ros::ServiceClient client = llm_client_;
  std::thread([shared, client]() mutable {
    const bool ok = client.call(shared->srv);
    std::lock_guard<std::mutex> lock(shared->mutex);
    shared->ok = ok;
    shared->finished = true;
    shared->done.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(shared->mutex);
  const bool finished = shared->done.wait_for(lock, std::chrono::duration<double>(llm_deadline_),
                                              [&shared] { return shared->finished; });
  if (!finished) return LlmCall::kTimedOut;
  srv = shared->srv;
  return shared->ok ? LlmCall::kAnswered : LlmCall::kUnavailable;
}

void PlannerNode::markAssigned(EntityId entity, std::unique_lock<std::mutex>& lock) {
  if (entity == assigned_) return;
  const EntityId previous = assigned_;
  const bool release_previous = previous != 0 && records_.count(previous) &&
                                records_.at(previous).status == Status::kAssigned;
  // The expectations come first: the change sets may arrive before the calls return.
  if (release_previous) loop_->expectStatus(previous, Status::kObserved);
  loop_->expectStatus(entity, Status::kAssigned);
  assigned_ = entity;
  lock.unlock();
  adm::MarkAssigned srv;
  if (release_previous) {
    srv.request.entity_ids = {previous};
    srv.request.assigned = false;
    assign_client_.call(srv);
  }
  srv.request.entity_ids = {entity};
  srv.request.assigned = true;
  const bool called = assign_client_.call(srv);
  lock.lock();
  if (!called || !srv.response.success) {
    ROS_WARN_STREAM_NAMED("planner", "mark_assigned " << entity << " refused: "
                                                      << (called ? srv.response.message
                                                                 : "memory_server unavailable"));
  }
}

adm::ExecuteSkillGoal PlannerNode::prepareDispatch(const Step& step) {
  const EntityId held = heldEntityOf(records_);
  loop_->expectOutcomesOf(step, held);
  adm::ExecuteSkillGoal goal;
  goal.step = messages::toMessage(boundToHeld(step, skills_, held));
  current_skill_ = step.skill;
  ROS_INFO_STREAM_NAMED("planner", "dispatch " << step.skill << " entity " << step.entity
                                               << " station " << step.station);
  if (!dry_run_) ++goal_id_;
  return goal;
}

void PlannerNode::sendGoal(const adm::ExecuteSkillGoal& goal, const Step& step,
                           std::uint64_t goal_id) {
  executor_->sendGoal(goal, [this, step, goal_id](const actionlib::SimpleClientGoalState& state,
                                                  const adm::ExecuteSkillResultConstPtr& result) {
    onSkillDone(state, result, step, goal_id);
  });
}

bool PlannerNode::abandonLostGoal() {
  if (!loop_->inFlight() || dry_run_) return false;
  const ros::Time now = ros::Time::now();
  if (executor_lost_since_.isZero()) executor_lost_since_ = now;
  if ((now - executor_lost_since_).toSec() < executor_lost_timeout_) return false;
  // The executor died with our goal: no result will ever come for it.
  ++goal_id_;  // a late callback of the abandoned goal is ignored
  ROS_WARN_STREAM_NAMED("planner", current_skill_ << " lost: the executor has been gone for "
                                                  << executor_lost_timeout_ << " s");
  current_skill_.clear();
  loop_->onOutcome(false, "the executor went away during the skill");
  loop_->retireExpectations(memoryStatuses());
  return true;
}

void PlannerNode::onSkillDone(const actionlib::SimpleClientGoalState& state,
                              const adm::ExecuteSkillResultConstPtr& result, const Step& step,
                              std::uint64_t goal_id) {
  std::lock_guard<std::mutex> lock(finished_mutex_);
  finished_.push_back({state, result, step, goal_id});
}

void PlannerNode::applyFinishedSkills() {
  std::vector<FinishedSkill> finished;
  {
    std::lock_guard<std::mutex> lock(finished_mutex_);
    finished.swap(finished_);
  }
  if (finished.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& f : finished) {
    // The executor wrote the outcome to memory before finishing its goal, and the result
    // carries what it changed: the change set that says so may come after the result.
    mirror_.takeResult(f.result && f.result->memory_updated,
                       f.result ? recordsOf(f.result->records) : Records{});
    applyOutcome(f);
  }
}

void PlannerNode::applyOutcome(const FinishedSkill& finished) {
  if (finished.goal_id != goal_id_) return;  // abandoned as lost or given up
  const auto& state = finished.state;
  const auto& result = finished.result;
  const Step& step = finished.step;
  const bool success =
      state == actionlib::SimpleClientGoalState::SUCCEEDED && result && result->outcome.success;
  const std::string reason = result ? result->outcome.reason : state.toString();
  ++skills_executed_;
  last_outcome_.last_skill = step.skill;
  last_outcome_.last_entity = step.entity;
  last_outcome_.last_station = step.station;
  last_outcome_.last_success = success;
  current_skill_.clear();
  ROS_INFO_STREAM_NAMED(
      "planner", step.skill << (success ? " succeeded" : " failed: ") << (success ? "" : reason));
  if (loop_->exploring()) {
    // Looked from there, or found no way there: either way not a lookout again. A lookout
    // preempted by evidence on the way stays one.
    if (state != actionlib::SimpleClientGoalState::PREEMPTED && step.pose) {
      visited_lookouts_.push_back(*step.pose);
    }
    next_lookout_search_ = 0.0;
  }
  const bool exploring = loop_->exploring();
  loop_->onOutcome(success, step.skill + " failed: " + reason);
  loop_->retireExpectations(memoryStatuses());
  const SkillSignature* skill = skills_.find(step.skill);
  if (!exploring && state != actionlib::SimpleClientGoalState::PREEMPTED && skill != nullptr &&
      FailureTally::countsAgainstTheEntity(skill->runs)) {
    const bool picked = success && skill->effect == Effect::kPick;
    if (failures_.record(step.entity, success, picked, step.skill + " failed: " + reason)) {
      ROS_WARN_STREAM_NAMED("planner", "giving up entity " << step.entity << ": "
                                                           << failures_.givenUp().at(step.entity));
    }
  }
  const std::size_t delivered = deliveredCount();
  if (delivered != announced_delivered_) {
    announced_delivered_ = delivered;
    ROS_INFO_STREAM_NAMED("planner", "delivered " << delivered);
  }
}

void PlannerNode::publishStatus(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  adm::PlannerStatus msg;
  msg.header.stamp = ros::Time::now();
  msg.state = planning_                 ? "planning"
              : !current_skill_.empty() ? "executing"
              : completion_.complete    ? "done"
              : completion_.ended       ? "ended"
                                        : "waiting";
  msg.completion = completion_.why;
  msg.delivered = static_cast<std::uint32_t>(deliveredCount());
  msg.total = static_cast<std::uint32_t>(containersKnown(completionInputs(), statics_));
  msg.skills_executed = skills_executed_;
  msg.disproved_on_the_way = disproved_on_the_way_;
  msg.planner_calls = planner_calls_;
  msg.snapshot_calls = snapshot_calls_;
  msg.backend_calls = backend_calls_;
  msg.reasks = static_cast<std::uint32_t>(llm_sessions_.reasks);
  msg.fallbacks = fallbacks_;
  msg.llm_sessions = static_cast<std::uint32_t>(llm_sessions_.sessions);
  msg.first_asks_accepted = static_cast<std::uint32_t>(llm_sessions_.first_ask_accepted);
  msg.ask_latency_p50 = llm_sessions_.latencyAt(0.5);
  msg.ask_latency_p95 = llm_sessions_.latencyAt(0.95);
  msg.http_posts = http_posts_;
  msg.http_retries = http_retries_;
  msg.rejected_plans = rejected_plans_;
  for (const auto& [reason, count] : loop_->replansByReason()) {
    msg.replan_reasons.push_back(reason);
    msg.replan_counts.push_back(static_cast<std::uint32_t>(count));
  }
  msg.last_query_bytes = last_query_bytes_;
  msg.last_exposed = last_exposed_;
  msg.last_context_proxy = 48 + 18 * last_exposed_;
  msg.context_proxy_total = context_proxy_total_;
  msg.input_tokens = input_tokens_;
  msg.output_tokens = output_tokens_;
  msg.total_tokens = total_tokens_;
  msg.current_skill = current_skill_;
  msg.last_decision = last_decision_;
  status_pub_.publish(msg);
}

}  // namespace adm::planner

int main(int argc, char** argv) {
  ros::init(argc, argv, "planner");
  try {
    adm::planner::PlannerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::MultiThreadedSpinner spinner(2);  // planning blocks one thread; callbacks use the other
    spinner.spin();
  } catch (const adm::memory::MemoryError& e) {
    ROS_FATAL_STREAM_NAMED("planner", e.what());
    return 1;
  }
  return 0;
}
