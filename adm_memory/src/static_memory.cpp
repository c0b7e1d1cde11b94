#include "adm/memory/static_memory.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>

namespace adm::memory {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw MemoryError("static memory: " + where + ": " + what);
}

std::vector<std::string> stringList(const YAML::Node& node, const std::string& where) {
  if (!node) return {};
  if (!node.IsSequence()) fail(where, "must be a list of strings");
  std::vector<std::string> out;
  for (const auto& item : node) {
    if (!item.IsScalar() || item.as<std::string>().empty()) fail(where, "holds an empty entry");
    out.push_back(item.as<std::string>());
  }
  return out;
}

double number(const YAML::Node& node, const std::string& where) {
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "must be a number");
  }
  // .nan and .inf are YAML numbers, but no pose or yaw can be one.
  if (!std::isfinite(value)) fail(where, "must be a finite number");
  return value;
}

Station parseStation(const YAML::Node& node, std::size_t index,
                     const std::set<std::string>& classes) {
  const std::string where = "stations[" + std::to_string(index) + "]";
  if (!node.IsMap()) fail(where, "must be a map");
  Station station;
  if (!node["id"] || node["id"].as<std::string>().empty()) fail(where, "needs an id");
  station.id = node["id"].as<std::string>();
  const YAML::Node position = node["position"];
  if (!position || !position.IsSequence() || position.size() < 2 || position.size() > 3) {
    fail(where + ".position", "must be [x, y] or [x, y, z]");
  }
  for (std::size_t i = 0; i < position.size(); ++i) {
    station.position[static_cast<Eigen::Index>(i)] = number(position[i], where + ".position");
  }
  if (node["yaw"]) station.yaw = number(node["yaw"], where + ".yaw");
  if (const YAML::Node size = node["size"]) {
    if (!size.IsSequence() || size.size() != 2) fail(where + ".size", "must be [width, depth]");
    station.size = {number(size[0], where + ".size"), number(size[1], where + ".size")};
    if (!(station.size.array() > 0.0).all()) fail(where + ".size", "must be positive");
  }
  station.accepts = stringList(node["accepts"], where + ".accepts");
  for (const auto& accepted : station.accepts) {
    if (!classes.count(accepted)) fail(where + ".accepts", "unknown class '" + accepted + "'");
  }
  return station;
}

Region parseRegion(const YAML::Node& node, std::size_t index) {
  const std::string where = "regions[" + std::to_string(index) + "]";
  if (!node.IsMap() || !node["name"]) fail(where, "needs a name");
  Region region;
  region.name = node["name"].as<std::string>();
  const YAML::Node polygon = node["polygon"];
  if (!polygon || !polygon.IsSequence() || polygon.size() < 3) {
    fail(where + ".polygon", "needs at least three [x, y] points");
  }
  for (const auto& point : polygon) {
    if (!point.IsSequence() || point.size() != 2) fail(where + ".polygon", "points are [x, y]");
    region.polygon.emplace_back(number(point[0], where + ".polygon"),
                                number(point[1], where + ".polygon"));
  }
  return region;
}

}  // namespace

bool Station::operator==(const Station& other) const {
  return id == other.id && position == other.position && yaw == other.yaw && size == other.size &&
         accepts == other.accepts;
}

bool Region::operator==(const Region& other) const {
  return name == other.name && polygon == other.polygon;
}

StaticMemory::StaticMemory(std::vector<std::string> classes, std::vector<Station> stations,
                           std::vector<Region> regions, std::vector<std::string> rules)
    : classes_(std::move(classes)),
      stations_(std::move(stations)),
      regions_(std::move(regions)),
      rules_(std::move(rules)) {}

const Region* StaticMemory::arena() const {
  for (const auto& region : regions_) {
    if (region.name == "arena") return &region;
  }
  return nullptr;
}

