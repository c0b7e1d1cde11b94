#include "adm/memory/spatial_index.hpp"

#include <algorithm>
#include <cmath>

namespace adm::memory {

SpatialIndex::SpatialIndex(double cell_size) : cell_size_(cell_size) {
  if (!(cell_size > 0.0)) throw MemoryError("SpatialIndex cell size must be > 0");
}

std::int64_t SpatialIndex::cellCoordinate(double v) const {
  return static_cast<std::int64_t>(std::floor(v / cell_size_));
}

SpatialIndex::CellKey SpatialIndex::keyOf(std::int64_t cx, std::int64_t cy) const {
  // 32 bits per axis cover +-2e9 cells: far beyond any map.
  return (cx << 32) ^ (cy & 0xffffffffLL);
}

void SpatialIndex::insert(EntityId id, const Position& p) {
  cells_[keyOf(cellCoordinate(p.x()), cellCoordinate(p.y()))].push_back({id, p});
}

bool SpatialIndex::erase(EntityId id, const Position& p) {
  auto cell = cells_.find(keyOf(cellCoordinate(p.x()), cellCoordinate(p.y())));
  if (cell == cells_.end()) return false;
  auto& entries = cell->second;
  auto it =
      std::find_if(entries.begin(), entries.end(), [id](const Entry& e) { return e.id == id; });
  if (it == entries.end()) return false;
  entries.erase(it);
  if (entries.empty()) cells_.erase(cell);
  return true;
}

void SpatialIndex::move(EntityId id, const Position& from, const Position& to) {
  const CellKey old_key = keyOf(cellCoordinate(from.x()), cellCoordinate(from.y()));
  const CellKey new_key = keyOf(cellCoordinate(to.x()), cellCoordinate(to.y()));
  if (old_key == new_key) {
    for (auto& entry : cells_[old_key]) {
      if (entry.id == id) entry.position = to;
    }
    return;
  }
  if (erase(id, from)) insert(id, to);
}

std::optional<SpatialIndex::Hit> SpatialIndex::nearest(
    const Position& p, double radius, const std::function<bool(EntityId)>& eligible) const {
  std::optional<Hit> best;
  const std::int64_t cx = cellCoordinate(p.x());
  const std::int64_t cy = cellCoordinate(p.y());
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      auto cell = cells_.find(keyOf(cx + dx, cy + dy));
      if (cell == cells_.end()) continue;
      for (const auto& entry : cell->second) {
        const double d = (entry.position - p).norm();
        if (d > radius || (eligible && !eligible(entry.id))) continue;
        if (!best || d < best->distance || (d == best->distance && entry.id < best->id)) {
          best = Hit{entry.id, d};
        }
      }
    }
  }
  return best;
}

}  // namespace adm::memory
