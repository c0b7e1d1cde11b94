// Retrieval + query construction at 10 .. 10,000 active records (K = 8), validation time per
// plan, the lookout search over a map, and the query size over a long synthetic mission
// driven through the real memory.
// Run: rosrun adm adm_planner_bench   (or .ws/devel/lib/adm/adm_planner_bench)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/planner/exploration.hpp"
#include "adm/planner/query.hpp"
#include "adm/planner/retrieval.hpp"
#include "adm/planner/validator.hpp"

namespace adm::planner {
namespace {

memory::StaticMemory statics() {
  return memory::StaticMemory({"red_can", "blue_can"},
                              {{"bin_red", Eigen::Vector3d(3, 1, 0), 0.0, {"red_can"}},
                               {"bin_blue", Eigen::Vector3d(3, -1, 0), 0.0, {"blue_can"}}},
                              {}, {"Carry at most one container at a time."});
}

SkillProfile skills() {
  return parseSkillProfiles(R"(
default:
  navigate: {args: {target: entity|station|pose}, hand: any}
  approach: {args: {entity: entity}, hand: empty, statuses: [observed, assigned, failed], after: navigate}
  grasp: {args: {entity: entity}, hand: empty, effect: pick, statuses: [observed, assigned, failed], after: approach}
  deliver: {args: {station: station}, hand: holding, effect: place, after: navigate}
  verify: {args: {target: entity|station}, hand: any}
)")
      .at("default");
}

std::vector<MemoryRecord> records(std::int64_t n) {
  std::vector<MemoryRecord> out;
  std::uint32_t state = 7;
  for (std::int64_t i = 1; i <= n; ++i) {
    state = state * 1664525u + 1013904223u;
    MemoryRecord r;
    r.id = static_cast<EntityId>(i);
    r.class_name = i % 2 ? "red_can" : "blue_can";
    r.position = Eigen::Vector3d((state >> 8) % 5000 / 100.0, (state >> 4) % 5000 / 100.0, 0);
    r.support = 0.3 + (state % 70) / 100.0;
    r.status = i % 10 == 0 ? Status::kDelivered : Status::kObserved;
    out.push_back(r);
  }
  return out;
}

void BM_RetrieveAndBuildQuery(benchmark::State& state) {
  const auto all = records(state.range(0));
  const auto statics_ = statics();
  const auto skills_ = skills();
  RetrievalConfig config;
  config.k = 8;
  ExecutionState robot;
  robot.robot_position = Eigen::Vector3d(25, 25, 0);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto retrieved = retrieve(all, robot.robot_position, 0.0, config);
    const Query q = buildQuery(Goal{}, robot, statics_, skills_, retrieved, {});
    bytes = q.text.size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["query_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RetrieveAndBuildQuery)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond);

void BM_ValidatePlan(benchmark::State& state) {
  const auto statics_ = statics();
  const auto skills_ = skills();
  ValidationContext context;
  context.skills = &skills_;
  context.statics = &statics_;
  for (const auto& r : records(state.range(0))) context.records[r.id] = r;
  const Plan plan{{"navigate", 1, "", std::nullopt},
                  {"approach", 1, "", std::nullopt},
                  {"grasp", 1, "", std::nullopt},
                  {"navigate", 0, "bin_red", std::nullopt},
                  {"deliver", 0, "bin_red", std::nullopt}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(validatePlan(plan, context));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ValidatePlan)->Arg(100)->Arg(10000)->Unit(benchmark::kMicrosecond);

/// One lookout search (unknownFloor, lookedAt and chooseLookout, as the planner runs them)
/// on a square free map of `range(0)` m at 5 cm, walls around it, with the planner's
/// defaults. range(1): the share of the floor unknown, in percent (100: the mission's start,
/// before any camera saw anything), in a band along one wall.
void BM_LookoutSearch(benchmark::State& state) {
  const double side = static_cast<double>(state.range(0));
  FloorMap map;
  map.resolution = 0.05;
  map.width = map.height = static_cast<int>(side / map.resolution);
  map.data.assign(static_cast<std::size_t>(map.width * map.height), 0);
  for (int i = 0; i < map.width; ++i) {
    map.data[static_cast<std::size_t>(i)] = 100;
    map.data[static_cast<std::size_t>((map.height - 1) * map.width + i)] = 100;
    map.data[static_cast<std::size_t>(i * map.width)] = 100;
    map.data[static_cast<std::size_t>(i * map.width + map.width - 1)] = 100;
  }
  FloorMap robot_seen = map;
  const int unknown_rows = static_cast<int>(map.height * state.range(1) / 100);
  for (std::size_t i = 0; i < robot_seen.data.size(); ++i) {
    robot_seen.data[i] = static_cast<int>(i / map.width) < unknown_rows ? -1 : 0;
  }
  const LookoutConfig config;
  const std::vector<Pose2D> visited = {{side / 2.0, side / 2.0, 0.0}};
  for (auto _ : state) {
    const FloorMap unknown = lookedAt(unknownFloor(map, robot_seen, FloorMap{}), visited, config);
    benchmark::DoNotOptimize(chooseLookout(map, unknown, {side / 2.0, side / 2.0}, config));
  }
}
BENCHMARK(BM_LookoutSearch)
    ->Args({4, 100})
    ->Args({4, 10})
    ->Args({10, 100})
    ->Args({10, 10})
    ->Args({20, 10})
    ->Unit(benchmark::kMillisecond);

/// A long mission: containers keep appearing and being reported (with noise and false
/// reports), one is delivered every 25 steps. The query size must stay bounded by K.
void printMissionTable() {
  memory::DynamicMemory memory(memory::MemoryConfig{}, statics());
  const auto skills_ = skills();
  RetrievalConfig config;
  std::uint32_t rng = 3;
  auto next = [&rng]() {
    rng = rng * 1664525u + 1013904223u;
    return (rng >> 8) / static_cast<double>(1u << 24);
  };
  std::size_t observations = 0;
  std::printf("\nquery size over a long synthetic mission (K = %zu)\n", config.k);
  std::printf("%8s %13s %9s %10s %5s %12s %13s\n", "step", "observations", "records", "delivered",
              "n_t", "query_bytes", "proxy_48+18n");
  std::size_t delivered = 0;
  for (int step = 1; step <= 5000; ++step) {
    const int containers = std::min(2000, 5 + step / 2);
    for (int k = 0; k < 4; ++k) {
      memory::Observation obs;
      const int c = static_cast<int>(next() * containers);
      obs.class_name = c % 2 ? "red_can" : "blue_can";
      obs.position = Eigen::Vector3d(c % 50, c / 50.0 * 1.5, 0) +
                     Eigen::Vector3d(next() * 0.1, next() * 0.1, 0);
      if (next() < 0.1) obs.position += Eigen::Vector3d(next() * 3, next() * 3, 0);  // false
      obs.confidence = 0.55 + 0.4 * next();
      obs.source = "aerial";
      obs.stamp = step;
      memory.observe(obs, step);
      ++observations;
    }
    if (step % 25 == 0 && !memory.records().empty()) {
      const auto id =
          memory.records()[static_cast<std::size_t>(next() * memory.records().size())].id;
      memory.applyOutcome({"grasp", id, "", true, true, "", static_cast<double>(step)}, step);
      const std::string bin = memory.record(id)->class_name == "red_can" ? "bin_red" : "bin_blue";
      if (memory.applyOutcome({"deliver", id, bin, true, true, "", static_cast<double>(step)}, step)
              .accepted) {
        ++delivered;
      }
    }
    if (step == 1 || step == 10 || step == 100 || step % 1000 == 0) {
      std::vector<MemoryRecord> all, terminal;
      for (const auto& r : memory.records()) {
        const memory::Candidate* best = r.belief.best();
        MemoryRecord m{r.id,
                       r.class_name,
                       r.position,
                       r.status,
                       best ? best->support : 0.0,
                       r.belief.stamp(),
                       r.station_id};
        all.push_back(m);
        if (m.status == Status::kDelivered) terminal.push_back(m);
      }
      ExecutionState robot;
      const auto retrieved = retrieve(all, robot.robot_position, step, config);
      const Query q = buildQuery(Goal{}, robot, statics(), skills_, retrieved, terminal);
      std::printf("%8d %13zu %9zu %10zu %5zu %12zu %13zu\n", step, observations, all.size(),
                  delivered, q.exposed(), q.text.size(), q.proxy());
    }
  }
}

}  // namespace
}  // namespace adm::planner

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  adm::planner::printMissionTable();
  return 0;
}
