#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "adm/sim/episode.hpp"
#include "adm/sim/scenario.hpp"

namespace adm::sim {

/// One faithful reading of a value the paper leaves open: a change to the benchmark's
/// configuration, and the paper's sentence it reads.
struct Reading {
  std::string name;
  std::string sentence;  ///< the paper's words it reads
  std::function<void(BenchmarkConfig&)> apply;
  /// The methods whose episodes it changes; empty: every method (it changes the world). A
  /// method's table under a combination is that under the readings that change it
  /// (Readings.EachReadingChangesOnlyTheMethodsItNames), so adm_bench runs each once.
  std::vector<Method> methods;

  bool changes(Method method) const;
};

/// The readings beside the repository's own (config/benchmark.yaml as shipped).
std::vector<Reading> readings();

/// What Table II measured for one scenario and method: successes of `trials`, and each
/// episode's context.
struct TableCell {
  int successes = 0;
  int trials = 0;
  std::vector<double> context;
};
/// scenario ("S-6", "D-10", "DN-14") -> method -> its cell.
using TableResult = std::map<std::string, std::map<Method, TableCell>>;

/// How close a table comes to the paper's Table II.
struct Closeness {
  int cells_inside = 0;  ///< of the paper's 20 (success in 3 scenarios, DN-14 context, 5 methods)
  int cells = 20;
  int orderings_kept = 0;  ///< of the paper's 9 (orderings())
  int orderings = 9;
  std::vector<std::string> orderings_broken;
};

/// The paper's Table II: success (%) by scenario and method, and DN-14's mean context.
double paperSuccess(const std::string& scenario, Method method);
double paperContext(Method method);

/// A cell's mean context.
double meanContext(const TableCell& cell);

/// The 95 % interval of a mean context: mean +- 1.96 s / sqrt(n).
std::pair<double, double> meanInterval(const std::vector<double>& values);

/// The paper's cells that fall inside our 95 % intervals (Wilson for success, the mean's for
/// context), and the paper's orderings the table keeps: no memory < static < unfiltered <=
/// ADM in success at D-10 and at DN-14, and ADM < oracle < static < unfiltered in DN-14's
/// context.
Closeness closeness(const TableResult& table);

}  // namespace adm::sim
