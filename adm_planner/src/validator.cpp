#include "adm/planner/validator.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "adm/planner/retrieval.hpp"

namespace adm::planner {
namespace {

/// The step's main target as a key for `after` preconditions.
std::string targetKey(const Step& step) {
  if (step.entity != 0) return "entity:" + std::to_string(step.entity);
  if (!step.station.empty()) return "station:" + step.station;
  if (step.pose) {
    std::ostringstream key;
    key << "pose:" << step.pose->x << ',' << step.pose->y;
    return key.str();
  }
  return "";
}

std::string joinTypes(const std::vector<ArgType>& types) {
  std::string out;
  for (const auto t : types) out += (out.empty() ? "" : " or ") + std::string(toString(t));
  return out;
}

class PlanSimulation {
 public:
  PlanSimulation(const Plan& plan, const ValidationContext& context)
      : plan_(plan), ctx_(context), held_(context.state.held) {
    if (context.state.last_success && !context.state.last_skill.empty()) {
      Step last;
      last.entity = context.state.last_entity;
      last.station = context.state.last_station;
      done_.insert(context.state.last_skill + "@" + targetKey(last));
    }
  }

  std::vector<Violation> run() {
    if (plan_.empty()) add(0, ViolationCode::kEmptyPlan, "the plan has no steps");
    for (std::size_t i = 0; i < plan_.size(); ++i) checkStep(i);
    return violations_;
  }

 private:
  /// Status after the earlier steps of the plan (only simulated changes are stored).
  Status statusOf(const std::pair<const EntityId, MemoryRecord>& record) const {
    const auto simulated = simulated_status_.find(record.first);
    return simulated == simulated_status_.end() ? record.second.status : simulated->second;
  }

  void add(std::size_t step, ViolationCode code, const std::string& message) {
    violations_.push_back({step, code, message});
  }

  void checkArguments(std::size_t i, const SkillSignature& skill) {
    const Step& step = plan_[i];
    const std::map<ArgType, bool> given{{ArgType::kEntity, step.entity != 0},
                                        {ArgType::kStation, !step.station.empty()},
                                        {ArgType::kPose, step.pose.has_value()}};
    std::set<ArgType> claimed;
    for (const auto& arg : skill.args) {
      int present = 0;
      for (const auto type : arg.accepts) {
        if (given.at(type) && !claimed.count(type)) {
          ++present;
          claimed.insert(type);
        }
      }
      if (present == 0) {
        add(i, ViolationCode::kMissingArgument,
            "argument '" + arg.name + "' (" + joinTypes(arg.accepts) + ") is missing");
      } else if (present > 1) {
        add(i, ViolationCode::kMistypedArgument,
            "argument '" + arg.name + "' takes one of " + joinTypes(arg.accepts) + ", got several");
      }
    }
    for (const auto& [type, present] : given) {
      if (present && !claimed.count(type)) {
        // The held entity may be named on a place step: it is what gets delivered.
        if (type == ArgType::kEntity && skill.effect == Effect::kPlace && step.entity == held_)
          continue;
        add(i, ViolationCode::kMistypedArgument,
            std::string(toString(type)) + " is not an argument of " + skill.name);
      }
    }
  }

  void checkPose(std::size_t i) {
    const Step& step = plan_[i];
    if (!step.pose) return;
    const Pose2D& pose = *step.pose;
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
      add(i, ViolationCode::kImplausiblePose, "the pose is not finite");
    } else if (!ctx_.statics->insideArena(memory::Position(pose.x, pose.y, 0.0))) {
      add(i, ViolationCode::kImplausiblePose, "the pose lies outside the arena");
    } else if (ctx_.traversable && !ctx_.traversable(pose.x, pose.y)) {
      add(i, ViolationCode::kImplausiblePose,
          "the pose is on an occupied cell of the map, or on an obstacle below the LiDAR");
    }
  }

  void checkEntity(std::size_t i, const SkillSignature& skill) {
    const Step& step = plan_[i];
    if (step.entity == 0) return;
    const auto record = ctx_.records.find(step.entity);
    if (record == ctx_.records.end()) {
      add(i, ViolationCode::kUnknownEntity,
          "entity " + std::to_string(step.entity) + " is not in memory");
      return;
    }
    const Status status = statusOf(*record);
    const bool allowed =
        std::find(skill.statuses.begin(), skill.statuses.end(), status) != skill.statuses.end();
    if (status == Status::kDelivered && !allowed) {
      add(i, ViolationCode::kInactiveEntity,
          "entity " + std::to_string(step.entity) + " is already delivered");
      return;
    }
    if (!skill.statuses.empty() && !allowed) {
      add(i, ViolationCode::kWrongStatus,
          "entity " + std::to_string(step.entity) + " is " + memory::toString(status) + "; " +
              skill.name + " needs another status");
      return;
    }
    if (status != Status::kGrasped &&
        decayedConfidence(record->second, ctx_.now, ctx_.decay_horizon) < ctx_.sigma_min) {
      add(i, ViolationCode::kInactiveEntity,
          "entity " + std::to_string(step.entity) + " is no longer supported by evidence");
    }
  }

