#include "adm/sim/readings.hpp"

#include <algorithm>
#include <cmath>

#include "adm/sim/stats.hpp"

namespace adm::sim {

std::vector<Reading> readings() {
  return {
      {"relocation_per_arena",
       "\"relocation 0 to 0.025\": a probability per step, of each container (ours) or of one "
       "container of the arena",
       [](BenchmarkConfig& c) {
         for (auto& [name, s] : c.scenarios) s.relocation_unit = RelocationUnit::kArena;
       }},
      {"d10_with_s6_noise",
       "D-10 is \"dynamic\" and DN-14 \"dynamic and noisy\": D-10 takes S-6's noise (false "
       "reports, latency, detection) and its own relocation, not the midpoints (ours)",
       [](BenchmarkConfig& c) {
         const Scenario& s6 = c.scenarios.at("S-6");
         Scenario& d10 = c.scenarios.at("D-10");
         d10.false_report = s6.false_report;
         d10.latency = s6.latency;
         d10.detection = s6.detection;
       }},
      {"static_initial_layout",
       "\"Keeping only the initial map\", \"initial static memory\": the initial layout, "
       "every container where it stood, not the step-0 sweep with its misses and false "
       "reports (ours)",
       [](BenchmarkConfig& c) {
         for (auto& [name, s] : c.scenarios) s.static_content = StaticContent::kInitialLayout;
       },
       {Method::kStatic}},
      {"no_memory_current_reports",
       "\"No memory\" (Huang et al., zero-shot planners that act on the observation at hand): "
       "the planner is shown this step's aerial reports as well as its view, and keeps none "
       "(ours shows it no report)",
       [](BenchmarkConfig& c) {
         for (auto& [name, s] : c.scenarios) s.no_memory_reports = true;
       },
       {Method::kNoMemory}},
      {"no_memory_random_walk",
       "\"No memory\" (Huang et al.) keeps nothing between steps, not even where it has "
       "searched: it explores by a random walk (ours by a step-indexed serpentine sweep, "
       "whose phase covers the arena in order)",
       [](BenchmarkConfig& c) {
         for (auto& [name, s] : c.scenarios) s.no_memory_random_walk = true;
       },
       {Method::kNoMemory}},
      {"unfiltered_every_report",
       "\"Appending every observation\": every aerial report, not only those at or above the "
       "acceptance threshold, which the paper names as part of Attention (ours applies it)",
       [](BenchmarkConfig& c) {
         for (auto& [name, s] : c.scenarios) s.unfiltered_threshold = false;
       },
       {Method::kUnfiltered}},
      {"unfiltered_never_superseded",
       "Appending every observation \"retains mutually inconsistent records\": none is "
       "dropped when the robot's own view disproves it (ours drops it)",
       [](BenchmarkConfig& c) {
         for (auto& [name, s] : c.scenarios) s.unfiltered_supersedes = false;
       },
       {Method::kUnfiltered}},
  };
}

bool Reading::changes(Method method) const {
  return methods.empty() || std::find(methods.begin(), methods.end(), method) != methods.end();
}

double paperSuccess(const std::string& scenario, Method method) {
  // Table II of the paper, in percent of 100 paired seeds.
  static const std::map<std::string, std::map<Method, double>> kSuccess{
      {"S-6",
       {{Method::kNoMemory, 63},
        {Method::kStatic, 100},
        {Method::kUnfiltered, 100},
        {Method::kAdm, 100},
        {Method::kOracle, 100}}},
      {"D-10",
       {{Method::kNoMemory, 17},
        {Method::kStatic, 84},
        {Method::kUnfiltered, 96},
        {Method::kAdm, 98},
        {Method::kOracle, 98}}},
      {"DN-14",
       {{Method::kNoMemory, 11},
        {Method::kStatic, 62},
        {Method::kUnfiltered, 97},
        {Method::kAdm, 100},
        {Method::kOracle, 100}}}};
  return kSuccess.at(scenario).at(method);
}

double paperContext(Method method) {
  static const std::map<Method, double> kContext{{Method::kNoMemory, 5978},
                                                 {Method::kStatic, 3876},
                                                 {Method::kUnfiltered, 53049},
                                                 {Method::kAdm, 2212},
                                                 {Method::kOracle, 2576}};
  return kContext.at(method);
}

std::pair<double, double> meanInterval(const std::vector<double>& values) {
  if (values.empty()) return {0.0, 0.0};
  double sum = 0.0;
  for (const double v : values) sum += v;
  const double n = static_cast<double>(values.size());
  const double mean = sum / n;
  double squares = 0.0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  const double sd = values.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  const double half = 1.96 * sd / std::sqrt(n);
  return {mean - half, mean + half};
}

namespace {

double successRate(const TableCell& cell) {
  return cell.trials > 0 ? 100.0 * cell.successes / cell.trials : 0.0;
}

}  // namespace

double meanContext(const TableCell& cell) {
  double sum = 0.0;
  for (const double v : cell.context) sum += v;
  return cell.context.empty() ? 0.0 : sum / static_cast<double>(cell.context.size());
}

Closeness closeness(const TableResult& table) {
  Closeness out;
  for (const auto& scenario : {"S-6", "D-10", "DN-14"}) {
    for (const Method m : allMethods()) {
      const TableCell& cell = table.at(scenario).at(m);
      const auto [lo, hi] = wilson(cell.successes, cell.trials);
      const double paper = paperSuccess(scenario, m) / 100.0;
      out.cells_inside += paper >= lo - 1e-12 && paper <= hi + 1e-12 ? 1 : 0;
    }
  }
  for (const Method m : allMethods()) {
    const auto [lo, hi] = meanInterval(table.at("DN-14").at(m).context);
    const double paper = paperContext(m);
    out.cells_inside += paper >= lo && paper <= hi ? 1 : 0;
  }
  const auto keep = [&out](bool kept, const std::string& what) {
    if (kept) {
      ++out.orderings_kept;
    } else {
      out.orderings_broken.push_back(what);
    }
  };
  for (const auto& scenario : {"D-10", "DN-14"}) {
    const auto& row = table.at(scenario);
    const std::string at = std::string(" at ") + scenario;
    const double none = successRate(row.at(Method::kNoMemory)),
                 fixed = successRate(row.at(Method::kStatic)),
                 unfiltered = successRate(row.at(Method::kUnfiltered)),
                 adm = successRate(row.at(Method::kAdm));
    keep(none < fixed, "no memory < static" + at);
    keep(fixed < unfiltered, "static < unfiltered" + at);
    keep(unfiltered <= adm, "unfiltered <= ADM" + at);
  }
  const auto& dn = table.at("DN-14");
  const double adm = meanContext(dn.at(Method::kAdm)), oracle = meanContext(dn.at(Method::kOracle)),
               fixed = meanContext(dn.at(Method::kStatic)),
               unfiltered = meanContext(dn.at(Method::kUnfiltered));
  keep(adm < oracle, "context ADM < oracle");
  keep(oracle < fixed, "context oracle < static");
  keep(fixed < unfiltered, "context static < unfiltered");
  return out;
}

}  // namespace adm::sim
