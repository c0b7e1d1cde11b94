#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/skills.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// Why a plan step may not be dispatched (rule 10).
enum class ViolationCode {
  kEmptyPlan,
  kUnknownSkill,
  kMissingArgument,
  kMistypedArgument,
  kUnknownEntity,
  kInactiveEntity,
  kUnknownStation,
  kGraspWhileHolding,
  kDeliverWhileNotHolding,
  kIncompatibleStation,
  kWrongStatus,
  kOutOfOrder,
  kImplausiblePose,  ///< not finite, outside the arena, or on an occupied cell of the map
};

const char* toString(ViolationCode code);

struct Violation {
  std::size_t step = 0;  ///< index into the plan
  ViolationCode code = ViolationCode::kEmptyPlan;
  std::string message;
};

/// What the validator checks a plan against: the latest memory, M^s and x_t.
struct ValidationContext {
  const SkillProfile* skills = nullptr;
  const memory::StaticMemory* statics = nullptr;
  std::map<EntityId, MemoryRecord> records;
  ExecutionState state;
  Time now = 0.0;
  double sigma_min = 0.1;
  double decay_horizon = 18.0;
  /// Whether the robot can stand at (x, y) on the current map; empty while no map is loaded.
  std::function<bool(double x, double y)> traversable;
};

/// Rule 10: every violation of the plan, each with a reason, simulating the hand and the
/// completed skills step by step. An empty result means the plan may be dispatched.
std::vector<Violation> validatePlan(const Plan& plan, const ValidationContext& context);

/// "step 2 (grasp): grasp_while_holding: ..." lines, for logs and for re-asking the LLM.
std::vector<std::string> describe(const std::vector<Violation>& violations, const Plan& plan);

}  // namespace adm::planner
