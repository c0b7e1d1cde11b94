// Observation-update throughput of the dynamic memory at 10 .. 10,000 active entities.
// Run: rosrun adm adm_memory_bench   (or .ws/devel/lib/adm/adm_memory_bench)
#include <benchmark/benchmark.h>

#include <array>

#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/mission_journal.hpp"

namespace adm::memory {
namespace {

constexpr int kRing = 4096;

StaticMemory statics() { return StaticMemory({"red_can", "blue_can"}, {}); }

/// Entities on a 1 m grid, so each observation associates with exactly one of them.
Position slot(std::int64_t i, std::int64_t n) {
  const auto side = static_cast<std::int64_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  return Position(static_cast<double>(i % side), static_cast<double>(i / side), 0.0);
}

struct Workload {
  std::unique_ptr<DynamicMemory> memory;
  std::vector<Observation> ring;
};

/// N entities, then a ring of aerial reports spread over them. Offsets of 0.15 m keep up to
/// four candidates alive per entity, all under the max_candidates bound.
Workload makeWorkload(std::int64_t n) {
  Workload w{std::make_unique<DynamicMemory>(MemoryConfig{}, statics()), {}};
  for (std::int64_t i = 0; i < n; ++i) {
    Observation obs;
    obs.class_name = i % 2 ? "blue_can" : "red_can";
    obs.position = slot(i, n);
    obs.confidence = 0.9;
    obs.source = "aerial";
    w.memory->observe(obs, 0.0);
  }
  std::uint32_t state = 99;
  for (int k = 0; k < kRing; ++k) {
    state = state * 1664525u + 1013904223u;
    const std::int64_t i = static_cast<std::int64_t>(state >> 8) % n;
    Observation obs;
    obs.class_name = i % 2 ? "blue_can" : "red_can";
    obs.position = slot(i, n) + Position(0.15 * (k % 4), 0.0, 0.0);
    obs.confidence = 0.6 + 0.3 * ((state >> 4) % 100) / 100.0;
    obs.source = (k % 5 == 0) ? "onboard" : "aerial";
    w.ring.push_back(obs);
  }
  return w;
}

void BM_ObservationUpdate(benchmark::State& state) {
  Workload w = makeWorkload(state.range(0));
  double t = 1.0;
  std::size_t k = 0;
  std::size_t max_candidates = 0;
  for (auto _ : state) {
    Observation& obs = w.ring[k++ % kRing];
    obs.stamp = t;
    benchmark::DoNotOptimize(w.memory->observe(obs, t));
    t += 1e-3;
  }
  for (const auto& record : w.memory->records()) {
    max_candidates = std::max(max_candidates, record.belief.candidates().size());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["entities"] = static_cast<double>(w.memory->records().size());
  state.counters["max_candidates"] = static_cast<double>(max_candidates);
}
BENCHMARK(BM_ObservationUpdate)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

/// The same updates with the mission journal on a file, by durability mode: 0 none (written,
/// never synced), 1 group commit (synced every 50 ms, memory_server's default), 2 per entry.
void BM_ObservationUpdateJournaled(benchmark::State& state) {
  Workload w = makeWorkload(10000);
  const auto dir = std::filesystem::temp_directory_path() / "adm_memory_bench_journal";
  std::filesystem::remove_all(dir);
  const Durability mode = std::array<Durability, 3>{Durability::kNone, Durability::kGroup,
                                                    Durability::kPerEntry}[state.range(0)];
  DynamicMemory memory(MemoryConfig{}, w.memory->staticMemory());
  MissionJournal journal((dir / "journal.jsonl").string(), "bench", false, 10000, memory, mode);
  memory.setJournal(&journal);
  double t = 1.0;
  std::size_t k = 0;
  for (auto _ : state) {
    Observation& obs = w.ring[k++ % kRing];
    obs.stamp = t;
    benchmark::DoNotOptimize(memory.observe(obs, t));
    t += 1e-3;
  }
  memory.setJournal(nullptr);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(toString(mode));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ObservationUpdateJournaled)->Arg(0)->Arg(1)->Arg(2);

}  // namespace
}  // namespace adm::memory

BENCHMARK_MAIN();
