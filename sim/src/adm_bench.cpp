// The paper's task-level memory evaluation (Table II) with the product's own memory,
// retrieval and policy, plus the ablations the paper leaves open.
//   rosrun adm adm_bench --out DIR [--seeds 100] [--no-ablations] [--threads 2]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "adm/memory/types.hpp"
#include "adm/planner/llm_transport.hpp"
#include "adm/sim/episode.hpp"
#include "adm/sim/llm_chooser.hpp"
#include "adm/sim/readings.hpp"
#include "adm/sim/stats.hpp"

namespace {

using namespace adm::sim;

struct Options {
  std::string out = "bench_out";
  std::string config = ADM_CONFIG_DIR "/benchmark.yaml";
  std::string plot = ADM_PLOT_SCRIPT;
  int seeds = 100;
  int first_seed = 1;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  bool ablations = true;
  bool readings = false;  ///< Table II under each reading of what the paper leaves open
  bool quiet = false;
  /// Progress as one \r-updated line on a terminal; elsewhere (a CI log) one line per run.
  bool tty = isatty(fileno(stderr)) != 0;
  // Live-LLM mode (the paper's pilot): planned through an OpenAI-compatible server.
  std::string live_url;
  std::string live_api = "openai_responses";
  std::string live_model = "gpt-5-mini-2025-08-07";  // the paper's frozen snapshot
  std::string live_dialect = "auto";
  int live_seeds = 3;
  bool live_only = false;
  bool live_query_schema = true;  ///< each ask under its query's own schema, else plan.schema.json
};

struct Row {
  std::string scenario, method, variant;
  std::vector<EpisodeResult> episodes;  // by seed
};

/// Run `count` episodes in parallel; results are placed by seed, so threads never change them.
std::vector<EpisodeResult> runSeeds(const Scenario& s, const AdmParameters& adm, Method method,
                                    const Options& o, const std::string& label) {
  std::vector<EpisodeResult> results(static_cast<std::size_t>(o.seeds));
  std::atomic<int> next{0}, done{0};
  std::mutex print;
  auto work = [&]() {
    for (int i = next++; i < o.seeds; i = next++) {
      const Tape tape = makeTape(s, static_cast<std::uint64_t>(o.first_seed + i));
      results[static_cast<std::size_t>(i)] = runEpisode(s, adm, method, tape);
      const int finished = ++done;
      if (!o.quiet && (finished == o.seeds || (o.tty && finished % 10 == 0))) {
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, o.tty ? "\r  %-44s %4d/%d" : "  %-44s %4d/%d\n", label.c_str(),
                     finished, o.seeds);
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < o.threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  return results;
}

double mean(const std::vector<EpisodeResult>& e,
            const std::function<double(const EpisodeResult&)>& f) {
  double sum = 0.0;
  for (const auto& r : e) sum += f(r);
  return e.empty() ? 0.0 : sum / static_cast<double>(e.size());
}

std::vector<double> column(const std::vector<EpisodeResult>& e,
                           const std::function<double(const EpisodeResult&)>& f) {
  std::vector<double> out;
  for (const auto& r : e) out.push_back(f(r));
  return out;
}

int successes(const std::vector<EpisodeResult>& e) {
  return static_cast<int>(
      std::count_if(e.begin(), e.end(), [](const auto& r) { return r.success; }));
}

const auto kSuccess = [](const EpisodeResult& r) { return r.success ? 100.0 : 0.0; };
const auto kContext = [](const EpisodeResult& r) { return static_cast<double>(r.context); };

void writeSummaryHeader(std::ofstream& csv) {
  csv << "scenario,method,success,context,success_lo,success_hi,steps,planner_calls,"
         "failed_actions,stale_visits,exposed_per_call,seeds,variant\n";
}

void writeSummary(std::ofstream& csv, const Row& row) {
  const auto& e = row.episodes;
  const auto [lo, hi] = wilson(successes(e), static_cast<int>(e.size()));
  const double calls = mean(e, [](const auto& r) { return r.planner_calls; });
  csv << row.scenario << ',' << row.method << ',' << mean(e, kSuccess) << ',' << mean(e, kContext)
      << ',' << 100 * lo << ',' << 100 * hi << ',' << mean(e, [](const auto& r) { return r.steps; })
      << ',' << calls << ',' << mean(e, [](const auto& r) { return r.failed_actions; }) << ','
      << mean(e, [](const auto& r) { return r.stale_visits; }) << ','
      << (calls > 0 ? mean(e, [](const auto& r) { return r.exposed_total; }) / calls : 0.0) << ','
      << e.size() << ',' << row.variant << '\n';
}

void printRow(const Row& row, const char* label) {
  const auto& e = row.episodes;
  const auto [lo, hi] = wilson(successes(e), static_cast<int>(e.size()));
  std::printf("  %-20s %6.1f%% [%5.1f, %5.1f] %10.0f %8.1f %7.1f %7.2f %7.2f\n", label,
              mean(e, kSuccess), 100 * lo, 100 * hi, mean(e, kContext),
              mean(e, [](const auto& r) { return r.steps; }),
              mean(e, [](const auto& r) { return r.planner_calls; }),
              mean(e, [](const auto& r) { return r.failed_actions; }),
              mean(e, [](const auto& r) { return r.stale_visits; }));
}

void printHeader(const std::string& title) {
  std::printf("\n%s\n  %-20s %7s %14s %10s %8s %7s %7s %7s\n", title.c_str(), "", "success",
              "Wilson 95%", "context", "steps", "calls", "failed", "stale");
}

void printDifference(const std::string& what, const Row& a, const Row& b) {
  const auto [slo, shi] =
      pairedBootstrap(column(a.episodes, kSuccess), column(b.episodes, kSuccess));
  const auto [clo, chi] =
      pairedBootstrap(column(a.episodes, kContext), column(b.episodes, kContext));
  std::printf("  %-26s success %+6.1f pts [%+6.1f, %+6.1f]   context %+9.0f [%+9.0f, %+9.0f]\n",
              what.c_str(), mean(a.episodes, kSuccess) - mean(b.episodes, kSuccess), slo, shi,
              mean(a.episodes, kContext) - mean(b.episodes, kContext), clo, chi);
}

struct Ablation {
  std::string name;
  std::vector<std::pair<std::string, std::function<void(AdmParameters&)>>> variants;
};

std::vector<Ablation> ablations() {
  std::vector<Ablation> out;
  Ablation k{"k", {}};
  for (int v : {2, 4, 6, 8, 12, 16})
    k.variants.push_back(
        {"K=" + std::to_string(v), [v](AdmParameters& p) { p.k = static_cast<std::size_t>(v); }});
  Ablation beta{"beta", {}};
  for (double v : {6.0, 12.0, 18.0, 36.0, 72.0}) {
    beta.variants.push_back({"beta=" + std::to_string(static_cast<int>(v)),
                             [v](AdmParameters& p) { p.decay_horizon = v; }});
  }
  Ablation threshold{"threshold", {}};
  for (double v : {0.3, 0.45, 0.55, 0.7}) {
    std::ostringstream name;
    name << "threshold=" << v;
    threshold.variants.push_back(
        {name.str(), [v](AdmParameters& p) { p.acceptance_threshold = v; }});
  }
  Ablation weights{"source_weights", {}};
  for (double v : {0.4, 0.6, 0.8, 1.0}) {
    std::ostringstream name;
    name << "w_aerial=" << v;
    weights.variants.push_back({name.str(), [v](AdmParameters& p) { p.aerial_weight = v; }});
  }
  Ablation distance{"distance_term",
                    {{"with distance", [](AdmParameters&) {}},
                     {"without distance", [](AdmParameters& p) { p.use_distance = false; }}}};
  Ablation relevance{"task_relevance",
                     {{"Eq. 6", [](AdmParameters&) {}},
                      {"round trip", [](AdmParameters& p) { p.task_relevance = true; }}}};
  return {k, beta, threshold, weights, distance, relevance};
}

int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--out")
      o.out = value();
    else if (a == "--config")
      o.config = value();
    else if (a == "--seeds")
      o.seeds = std::stoi(value());
    else if (a == "--first-seed")
      o.first_seed = std::stoi(value());
    else if (a == "--threads")
      o.threads = static_cast<unsigned>(std::max(1, std::stoi(value())));
    else if (a == "--no-ablations")
      o.ablations = false;
    else if (a == "--readings")
      o.readings = true;
    else if (a == "--no-plot")
      o.plot.clear();
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--live-url")
      o.live_url = value();
    else if (a == "--live-api")
      o.live_api = value();
    else if (a == "--live-model")
      o.live_model = value();
    else if (a == "--live-dialect")
      o.live_dialect = value();
    else if (a == "--live-seeds")
      o.live_seeds = std::stoi(value());
    else if (a == "--live-only")
      o.live_only = true;
    else if (a == "--live-plan-schema")
      o.live_query_schema = false;
    else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: adm_bench [--out DIR] [--seeds N] [--first-seed S] [--threads T]\n"
          "                 [--config benchmark.yaml] [--no-ablations] [--no-plot] [--quiet]\n"
          "                 [--readings]\n"
          "                 [--live-url URL [--live-api openai_responses|openai_chat]\n"
          "                  [--live-model M] [--live-dialect "
          "auto|openai|json_object_schema|json_object]\n"
          "                  [--live-seeds N] [--live-only] [--live-plan-schema]]\n"
          "The live mode plans through an OpenAI-compatible server; the key comes from\n"
          "OPENAI_API_KEY. --live-plan-schema sends config/plan.schema.json with every ask instead "
          "of\n"
          "each query's own schema.\n");
      return 0;
    } else {
      throw std::runtime_error("unknown argument " + a + " (see --help)");
    }
  }
  if (o.seeds < 1) throw std::runtime_error("--seeds must be >= 1");
  return -1;
}

