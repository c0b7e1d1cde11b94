#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "adm/memory/belief.hpp"
#include "adm/memory/config.hpp"
#include "adm/memory/journal.hpp"
#include "adm/memory/rules.hpp"
#include "adm/memory/spatial_index.hpp"
#include "adm/memory/static_memory.hpp"
#include "adm/memory/types.hpp"

namespace adm::memory {

/// Rule 1: the one current record e = (z, c, p, q, sigma, tau, o) of an entity.
struct EntityRecord {
  EntityId id = 0;
  std::string class_name;
  Status status = Status::kObserved;
  Belief belief;
  /// Last known position; equals the best candidate while the belief is not empty.
  Position position = Position::Zero();
  Time stamp = 0.0;  ///< tau: time of the latest accepted evidence
  std::string source;
  std::string station_id;  ///< where it was delivered
  bool operator==(const EntityRecord& other) const;
};

/// What one input did to memory.
struct UpdateResult {
  bool accepted = false;
  std::optional<Rejection> rejection;
  EntityId entity = 0;
  bool created = false;
  ChangeSet changes;
};

/// Counts of applied and refused inputs, by reason.
struct Counters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::map<std::string, std::uint64_t> rejected_by_reason;
};

/// The dynamic memory M^d_t: association (Eq. 3), beliefs (Eq. 4), per-field arbitration,
/// exact change sets and the audit journal. Not thread-safe: one owner serializes calls.
class DynamicMemory {
 public:
  /// Throws MemoryError when config.problems() is not empty.
  explicit DynamicMemory(MemoryConfig config, StaticMemory statics = {});

  /// Apply an observation (rules 2-6) at time `now`.
  UpdateResult observe(const Observation& obs, Time now);
  /// Apply a skill outcome (rule 5) at time `now`.
  UpdateResult applyOutcome(const SkillOutcome& outcome, Time now);
  /// Mark an entity assigned (the planner's target) or release it.
  UpdateResult assign(const Assignment& assignment, Time now);
  /// Forget every entity. Ids keep increasing so stale references never alias.
  void reset(Time now);
  /// Replace M^s.
  void setStaticMemory(StaticMemory statics, Time now);
  /// Journal and count input refused before it reached the core.
  void recordExternalRejection(const ExternalRejection& rejection, Time now);

  /// Re-apply one journal entry (replay). Throws MemoryError if its result differs.
  void replay(const JournalEntry& entry);

  /// The sink receives every entry from now on; nullptr detaches it. Not owned.
  void setJournal(JournalSink* sink) { journal_ = sink; }

  /// The record with this id, or nullptr.
  const EntityRecord* record(EntityId id) const;
  /// Every record, ordered by id.
  const std::vector<EntityRecord>& records() const { return records_; }
  const StaticMemory& staticMemory() const { return statics_; }
  const MemoryConfig& config() const { return config_; }
  const Counters& counters() const { return counters_; }
  /// Number of journal entries applied so far.
  std::uint64_t seq() const { return seq_; }

  /// Same records, statics, counters and sequence: the replay test's notion of identity.
  bool sameStateAs(const DynamicMemory& other) const;

  /// The whole state as one JSON document (a journal snapshot); doubles round-trip exactly.
  std::string stateJson() const;
  /// Replace the state with one from stateJson(); the configuration stays. Throws
  /// MemoryError on a malformed document. Afterwards sameStateAs(the original) holds.
  void restoreState(const std::string& state_json);

 private:
  UpdateResult observeAccepted(const Observation& obs);
  /// The record an observation associates with: the nearest associable one of its class.
  std::optional<SpatialIndex::Hit> associate(const Observation& obs);
  UpdateResult applyAbsence(const Observation& obs);
  EntityRecord& createRecord(const Observation& obs);
  void refreshEvidence(EntityRecord& record, const Observation& obs);
  /// Recompute position from the belief, keep the index in step, and diff the record.
  ChangeSet settle(EntityRecord& record);
  ReportedFields currentFields(const EntityRecord& record) const;
  UpdateResult reject(Rejection reason, EntityId entity = 0);
  void journal(const JournalInput& input, Time now, const UpdateResult& result);
  SpatialIndex& indexFor(const std::string& class_name);
  EntityRecord* mutableRecord(EntityId id);

  MemoryConfig config_;
  StaticMemory statics_;
  std::vector<EntityRecord> records_;
  /// What the change sets last announced, per record (same order as records_).
  std::vector<ReportedFields> reported_;
  std::unordered_map<std::string, SpatialIndex> index_by_class_;
  EntityId first_id_ = 1;  ///< id of records_[0]
  EntityId next_id_ = 1;
  std::optional<Time> scan_start_;  ///< the first sighting taken (MemoryConfig::initial_scan)
  Counters counters_;
  std::uint64_t seq_ = 0;
  JournalSink* journal_ = nullptr;
};

}  // namespace adm::memory
