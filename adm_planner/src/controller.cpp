#include "adm/planner/controller.hpp"

namespace adm::planner {

const char* toString(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::kNoPlan:
      return "no_plan";
    case ReplanReason::kExecutionFailed:
      return "execution_failed";
    case ReplanReason::kMemoryChange:
      return "memory_change";
    case ReplanReason::kPlanRejected:
      return "plan_rejected";
    case ReplanReason::kWatchdog:
      return "watchdog";
  }
  return "unknown";
}

const char* toString(Decision::Action action) {
  switch (action) {
    case Decision::Action::kWait:
      return "wait";
    case Decision::Action::kReplan:
      return "replan";
    case Decision::Action::kDispatch:
      return "dispatch";
    case Decision::Action::kPreempt:
      return "preempt";
    case Decision::Action::kAbandon:
      return "abandon";
    case Decision::Action::kDone:
      return "done";
  }
  return "unknown";
}

void RecedingHorizon::requestReplan(ReplanReason reason, const std::string& why) {
  plan_.clear();
  pending_replan_ = true;
  pending_reason_ = reason;
  pending_why_ = why;
}

void RecedingHorizon::setPlan(Plan plan) {
  restart_idle_clock_ = true;
  planning_ = false;
  plan_ = std::move(plan);
  pending_replan_ = plan_.empty();
  waiting_for_evidence_ = false;
  if (plan_.empty()) {
    pending_reason_ = ReplanReason::kNoPlan;
    pending_why_ = "the plan was empty";
    return;
  }
  // The plan was made from memory as it was when planning started.
  std::vector<FieldChange> late;
  late.swap(changed_while_planning_);
  if (affectsPlan(late, view_while_planning_)) {
    requestReplan(ReplanReason::kMemoryChange, "memory changed under the plan while planning");
  }
}

void RecedingHorizon::planRejected(const std::string& why) {
  restart_idle_clock_ = true;
  planning_ = false;
  plan_.clear();
  pending_replan_ = false;
  rejected_why_ = why;
  if (!changed_while_planning_.empty()) {
    changed_while_planning_.clear();
    requestReplan(ReplanReason::kMemoryChange, "new evidence arrived while planning: " + why);
    return;
  }
  // Asking again with the same memory would give the same answer: wait for evidence.
  waiting_for_evidence_ = true;
}

void RecedingHorizon::expectStatus(EntityId entity, Status status) {
  expected_[entity].insert(status);
}

void RecedingHorizon::expectOutcomesOf(const Step& step, EntityId held) {
  const SkillSignature* skill = skills_.find(step.skill);
  if (step.entity != 0) expectStatus(step.entity, Status::kFailed);
  if (skill != nullptr && skill->effect == Effect::kPick)
    expectStatus(step.entity, Status::kGrasped);
  if (skill != nullptr && skill->effect == Effect::kPlace && held != 0) {
    expectStatus(held, Status::kDelivered);
  }
}

void RecedingHorizon::retireExpectations(const std::map<EntityId, Status>& memory_status) {
  for (auto it = expected_.begin(); it != expected_.end();) {
    const auto shown = memory_status.find(it->first);
    const bool in_transit = shown != memory_status.end() && it->second.count(shown->second);
    if (in_transit) {
      it->second = {shown->second};
      ++it;
    } else {
      it = expected_.erase(it);
    }
  }
}

bool RecedingHorizon::explore(const Step& lookout) {
  if (!waitingForEvidence() || complete_ || planning_) return false;
  plan_ = {lookout};
  exploring_ = true;
  restart_idle_clock_ = true;
  return true;
}

void RecedingHorizon::dispatchAborted(const std::string& why) {
  restart_idle_clock_ = true;
  in_flight_ = false;
  preempt_ = false;
  if (exploring_) {  // a lookout the recheck refused: still waiting, nothing to replan
    exploring_ = false;
    plan_.clear();
    return;
  }
  if (!pending_replan_) requestReplan(ReplanReason::kMemoryChange, why);
}

bool isOwnPickEffect(const Step& in_flight, const SkillProfile& skills, const FieldChange& change) {
  const SkillSignature* skill = skills.find(in_flight.skill);
  return skill != nullptr && skill->effect == Effect::kPick && in_flight.entity != 0 &&
         change.entity == in_flight.entity &&
         (change.field == Field::kPose || change.field == Field::kConfidence);
}

bool RecedingHorizon::affectsPlan(const std::vector<FieldChange>& changes,
                                  const MemoryView& view) const {
  const auto confidence = [&view](EntityId id) {
    const auto found = view.confidence.find(id);
    return found == view.confidence.end() ? 0.0 : found->second;
  };
  return affects(changes, dependencies(plan_, skills_, view.held), confidence, view.sigma_min);
}

bool RecedingHorizon::needsValues(const std::vector<FieldChange>& changes, EntityId held) const {
  const Dependencies deps = dependencies(plan_, skills_, held);
  for (const auto& change : changes) {
    if (deps.count({change.entity, change.field})) return true;
    if (change.field == Field::kStatus && expected_.count(change.entity)) return true;
  }
  return false;
}