/// The figures of the CSVs in o.out (scripts/plot_bench.py), unless --no-plot.
int plot(const Options& o) {
  std::fflush(stdout);
  if (o.plot.empty()) return 0;
  const std::string command = "/usr/bin/python3 '" + o.plot + "' '" + o.out + "'";
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "adm_bench: plotting failed (%s)\n", command.c_str());
    return 1;
  }
  return 0;
}

/// Table II under the repository's reading, each other reading alone, and every combination
/// of them; readings.csv, and the combination closest to the paper.
int runReadings(const Options& o, const BenchmarkConfig& base) {
  const std::vector<Reading> all = readings();
  Options quiet = o;
  quiet.quiet = true;
  std::ofstream csv(o.out + "/readings.csv");
  csv << "readings,cells_inside,cells,orderings_kept,orderings,orderings_broken";
  for (const auto& scenario : {"D-10", "DN-14"})
    for (const Method m : allMethods()) csv << ',' << scenario << ' ' << toString(m) << " %";
  csv << ",DN-14 context adm,DN-14 context unfiltered\n";
  // The paper's own figures first, to read each reading against.
  csv << "paper,,,,,";
  for (const auto& scenario : {"D-10", "DN-14"})
    for (const Method m : allMethods()) csv << ',' << paperSuccess(scenario, m);
  csv << ',' << paperContext(Method::kAdm) << ',' << paperContext(Method::kUnfiltered) << '\n';
  std::printf(
      "Table II under each reading (%d seeds); paper cells inside our 95%% intervals of 20, "
      "orderings kept of 9\n",
      o.seeds);
  std::printf("  %-44s %5s %5s  DN-14 success (none/static/unfiltered/ADM/oracle), ADM context\n",
              "readings", "cells", "order");
  std::string best_name;
  Closeness best;
  // A method's cell under a combination is its cell under the readings of it that change the
  // method (Reading::methods): each is run once.
  std::map<std::tuple<std::string, Method, std::size_t>, TableCell> runs;
  for (std::size_t subset = 0; subset < (std::size_t{1} << all.size()); ++subset) {
    BenchmarkConfig config = base;
    std::string name;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if ((subset >> i & 1U) == 0) continue;
      all[i].apply(config);
      name += (name.empty() ? "" : "+") + all[i].name;
    }
    if (name.empty()) name = "repository";
    TableResult table;
    for (const auto& scenario : {"S-6", "D-10", "DN-14"}) {
      for (const Method m : allMethods()) {
        std::size_t relevant = 0;
        for (std::size_t i = 0; i < all.size(); ++i)
          if (all[i].changes(m)) relevant |= subset & (std::size_t{1} << i);
        const auto key = std::make_tuple(std::string(scenario), m, relevant);
        if (runs.count(key) == 0) {
          const auto episodes = runSeeds(config.scenarios.at(scenario), config.adm, m, quiet, "");
          runs[key] = {successes(episodes), static_cast<int>(episodes.size()),
                       column(episodes, kContext)};
        }
        table[scenario][m] = runs.at(key);
      }
    }
    const Closeness c = closeness(table);
    std::string broken;
    for (const auto& b : c.orderings_broken) broken += (broken.empty() ? "" : "; ") + b;
    csv << name << ',' << c.cells_inside << ',' << c.cells << ',' << c.orderings_kept << ','
        << c.orderings << ",\"" << broken << '"';
    for (const auto& scenario : {"D-10", "DN-14"}) {
      for (const Method m : allMethods()) {
        const TableCell& cell = table[scenario][m];
        csv << ',' << 100.0 * cell.successes / std::max(1, cell.trials);
      }
    }
    csv << ',' << meanContext(table["DN-14"][Method::kAdm]) << ','
        << meanContext(table["DN-14"][Method::kUnfiltered]) << '\n';
    const auto& dn = table["DN-14"];
    std::printf("  %-44s %2d/20 %2d/9   %3d %3d %3d %3d %3d   %6.0f\n", name.c_str(),
                c.cells_inside, c.orderings_kept, dn.at(Method::kNoMemory).successes,
                dn.at(Method::kStatic).successes, dn.at(Method::kUnfiltered).successes,
                dn.at(Method::kAdm).successes, dn.at(Method::kOracle).successes,
                meanContext(dn.at(Method::kAdm)));
    if (best_name.empty() ||
        c.cells_inside + c.orderings_kept > best.cells_inside + best.orderings_kept) {
      best_name = name;
      best = c;
    }
  }
  std::printf("closest to the paper: %s (%d of 20 cells, %d of 9 orderings)\n", best_name.c_str(),
              best.cells_inside, best.orderings_kept);
  for (const auto& reading : all)
    std::printf("  %s: %s\n", reading.name.c_str(), reading.sentence.c_str());
  return 0;
}

