#include "adm/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include "adm/memory/types.hpp"

namespace adm::sim {
namespace {

template <typename T>
void read(const YAML::Node& node, const char* key, T& value, const std::string& where) {
  if (!node[key]) return;
  try {
    value = node[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw memory::MemoryError("benchmark config: " + where + "." + key + ": " + e.what());
  }
}

void readRange(const YAML::Node& node, const char* key, std::pair<double, double>& range) {
  if (!node[key]) return;
  if (!node[key].IsSequence() || node[key].size() != 2) {
    throw memory::MemoryError(std::string("benchmark config: ") + key + " must be [low, high]");
  }
  range = {node[key][0].as<double>(), node[key][1].as<double>()};
}

/// A key naming one of two readings: whether it names `other` (absent: `current`).
bool namesOther(const YAML::Node& node, const char* key, const char* ours, const char* other,
                bool current) {
  if (!node[key]) return current;
  const std::string value = node[key].as<std::string>();
  if (value != ours && value != other) {
    throw memory::MemoryError(std::string("benchmark config: ") + key + " must be " + ours +
                              " or " + other + ", not '" + value + "'");
  }
  return value == other;
}

Scenario readScenario(const YAML::Node& node, const std::string& name, Scenario base) {
  base.name = name;
  read(node, "containers", base.containers, name);
  read(node, "grid", base.grid, name);
  read(node, "budget", base.budget, name);
  read(node, "relocation", base.relocation, name);
  read(node, "false_report", base.false_report, name);
  read(node, "latency", base.latency, name);
  read(node, "detection", base.detection, name);
  if (base.containers < 1 || base.grid < 3 || base.budget < 1 || base.latency < 0 ||
      base.containers > base.grid * base.grid - 3) {
    throw memory::MemoryError("benchmark config: scenario " + name + " is inconsistent");
  }
  return base;
}

AdmParameters readAdm(const YAML::Node& node, AdmParameters adm) {
  if (!node) return adm;
  read(node, "k", adm.k, "adm");
  read(node, "acceptance_threshold", adm.acceptance_threshold, "adm");
  read(node, "decay_horizon", adm.decay_horizon, "adm");
  read(node, "sigma_min", adm.sigma_min, "adm");
  read(node, "aerial_weight", adm.aerial_weight, "adm");
  read(node, "onboard_weight", adm.onboard_weight, "adm");
  read(node, "association_radius", adm.association_radius, "adm");
  read(node, "pose_tolerance", adm.pose_tolerance, "adm");
  return adm;
}

}  // namespace

BenchmarkConfig loadBenchmarkConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw memory::MemoryError("benchmark config: " + path + ": " + e.what());
  }
  Scenario shared;
  read(root, "report_period", shared.report_period, "root");
  read(root, "relocation_radius", shared.relocation_radius, "root");
  shared.relocation_unit = namesOther(root, "relocation_unit", "container", "arena", false)
                               ? RelocationUnit::kArena
                               : RelocationUnit::kContainer;
  shared.static_content = namesOther(root, "static_content", "sweep", "layout", false)
                              ? StaticContent::kInitialLayout
                              : StaticContent::kInitialSweep;
  shared.no_memory_reports = namesOther(root, "no_memory_reports", "none", "current", false);
  shared.no_memory_random_walk =
      namesOther(root, "no_memory_exploration", "sweep", "random_walk", false);
  if (const YAML::Node unfiltered = root["unfiltered"]) {
    read(unfiltered, "threshold", shared.unfiltered_threshold, "unfiltered");
    read(unfiltered, "supersedes", shared.unfiltered_supersedes, "unfiltered");
  }
  read(root, "pick_failure", shared.pick_failure, "root");
  read(root, "view_radius", shared.view_radius, "root");
  read(root, "onboard_confidence", shared.onboard_confidence, "root");
  readRange(root, "true_confidence", shared.true_confidence);
  readRange(root, "false_confidence", shared.false_confidence);
  if (shared.report_period < 1) throw memory::MemoryError("benchmark config: report_period < 1");

  BenchmarkConfig config;
  if (!root["scenarios"] || !root["scenarios"].IsMap()) {
    throw memory::MemoryError("benchmark config: `scenarios` must map names to scenarios");
  }
  for (const auto& entry : root["scenarios"]) {
    const auto name = entry.first.as<std::string>();
    config.scenarios[name] = readScenario(entry.second, name, shared);
  }
  // The skills sit beside the benchmark's config, as config/skills.yaml beside
  // config/benchmark.yaml.
  AdmParameters defaults;
  const std::string dir = path.substr(0, path.find_last_of('/') + 1);
  const auto profiles = planner::loadSkillProfiles(dir + "skills.yaml");
  defaults.skills = profiles.at("default");
  config.adm = readAdm(root["adm"], defaults);
  if (root["live_pilot"]) {
    config.live_pilot = readScenario(root["live_pilot"], "live-pilot", shared);
    config.live_pilot_adm = readAdm(root["live_pilot"], config.adm);
    // A model plans the pilot with its seven skills, the fallback with the policy's: the
    // episode's controller (D(P), the effects it expects) and grid read both.
    std::vector<planner::SkillSignature> both = profiles.at("live_pilot").skills();
    for (const auto& skill : profiles.at("default").skills()) {
      if (profiles.at("live_pilot").find(skill.name) == nullptr) both.push_back(skill);
    }
    config.live_pilot_adm.skills = planner::SkillProfile("live_pilot+default", both);
  }
  return config;
}

}  // namespace adm::sim
