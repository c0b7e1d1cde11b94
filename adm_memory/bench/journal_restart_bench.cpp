// Restart time and memory of memory_server's journal at 10k, 100k and 1M entries, with
// snapshots (the default, every 10,000 entries) and without. Each restart runs in a fresh
// child process so that its peak RSS is its own. Prints a table; times nothing in tests.
//
//   adm_journal_restart_bench [DIR]      (default: a folder under /tmp)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/mission_journal.hpp"

namespace {

using namespace adm::memory;
namespace fs = std::filesystem;

StaticMemory arena() {
  return StaticMemory({"red_can", "blue_can"},
                      {{"bin_red", Position(3, 0, 0), 0.0, {"red_can"}},
                       {"bin_blue", Position(0, 3, 0), 0.0, {"blue_can"}}});
}

/// A long mission: reports of 40 containers in a 6 m arena from both sources, 10 Hz.
void writeMission(const std::string& path, std::uint64_t entries, std::uint64_t compact_every) {
  DynamicMemory memory(MemoryConfig{}, arena());
  MissionJournal journal(path, "bench", false, compact_every, memory);
  memory.setJournal(&journal);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> container(0, 39);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (std::uint64_t i = 0; memory.seq() < entries; ++i) {
    const int c = container(rng);
    Observation obs;
    obs.class_name = c % 2 ? "red_can" : "blue_can";
    obs.position = Position((c % 8) * 0.75 + noise(rng), (c / 8) * 1.2 + noise(rng), 0);
    obs.confidence = 0.9;
    obs.source = i % 3 ? "aerial" : "onboard";
    obs.sensor_id = obs.source;
    obs.stamp = i * 0.1;
    memory.observe(obs, obs.stamp);
  }
  memory.setJournal(nullptr);
}

long rssKiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

/// Restart in a child: prints restore time, RSS before, after and at peak.
void restartInChild(const std::string& path, std::uint64_t compact_every) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    const long before = rssKiB();
    const auto start = std::chrono::steady_clock::now();
    DynamicMemory memory(MemoryConfig{}, arena());
    MissionJournal journal(path, "bench", false, compact_every, memory);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const long after = rssKiB();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf(" %10.1f %10llu %10ld %10ld %10ld %8.2f\n", ms,
                static_cast<unsigned long long>(journal.restored().replayed), before, after,
                usage.ru_maxrss,
                static_cast<double>(usage.ru_maxrss - before) /
                    static_cast<double>(std::max(1L, after - before)));
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

std::uintmax_t bytes(const std::string& path) {
  std::error_code error;
  const auto size = fs::file_size(path, error);
  return error ? 0 : size;
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path dir =
      argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "adm_restart_bench";
  fs::create_directories(dir);
  std::printf("%9s %8s %12s %10s %10s %10s %10s %10s %10s %8s\n", "entries", "snapshot",
              "journal B", "snap B", "restart ms", "replayed", "rss0 KiB", "rss KiB", "peak KiB",
              "peak/st");
  for (const std::uint64_t entries : {10000ULL, 100000ULL, 1000000ULL}) {
    for (const std::uint64_t every : {10000ULL, 0ULL}) {
      const std::string path =
          (dir / ("journal_" + std::to_string(entries) + "_" + std::to_string(every) + ".jsonl"))
              .string();
      for (const auto& file : fs::directory_iterator(dir)) fs::remove(file.path());
      writeMission(path, entries, every);
      std::printf("%9llu %8s %12ju %10ju", static_cast<unsigned long long>(entries),
                  every ? "10000" : "none", bytes(path), bytes(path + ".snapshot"));
      restartInChild(path, every);
    }
  }
  fs::remove_all(dir);
  return 0;
}