/// The paper's live pilot: paired seeds planned by an LLM, ADM against unfiltered memory.
int runLive(const Options& o, const BenchmarkConfig& config) {
  using adm::planner::JsonSchema;
  const std::string dir = ADM_CONFIG_DIR;
  const JsonSchema schema = JsonSchema::load(dir + "/plan.schema.json");
  // The pilot's seven skills: the query shows them, and the validator checks plans with them.
  const auto skills = adm::planner::loadSkillProfiles(dir + "/skills.yaml").at("live_pilot");
  std::ifstream prompt_file(dir + "/llm_system_prompt.txt");
  std::string prompt((std::istreambuf_iterator<char>(prompt_file)), {});
  prompt.erase(prompt.find_last_not_of(" \n\r\t") + 1);
  // The transport's settings are llm_client's (one file for both clients).
  adm::planner::LlmConfig llm = adm::planner::loadLlmConfig(dir + "/llm_client.yaml");
  llm.api = adm::planner::wireApiFromBackend(o.live_api);
  llm.base_url = o.live_url;
  llm.model = o.live_model;
  llm.dialect = o.live_dialect;
  const char* key = std::getenv("OPENAI_API_KEY");
  adm::planner::LlmClient client(llm, schema, prompt, key ? key : "");
  adm::planner::LlmHealth health(/*window=*/60.0, /*warn_period=*/10.0);
  const Scenario& s = config.live_pilot;
  std::ofstream csv(o.out + "/live.csv"), paths(o.out + "/live_paths.csv");
  paths << "scenario,method,seed,t,x,y\n";
  csv << "scenario,method,seed,success,context,steps,planner_calls,llm_calls,asks,reasks,"
         "http_posts,"
         "http_retries,fallbacks,input_tokens,output_tokens,total_tokens,asks_without_usage,"
         "latency,model_steps,policy_steps,query_schema,first_ask_accepted,latency_p50,"
         "latency_p95\n";
  std::printf(
      "\nLive-LLM pilot: %dx%d grid, %d containers, %d steps, K = %zu, beta = %.0f, %s via %s\n",
      s.grid, s.grid, s.containers, s.budget, config.live_pilot_adm.k,
      config.live_pilot_adm.decay_horizon, o.live_model.c_str(), o.live_api.c_str());
  std::printf("  %-20s %5s %8s %6s %5s %7s %6s %8s %9s %10s %11s %11s %12s\n", "method", "seed",
              "success", "calls", "asks", "reasks", "posts", "retries", "fallback", "in_tokens",
              "out_tokens", "model_steps", "policy_steps");
  for (const Method m : {Method::kAdm, Method::kUnfiltered}) {
    double tokens = 0, calls = 0;
    for (int i = 0; i < o.live_seeds; ++i) {
      const int seed = o.first_seed + i;
      const Tape tape = makeTape(s, static_cast<std::uint64_t>(seed));
      LlmChooser chooser(client, schema, skills, tape, /*max_reasks=*/2, health,
                         o.live_query_schema);
      const EpisodeResult r = runEpisode(s, config.live_pilot_adm, m, tape, &chooser);
      const auto& t = chooser.totals();
      std::printf("  %-20s %5d %8s %6d %5d %7d %6d %8d %9d %10ld %11ld %11d %12d\n", toString(m),
                  seed, r.success ? "yes" : "no", r.planner_calls, t.sessions.asks,
                  t.sessions.reasks, t.posts, t.retries, t.fallbacks, t.input_tokens,
                  t.output_tokens, r.model_steps, r.policy_steps);
      csv << s.name << ',' << toString(m) << ',' << seed << ',' << r.success << ',' << r.context
          << ',' << r.steps << ',' << r.planner_calls << ',' << t.sessions.sessions << ','
          << t.sessions.asks << ',' << t.sessions.reasks << ',' << t.posts << ',' << t.retries
          << ',' << t.fallbacks << ',' << t.input_tokens << ',' << t.output_tokens << ','
          << t.total_tokens << ',' << t.asks_without_usage << ',' << t.latency << ','
          << r.model_steps << ',' << r.policy_steps << ',' << o.live_query_schema << ','
          << t.sessions.first_ask_accepted << ',' << t.sessions.latencyAt(0.5) << ','
          << t.sessions.latencyAt(0.95) << '\n';
      for (std::size_t step = 0; step < r.path.size(); ++step) {
        paths << s.name << ',' << toString(m) << ',' << seed << ',' << step << ',' << r.path[step].x
              << ',' << r.path[step].y << '\n';
      }
      tokens += static_cast<double>(t.input_tokens);
      calls += r.planner_calls;
    }
    std::printf("  %-20s mean input tokens %.0f, mean planner calls %.1f\n", toString(m),
                tokens / o.live_seeds, calls / o.live_seeds);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  BenchmarkConfig config;
  try {
    if (const int code = parse(argc, argv, o); code >= 0) return code;
    config = loadBenchmarkConfig(o.config);
    std::filesystem::create_directories(o.out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adm_bench: %s\n", e.what());
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  if (o.readings) {
    const int code = runReadings(o, config);
    std::printf("wall time %.1f s on %u threads; CSV in %s/readings.csv\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                o.threads, o.out.c_str());
    return code != 0 ? code : plot(o);
  }
  if (!o.live_url.empty()) {
    try {
      runLive(o, config);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "adm_bench: live mode: %s\n", e.what());
      return 2;
    }
    if (o.live_only) return 0;
  }
  const std::vector<std::string> order{"S-6", "D-10", "DN-14"};
  std::ofstream summary(o.out + "/table2.csv"), episodes(o.out + "/episodes.csv");
  writeSummaryHeader(summary);
  episodes << "scenario,method,seed,success,context,steps,planner_calls,failed_actions,stale_"
              "visits,exposed\n";
  std::map<std::string, std::map<Method, Row>> table;
  for (const auto& name : order) {
    const Scenario& s = config.scenarios.at(name);
    for (const Method m : allMethods()) {
      Row row{name, toString(m), "", runSeeds(s, config.adm, m, o, name + " " + toString(m))};
      writeSummary(summary, row);
      for (std::size_t i = 0; i < row.episodes.size(); ++i) {
        const auto& r = row.episodes[i];
        episodes << name << ',' << row.method << ',' << o.first_seed + static_cast<int>(i) << ','
                 << r.success << ',' << r.context << ',' << r.steps << ',' << r.planner_calls << ','
                 << r.failed_actions << ',' << r.stale_visits << ',' << r.exposed_total << '\n';
      }
      table[name][m] = std::move(row);
    }
  }
  summary.close();  // the plot script reads them
  episodes.close();
  if (!o.quiet && o.tty) std::fprintf(stderr, "\n");
  std::printf("Task-level memory evaluation, %d paired seeds per scenario (Table II)\n", o.seeds);
  for (const auto& name : order) {
    printHeader(name);
    for (const Method m : allMethods()) printRow(table[name][m], toString(m));
  }
  std::printf("\nPaired bootstrap 95%% intervals of the differences (2,000 resamples)\n");
  for (const auto& name : order) {
    std::printf(" %s\n", name.c_str());
    printDifference("ADM - static memory", table[name][Method::kAdm], table[name][Method::kStatic]);
    printDifference("ADM - unfiltered dynamic", table[name][Method::kAdm],
                    table[name][Method::kUnfiltered]);
  }

  if (o.ablations) {
    for (const auto& ablation : ablations()) {
      std::ofstream csv(o.out + "/ablation_" + ablation.name + ".csv");
      writeSummaryHeader(csv);
      printHeader("Ablation: " + ablation.name + " (ADM)");
      std::map<std::string, Row> first;
      for (const auto& name : order) {
        for (const auto& [label, apply] : ablation.variants) {
          AdmParameters p = config.adm;
          apply(p);
          Row row{name, "adm", label,
                  runSeeds(config.scenarios.at(name), p, Method::kAdm, o, name + " " + label)};
          writeSummary(csv, row);
          if (!o.quiet && o.tty) std::fprintf(stderr, "\n");
          std::printf(" %-6s", name.c_str());
          printRow(row, label.c_str());
          if (ablation.name == "task_relevance" || ablation.name == "distance_term") {
            if (first.count(name))
              printDifference(label + " - " + first[name].variant, row, first[name]);
            else
              first[name] = row;
          }
        }
      }
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nwall time %.1f s on %u threads; CSV in %s\n", wall, o.threads, o.out.c_str());
  return plot(o);
}
