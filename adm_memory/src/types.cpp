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

constexpr std::array<std::pair<Rejection, const char*>, 28> kRejectionNames{{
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
    {Rejection::kOutsideArena, "outside_arena"},
    {Rejection::kInsideStation, "inside_station"},
    {Rejection::kAfterInitialScan, "after_initial_scan"},
    {Rejection::kEntityLimit, "entity_limit"},
    {Rejection::kNotGrasped, "not_grasped"},
    {Rejection::kUnknownStation, "unknown_station"},
    {Rejection::kWrongStation, "wrong_station"},
    {Rejection::kAlreadyHolding, "already_holding"},
    {Rejection::kInvalidUtf8, "invalid_utf8"},
    {Rejection::kJournalUnavailable, "journal_unavailable"},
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

namespace {

/// Length of the well-formed UTF-8 sequence at text[i], or 0 when there is none.
std::size_t utf8SequenceLength(const std::string& text, std::size_t i) {
  const auto byte = [&text](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // bounds of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    length = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    length = 3;
    if (b0 == 0xE0) low = 0xA0;   // no overlong forms
    if (b0 == 0xED) high = 0x9F;  // no surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    length = 4;
    if (b0 == 0xF0) low = 0x90;
    if (b0 == 0xF4) high = 0x8F;  // nothing past U+10FFFF
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

}  // namespace

bool isValidUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceLength(text, i);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

std::string escapeInvalidUtf8(const std::string& text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceLength(text, i);
    if (length > 0) {
      out.append(text, i, length);
      i += length;
      continue;
    }
    const auto b = static_cast<unsigned char>(text[i++]);
    out += "\\x";
    out += kHex[b >> 4];
    out += kHex[b & 0xF];
  }
  return out;
}

}  // namespace adm::memory
