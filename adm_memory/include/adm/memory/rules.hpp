#pragma once

#include <optional>
#include <string>

#include "adm/memory/belief.hpp"
#include "adm/memory/config.hpp"
#include "adm/memory/types.hpp"

namespace adm::memory {

class StaticMemory;

/// Rule 4 and input hygiene: why an observation must not touch memory, or nullopt.
/// Checks finiteness, class, source, confidence range, stamp window and, for remote
/// sources, the acceptance threshold. Verified absence must come from a local source.
/// The stamp checks that observations and outcomes share: not further than max_stamp_future
/// ahead of `now`, not older than max_stamp_age.
std::optional<Rejection> screenStamp(Time stamp, const MemoryConfig& config, Time now);

std::optional<Rejection> screenObservation(const Observation& obs, const MemoryConfig& config,
                                           const StaticMemory& statics, Time now);

/// Messages lost between a publisher and us: the gap between the last header.seq seen from
/// it and this one. A seq that does not grow (a restarted publisher, or one that leaves seq
/// at 0, as roscpp does unless the node sets it) counts no loss.
std::uint64_t seqGap(std::optional<std::uint32_t> last, std::uint32_t seq);

/// The static-memory baseline: whether a sighting comes after the initial scan that began
/// at `scan_start` (the first sighting memory took; none yet: it begins the scan). Absences
/// never do: finding a scanned container missing is the plan's progress, not a revision.
bool afterInitialScan(const Observation& obs, std::optional<Time> scan_start,
                      const MemoryConfig& config);

/// The unfiltered-dynamic baseline: whether an accepted observation starts a record of its
/// own instead of being associated (Eq. 3). Only remote reports do, and only in that mode.
bool startsOwnRecord(const Observation& obs, const MemoryConfig& config);

/// Rule 4: a local observation at or above the verified threshold resets the belief.
bool isVerifiedObservation(const Observation& obs, const MemoryConfig& config);

/// The kinds of evidence that status arbitration (rule 5) distinguishes.
enum class Evidence {
  kObservation,         ///< any accepted positive observation
  kAbsence,             ///< verified absence
  kAssign,              ///< the planner selected the entity as a target
  kRelease,             ///< the planner dropped the selection
  kGraspVerified,       ///< verified successful grasp
  kDeliverVerified,     ///< verified successful delivery
  kOtherSkillVerified,  ///< verified success of a skill that does not change status
  kSkillUnverified,     ///< success reported without verification
  kSkillFailed,         ///< the skill failed
  kGraspLost,           ///< a verified failure of the pick skill: the hand holds nothing
};

const char* toString(Evidence evidence);

struct StatusDecision {
  Status next;
  std::optional<Rejection> rejection;  ///< set when the evidence may not touch this status
};

/// Rule 5: the status after `evidence` arrives for an entity in `current`. Observations
/// never change status; only verified outcomes advance it; failures keep completed work.
StatusDecision arbitrateStatus(Status current, Evidence evidence);

/// Rule 5's plausibility of an outcome before arbitration: its stamp (as for observations),
/// a verified grasp while `other_held` (another entity is grasped), and a verified delivery
/// to a station that does not exist or does not take `class_name`, or of an entity that is
/// not held (`current` must be grasped; a repeated delivery report is left to arbitration).
std::optional<Rejection> screenOutcome(const SkillOutcome& outcome, Evidence evidence,
                                       Status current, const std::string& class_name,
                                       bool other_held, const MemoryConfig& config,
                                       const StaticMemory& statics, Time now);

/// Rule 5: perception may revise pose and confidence only of entities not yet grasped or
/// delivered; for those the executor's verified outcome owns the pose.
bool perceptionMayRevise(Status status);

/// Rule 5b: which records an observation may associate with. With station_radius on, a
/// container seen in a bin is refused before association, so a delivered record takes no
/// observation: a can of its class standing beside the bin is another can, not this one.
/// With it off, the delivered record absorbs sightings at its bin, which have nowhere else
/// to go. A grasped record always takes them (the can in the gripper).
bool associable(Status status, const MemoryConfig& config);

/// Map a skill outcome to the evidence it carries.
Evidence classifyOutcome(const SkillOutcome& outcome, const MemoryConfig& config);

/// Rule 7 (Eq. 5): the planner's view of a belief at time t.
struct PlannerEstimate {
  Position position = Position::Zero();  ///< p-hat = argmax of the decayed belief
  double confidence = 0.0;               ///< sigma-bar = min(1, max decayed support)
};
PlannerEstimate plannerEstimate(const Belief& belief, Time t, double beta);

/// The fields of a record that change sets compare (rule 6).
struct ReportedFields {
  std::string class_name;
  Position position = Position::Zero();
  Status status = Status::kObserved;
  double confidence = 0.0;
  std::string source;
  bool operator==(const ReportedFields& other) const;
};

/// Rule 6: the fields that changed from `before` to `after`, after pose- and
/// confidence-tolerance filtering. A confirming observation yields an empty set.
ChangeSet diffFields(EntityId id, const ReportedFields& before, const ReportedFields& after,
                     const MemoryConfig& config);

/// Rule 6: every field of an entity that just entered memory.
ChangeSet allFields(EntityId id);

}  // namespace adm::memory
