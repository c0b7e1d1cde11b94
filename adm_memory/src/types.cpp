#include "adm/memory/types.hpp"

#include <array>
#include <utility>

namespace adm::memory {
namespace {

constexpr std::array<std::pair<Status, const char*>, 5> kStatusNames{{
    {Status::kObserved, "observed"},
    {Status::kAssigned, "assigned"},
    {Status::kGrasped, "grasped"},
    {Status::kDelivered, "delivered"},
    {Status::kFailed, "failed"},
}};

constexpr std::array<std::pair<Rejection, const char*>, 18> kRejectionNames{{
    {Rejection::kNonFinitePose, "non_finite_pose"},
    {Rejection::kUnknownClass, "unknown_class"},
    {Rejection::kUnknownSource, "unknown_source"},
    {Rejection::kConfidenceOutOfRange, "confidence_out_of_range"},
    {Rejection::kStampInFuture, "stamp_in_future"},
    {Rejection::kStampTooOld, "stamp_too_old"},
    {Rejection::kBelowAcceptanceThreshold, "below_acceptance_threshold"},
    {Rejection::kAbsenceFromRemoteSource, "absence_from_remote_source"},
    {Rejection::kAbsenceWithoutCandidate, "absence_without_candidate"},
    {Rejection::kUnknownEntity, "unknown_entity"},
    {Rejection::kUnverifiedOutcome, "unverified_outcome"},
    {Rejection::kStatusConflict, "status_conflict"},
    {Rejection::kAbsenceOlderThanSupport, "absence_older_than_support"},
    {Rejection::kBelowPruneThreshold, "below_prune_threshold"},
    {Rejection::kEmptyFrame, "empty_frame"},
    {Rejection::kUnknownFrame, "unknown_frame"},
    {Rejection::kTransformUnavailable, "transform_unavailable"},
    {Rejection::kOversizedArray, "oversized_array"},
}};

template <typename Enum, std::size_t N>
const char* nameOf(const std::array<std::pair<Enum, const char*>, N>& table, Enum value) {
  for (const auto& [key, name] : table) {
    if (key == value) return name;
  }
  return "unknown";
}

template <typename Enum, std::size_t N>
std::optional<Enum> valueOf(const std::array<std::pair<Enum, const char*>, N>& table,
                            const std::string& name) {
  for (const auto& [key, text] : table) {
    if (name == text) return key;
  }
  return std::nullopt;
}

}  // namespace

const char* toString(Status status) { return nameOf(kStatusNames, status); }
std::optional<Status> statusFromString(const std::string& name) {
  return valueOf(kStatusNames, name);
}

const char* toString(Rejection reason) { return nameOf(kRejectionNames, reason); }
std::optional<Rejection> rejectionFromString(const std::string& name) {
  return valueOf(kRejectionNames, name);
}

const char* toString(Field field) {
  switch (field) {
    case Field::kClass:
      return "class";
    case Field::kPose:
      return "pose";
    case Field::kStatus:
      return "status";
    case Field::kConfidence:
      return "confidence";
    case Field::kSource:
      return "source";
  }
  return "unknown";
}

}  // namespace adm::memory
