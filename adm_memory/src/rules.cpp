#include "adm/memory/rules.hpp"

#include <algorithm>
#include <cmath>

#include "adm/memory/static_memory.hpp"

namespace adm::memory {

std::optional<Rejection> screenStamp(Time stamp, const MemoryConfig& config, Time now) {
  if (stamp > now + config.max_stamp_future) return Rejection::kStampInFuture;
  if (stamp < now - config.max_stamp_age) return Rejection::kStampTooOld;
  return std::nullopt;
}

std::optional<Rejection> screenObservation(const Observation& obs, const MemoryConfig& config,
                                           const StaticMemory& statics, Time now) {
  if (!obs.position.allFinite() || !std::isfinite(obs.stamp)) return Rejection::kNonFinitePose;
  if (!statics.knowsClass(obs.class_name)) return Rejection::kUnknownClass;
  if (!statics.insideArena(obs.position)) return Rejection::kOutsideArena;
  if (config.station_radius > 0.0 && statics.insideStation(obs.position, config.station_radius)) {
    return Rejection::kInsideStation;
  }
  const auto source = config.sources.find(obs.source);
  if (source == config.sources.end()) return Rejection::kUnknownSource;
  if (!(obs.confidence >= 0.0 && obs.confidence <= 1.0)) return Rejection::kConfidenceOutOfRange;
  if (const auto stale = screenStamp(obs.stamp, config, now)) return stale;
  if (source->second.remote) {
    if (obs.absent) return Rejection::kAbsenceFromRemoteSource;
    if (obs.confidence < config.acceptance_threshold) return Rejection::kBelowAcceptanceThreshold;
  }
  return std::nullopt;
}

std::optional<Rejection> screenOutcome(const SkillOutcome& outcome, Evidence evidence,
                                       Status current, const std::string& class_name,
                                       bool other_held, const MemoryConfig& config,
                                       const StaticMemory& statics, Time now) {
  if (!std::isfinite(outcome.stamp)) return Rejection::kStampTooOld;
  if (const auto stale = screenStamp(outcome.stamp, config, now)) return stale;
  if (evidence == Evidence::kGraspVerified && other_held) return Rejection::kAlreadyHolding;
  if (evidence == Evidence::kDeliverVerified) {
    const Station* station = statics.station(outcome.station_id);
    if (station == nullptr) return Rejection::kUnknownStation;
    const auto& accepts = station->accepts;
    if (std::find(accepts.begin(), accepts.end(), class_name) == accepts.end()) {
      return Rejection::kWrongStation;
    }
    if (current != Status::kGrasped && current != Status::kDelivered) {
      return Rejection::kNotGrasped;
    }
  }
  return std::nullopt;
}

bool afterInitialScan(const Observation& obs, std::optional<Time> scan_start,
                      const MemoryConfig& config) {
  if (config.initial_scan <= 0.0 || obs.absent || !scan_start) return false;
  return obs.stamp > *scan_start + config.initial_scan;
}

bool startsOwnRecord(const Observation& obs, const MemoryConfig& config) {
  if (!config.keep_reports_apart || obs.absent) return false;
  const auto source = config.sources.find(obs.source);
  return source != config.sources.end() && source->second.remote;
}

std::uint64_t seqGap(std::optional<std::uint32_t> last, std::uint32_t seq) {
  if (!last || seq <= *last) return 0;
  return static_cast<std::uint64_t>(seq) - *last - 1;
}

bool isVerifiedObservation(const Observation& obs, const MemoryConfig& config) {
  const auto source = config.sources.find(obs.source);
  return source != config.sources.end() && !source->second.remote && !obs.absent &&
         obs.confidence >= config.verified_threshold;
}

const char* toString(Evidence evidence) {
  switch (evidence) {
    case Evidence::kObservation:
      return "observation";
    case Evidence::kAbsence:
      return "absence";
    case Evidence::kAssign:
      return "assign";
    case Evidence::kRelease:
      return "release";
    case Evidence::kGraspVerified:
      return "grasp_verified";
    case Evidence::kDeliverVerified:
      return "deliver_verified";
    case Evidence::kOtherSkillVerified:
      return "other_skill_verified";
    case Evidence::kSkillUnverified:
      return "skill_unverified";
    case Evidence::kSkillFailed:
      return "skill_failed";
    case Evidence::kGraspLost:
      return "grasp_lost";
  }
  return "unknown";
}

StatusDecision arbitrateStatus(Status current, Evidence evidence) {
  const bool done = current == Status::kDelivered;
  const bool held = current == Status::kGrasped;
  switch (evidence) {
    case Evidence::kObservation:
    case Evidence::kAbsence:
    case Evidence::kOtherSkillVerified:
      return {current, std::nullopt};
    case Evidence::kSkillUnverified:
      return {current, Rejection::kUnverifiedOutcome};
    case Evidence::kAssign:
      if (done || held) return {current, Rejection::kStatusConflict};
      return {Status::kAssigned, std::nullopt};
    case Evidence::kRelease:
      if (done || held) return {current, Rejection::kStatusConflict};
      return {current == Status::kAssigned ? Status::kObserved : current, std::nullopt};
    case Evidence::kGraspVerified:
      // A late grasp report must not undo a delivery.
      return {done ? current : Status::kGrasped, std::nullopt};
    case Evidence::kDeliverVerified:
      return {Status::kDelivered, std::nullopt};
    case Evidence::kSkillFailed:
      // Reconsider the target, but keep a verified grasp or delivery.
      return {(done || held) ? current : Status::kFailed, std::nullopt};
    case Evidence::kGraspLost:
      // The gripper was seen empty: a held entity is somewhere on the floor again.
      return {done ? current : Status::kFailed, std::nullopt};
  }
  return {current, std::nullopt};
}

bool perceptionMayRevise(Status status) {
  return status != Status::kGrasped && status != Status::kDelivered;
}

bool associable(Status status, const MemoryConfig& config) {
  return status != Status::kDelivered || config.station_radius <= 0.0;
}

Evidence classifyOutcome(const SkillOutcome& outcome, const MemoryConfig& config) {
  const auto effect = config.status_skills.find(outcome.skill);
  if (!outcome.success) {
    const bool pick = effect != config.status_skills.end() && effect->second == Status::kGrasped;
    return pick && outcome.verified ? Evidence::kGraspLost : Evidence::kSkillFailed;
  }
  if (!outcome.verified) return Evidence::kSkillUnverified;
  if (effect == config.status_skills.end()) return Evidence::kOtherSkillVerified;
  return effect->second == Status::kDelivered ? Evidence::kDeliverVerified
                                              : Evidence::kGraspVerified;
}

PlannerEstimate plannerEstimate(const Belief& belief, Time t, double beta) {
  const Candidate* best = belief.best();
  if (best == nullptr) return {};
  // Decay is uniform over candidates, so the argmax at t is the argmax at the stamp.
  const double support = best->support * decayFactor(t - belief.stamp(), beta);
  return {best->position, std::min(1.0, support)};
}

bool ReportedFields::operator==(const ReportedFields& other) const {
  return class_name == other.class_name && position == other.position && status == other.status &&
         confidence == other.confidence && source == other.source;
}

ChangeSet diffFields(EntityId id, const ReportedFields& before, const ReportedFields& after,
                     const MemoryConfig& config) {
  ChangeSet changes;
  auto mark = [&changes, id](Field field) { changes.push_back({id, field}); };
  if (after.class_name != before.class_name) mark(Field::kClass);
  if ((after.position - before.position).norm() > config.pose_tolerance) mark(Field::kPose);
  if (after.status != before.status) mark(Field::kStatus);
  if (std::abs(after.confidence - before.confidence) > config.confidence_tolerance) {
    mark(Field::kConfidence);
  }
  if (after.source != before.source) mark(Field::kSource);
  return changes;
}

ChangeSet allFields(EntityId id) {
  return {{id, Field::kClass},
          {id, Field::kPose},
          {id, Field::kStatus},
          {id, Field::kConfidence},
          {id, Field::kSource}};
}

}  // namespace adm::memory
