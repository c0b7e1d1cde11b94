#include "adm/memory/config.hpp"

#include <cmath>
#include <sstream>

namespace adm::memory {
namespace {

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::vector<std::string> MemoryConfig::problems() const {
  std::vector<std::string> out;
  auto require = [&out](bool ok, const std::string& message) {
    if (!ok) out.push_back(message);
  };
  require(positiveFinite(association_radius), "association_radius must be > 0");
  require(positiveFinite(decay_horizon), "decay_horizon (beta) must be > 0");
  require(acceptance_threshold >= 0.0 && acceptance_threshold <= 1.0,
          "acceptance_threshold must be in [0, 1]");
  require(verified_threshold >= 0.0 && verified_threshold <= 1.0,
          "verified_threshold must be in [0, 1]");
  require(positiveFinite(pose_tolerance), "pose_tolerance must be > 0");
  require(pose_tolerance <= association_radius,
          "pose_tolerance must not exceed association_radius");
  require(confidence_tolerance >= 0.0 && confidence_tolerance < 1.0,
          "confidence_tolerance must be in [0, 1)");
  require(prune_threshold >= 0.0 && prune_threshold < 1.0, "prune_threshold must be in [0, 1)");
  require(station_radius >= 0.0 && station_radius < association_radius,
          "station_radius must be in [0, association_radius)");
  require(max_candidates >= 1, "max_candidates must be >= 1");
  require(max_entities >= 1, "max_entities must be >= 1");
  require(initial_scan >= 0.0 && std::isfinite(initial_scan),
          "initial_scan must be >= 0 seconds (0: off)");
  require(max_stamp_future >= 0.0, "max_stamp_future must be >= 0");
  require(positiveFinite(max_stamp_age), "max_stamp_age must be > 0");
  require(!sources.empty(), "at least one evidence source must be configured");
  for (const auto& [name, source] : sources) {
    std::ostringstream message;
    message << "weight of source '" << name << "' must be in (0, 1]";
    require(source.weight > 0.0 && source.weight <= 1.0, message.str());
  }
  return out;
}

}  // namespace adm::memory
