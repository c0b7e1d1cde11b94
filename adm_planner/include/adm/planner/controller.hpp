#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "adm/planner/affects.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// What the controller needs to know about memory when a change set arrives.
struct MemoryView {
  std::map<EntityId, Status> status;
  std::map<EntityId, double> confidence;  ///< decayed sigma-bar now
  double sigma_min = 0.1;
  EntityId held = 0;
};

/// Why the controller asks for a new plan (rule 11).
enum class ReplanReason { kNoPlan, kExecutionFailed, kMemoryChange, kPlanRejected, kWatchdog };
const char* toString(ReplanReason reason);

/// What the planner node must do next, and why.
struct Decision {
  enum class Action { kWait, kReplan, kDispatch, kPreempt, kAbandon, kDone };
  Action action = Action::kWait;
  ReplanReason reason = ReplanReason::kNoPlan;  ///< set when action is kReplan
  std::string why;
};
const char* toString(Decision::Action action);

/// Whether `change` is the visible effect of the pick skill in flight: while `in_flight`
/// lifts its entity off the floor, that entity's pose and confidence change (it leaves the
/// spot the cameras knew it at) because of the skill itself, so they must not preempt it.
bool isOwnPickEffect(const Step& in_flight, const SkillProfile& skills, const FieldChange& change);

/// The receding-horizon loop of Algorithm 1 without ROS: it holds the remaining plan,
/// commits one skill at a time, and replans exactly when there is no plan, a skill failed,
/// or a memory change touches D(P).
class RecedingHorizon {
 public:
  explicit RecedingHorizon(const SkillProfile& skills) : skills_(skills) {}

  /// A validated plan arrived.
  void setPlan(Plan plan);
  /// The backend returned no usable plan.
  void planRejected(const std::string& why);
  /// A status change of `entity` to `status` is the expected effect of our own action
  /// (assignment, grasp, delivery, failure) and must not trigger a replan. The first change
  /// set that shows it consumes it; retireExpectations drops it when its step ends.
  void expectStatus(EntityId entity, Status status);
  /// The statuses dispatching `step` may bring, with `held` in the gripper: its entity may
  /// fail; a pick grasps it; a place delivers what is held.
  void expectOutcomesOf(const Step& step, EntityId held);
  /// A step ended and memory now shows `memory_status`: expectations that memory already
  /// shows stay until their change set arrives (it may still be in transit); the others can
  /// no longer come from our own action, so a later change to them is a real surprise.
  void retireExpectations(const std::map<EntityId, Status>& memory_status);
  /// Replan when nothing has happened for `seconds` with no skill in flight and no planning
  /// (0: never). The clock is the `now` given to decide().
  void setWatchdog(double seconds) { watchdog_timeout_ = seconds; }
  /// Give up a step that has been in flight for `seconds` (0: never): longer than any
  /// skill's own timeout plus a margin, so only a result that will never come trips it.
  void setInFlightTimeout(double seconds) { in_flight_timeout_ = seconds; }
  /// A change set arrived, with the current statuses; drops the plan when the change
  /// affects the remaining steps (including the one in flight, which is then preempted).
  void onChanges(const std::vector<FieldChange>& changes, const MemoryView& view);
  /// Whether judging these changes needs fresh values: one meets D(P) of the remaining plan,
  /// or changes the status of an entity with an expected status. Others are judged without.
  bool needsValues(const std::vector<FieldChange>& changes, EntityId held) const;
  /// The in-flight skill finished.
  void onOutcome(bool success, const std::string& why);
  /// The step that decide() handed out was not sent: the recheck against the latest memory
  /// failed, or the plan was dropped meanwhile. Nothing is in flight; the loop plans again.
  void dispatchAborted(const std::string& why);
  /// Whether the loop waits for evidence, with nothing in flight: the last plan asked for
  /// was refused or empty, and no change has come since.
  bool waitingForEvidence() const { return waiting_for_evidence_ && !in_flight_ && !exploring_; }
  /// While waiting for evidence: drive to a lookout (`lookout`, a navigate step to a pose)
  /// to look at floor nobody has seen. False, and nothing changes, when not waiting. The
  /// next decide() dispatches it; its outcome, success or not, leaves the loop waiting
  /// again, and new evidence preempts it.
  bool explore(const Step& lookout);
  /// Whether the step in flight or about to be dispatched is an exploration.
  bool exploring() const { return exploring_; }
  /// The mission's completion condition holds.
  void setComplete(bool complete) { complete_ = complete; }

  /// What to do now, at time `now` (seconds, for the watchdog). kDispatch hands out the next
  /// step (see next()); it stays in flight until onOutcome or dispatchAborted. kPreempt:
  /// cancel the step in flight. kAbandon: the step in flight outlived the in-flight timeout;
  /// stop waiting for its result and report onOutcome(false, ...). kReplan: call setPlan or
  /// planRejected next.
  Decision decide(double now = 0.0);
  /// Whether a step is in flight (dispatched, no outcome yet).
  bool inFlight() const { return in_flight_; }
  /// The expectations not yet seen, by entity (for diagnostics and tests).
  const std::map<EntityId, std::set<Status>>& expectations() const { return expected_; }
  /// The step to dispatch after decide() returned kDispatch.
  const Step& next() const { return plan_.front(); }
  const Plan& remaining() const { return plan_; }
  const std::map<std::string, int>& replansByReason() const { return replans_; }

 private:
  void requestReplan(ReplanReason reason, const std::string& why);
  Decision decideNow();
  bool affectsPlan(const std::vector<FieldChange>& changes, const MemoryView& view) const;

  const SkillProfile& skills_;
  Plan plan_;
  bool in_flight_ = false;
  bool preempt_ = false;
  bool complete_ = false;
  bool waiting_for_evidence_ = false;
  bool exploring_ = false;  ///< plan_ is one lookout, not a plan of the backend's
  bool planning_ = false;   ///< between a kReplan decision and setPlan / planRejected
  std::vector<FieldChange> changed_while_planning_;
  MemoryView view_while_planning_;
  std::string rejected_why_;
  std::map<EntityId, std::set<Status>> expected_;
  bool pending_replan_ = true;
  ReplanReason pending_reason_ = ReplanReason::kNoPlan;
  std::string pending_why_ = "no plan yet";
  std::map<std::string, int> replans_;
  double watchdog_timeout_ = 0.0;
  double idle_since_ = 0.0;
  double in_flight_timeout_ = 0.0;
  double dispatched_at_ = 0.0;
  bool abandon_reported_ = false;
  bool restart_idle_clock_ = true;
};

}  // namespace adm::planner
