#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "adm/memory/types.hpp"

namespace adm::memory {

/// Uniform hash grid over (x, y) for one class. With the cell size equal to the query
/// radius, a nearest query reads 9 cells, so its cost does not grow with the entity count.
class SpatialIndex {
 public:
  explicit SpatialIndex(double cell_size);

  void insert(EntityId id, const Position& p);
  /// Remove id stored at p. False if it is not there.
  bool erase(EntityId id, const Position& p);
  void move(EntityId id, const Position& from, const Position& to);

  struct Hit {
    EntityId id;
    double distance;
  };
  /// The nearest entry by L2 distance within radius (radius <= cell size), ties to lower id;
  /// with `eligible`, the nearest of the entries it accepts.
  std::optional<Hit> nearest(const Position& p, double radius,
                             const std::function<bool(EntityId)>& eligible = {}) const;

 private:
  struct Entry {
    EntityId id;
    Position position;
  };
  using CellKey = std::int64_t;
  CellKey keyOf(std::int64_t cx, std::int64_t cy) const;
  std::int64_t cellCoordinate(double v) const;

  double cell_size_;
  std::unordered_map<CellKey, std::vector<Entry>> cells_;
};

}  // namespace adm::memory