bool insideFootprint(const Station& station, const Position& p, double radius) {
  const Eigen::Vector2d offset = (p - station.position).head<2>();
  if (station.size.isZero()) return offset.norm() <= radius;
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-station.yaw) * offset;
  return std::abs(local.x()) <= station.size.x() / 2.0 &&
         std::abs(local.y()) <= station.size.y() / 2.0;
}

bool StaticMemory::insideStation(const Position& p, double radius) const {
  return std::any_of(stations_.begin(), stations_.end(),
                     [&](const Station& s) { return insideFootprint(s, p, radius); });
}

bool StaticMemory::insideArena(const Position& p) const {
  const Region* region = arena();
  if (region == nullptr) return true;
  // Even-odd rule; a point on the boundary counts as inside.
  const auto& poly = region->polygon;
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    const double cross = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    const bool on_segment = std::abs(cross) < 1e-12 && p.x() >= std::min(a.x(), b.x()) &&
                            p.x() <= std::max(a.x(), b.x()) && p.y() >= std::min(a.y(), b.y()) &&
                            p.y() <= std::max(a.y(), b.y());
    if (on_segment) return true;
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

bool StaticMemory::knowsClass(const std::string& class_name) const {
  return std::find(classes_.begin(), classes_.end(), class_name) != classes_.end();
}

const Station* StaticMemory::station(const std::string& id) const {
  for (const auto& station : stations_) {
    if (station.id == id) return &station;
  }
  return nullptr;
}

bool StaticMemory::operator==(const StaticMemory& other) const {
  return classes_ == other.classes_ && stations_ == other.stations_ && regions_ == other.regions_ &&
         rules_ == other.rules_;
}

StaticMemory parseStaticMemory(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail("YAML", e.what());
  }
  if (!root.IsMap()) fail("document", "must be a map with classes and stations");
  std::vector<std::string> classes = stringList(root["classes"], "classes");
  if (classes.empty()) fail("classes", "must list at least one class");
  const std::set<std::string> class_set(classes.begin(), classes.end());
  if (class_set.size() != classes.size()) fail("classes", "holds a duplicate");

  std::vector<Station> stations;
  if (const YAML::Node node = root["stations"]) {
    if (!node.IsSequence()) fail("stations", "must be a list");
    for (std::size_t i = 0; i < node.size(); ++i) {
      stations.push_back(parseStation(node[i], i, class_set));
      for (std::size_t j = 0; j + 1 < stations.size(); ++j) {
        if (stations[j].id == stations.back().id)
          fail("stations", "duplicate id " + stations[j].id);
      }
    }
  }
  std::vector<Region> regions;
  if (const YAML::Node node = root["regions"]) {
    if (!node.IsSequence()) fail("regions", "must be a list");
    for (std::size_t i = 0; i < node.size(); ++i) regions.push_back(parseRegion(node[i], i));
  }
  StaticMemory statics(std::move(classes), std::move(stations), std::move(regions),
                       stringList(root["rules"], "rules"));
  for (std::size_t i = 0; i < statics.stations().size(); ++i) {
    if (!statics.insideArena(statics.stations()[i].position)) {
      fail("stations[" + std::to_string(i) + "].position", "lies outside the arena region");
    }
  }
  return statics;
}

bool checkInputFile(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  struct stat info {};
  // stat, not open: opening a FIFO would block until a writer comes.
  if (::stat(path.c_str(), &info) != 0) return false;
  if (!S_ISREG(info.st_mode)) {
    throw MemoryError(what + ": " + path + " is not a regular file");
  }
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) {
    throw MemoryError(what + ": " + path + " has " + std::to_string(info.st_size) +
                      " bytes, more than the limit of " + std::to_string(max_bytes));
  }
  return true;
}

StaticMemory loadStaticMemory(const std::string& path) {
  if (!checkInputFile(path, kMaxStaticMemoryBytes, "static memory")) {
    throw MemoryError("static memory: cannot read " + path);
  }
  std::ifstream in(path);
  if (!in) throw MemoryError("static memory: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parseStaticMemory(text.str());
}

}  // namespace adm::memory
