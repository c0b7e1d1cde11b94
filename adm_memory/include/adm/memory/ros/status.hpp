#pragma once

#include <cstdint>
#include <optional>

#include <adm/EntityRecord.h>

#include "adm/memory/types.hpp"

/// EntityRecord's status and the memory core's, one mapping for every node. Header-only and
/// on memory's types alone, so that memory_server uses it without the planner's.
namespace adm::messages {

inline std::uint8_t statusToMessage(memory::Status status) {
  switch (status) {
    case memory::Status::kObserved:
      return adm::EntityRecord::OBSERVED;
    case memory::Status::kAssigned:
      return adm::EntityRecord::ASSIGNED;
    case memory::Status::kGrasped:
      return adm::EntityRecord::GRASPED;
    case memory::Status::kDelivered:
      return adm::EntityRecord::DELIVERED;
    case memory::Status::kFailed:
      return adm::EntityRecord::FAILED;
  }
  return adm::EntityRecord::OBSERVED;  // unreachable: every Status is listed
}

/// nullopt for a value EntityRecord does not define (a sender of another version).
inline std::optional<memory::Status> statusFromMessage(std::uint8_t status) {
  switch (status) {
    case adm::EntityRecord::OBSERVED:
      return memory::Status::kObserved;
    case adm::EntityRecord::ASSIGNED:
      return memory::Status::kAssigned;
    case adm::EntityRecord::GRASPED:
      return memory::Status::kGrasped;
    case adm::EntityRecord::DELIVERED:
      return memory::Status::kDelivered;
    case adm::EntityRecord::FAILED:
      return memory::Status::kFailed;
    default:
      return std::nullopt;
  }
}

}  // namespace adm::messages
