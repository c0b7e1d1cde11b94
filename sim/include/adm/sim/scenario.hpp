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

/// What static memory's "initial map" holds ("keeping only the initial map", "initial static
/// memory"), which the paper leaves open: the step-0 sweep with its misses and false reports
/// (the repository's reading), or the initial layout itself, every container where it stood.
enum class StaticContent { kInitialSweep, kInitialLayout };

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
  StaticContent static_content = StaticContent::kInitialSweep;
  /// Unfiltered memory "appending every observation ... retains mutually inconsistent
  /// records". The repository's reading applies the acceptance threshold to what it appends
  /// (the paper names the threshold as part of Attention, so a reading without it is as
  /// faithful) and drops a record its own view disproves.
  bool unfiltered_threshold = true;
  bool unfiltered_supersedes = true;
  /// "No memory" keeps nothing between steps. The repository's reading gives it no report at
  /// all, only its view; the other shows it the aerial reports that arrive in this step too.
  bool no_memory_reports = false;
  /// Where no memory explores: the repository's reading, a step-indexed serpentine sweep
  /// (CoverageSweep: it needs no record, yet its phase says where it has been), or a random
  /// walk, which keeps nothing at all.
  bool no_memory_random_walk = false;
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
