#include "adm/sim/tape.hpp"

#include <algorithm>
#include <cstdlib>
#include <functional>

namespace adm::sim {
namespace {

/// splitmix64: a small, portable generator, so tapes are identical on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t state_;
};

bool isStation(const Tape& tape, const Cell& c) {
  return c == tape.stations[0] || c == tape.stations[1];
}

Report sweepReport(const Scenario& s, const Tape& tape, Random& rng, int container, int step) {
  Report r;
  r.made = step;
  if (rng.uniform() < s.false_report) {
    r.container = -1;
    r.cls = rng.below(2);
    r.cell = {rng.below(s.grid), rng.below(s.grid)};
    r.confidence = rng.uniform(s.false_confidence.first, s.false_confidence.second);
  } else {
    r.container = container;
    r.cls = tape.classes[static_cast<std::size_t>(container)];
    r.cell = tape.positions[static_cast<std::size_t>(step)][static_cast<std::size_t>(container)];
    r.confidence = rng.uniform(s.true_confidence.first, s.true_confidence.second);
  }
  return r;
}

}  // namespace

int manhattan(const Cell& a, const Cell& b) { return std::abs(a.x - b.x) + std::abs(a.y - b.y); }
int chebyshev(const Cell& a, const Cell& b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y));
}

Tape makeTape(const Scenario& s, std::uint64_t seed) {
  Random rng(seed * 0x100000001B3ULL ^ std::hash<std::string>{}(s.name));
  Tape tape;
  tape.seed = seed;
  tape.stations[0] = {s.grid - 1, 0};
  tape.stations[1] = {s.grid - 1, s.grid - 1};
  std::vector<Cell> cells;
  for (int i = 0; i < s.containers; ++i) {
    tape.classes.push_back(i % 2);
    Cell c;
    do {
      c = {rng.below(s.grid), rng.below(s.grid)};
    } while (isStation(tape, c) || c == Cell{0, 0} ||
             std::find(cells.begin(), cells.end(), c) != cells.end());
    cells.push_back(c);
  }
  tape.positions.push_back(cells);
  // A relocated container lands within relocation_radius cells, off the stations.
  const auto relocate = [&](Cell& c) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      const Cell moved{
          std::clamp(c.x + rng.below(2 * s.relocation_radius + 1) - s.relocation_radius, 0,
                     s.grid - 1),
          std::clamp(c.y + rng.below(2 * s.relocation_radius + 1) - s.relocation_radius, 0,
                     s.grid - 1)};
      if (moved != c && !isStation(tape, moved)) {
        c = moved;
        return;
      }
    }
  };
  for (int t = 1; t < s.budget; ++t) {
    std::vector<Cell> next = tape.positions.back();
    if (s.relocation_unit == RelocationUnit::kContainer) {
      for (auto& c : next) {
        if (rng.uniform() < s.relocation) relocate(c);
      }
    } else if (rng.uniform() < s.relocation && !next.empty()) {
      relocate(next[static_cast<std::size_t>(rng.below(static_cast<int>(next.size())))]);
    }
    tape.positions.push_back(next);
  }
  tape.arrivals.assign(static_cast<std::size_t>(s.budget), {});
  for (int c = 0; c < s.containers; ++c) {
    if (rng.uniform() < s.detection) tape.initial_scan.push_back(sweepReport(s, tape, rng, c, 0));
  }
  for (int t = s.report_period; t < s.budget; t += s.report_period) {
    for (int c = 0; c < s.containers; ++c) {
      if (rng.uniform() >= s.detection) continue;  // missed detection
      Report r = sweepReport(s, tape, rng, c, t);
      r.arrives = t + s.latency;
      if (r.arrives < s.budget) tape.arrivals[static_cast<std::size_t>(r.arrives)].push_back(r);
    }
  }
  for (int t = 0; t < s.budget; ++t) tape.pick_draws.push_back(rng.uniform());
  return tape;
}

}  // namespace adm::sim
