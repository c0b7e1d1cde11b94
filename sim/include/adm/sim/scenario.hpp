#pragma once

#include <map>
#include <string>
#include <utility>

#include "adm/planner/skills.hpp"

namespace adm::sim {

/// What the paper's "relocation 0 to 0.025" is a probability of, which it leaves open: that
/// each container moves in a step (the repository's reading), or that one container of the
/// arena does.
enum class RelocationUnit { kContainer, kArena };

/// One scenario of the task-level benchmark and the choices shared by all of them
/// (config/benchmark.yaml, documented in docs/benchmark.md).
struct Scenario {
  std::string name;
  int containers = 6;
  int grid = 5;
  int budget = 80;
  double relocation = 0.0;  ///< per step, of each container or of the arena (relocation_unit)
  RelocationUnit relocation_unit = RelocationUnit::kContainer;
  double false_report = 0.05;  ///< share of aerial reports that are false
  int latency = 2;             ///< steps from a sweep to its reports arriving
  double detection = 0.85;     ///< per container and sweep
  int report_period = 4;
  int relocation_radius = 2;
  double pick_failure = 0.05;
  int view_radius = 1;
  std::pair<double, double> true_confidence{0.55, 0.95};
  std::pair<double, double> false_confidence{0.30, 0.80};
  double onboard_confidence = 0.95;
};

/// ADM parameters of the benchmark (paper: K = 8, threshold 0.55, beta = 18).
struct AdmParameters {
  std::size_t k = 8;
  double acceptance_threshold = 0.55;
  double decay_horizon = 18.0;
  double sigma_min = 0.1;
  double aerial_weight = 0.8;
  double onboard_weight = 1.0;
  double association_radius = 0.5;
  double pose_tolerance = 0.1;
  bool use_distance = true;  ///< ablation: the score without its distance term
  /// Eq. 6 "may suppress a distant entity important to a future subgoal": with this option
  /// the distance term is the whole round trip robot -> entity -> its station, so an entity
  /// far from the robot but near its station keeps its rank.
  bool task_relevance = false;
  /// The robot's skills (config/skills.yaml, profile default): D(P) of the policy's plan is
  /// read from their signatures, as the planner node reads it.
  planner::SkillProfile skills;
};

struct BenchmarkConfig {
  std::map<std::string, Scenario> scenarios;
  AdmParameters adm;
  Scenario live_pilot;
  AdmParameters live_pilot_adm;
};

/// Read config/benchmark.yaml. Throws memory::MemoryError naming the key.
BenchmarkConfig loadBenchmarkConfig(const std::string& path);

}  // namespace adm::sim
