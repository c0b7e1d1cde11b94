#include "adm/planner/completion.hpp"

#include "adm/planner/policy.hpp"
#include "adm/planner/retrieval.hpp"

namespace adm::planner {
namespace {

std::size_t countDelivered(const std::vector<MemoryRecord>& records) {
  std::size_t n = 0;
  for (const auto& r : records) n += r.status == Status::kDelivered ? 1 : 0;
  return n;
}

}  // namespace

bool needsDelivery(const MemoryRecord& record, const memory::StaticMemory& statics, Time now,
                   double sigma_min, double decay_horizon) {
  if (!isRetrievable(record.status) || record.support <= 0.0) return false;
  if (decayedConfidence(record, now, decay_horizon) < sigma_min) return false;
  return nearestAcceptingStation(statics, record.class_name, record.position) != nullptr;
}

std::string workLeft(const CompletionInputs& in, const memory::StaticMemory& statics) {
  for (const auto& r : in.records) {
    if (r.status == Status::kGrasped) {
      return "holding entity " + std::to_string(r.id) + " (" + r.class_name + ")";
    }
  }
  for (const auto& r : in.records) {
    if (in.given_up.count(r.id) == 0 &&
        needsDelivery(r, statics, in.now, in.sigma_min, in.decay_horizon)) {
      return "entity " + std::to_string(r.id) + " (" + r.class_name + ") still needs delivering";
    }
  }
  const std::size_t delivered = countDelivered(in.records);
  if (in.expected_entities > 0 && delivered < static_cast<std::size_t>(in.expected_entities)) {
    return "delivered " + std::to_string(delivered) + " of the " +
           std::to_string(in.expected_entities) + " expected";
  }
  return "";
}

CompletionVerdict missionCompletion(const CompletionInputs& in,
                                    const memory::StaticMemory& statics) {
  const std::string work = workLeft(in, statics);
  if (!work.empty()) return {false, work};
  if (!in.unexplored.empty()) return {false, in.unexplored};
  int sweeps = 0;
  for (const Time started : in.sweep_starts) sweeps += started >= in.settled_since ? 1 : 0;
  if (sweeps < in.sweeps_required) {
    return {false, "aerial sweeps since memory showed no work left: " + std::to_string(sweeps) +
                       " of " + std::to_string(in.sweeps_required)};
  }
  if (!in.given_up.empty()) {
    std::string why = "ended without delivering what the robot gave up:";
    for (const auto& [id, reason] : in.given_up) {
      why += " entity " + std::to_string(id) + " (" + reason + ");";
    }
    why.pop_back();
    return {false, why, /*ended=*/true};
  }
  return {true, "nothing held, nothing left to deliver, and " + std::to_string(in.sweeps_required) +
                    " sweeps of the arena since (" + std::to_string(countDelivered(in.records)) +
                    " delivered)"};
}

std::size_t containersKnown(const CompletionInputs& in, const memory::StaticMemory& statics) {
  std::size_t known = 0;
  for (const auto& r : in.records) {
    known += r.status == Status::kDelivered || r.status == Status::kGrasped ||
                     needsDelivery(r, statics, in.now, in.sigma_min, in.decay_horizon)
                 ? 1
                 : 0;
  }
  return known;
}

std::string unexpectedCountWarning(const CompletionInputs& in,
                                   const memory::StaticMemory& statics) {
  if (in.expected_entities <= 0) return "";
  const std::size_t seen = containersKnown(in, statics);
  if (seen <= static_cast<std::size_t>(in.expected_entities)) return "";
  return "memory has " + std::to_string(seen) +
         " containers to deliver or delivered, more than "
         "expected_entities " +
         std::to_string(in.expected_entities) + ": the world holds more than the count said";
}

}  // namespace adm::planner
