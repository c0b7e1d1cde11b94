#pragma once

#include <map>
#include <string>
#include <vector>

#include "adm/memory/static_memory.hpp"
#include "adm/planner/types.hpp"

namespace adm::planner {

/// What the completion rule reads: memory, since when it has shown no work left, and the
/// drone's sweeps.
struct CompletionInputs {
  std::vector<MemoryRecord> records;
  Time now = 0.0;
  double sigma_min = 0.1;       ///< retrieval's sigma_min: below it a record is not evidence
  double decay_horizon = 18.0;  ///< retrieval's beta
  /// Since when memory has shown no work left (workLeft empty): the last time something was
  /// held or still to deliver, or the mission's start. A pickup holds the mission open, and
  /// so does a record that dropped out of evidence only a moment ago.
  Time settled_since = 0.0;
  /// When each complete aerial sweep began.
  std::vector<Time> sweep_starts;
  /// Sweeps that must have begun since settled_since: a sweep misses a can with the
  /// detector's miss rate, all of them with that rate to this power.
  int sweeps_required = 3;
  /// Floor nobody has seen that a lookout the robot can reach would show ("" when there is
  /// none, or nothing maps the floor): what lies there may be a container.
  std::string unexplored;
  /// The entities the robot stopped trying (FailureTally), with why: no work left for the
  /// robot, but not delivered either.
  std::map<EntityId, std::string> given_up;
  /// A known count of containers (0: unknown). Checked, never trusted.
  int expected_entities = 0;
};

struct CompletionVerdict {
  bool complete = false;
  std::string why;  ///< what holds the mission open, what made it complete, or what ended it
  /// Not complete, but nothing is left that the robot will try: the mission ends, and `why`
  /// names what it gave up.
  bool ended = false;
};

/// Whether `record` still needs delivering: the planner could retrieve it (Eq. 7: not
/// delivered, not held, sigma-bar >= sigma_min) and some station accepts its class.
bool needsDelivery(const MemoryRecord& record, const memory::StaticMemory& statics, Time now,
                   double sigma_min, double decay_horizon);

/// What in memory holds the mission open ("" when nothing does): a held entity, a record
/// still to deliver that was not given up, or fewer deliveries than expected_entities.
std::string workLeft(const CompletionInputs& in, const memory::StaticMemory& statics);

/// The paper's rule, "all containers placed at their assigned stations and no held object",
/// where nobody knows the containers in advance: no work is left in memory (workLeft), no
/// floor nobody has seen is in reach (unexplored), and
/// sweeps_required whole aerial sweeps have begun since memory last showed work left (so the
/// drone has looked everywhere since the robot or the world last changed what is known).
/// With entities given up, the same conditions end the mission instead: not complete, and
/// the verdict names them.
CompletionVerdict missionCompletion(const CompletionInputs& in,
                                    const memory::StaticMemory& statics);

/// Containers memory knows: delivered, held, or still needing delivery.
std::size_t containersKnown(const CompletionInputs& in, const memory::StaticMemory& statics);

/// The known count's check: a warning when memory has delivered or still holds more
/// containers than expected_entities ("" otherwise, or when the count is unknown).
std::string unexpectedCountWarning(const CompletionInputs& in, const memory::StaticMemory& statics);

}  // namespace adm::planner
