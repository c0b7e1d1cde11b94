#include "adm/memory/dynamic_memory.hpp"

#include <algorithm>
#include <sstream>

namespace adm::memory {
namespace {

std::string joinProblems(const std::vector<std::string>& problems) {
  std::ostringstream out;
  out << "invalid memory config:";
  for (const auto& p : problems) out << ' ' << p << ';';
  return out.str();
}

UpdateResult acceptedResult(EntityId entity, ChangeSet changes = {}, bool created = false) {
  UpdateResult result;
  result.accepted = true;
  result.entity = entity;
  result.created = created;
  result.changes = std::move(changes);
  return result;
}

}  // namespace

bool EntityRecord::operator==(const EntityRecord& other) const {
  return id == other.id && class_name == other.class_name && status == other.status &&
         belief == other.belief && position == other.position && stamp == other.stamp &&
         source == other.source && station_id == other.station_id;
}

DynamicMemory::DynamicMemory(MemoryConfig config, StaticMemory statics)
    : config_(std::move(config)), statics_(std::move(statics)) {
  const auto problems = config_.problems();
  if (!problems.empty()) throw MemoryError(joinProblems(problems));
}

const EntityRecord* DynamicMemory::record(EntityId id) const {
  if (id < first_id_ || id >= next_id_) return nullptr;
  return &records_[id - first_id_];
}

EntityRecord* DynamicMemory::mutableRecord(EntityId id) {
  return const_cast<EntityRecord*>(record(id));
}

SpatialIndex& DynamicMemory::indexFor(const std::string& class_name) {
  auto it = index_by_class_.find(class_name);
  if (it == index_by_class_.end()) {
    it = index_by_class_.emplace(class_name, SpatialIndex(config_.association_radius)).first;
  }
  return it->second;
}

UpdateResult DynamicMemory::observe(const Observation& obs, Time now) {
  UpdateResult result;
  if (const auto rejection = screenObservation(obs, config_, statics_, now)) {
    result = reject(*rejection);
  } else if (afterInitialScan(obs, scan_start_, config_)) {
    result = reject(Rejection::kAfterInitialScan);
  } else {
    if (!obs.absent && !scan_start_) scan_start_ = obs.stamp;
    result = obs.absent ? applyAbsence(obs) : observeAccepted(obs);
  }
  journal(obs, now, result);
  return result;
}

std::optional<SpatialIndex::Hit> DynamicMemory::associate(const Observation& obs) {
  return indexFor(obs.class_name)
      .nearest(obs.position, config_.association_radius, [this](EntityId id) {
        return associable(records_[id - first_id_].status, config_);
      });
}

UpdateResult DynamicMemory::observeAccepted(const Observation& obs) {
  const auto hit = startsOwnRecord(obs, config_) ? std::nullopt : associate(obs);
  if (!hit) {
    // A new record is pruned like any candidate: too little support never becomes one.
    if (config_.sources.at(obs.source).weight * obs.confidence < config_.prune_threshold) {
      return reject(Rejection::kBelowPruneThreshold);
    }
    if (records_.size() >= config_.max_entities) return reject(Rejection::kEntityLimit);
    const EntityRecord& created = createRecord(obs);
    return acceptedResult(created.id, allFields(created.id), true);
  }
  EntityRecord& record = records_[hit->id - first_id_];
  if (!perceptionMayRevise(record.status)) return acceptedResult(record.id);

  const double amount = config_.sources.at(obs.source).weight * obs.confidence;
  if (isVerifiedObservation(obs, config_) && obs.stamp >= record.belief.stamp()) {
    record.belief.resetTo(obs.position, amount, obs.stamp);
  } else {
    record.belief.addEvidence(obs.position, amount, obs.stamp, config_.decay_horizon,
                              config_.pose_tolerance);
  }
  record.belief.prune(config_.prune_threshold, config_.max_candidates);
  refreshEvidence(record, obs);
  return acceptedResult(record.id, settle(record));
}

UpdateResult DynamicMemory::applyAbsence(const Observation& obs) {
  const auto hit = associate(obs);
  if (!hit) return reject(Rejection::kAbsenceWithoutCandidate);
  EntityRecord& record = records_[hit->id - first_id_];
  if (!perceptionMayRevise(record.status)) return acceptedResult(record.id);

  // Absence is evidence at its stamp: it cannot undo support that arrived after it.
  if (obs.stamp < record.belief.stamp()) {
    return reject(Rejection::kAbsenceOlderThanSupport, record.id);
  }
  record.belief.decayTo(obs.stamp, config_.decay_horizon);
  // The absence says the class is not where the sensor looked: it removes a candidate at
  // that pose (within the pose tolerance), not any candidate of the associated record.
  if (!record.belief.removeNear(obs.position, config_.pose_tolerance)) {
    return reject(Rejection::kAbsenceWithoutCandidate, record.id);
  }
  record.belief.prune(config_.prune_threshold, config_.max_candidates);
  refreshEvidence(record, obs);
  return acceptedResult(record.id, settle(record));
}

EntityRecord& DynamicMemory::createRecord(const Observation& obs) {
  EntityRecord record;
  record.id = next_id_++;
  record.class_name = obs.class_name;
  record.belief.resetTo(obs.position, config_.sources.at(obs.source).weight * obs.confidence,
                        obs.stamp);
  record.position = obs.position;
  record.stamp = obs.stamp;
  record.source = obs.source;
  records_.push_back(record);
  reported_.push_back(currentFields(records_.back()));
  indexFor(obs.class_name).insert(record.id, record.position);
  return records_.back();
}

void DynamicMemory::refreshEvidence(EntityRecord& record, const Observation& obs) {
  // A delayed report adds support but does not make itself the latest evidence.
  if (obs.stamp < record.stamp) return;
  record.stamp = obs.stamp;
  record.source = obs.source;
}

ReportedFields DynamicMemory::currentFields(const EntityRecord& record) const {
  const Candidate* best = record.belief.best();
  return {record.class_name, record.position, record.status,
          best == nullptr ? 0.0 : std::min(1.0, best->support), record.source};
}

ChangeSet DynamicMemory::settle(EntityRecord& record) {
  if (const Candidate* best = record.belief.best()) {
    if (best->position != record.position) {
      indexFor(record.class_name).move(record.id, record.position, best->position);
      record.position = best->position;
    }
  }
  const ReportedFields now = currentFields(record);
  ReportedFields& reported = reported_[record.id - first_id_];
  ChangeSet changes = diffFields(record.id, reported, now, config_);
  // Announce what changed; what the filters held back stays at its announced value, so
  // slow drift still surfaces once it exceeds the tolerance.
  for (const auto& change : changes) {
    switch (change.field) {
      case Field::kClass:
        reported.class_name = now.class_name;
        break;
      case Field::kPose:
        reported.position = now.position;
        break;
      case Field::kStatus:
        reported.status = now.status;
        break;
      case Field::kConfidence:
        reported.confidence = now.confidence;
        break;
      case Field::kSource:
        reported.source = now.source;
        break;
    }
  }
  return changes;
}

UpdateResult DynamicMemory::applyOutcome(const SkillOutcome& outcome, Time now) {
  UpdateResult result;
  EntityRecord* record = mutableRecord(outcome.entity);
  if (outcome.entity == 0) {
    result = acceptedResult(0);  // e.g. navigate to a station: nothing in M^d to revise
  } else if (record == nullptr) {
    result = reject(Rejection::kUnknownEntity, outcome.entity);
  } else {
    const Evidence evidence = classifyOutcome(outcome, config_);
    const bool other_held = std::any_of(records_.begin(), records_.end(), [&](const auto& r) {
      return r.status == Status::kGrasped && r.id != record->id;
    });
    const auto implausible = screenOutcome(outcome, evidence, record->status, record->class_name,
                                           other_held, config_, statics_, now);
    const StatusDecision decision = arbitrateStatus(record->status, evidence);
    if (implausible) {
      result = reject(*implausible, record->id);
    } else if (decision.rejection) {
      result = reject(*decision.rejection, record->id);
    } else {
      if (evidence == Evidence::kDeliverVerified && record->status != Status::kDelivered) {
        record->station_id = outcome.station_id;
        if (const Station* station = statics_.station(outcome.station_id)) {
          record->belief.resetTo(station->position, 1.0, outcome.stamp);
        }
      }
      record->status = decision.next;
      record->stamp = std::max(record->stamp, outcome.stamp);
      result = acceptedResult(record->id, settle(*record));
    }
  }
  journal(outcome, now, result);
  return result;
}

UpdateResult DynamicMemory::assign(const Assignment& assignment, Time now) {
  UpdateResult result;
  EntityRecord* record = mutableRecord(assignment.entity);
  if (record == nullptr) {
    result = reject(Rejection::kUnknownEntity, assignment.entity);
  } else {
    const StatusDecision decision = arbitrateStatus(
        record->status, assignment.assigned ? Evidence::kAssign : Evidence::kRelease);
    if (decision.rejection) {
      result = reject(*decision.rejection, record->id);
    } else {
      record->status = decision.next;
      result = acceptedResult(record->id, settle(*record));
    }
  }
  journal(assignment, now, result);
  return result;
}

void DynamicMemory::reset(Time now) {
  records_.clear();
  reported_.clear();
  index_by_class_.clear();
  first_id_ = next_id_;
  journal(ResetRequest{}, now, acceptedResult(0));
}

void DynamicMemory::setStaticMemory(StaticMemory statics, Time now) {
  statics_ = std::move(statics);
  journal(statics_, now, acceptedResult(0));
}

void DynamicMemory::recordExternalRejection(const ExternalRejection& rejection, Time now) {
  journal(rejection, now, reject(rejection.reason));
}

UpdateResult DynamicMemory::reject(Rejection reason, EntityId entity) {
  UpdateResult result;
  result.rejection = reason;
  result.entity = entity;
  return result;
}

void DynamicMemory::journal(const JournalInput& input, Time now, const UpdateResult& result) {
  ++seq_;
  if (result.accepted) {
    ++counters_.accepted;
  } else {
    ++counters_.rejected;
    ++counters_.rejected_by_reason[toString(*result.rejection)];
  }
  if (journal_ == nullptr) return;
  JournalEntry entry;
  entry.seq = seq_;
  entry.now = now;
  entry.input = input;
  entry.accepted = result.accepted;
  entry.reason = result.accepted ? "" : toString(*result.rejection);
  entry.entity = result.entity;
  journal_->append(entry);
}

void DynamicMemory::replay(const JournalEntry& entry) {
  UpdateResult result = acceptedResult(0);
  std::visit(
      [&](const auto& input) {
        using T = std::decay_t<decltype(input)>;
        if constexpr (std::is_same_v<T, Observation>) {
          result = observe(input, entry.now);
        } else if constexpr (std::is_same_v<T, SkillOutcome>) {
          result = applyOutcome(input, entry.now);
        } else if constexpr (std::is_same_v<T, Assignment>) {
          result = assign(input, entry.now);
        } else if constexpr (std::is_same_v<T, ResetRequest>) {
          reset(entry.now);
        } else if constexpr (std::is_same_v<T, StaticMemory>) {
          setStaticMemory(input, entry.now);
        } else {
          recordExternalRejection(input, entry.now);
          result = reject(input.reason);
        }
      },
      entry.input);
  const std::string reason = result.accepted ? "" : toString(*result.rejection);
  if (result.accepted != entry.accepted || reason != entry.reason ||
      result.entity != entry.entity) {
    throw MemoryError("journal replay diverged at seq " + std::to_string(entry.seq) +
                      ": journal says '" + entry.reason + "', replay says '" + reason + "'");
  }
}

bool DynamicMemory::sameStateAs(const DynamicMemory& other) const {
  return records_ == other.records_ && reported_ == other.reported_ && statics_ == other.statics_ &&
         first_id_ == other.first_id_ && next_id_ == other.next_id_ && seq_ == other.seq_ &&
         scan_start_ == other.scan_start_ && counters_.accepted == other.counters_.accepted &&
         counters_.rejected == other.counters_.rejected &&
         counters_.rejected_by_reason == other.counters_.rejected_by_reason;
}

}  // namespace adm::memory
