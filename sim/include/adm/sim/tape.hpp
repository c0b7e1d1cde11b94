#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "adm/sim/scenario.hpp"

namespace adm::sim {

struct Cell {
  int x = 0;
  int y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

int manhattan(const Cell& a, const Cell& b);
int chebyshev(const Cell& a, const Cell& b);

/// One aerial report: made at `made`, available to the robot at `arrives`.
struct Report {
  int made = 0;
  int arrives = 0;
  int container = -1;  ///< the container it is about; -1: a false report
  int cls = 0;         ///< 0 red, 1 blue
  Cell cell;
  double confidence = 0.0;
};

/// Everything random about one seed, drawn once and shared by every method: the world's
/// evolution without the robot, the aerial reports, the initial scan and the pick draws.
struct Tape {
  std::vector<int> classes;                   ///< per container
  std::vector<std::vector<Cell>> positions;   ///< [step][container], the robot aside
  std::vector<std::vector<Report>> arrivals;  ///< [step]: reports that arrive then
  std::vector<Report> initial_scan;           ///< the static map, a sweep at step 0
  std::vector<double> pick_draws;             ///< [step] uniform draw for PICK failure
  Cell stations[2];                           ///< station of class 0 and of class 1
  std::uint64_t seed = 0;                     ///< the seed it was drawn from
};

/// Deterministic in (scenario, seed).
Tape makeTape(const Scenario& scenario, std::uint64_t seed);

}  // namespace adm::sim