void RecedingHorizon::onChanges(const std::vector<FieldChange>& changes, const MemoryView& view) {
  const auto& statuses = view.status;
  std::vector<FieldChange> surprising;
  for (const auto& change : changes) {
    if (in_flight_ && !plan_.empty() && isOwnPickEffect(plan_.front(), skills_, change)) continue;
    if (change.field == Field::kStatus) {
      const auto expected = expected_.find(change.entity);
      const auto status = statuses.find(change.entity);
      if (expected != expected_.end() && status != statuses.end() &&
          expected->second.erase(status->second) > 0) {
        if (expected->second.empty()) expected_.erase(expected);
        continue;  // the effect our own skill or assignment was meant to have
      }
    }
    surprising.push_back(change);
  }
  if (surprising.empty()) return;
  if (planning_) {
    changed_while_planning_.insert(changed_while_planning_.end(), surprising.begin(),
                                   surprising.end());
    view_while_planning_ = view;
    return;
  }
  if (waiting_for_evidence_) {
    waiting_for_evidence_ = false;
    requestReplan(ReplanReason::kMemoryChange, "new evidence after: " + rejected_why_);
    if (in_flight_) {
      preempt_ = true;  // the lookout's drive: the evidence it was looking for has come
    } else {
      exploring_ = false;
    }
    return;
  }
  if (plan_.empty()) return;
  if (!affectsPlan(surprising, view)) return;
  const FieldChange& first = surprising.front();
  requestReplan(ReplanReason::kMemoryChange, "entity " + std::to_string(first.entity) + " " +
                                                 memory::toString(first.field) +
                                                 " changed under the plan");
  if (in_flight_) preempt_ = true;
}

void RecedingHorizon::onOutcome(bool success, const std::string& why) {
  restart_idle_clock_ = true;
  in_flight_ = false;
  preempt_ = false;
  if (exploring_) {  // whatever the lookout showed comes as evidence, not as an outcome
    exploring_ = false;
    plan_.clear();
    return;
  }
  if (pending_replan_) return;  // the plan was already dropped for a memory change
  if (!success) {
    requestReplan(ReplanReason::kExecutionFailed, why);
    return;
  }
  if (!plan_.empty()) plan_.erase(plan_.begin());
  if (plan_.empty()) requestReplan(ReplanReason::kNoPlan, "the plan is complete");
}

Decision RecedingHorizon::decide(double now) {
  // The watchdog measures idle time: it restarts whenever a plan, a rejection or an outcome
  // arrives, so a long skill or a slow backend never counts against it.
  if (restart_idle_clock_) {
    restart_idle_clock_ = false;
    idle_since_ = now;
  }
  const bool idle = !in_flight_ && !planning_ && !complete_;
  if (in_flight_ && in_flight_timeout_ > 0.0 && !abandon_reported_ &&
      now - dispatched_at_ > in_flight_timeout_) {
    abandon_reported_ = true;
    return {Decision::Action::kAbandon, ReplanReason::kWatchdog,
            plan_.empty()
                ? "a skill"
                : plan_.front().skill + " in flight for " + std::to_string(now - dispatched_at_) +
                      " s, past the in-flight timeout"};
  }
  Decision decision = decideNow();
  if (decision.action == Decision::Action::kDispatch) {
    dispatched_at_ = now;
    abandon_reported_ = false;
  }
  if (decision.action == Decision::Action::kWait && idle && watchdog_timeout_ > 0.0 &&
      now - idle_since_ > watchdog_timeout_) {
    waiting_for_evidence_ = false;
    requestReplan(ReplanReason::kWatchdog,
                  "idle for " + std::to_string(now - idle_since_) + " s while: " + decision.why);
    decision = decideNow();
  }
  if (decision.action != Decision::Action::kWait) idle_since_ = now;
  return decision;
}

Decision RecedingHorizon::decideNow() {
  if (preempt_) {
    preempt_ = false;
    return {Decision::Action::kPreempt, pending_reason_, pending_why_};
  }
  if (in_flight_) return {Decision::Action::kWait, pending_reason_, "a skill is in flight"};
  if (complete_) return {Decision::Action::kDone, pending_reason_, "the goal is complete"};
  if (waiting_for_evidence_) {
    if (exploring_ && !plan_.empty()) {
      in_flight_ = true;
      return {Decision::Action::kDispatch, ReplanReason::kPlanRejected,
              "exploring while: " + rejected_why_};
    }
    return {Decision::Action::kWait, ReplanReason::kPlanRejected, rejected_why_};
  }
  if (pending_replan_) {
    pending_replan_ = false;
    planning_ = true;
    changed_while_planning_.clear();
    ++replans_[toString(pending_reason_)];
    return {Decision::Action::kReplan, pending_reason_, pending_why_};
  }
  if (plan_.empty()) {
    requestReplan(ReplanReason::kNoPlan, "no plan");
    return decideNow();
  }
  in_flight_ = true;
  return {Decision::Action::kDispatch, pending_reason_, "next skill: " + plan_.front().skill};
}

}  // namespace adm::planner