  void checkStation(std::size_t i, const SkillSignature& skill) {
    const Step& step = plan_[i];
    if (step.station.empty()) return;
    const memory::Station* station = ctx_.statics->station(step.station);
    if (station == nullptr) {
      add(i, ViolationCode::kUnknownStation, "station '" + step.station + "' does not exist");
      return;
    }
    if (skill.effect != Effect::kPlace || held_ == 0) return;
    const auto record = ctx_.records.find(held_);
    if (record == ctx_.records.end()) return;
    const auto& accepts = station->accepts;
    if (std::find(accepts.begin(), accepts.end(), record->second.class_name) == accepts.end()) {
      add(i, ViolationCode::kIncompatibleStation,
          "station '" + step.station + "' does not accept " + record->second.class_name);
    }
  }

  void checkHand(std::size_t i, const SkillSignature& skill) {
    if (skill.hand == Hand::kEmpty && held_ != 0) {
      add(i, ViolationCode::kGraspWhileHolding,
          skill.name + " needs an empty gripper, but entity " + std::to_string(held_) + " is held");
    } else if (skill.hand == Hand::kHolding && held_ == 0) {
      add(i, ViolationCode::kDeliverWhileNotHolding, skill.name + " needs a held object");
    }
  }

  void checkOrder(std::size_t i, const SkillSignature& skill) {
    if (skill.after.empty()) return;
    if (!done_.count(skill.after + "@" + targetKey(plan_[i]))) {
      add(i, ViolationCode::kOutOfOrder,
          skill.name + " must follow " + skill.after + " to the same target");
    }
  }

  void checkStep(std::size_t i) {
    const Step& step = plan_[i];
    const SkillSignature* skill = ctx_.skills->find(step.skill);
    if (skill == nullptr) {
      add(i, ViolationCode::kUnknownSkill, "'" + step.skill + "' is not an exposed skill");
      return;
    }
    checkArguments(i, *skill);
    checkPose(i);
    checkEntity(i, *skill);
    checkStation(i, *skill);
    checkHand(i, *skill);
    checkOrder(i, *skill);
    // Apply the step's effect so later steps are checked against the state it leaves.
    if (skill->effect == Effect::kPick && step.entity != 0) {
      held_ = step.entity;
      simulated_status_[step.entity] = Status::kGrasped;
    } else if (skill->effect == Effect::kPlace && held_ != 0) {
      simulated_status_[held_] = Status::kDelivered;
      held_ = 0;
    }
    done_.insert(step.skill + "@" + targetKey(step));
  }

  const Plan& plan_;
  const ValidationContext& ctx_;
  EntityId held_;
  std::map<EntityId, Status> simulated_status_;
  std::set<std::string> done_;
  std::vector<Violation> violations_;
};

}  // namespace

const char* toString(ViolationCode code) {
  switch (code) {
    case ViolationCode::kEmptyPlan:
      return "empty_plan";
    case ViolationCode::kUnknownSkill:
      return "unknown_skill";
    case ViolationCode::kMissingArgument:
      return "missing_argument";
    case ViolationCode::kMistypedArgument:
      return "mistyped_argument";
    case ViolationCode::kUnknownEntity:
      return "unknown_entity";
    case ViolationCode::kInactiveEntity:
      return "inactive_entity";
    case ViolationCode::kUnknownStation:
      return "unknown_station";
    case ViolationCode::kGraspWhileHolding:
      return "grasp_while_holding";
    case ViolationCode::kDeliverWhileNotHolding:
      return "deliver_while_not_holding";
    case ViolationCode::kIncompatibleStation:
      return "incompatible_station";
    case ViolationCode::kWrongStatus:
      return "wrong_status";
    case ViolationCode::kOutOfOrder:
      return "out_of_order";
    case ViolationCode::kImplausiblePose:
      return "implausible_pose";
  }
  return "unknown";
}

std::vector<Violation> validatePlan(const Plan& plan, const ValidationContext& context) {
  if (context.skills == nullptr || context.statics == nullptr) {
    throw memory::MemoryError("validatePlan: context needs skills and static memory");
  }
  return PlanSimulation(plan, context).run();
}

std::vector<std::string> describe(const std::vector<Violation>& violations, const Plan& plan) {
  std::vector<std::string> lines;
  for (const auto& v : violations) {
    std::ostringstream line;
    line << "step " << v.step + 1;
    if (v.step < plan.size()) line << " (" << plan[v.step].skill << ")";
    line << ": " << toString(v.code) << ": " << v.message;
    lines.push_back(line.str());
  }
  return lines;
}

}  // namespace adm::planner
