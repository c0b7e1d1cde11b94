#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "adm/memory/types.hpp"

namespace adm::memory {

/// A collection station of the static memory M^s.
struct Station {
  std::string id;
  Position position = Position::Zero();
  double yaw = 0.0;
  std::vector<std::string> accepts;  ///< entity classes this station takes
  /// The footprint's width and depth (m, along the station's x and y): a bin's walls' outer
  /// extent. Zero: a point station, judged by a radius.
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  bool operator==(const Station& other) const;
};

/// A named semantic region, a polygon in the map's (x, y) plane.
struct Region {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;
  bool operator==(const Region& other) const;
};

/// Static memory M^s: entity classes, stations, semantic regions and task rules.
class StaticMemory {
 public:
  StaticMemory() = default;
  StaticMemory(std::vector<std::string> classes, std::vector<Station> stations,
               std::vector<Region> regions = {}, std::vector<std::string> rules = {});

  bool knowsClass(const std::string& class_name) const;
  /// The region named "arena", the bounds of every plausible pose, or nullptr.
  const Region* arena() const;
  /// Whether p (x, y) lies in the arena; true when there is none.
  bool insideArena(const Position& p) const;
  /// Whether p lies in a station (insideFootprint): within a sized station's footprint, or
  /// within `radius` of a point station's position.
  bool insideStation(const Position& p, double radius) const;
  /// The station with this id, or nullptr.
  const Station* station(const std::string& id) const;

  const std::vector<std::string>& classes() const { return classes_; }
  const std::vector<Station>& stations() const { return stations_; }
  const std::vector<Region>& regions() const { return regions_; }
  const std::vector<std::string>& rules() const { return rules_; }

  bool operator==(const StaticMemory& other) const;

 private:
  std::vector<std::string> classes_;
  std::vector<Station> stations_;
  std::vector<Region> regions_;
  std::vector<std::string> rules_;
};

/// Whether p (x, y) lies in `station`: inside its footprint (`size`, turned by its yaw) when
/// it has one, else within `radius` of its position. A can seen in a bin's corner is 0.21 m
/// from the centre of a 0.31 m bin, and one standing against a wall outside it 0.19 m: a
/// radius cannot tell the two apart, the footprint does.
bool insideFootprint(const Station& station, const Position& p, double radius);

/// Parse static memory YAML text (see config/static_memory.yaml). Throws MemoryError that
/// names the offending key.
StaticMemory parseStaticMemory(const std::string& yaml_text);
/// Read and parse a static memory YAML file (a regular file of at most 1 MiB). Throws
/// MemoryError.
StaticMemory loadStaticMemory(const std::string& path);

constexpr std::uintmax_t kMaxStaticMemoryBytes = 1u << 20;

/// Whether `path` names an input file we may read: false when it does not exist; throws
/// MemoryError naming `what` when it is not a regular file (a FIFO, a device such as
/// /dev/zero, a folder) or is larger than max_bytes. Never opens the path.
bool checkInputFile(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

}  // namespace adm::memory
