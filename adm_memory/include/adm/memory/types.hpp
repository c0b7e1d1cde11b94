#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace adm::memory {

/// Time is always an argument: ROS time in seconds, or simulator steps. Never a wall clock.
using Time = double;
/// Entity identifier z. Ids start at 1; 0 means "no entity".
using EntityId = std::uint32_t;
using Position = Eigen::Vector3d;

/// Task status q of an entity (paper, Eq. 1).
enum class Status { kObserved, kAssigned, kGrasped, kDelivered, kFailed };

const char* toString(Status status);
std::optional<Status> statusFromString(const std::string& name);

/// A normalized observation d_k = (c, p, sigma, tau, o) already in the map frame.
struct Observation {
  std::string class_name;
  Position position = Position::Zero();
  double confidence = 0.0;
  std::string source;
  std::string sensor_id;
  bool absent = false;  ///< verified absence of class_name at position
  Time stamp = 0.0;
};

/// The outcome y_t of one executed skill.
struct SkillOutcome {
  std::string skill;
  EntityId entity = 0;
  std::string station_id;
  bool success = false;
  bool verified = false;
  std::string reason;
  Time stamp = 0.0;
};

/// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past
/// U+10FFFF): the journal and every ROS string field need it.
bool isValidUtf8(const std::string& text);
/// `text` with every byte that is not part of well-formed UTF-8 written as \xNN, for logs.
std::string escapeInvalidUtf8(const std::string& text);

/// Thrown when a caller violates an invariant of the memory (bad config, corrupt journal).
class MemoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Why an input was not applied. Every rejection is counted by its name and journaled.
enum class Rejection {
  kNonFinitePose,
  kUnknownClass,
  kUnknownSource,
  kConfidenceOutOfRange,
  kStampInFuture,
  kStampTooOld,
  kBelowAcceptanceThreshold,
  kAbsenceFromRemoteSource,
  kAbsenceWithoutCandidate,
  kUnknownEntity,
  kUnverifiedOutcome,
  kStatusConflict,
  kAbsenceOlderThanSupport,  ///< delayed absence: newer evidence supports the candidate
  kBelowPruneThreshold,      ///< too weak to become a candidate of its own
  kOutsideArena,             ///< a pose outside the static memory's arena region
  kInsideStation,            ///< a container seen in a station: delivered, not a candidate
  kAfterInitialScan,         ///< static-memory mode: a sighting after the initial scan
  kEntityLimit,              ///< memory holds max_entities records already
  kNotGrasped,               ///< a verified delivery of an entity that is not held
  kUnknownStation,           ///< a verified delivery to a station M^s does not have
  kWrongStation,             ///< a verified delivery to a station that does not take the class
  kAlreadyHolding,           ///< a verified grasp while another entity is held
  kInvalidUtf8,              ///< a string of the message is not valid UTF-8 (ROS layer)
  kJournalUnavailable,       ///< the journal could not record the input (ROS layer)
  // Detected by the ROS node before the core sees the input.
  kEmptyFrame,
  kUnknownFrame,
  kTransformUnavailable,
  kOversizedArray,
};

/// Stable snake_case name of a rejection, used in counters, diagnostics and the journal.
const char* toString(Rejection reason);
std::optional<Rejection> rejectionFromString(const std::string& name);

/// A mutable record field h in C_t = {(z, h)}. The update time tau is not one: it advances
/// with every confirming observation, which would defeat the filter of rule 6. A change set
/// carries the stamp of the evidence that caused it instead.
enum class Field { kClass, kPose, kStatus, kConfidence, kSource };

const char* toString(Field field);

struct FieldChange {
  EntityId entity = 0;
  Field field = Field::kPose;
  bool operator==(const FieldChange& other) const {
    return entity == other.entity && field == other.field;
  }
};

/// The change set C_t of one update, ordered by (entity, field).
using ChangeSet = std::vector<FieldChange>;

}  // namespace adm::memory
