#include "adm/memory/config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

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

std::map<std::string, Status> statusSkillsOf(const std::string& skills_yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(skills_yaml);
  } catch (const YAML::Exception& e) {
    throw MemoryError(std::string("skills file: not YAML: ") + e.what());
  }
  if (!root.IsMap()) throw MemoryError("skills file: expected profiles of skills");
  std::map<std::string, Status> statuses;
  for (const auto& profile : root) {
    if (!profile.second.IsMap()) {
      throw MemoryError("skills file: profile '" + profile.first.as<std::string>() +
                        "' is not a map of skills");
    }
    for (const auto& skill : profile.second) {
      const std::string name = skill.first.as<std::string>();
      const YAML::Node effect = skill.second.IsMap() ? skill.second["effect"] : YAML::Node();
      if (!effect) continue;
      const std::string kind = effect.as<std::string>();
      if (kind != "pick" && kind != "place") {
        throw MemoryError("skills file: " + name + ": unknown effect '" + kind + "'");
      }
      const Status status = kind == "pick" ? Status::kGrasped : Status::kDelivered;
      const auto [known, added] = statuses.emplace(name, status);
      if (!added && known->second != status) {
        throw MemoryError("skills file: " + name + " has a different effect in another profile");
      }
    }
  }
  return statuses;
}

std::map<std::string, Status> loadStatusSkills(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MemoryError("skills file " + path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return statusSkillsOf(text.str());
  } catch (const MemoryError& e) {
    throw MemoryError(path + ": " + e.what());
  }
}

}  // namespace adm::memory
