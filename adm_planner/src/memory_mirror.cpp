#include "adm/planner/memory_mirror.hpp"

namespace adm::planner {

EntityId heldEntityOf(const Records& records) {
  for (const auto& [id, r] : records) {
    if (r.status == Status::kGrasped) return id;
  }
  return 0;
}

void MemoryMirror::beginSnapshot() { meanwhile_.emplace(); }

void MemoryMirror::takeSnapshot(Records records, std::uint64_t change_seq) {
  records_ = std::move(records);
  // The change sets go on from the snapshot's, or from the newest that came meanwhile.
  last_seq_ = change_seq;
  if (meanwhile_) {
    for (const auto& [seq, changed] : *meanwhile_) {
      if (seq <= change_seq) continue;
      merge(changed);
      if (seq > last_seq_) last_seq_ = seq;
    }
  }
  meanwhile_.reset();
  stale_ = false;
}

void MemoryMirror::abandonSnapshot() { meanwhile_.reset(); }

void MemoryMirror::takeChangeSet(std::uint64_t seq, const Records& changed) {
  // Equal or older than the last is a memory_server that started its numbering again.
  if (last_seq_ != 0 && seq != last_seq_ + 1) stale_ = true;
  last_seq_ = seq;
  merge(changed);
  if (meanwhile_) meanwhile_->emplace_back(seq, changed);
}

void MemoryMirror::takeResult(bool memory_updated, const Records& changed) {
  if (!memory_updated) {
    stale_ = true;
    return;
  }
  merge(changed);
}

void MemoryMirror::merge(const Records& changed) {
  for (const auto& [id, record] : changed) records_[id] = record;
}

}  // namespace adm::planner
