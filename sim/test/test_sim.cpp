#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numeric>
#include <optional>
#include <string>

#include "adm/sim/episode.hpp"
#include "adm/sim/llm_chooser.hpp"
#include "adm/sim/readings.hpp"
#include "adm/sim/stats.hpp"
#include "fake_llm_process.hpp"

namespace adm::sim {
namespace {

BenchmarkConfig config() {
  return loadBenchmarkConfig(std::string(ADM_CONFIG_DIR) + "/benchmark.yaml");
}

TEST(Wilson, MatchesHandWorkedIntervals) {
  // p = 0.5, n = 100: centre 0.5, half-width 1.96 sqrt(0.0025 + 0.000096) / 1.038416
  const auto [lo, hi] = wilson(50, 100);
  EXPECT_NEAR(lo, 0.403830, 1e-6);
  EXPECT_NEAR(hi, 0.596170, 1e-6);
  const auto [lo1, hi1] = wilson(100, 100);  // never [1, 1]: 0.963 at n = 100
  EXPECT_NEAR(lo1, 0.963005, 1e-6);
  EXPECT_NEAR(hi1, 1.0, 1e-9);
  EXPECT_NEAR(wilson(0, 10).second, 0.277540, 1e-6);
}

TEST(PairedBootstrap, BracketsTheMeanDifferenceAndIsZeroForIdenticalRuns) {
  std::vector<double> a, b;
  for (int i = 0; i < 100; ++i) {
    a.push_back(i % 4 == 0 ? 0 : 100);  // 75 %
    b.push_back(i % 2 == 0 ? 0 : 100);  // 50 %
  }
  const auto [lo, hi] = pairedBootstrap(a, b);
  EXPECT_LT(lo, 25.0);
  EXPECT_GT(hi, 25.0);
  EXPECT_GT(lo, 0.0);
  EXPECT_EQ(pairedBootstrap(a, a), std::make_pair(0.0, 0.0));
}

TEST(Config, HoldsTheThreeScenariosOfThePaper) {
  const auto c = config();
  EXPECT_EQ(c.scenarios.at("S-6").containers, 6);
  EXPECT_EQ(c.scenarios.at("DN-14").grid, 8);
  EXPECT_EQ(c.scenarios.at("DN-14").budget, 240);
  EXPECT_DOUBLE_EQ(c.scenarios.at("D-10").false_report, 0.175);  // midpoint of 0.05 and 0.30
  EXPECT_EQ(c.adm.k, 8u);
  EXPECT_DOUBLE_EQ(c.adm.decay_horizon, 18.0);
  EXPECT_EQ(c.live_pilot.grid, 6);
  // The paper's pilot rates, not D-10's midpoints.
  EXPECT_DOUBLE_EQ(c.live_pilot.relocation, 0.02);
  EXPECT_DOUBLE_EQ(c.live_pilot.detection, 0.80);
  EXPECT_DOUBLE_EQ(c.live_pilot.false_report, 0.25);
  EXPECT_EQ(c.live_pilot.latency, 2);
  EXPECT_EQ(c.live_pilot_adm.k, 6u);
}

TEST(Tape, IsIdenticalForASeedAndDiffersAcrossSeeds) {
  const Scenario s = config().scenarios.at("DN-14");
  const Tape a = makeTape(s, 7), b = makeTape(s, 7), c = makeTape(s, 8);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.pick_draws, b.pick_draws);
  EXPECT_NE(a.positions, c.positions);
  ASSERT_EQ(a.arrivals.size(), 240u);
  for (std::size_t t = 0; t < a.arrivals.size(); ++t) {
    for (const auto& r : a.arrivals[t]) EXPECT_EQ(r.arrives - r.made, s.latency);
  }
}

TEST(Tape, StaticScenarioNeverRelocates) {
  const Tape t = makeTape(config().scenarios.at("S-6"), 3);
  EXPECT_EQ(t.positions.front(), t.positions.back());
}

/// The share of containers that never moved in the first `steps` steps, over `seeds` tapes.
double untouchedShare(const Scenario& s, int seeds, int steps) {
  int untouched = 0, total = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Tape tape = makeTape(s, static_cast<std::uint64_t>(seed));
    for (int c = 0; c < s.containers; ++c) {
      bool moved = false;
      for (int t = 1; t <= steps; ++t)
        moved = moved || tape.positions[t][c] != tape.positions[0][c];
      untouched += moved ? 0 : 1;
      ++total;
    }
  }
  return static_cast<double>(untouched) / total;
}

TEST(Tape, RelocationIsPerContainerOrPerArenaAsConfigured) {
  // DN-14's 0.025 a step. Per container, one stays put for 40 steps with probability
  // 0.975^40 = 0.363; per arena, one of the 14 moves a step: (1 - 0.025 / 14)^40 = 0.931.
  Scenario s = config().scenarios.at("DN-14");
  ASSERT_EQ(s.relocation_unit, RelocationUnit::kContainer);  // the repository's reading
  EXPECT_NEAR(untouchedShare(s, 300, 40), 0.363, 0.03);
  s.relocation_unit = RelocationUnit::kArena;
  EXPECT_NEAR(untouchedShare(s, 300, 40), 0.931, 0.02);
  // At probability 1, per arena exactly one container moves each step.
  s.relocation = 1.0;
  const Tape tape = makeTape(s, 5);
  for (int t = 1; t < s.budget; ++t) {
    int moved = 0;
    for (int c = 0; c < s.containers; ++c)
      moved += tape.positions[t][c] != tape.positions[t - 1][c];
    EXPECT_EQ(moved, 1) << "step " << t;
  }
}

TEST(Readings, MeanIntervalByHand) {
  // 1..5: mean 3, s = sqrt(2.5) = 1.5811, 1.96 s / sqrt(5) = 1.3859.
  const auto [lo, hi] = meanInterval({1, 2, 3, 4, 5});
  EXPECT_NEAR(lo, 1.6141, 1e-4);
  EXPECT_NEAR(hi, 4.3859, 1e-4);
}

TEST(Readings, ThePapersOwnTableIsInsideEveryIntervalAndKeepsEveryOrdering) {
  TableResult table;
  for (const auto& scenario : {"S-6", "D-10", "DN-14"}) {
    for (const Method m : allMethods()) {
      table[scenario][m] = {static_cast<int>(paperSuccess(scenario, m)), 100,
                            std::vector<double>(100, paperContext(m))};
    }
  }
  Closeness c = closeness(table);
  EXPECT_EQ(c.cells_inside, 20);
  EXPECT_EQ(c.orderings_kept, 9);
  // No memory at 70 of 100 on DN-14: Wilson [0.604, 0.781] leaves out the paper's 0.11, and
  // 70 > 62 breaks no memory < static.
  table["DN-14"][Method::kNoMemory].successes = 70;
  c = closeness(table);
  EXPECT_EQ(c.cells_inside, 19);
  EXPECT_EQ(c.orderings_kept, 8);
  ASSERT_EQ(c.orderings_broken.size(), 1u);
  EXPECT_EQ(c.orderings_broken[0], "no memory < static at DN-14");
}

TEST(Readings, D10WithS6NoiseKeepsItsOwnRelocation) {
  BenchmarkConfig c = config();
  for (const auto& reading : readings()) {
    if (reading.name == "d10_with_s6_noise") reading.apply(c);
  }
  const Scenario& d10 = c.scenarios.at("D-10");
  EXPECT_DOUBLE_EQ(d10.false_report, 0.05);
  EXPECT_EQ(d10.latency, 2);
  EXPECT_DOUBLE_EQ(d10.detection, 0.85);
  EXPECT_DOUBLE_EQ(d10.relocation, 0.0125);
  EXPECT_EQ(c.scenarios.at("DN-14").false_report, config().scenarios.at("DN-14").false_report);
}

TEST(Episode, IsDeterministicAndTheSameForEveryRun) {
  const auto c = config();
  const Scenario& s = c.scenarios.at("D-10");
  const Tape tape = makeTape(s, 11);
  for (const Method m : allMethods()) {
    const EpisodeResult a = runEpisode(s, c.adm, m, tape), b = runEpisode(s, c.adm, m, tape);
    EXPECT_EQ(a.steps, b.steps) << toString(m);
    EXPECT_EQ(a.context, b.context) << toString(m);
    EXPECT_EQ(a.planner_calls, b.planner_calls) << toString(m);
  }
}

TEST(Episode, AdmExposesAtMostKRecordsPerCall) {
  const auto c = config();
  const Scenario& s = c.scenarios.at("DN-14");
  for (int seed = 1; seed <= 5; ++seed) {
    const EpisodeResult r =
        runEpisode(s, c.adm, Method::kAdm, makeTape(s, static_cast<std::uint64_t>(seed)));
    EXPECT_LE(r.exposed_total, static_cast<long>(c.adm.k) * r.planner_calls);
    EXPECT_EQ(r.context, 48L * r.planner_calls + 18L * r.exposed_total);
  }
}

TEST(Episode, TheOracleCompletesTheEasyScenario) {
  const auto c = config();
  const Scenario& s = c.scenarios.at("S-6");
  int success = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    success += runEpisode(s, c.adm, Method::kOracle, makeTape(s, static_cast<std::uint64_t>(seed)))
                   .success;
  }
  EXPECT_GE(success, 9);
}

/// Statics of the scenario's arena for the test choosers' plans, built on first use.
class ArenaChooser : public TargetChooser {
 protected:
  explicit ArenaChooser(const Tape& tape) : statics_(arenaStatics(tape)) {}
  memory::StaticMemory statics_;
};

class FirstCandidate : public ArenaChooser {
 public:
  explicit FirstCandidate(const Tape& tape) : ArenaChooser(tape) {}
  Answer choose(const std::vector<Candidate>& candidates, const Cell& robot, int) override {
    ++calls;
    if (candidates.empty()) return {};
    return {fetchPlan({candidates[0]}, statics_, robot), true};
  }
  int calls = 0;
};

TEST(Episode, AChooserReplacesThePolicyAtEveryPlanningCall) {
  const auto c = config();
  const Scenario& s = c.scenarios.at("S-6");
  const Tape tape = makeTape(s, 1);
  FirstCandidate chooser(tape);
  const EpisodeResult r = runEpisode(s, c.adm, Method::kAdm, tape, &chooser);
  EXPECT_GT(chooser.calls, 0);
  EXPECT_LE(chooser.calls, r.planner_calls);
  // Its plans are executed as it made them; only a replan while holding is the policy's.
  EXPECT_GT(r.model_steps, 0);
  EXPECT_LT(r.policy_steps, r.model_steps);
}

/// A plan that fetches every presented record, best score first.
class WholePlan : public ArenaChooser {
 public:
  explicit WholePlan(const Tape& tape) : ArenaChooser(tape) {}
  Answer choose(const std::vector<Candidate>& candidates, const Cell& robot, int) override {
    std::vector<Candidate> order = candidates;
    std::stable_sort(order.begin(), order.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    return {fetchPlan(order, statics_, robot), true};
  }
};

TEST(Episode, ThePlansLaterFetchesAreExecutedWithoutPlanningAgain) {
  // S-6 has no relocation: with the oracle, a plan that fetches all six containers is carried
  // out whole, so the episode plans once per container only when the plan fetches one.
  const auto c = config();
  const Scenario& s = c.scenarios.at("S-6");
  const Tape tape = makeTape(s, 3);
  FirstCandidate one(tape);
  WholePlan all(tape);
  const EpisodeResult single = runEpisode(s, c.adm, Method::kOracle, tape, &one);
  const EpisodeResult whole = runEpisode(s, c.adm, Method::kOracle, tape, &all);
  ASSERT_TRUE(single.success);
  ASSERT_TRUE(whole.success);
  EXPECT_GE(single.planner_calls, s.containers);
  EXPECT_LT(whole.planner_calls, single.planner_calls);
  EXPECT_LE(whole.planner_calls, 1 + whole.failed_actions);  // a failed pick replans
}

TEST(Episode, CoverageWaypointsDependOnTheStepAlone) {
  Scenario s;
  s.grid = 5;
  s.view_radius = 1;  // spacing 3: rows y = 1, 4; (1,1) (4,1), then back (4,4) (1,4)
  const std::vector<std::pair<int, Cell>> expected = {{0, {1, 1}}, {2, {1, 1}}, {3, {4, 1}},
                                                      {6, {4, 4}}, {9, {1, 4}}, {12, {1, 1}}};
  const CoverageSweep sweep(s);
  for (const auto& [t, cell] : expected) {
    EXPECT_EQ(sweep.at(t), cell) << "t = " << t;
  }
}

TEST(Episode, ThePolicyIsTheProductsBestScoreFirstTiesToTheLowerKey) {
  Tape tape;
  tape.stations[0] = {4, 0};
  tape.stations[1] = {4, 4};
  const auto statics = arenaStatics(tape);
  using C = TargetChooser::Candidate;
  // scores 0.3 (key 5), 0.5 (key 7), 0.5 (key 2): the tie at 0.5 goes to key 2, index 2.
  const std::vector<C> shown = {
      {5, 0, {1, 1}, 0.9, 0.3, 0}, {7, 1, {2, 2}, 0.9, 0.5, 0}, {2, 0, {3, 3}, 0.9, 0.5, 0}};
  EXPECT_EQ(policyChoice(shown, statics, Cell{0, 0}), 2);
  EXPECT_EQ(policyChoice({}, statics, Cell{0, 0}), -1);
}

/// A hand-made 5 x 5 world of one red container, stations red (4, 0) and blue (4, 4), no
/// aerial report, picks that never slip: `where(t)` is the container's cell at step t.
Tape oneContainerTape(int budget, Cell (*where)(int)) {
  Tape tape;
  tape.classes = {0};
  tape.stations[0] = {4, 0};
  tape.stations[1] = {4, 4};
  for (int t = 0; t < budget; ++t) tape.positions.push_back({where(t)});
  tape.arrivals.assign(static_cast<std::size_t>(budget), {});
  tape.pick_draws.assign(static_cast<std::size_t>(budget), 1.0);
  return tape;
}

/// One episode of `method` in that world (5 x 5, view radius 1) for `budget` steps.
EpisodeResult runOneContainer(Method method, int budget, Cell (*where)(int)) {
  Scenario s;
  s.containers = 1;
  s.grid = 5;
  s.budget = budget;
  s.view_radius = 1;
  return runEpisode(s, config().adm, method, oneContainerTape(budget, where));
}

TEST(Controller, ExploringWithoutNewEvidencePlansNoMoreAndTheFirstSightingPlansOnce) {
  // no_memory from (0, 0), the container at (4, 2). Worked by hand:
  //   t 0  plan (call 1): nothing in view -> rejected; explore towards the sweep's (1, 1)
  //   t 1-4  (1, 0) (1, 1), waits at (1, 1) until t 3 moves the sweep to (4, 1): (2, 1) (3, 1)
  //   t 5  from (3, 1) the container comes into view: the wait ends, plan (call 2), navigate
  //        (4, 1); t 6 (4, 2); t 7 approach (no action) and grasp; t 8-9 navigate (4, 1)
  //        (4, 0); t 10 deliver. The old loop planned again at every waypoint reached.
  const EpisodeResult r = runOneContainer(Method::kNoMemory, 40, [](int) { return Cell{4, 2}; });
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.planner_calls, 2);
  EXPECT_EQ(r.steps, 11);
  const std::vector<Cell> path = {{1, 0}, {1, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1},
                                  {4, 2}, {4, 2}, {4, 1}, {4, 0}, {4, 0}};
  EXPECT_EQ(r.path, path);
  EXPECT_EQ(r.context, 48 * 2 + 18 * 1);  // the first call was shown nothing
}

TEST(Controller, AChangeUnderTheNavigationInFlightPreemptsItAndReplans) {
  // The oracle goes for the container at (3, 0); at t 2 it moves to (3, 2). Worked by hand:
  //   t 0  plan (call 1), navigate (1, 0); t 1 (2, 0)
  //   t 2  the move is a pose change of the plan's entity: preempt, plan (call 2), navigate
  //        (3, 0); t 3 (3, 1); t 4 (3, 2); t 5 grasp; t 6-8 navigate (4, 2) (4, 1) (4, 0);
  //        t 9 deliver.
  const EpisodeResult r = runOneContainer(Method::kOracle, 30, [](int t) {
    return t < 2 ? Cell{3, 0} : Cell{3, 2};
  });
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.planner_calls, 2);
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(r.stale_visits, 0);  // it never went to the empty cell
  const std::vector<Cell> path = {{1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2},
                                  {3, 2}, {4, 2}, {4, 1}, {4, 0}, {4, 0}};
  EXPECT_EQ(r.path, path);
}

TEST(Controller, WithoutThatChangeTheSameMoveMakesAStaleVisit) {
  // no_memory reports no move of a container it saw (perception, not memory): with the
  // container in view from the start at (1, 1) and moving to (2, 2) at t 1, it picks at the
  // empty (1, 1) (a stale visit), replans, and sees it at (2, 2).
  const EpisodeResult r = runOneContainer(Method::kNoMemory, 30, [](int t) {
    return t < 1 ? Cell{1, 1} : Cell{2, 2};
  });
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.stale_visits, 1);
  EXPECT_EQ(r.planner_calls, 2);
}

/// Records what each planning call was shown, and chooses like the policy (best score).
class Spy : public ArenaChooser {
 public:
  explicit Spy(const Tape& tape) : ArenaChooser(tape) {}
  Answer choose(const std::vector<Candidate>& candidates, const Cell& robot, int t) override {
    calls.push_back({robot, t, candidates});
    int best = -1;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (best < 0 || candidates[i].score > candidates[static_cast<std::size_t>(best)].score)
        best = static_cast<int>(i);
    }
    if (best < 0) return {};
    return {fetchPlan({candidates[static_cast<std::size_t>(best)]}, statics_, robot), true};
  }
  struct Call {
    Cell robot;
    int t;
    std::vector<Candidate> shown;
  };
  std::vector<Call> calls;
};

TEST(Fairness, NoMemoryIsShownOnlyWhatIsInViewAndNoReport) {
  const auto c = config();
  for (const auto& name : {"S-6", "D-10", "DN-14"}) {
    const Scenario& s = c.scenarios.at(name);
    for (int seed = 1; seed <= 5; ++seed) {
      const Tape tape = makeTape(s, seed);
      Spy spy(tape);
      runEpisode(s, c.adm, Method::kNoMemory, tape, &spy);
      for (const auto& call : spy.calls) {
        for (const auto& shown : call.shown) {
          EXPECT_LE(chebyshev(shown.cell, call.robot), s.view_radius) << name << " t " << call.t;
          EXPECT_EQ(shown.made, call.t);  // seen now, not remembered
        }
      }
    }
  }
}

TEST(Fairness, StaticMemoryIsTheUnrevisedInitialScanPlusWhatIsInView) {
  const auto c = config();
  const Scenario& s = c.scenarios.at("DN-14");
  for (int seed = 1; seed <= 5; ++seed) {
    const Tape tape = makeTape(s, seed);
    Spy spy(tape);
    runEpisode(s, c.adm, Method::kStatic, tape, &spy);
    for (const auto& call : spy.calls) {
      for (const auto& shown : call.shown) {
        if (shown.made == call.t && chebyshev(shown.cell, call.robot) <= s.view_radius) continue;
        // Otherwise a scan entry, exactly as scanned at step 0.
        ASSERT_GE(shown.key, 0);
        ASSERT_LT(shown.key, static_cast<int>(tape.initial_scan.size()));
        const Report& scanned = tape.initial_scan[static_cast<std::size_t>(shown.key)];
        EXPECT_EQ(shown.cell, scanned.cell);
        EXPECT_EQ(shown.cls, scanned.cls);
        EXPECT_DOUBLE_EQ(shown.confidence, scanned.confidence);
      }
    }
  }
}

TEST(Fairness, StaleVisitsAreArrivalsAtAnEmptyCell) {
  // ADM and unfiltered memory drop a disproved target before the robot gets there: that is
  // memory at work, not a visit, and is not counted.
  const auto c = config();
  const Scenario& s = c.scenarios.at("D-10");
  int adm_stale = 0, static_stale = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    const Tape tape = makeTape(s, seed);
    adm_stale += runEpisode(s, c.adm, Method::kAdm, tape).stale_visits;
    static_stale += runEpisode(s, c.adm, Method::kStatic, tape).stale_visits;
  }
  EXPECT_LT(adm_stale, static_stale);
}

/// One episode in the one-container world under a reading: `report`, when given, is the
/// only aerial report, arriving at step 0; `spy` sees each planning call.
EpisodeResult runReading(Method method, const Scenario& reading, Cell (*where)(int),
                         const std::optional<Report>& report, std::vector<Spy::Call>* calls) {
  Scenario s = reading;
  s.containers = 1;
  s.grid = 5;
  s.budget = 40;
  s.view_radius = 1;
  Tape tape = oneContainerTape(s.budget, where);
  if (report) tape.arrivals[0].push_back(*report);
  Spy spy(tape);
  const EpisodeResult r = runEpisode(s, config().adm, method, tape, &spy);
  if (calls != nullptr) *calls = spy.calls;
  return r;
}

Cell atFourTwo(int) { return {4, 2}; }

TEST(Readings, StaticMemoryOfTheInitialLayoutKnowsWhatTheSweepMissed) {
  // The step-0 sweep missed the container at (4, 2) (the tape's initial scan is empty).
  // Read as that sweep, static memory knows nothing and explores as no memory does: 11 steps,
  // 2 planning calls (Controller.ExploringWithoutNewEvidence...). Read as the initial layout,
  // it fetches the container from step 0: navigate (1, 0) (2, 0) (3, 0) (4, 0) (4, 1) (4, 2)
  // at t 0-5, grasp t 6, navigate (4, 1) (4, 0) t 7-8, deliver t 9: 10 steps, 1 call (its
  // sighting at t 5 is no change of the plan's entity, the layout's key 0).
  Scenario sweep;
  const EpisodeResult missed = runReading(Method::kStatic, sweep, atFourTwo, std::nullopt, nullptr);
  ASSERT_TRUE(missed.success);
  EXPECT_EQ(missed.steps, 11);
  EXPECT_EQ(missed.planner_calls, 2);
  Scenario layout;
  layout.static_content = StaticContent::kInitialLayout;
  std::vector<Spy::Call> calls;
  const EpisodeResult known = runReading(Method::kStatic, layout, atFourTwo, std::nullopt, &calls);
  ASSERT_TRUE(known.success);
  EXPECT_EQ(known.steps, 10);
  EXPECT_EQ(known.planner_calls, 1);
  ASSERT_EQ(calls.size(), 1U);
  ASSERT_EQ(calls[0].shown.size(), 1U);
  EXPECT_EQ(calls[0].shown[0].cell, (Cell{4, 2}));
  EXPECT_DOUBLE_EQ(calls[0].shown[0].confidence, 1.0);
}

TEST(Readings, UnfilteredMemoryOfEveryReportKeepsOneBelowTheThreshold) {
  // One aerial report of the container at (4, 2), scored 0.50, below the 0.55 threshold.
  // Thresholded (ours), unfiltered memory drops it and its first planning call is shown
  // nothing; appending every report, the call is shown it, and the robot fetches it from step
  // 0 in the 10 steps worked out above.
  const Report low{0, 0, 0, 0, {4, 2}, 0.50};
  std::vector<Spy::Call> calls;
  Scenario ours;
  runReading(Method::kUnfiltered, ours, atFourTwo, low, &calls);
  ASSERT_FALSE(calls.empty());
  EXPECT_TRUE(calls[0].shown.empty());
  Scenario every;
  every.unfiltered_threshold = false;
  const EpisodeResult r = runReading(Method::kUnfiltered, every, atFourTwo, low, &calls);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.steps, 10);
  ASSERT_EQ(calls[0].shown.size(), 1U);
  EXPECT_EQ(calls[0].shown[0].cell, (Cell{4, 2}));
}

TEST(Readings, UnfilteredMemoryThatNeverSupersedesKeepsADisprovedRecord) {
  // A false report at (2, 0), scored 0.90, arrives at step 0; the container is at (4, 2).
  // The first call is shown the false record and the robot goes for it. From (1, 0) at t 1
  // its view holds (2, 0), empty. Superseding (ours), the record is dropped there and no
  // later call is shown it; never superseded, every later call is still shown it.
  const Report decoy{0, 0, -1, 0, {2, 0}, 0.90};
  const auto showsDecoy = [](const Spy::Call& call) {
    for (const auto& c : call.shown)
      if (c.cell == Cell{2, 0}) return true;
    return false;
  };
  std::vector<Spy::Call> calls;
  Scenario ours;
  runReading(Method::kUnfiltered, ours, atFourTwo, decoy, &calls);
  ASSERT_GE(calls.size(), 2U);
  EXPECT_TRUE(showsDecoy(calls[0]));
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_FALSE(showsDecoy(calls[i])) << i;
  Scenario kept;
  kept.unfiltered_supersedes = false;
  runReading(Method::kUnfiltered, kept, atFourTwo, decoy, &calls);
  ASSERT_GE(calls.size(), 2U);
  for (std::size_t i = 0; i < calls.size(); ++i) EXPECT_TRUE(showsDecoy(calls[i])) << i;
}

TEST(Readings, NoMemoryShownThisStepsReportsFetchesWhatItReports) {
  // An aerial report of the container at (4, 2), scored 0.90, arrives at step 0. No memory as
  // ours (no report) explores and finds it in 11 steps with 2 calls
  // (Controller.ExploringWithoutNewEvidence...). Shown the step's reports, its first call is
  // shown this one and fetches the container in the 10 steps worked out above, with 1 call:
  // the report is forgotten at step 1, which is no change the plan reads.
  const Report seen{0, 0, 0, 0, {4, 2}, 0.90};
  Scenario ours;
  const EpisodeResult blind = runReading(Method::kNoMemory, ours, atFourTwo, seen, nullptr);
  ASSERT_TRUE(blind.success);
  EXPECT_EQ(blind.steps, 11);
  EXPECT_EQ(blind.planner_calls, 2);
  Scenario current;
  current.no_memory_reports = true;
  std::vector<Spy::Call> calls;
  const EpisodeResult r = runReading(Method::kNoMemory, current, atFourTwo, seen, &calls);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(r.planner_calls, 1);
  ASSERT_EQ(calls[0].shown.size(), 1U);
  EXPECT_EQ(calls[0].shown[0].cell, (Cell{4, 2}));
}

TEST(Readings, NoMemoryOnARandomWalkFindsLaterWhatTheSweepFindsInOrder) {
  // The container at (4, 2), a budget of 11 steps. The sweep reaches (3, 1) in 5 moves (it
  // waits once at (1, 1)), sees the container and has delivered it after 11 steps whatever the
  // seed (Controller.ExploringWithoutNewEvidence...). A random walk from (0, 0) needs 3 moves
  // along x and 1 along y before it is in view, then the same 6 steps to fetch it: 10 at the
  // least, and only when its first moves happen to go straight there. Each of its moves is to
  // a 4-neighbour, and a seed replays its walk.
  Scenario s;
  s.containers = 1;
  s.grid = 5;
  s.budget = 11;
  s.view_radius = 1;
  Scenario walk = s;
  walk.no_memory_random_walk = true;
  int sweep_successes = 0, walk_successes = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    Tape tape = oneContainerTape(s.budget, atFourTwo);
    tape.seed = seed;
    sweep_successes += runEpisode(s, config().adm, Method::kNoMemory, tape).success;
    const EpisodeResult r = runEpisode(walk, config().adm, Method::kNoMemory, tape);
    walk_successes += r.success;
    if (r.success) {
      EXPECT_GE(r.steps, 10) << "seed " << seed;
    }
    Cell at{0, 0};
    for (const Cell& next : r.path) {
      EXPECT_LE(std::abs(next.x - at.x) + std::abs(next.y - at.y), 1) << "seed " << seed;
      at = next;
    }
    EXPECT_EQ(runEpisode(walk, config().adm, Method::kNoMemory, tape).path, r.path);
  }
  EXPECT_EQ(sweep_successes, 100);
  EXPECT_LT(walk_successes, 50);
  // The walk differs between seeds: 100 seeds do not all take one path.
  Tape first = oneContainerTape(s.budget, atFourTwo), second = first;
  second.seed = 1;
  EXPECT_NE(runEpisode(walk, config().adm, Method::kNoMemory, first).path,
            runEpisode(walk, config().adm, Method::kNoMemory, second).path);
}

TEST(Readings, EachReadingChangesOnlyTheMethodsItNames) {
  // adm_bench --readings runs a method once per combination of the readings that change it;
  // that is sound only if a reading leaves every other method's episodes as they were.
  const BenchmarkConfig base = config();
  for (const Reading& reading : readings()) {
    if (reading.methods.empty()) continue;
    BenchmarkConfig read = base;
    reading.apply(read);
    for (const Method m : allMethods()) {
      if (reading.changes(m)) continue;
      for (const auto& name : {"D-10", "DN-14"}) {
        for (int seed = 1; seed <= 8; ++seed) {
          const Tape tape = makeTape(base.scenarios.at(name), seed);
          const EpisodeResult a = runEpisode(base.scenarios.at(name), base.adm, m, tape);
          const EpisodeResult b = runEpisode(read.scenarios.at(name), read.adm, m, tape);
          EXPECT_EQ(a.path, b.path) << reading.name << " " << toString(m) << " " << name;
          EXPECT_EQ(a.context, b.context) << reading.name << " " << toString(m) << " " << name;
        }
      }
    }
  }
}

TEST(Readings, TheConfigNamesEachReadingAndRefusesOthers) {
  const auto c = config();
  for (const auto& [name, s] : c.scenarios) {
    EXPECT_EQ(s.static_content, StaticContent::kInitialSweep) << name;
    EXPECT_TRUE(s.unfiltered_threshold) << name;
    EXPECT_TRUE(s.unfiltered_supersedes) << name;
    EXPECT_FALSE(s.no_memory_reports) << name;
    EXPECT_FALSE(s.no_memory_random_walk) << name;
  }
  const std::string path = ::testing::TempDir() + "readings_bad.yaml";
  {
    std::ifstream shipped(std::string(ADM_CONFIG_DIR) + "/benchmark.yaml");
    std::string text((std::istreambuf_iterator<char>(shipped)), {});
    const std::string ours = "static_content: sweep";
    ASSERT_NE(text.find(ours), std::string::npos);
    text.replace(text.find(ours), ours.size(), "static_content: everything");
    std::ofstream(path) << text;
  }
  try {
    loadBenchmarkConfig(path);
    ADD_FAILURE() << "a static_content that names no reading was taken";
  } catch (const memory::MemoryError& e) {
    EXPECT_STREQ(e.what(),
                 "benchmark config: static_content must be sweep or layout, not 'everything'");
  }
  std::remove(path.c_str());
}

TEST(LiveLlm, PlansThePilotThroughTheTransportAndFallsBackOnBadPlans) {
  planner::testing::FakeLlmProcess server(18196);
  const auto c = config();
  const std::string dir = ADM_CONFIG_DIR;
  const auto schema = planner::JsonSchema::load(dir + "/plan.schema.json");
  const auto skills = planner::loadSkillProfiles(dir + "/skills.yaml").at("default");
  planner::LlmConfig llm;
  llm.base_url = server.baseUrl();
  llm.timeout = 2.0;
  planner::LlmClient client(llm, schema, "plan", "", [](double) {});
  const Tape tape = makeTape(c.live_pilot, 1);

  planner::LlmHealth health(60.0, 10.0);
  ASSERT_TRUE(server.control(R"({"script": []})"));
  LlmChooser chooser(client, schema, skills, tape, 2, health);
  const EpisodeResult r = runEpisode(c.live_pilot, c.live_pilot_adm, Method::kAdm, tape, &chooser);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(chooser.totals().sessions.asks, chooser.totals().sessions.sessions);
  EXPECT_EQ(chooser.totals().posts, chooser.totals().sessions.asks);
  EXPECT_EQ(chooser.totals().asks_without_usage, 0);  // every answer carried usage
  EXPECT_GT(chooser.totals().input_tokens, 0);
  EXPECT_EQ(chooser.totals().fallbacks, 0);
  EXPECT_EQ(chooser.totals().sessions.first_ask_accepted, chooser.totals().sessions.sessions);
  EXPECT_EQ(chooser.totals().sessions.ask_latencies.size(),
            static_cast<std::size_t>(chooser.totals().sessions.asks));
  EXPECT_LE(chooser.totals().sessions.sessions, r.planner_calls);
  EXPECT_GT(r.model_steps, 0);  // the server's plans, executed as it wrote them

  // A server that names entities memory does not hold: re-asked, then the policy answers.
  ASSERT_TRUE(server.control(R"({"script": [], "default": "hallucinated"})"));
  LlmChooser fooled(client, schema, skills, tape, 2, health);
  const EpisodeResult f = runEpisode(c.live_pilot, c.live_pilot_adm, Method::kAdm, tape, &fooled);
  EXPECT_TRUE(f.success);
  EXPECT_EQ(fooled.totals().fallbacks, fooled.totals().sessions.sessions);
  EXPECT_EQ(fooled.totals().sessions.asks,
            3 * fooled.totals().sessions.sessions);  // one budget: 1 + 2 re-asks
  EXPECT_EQ(fooled.totals().sessions.reasks, 2 * fooled.totals().sessions.sessions);
  EXPECT_EQ(fooled.totals().posts, fooled.totals().sessions.asks);  // never nested, never retried
  EXPECT_EQ(fooled.totals().sessions.first_ask_accepted, 0);
  EXPECT_EQ(f.model_steps, 0);  // every step the policy's: no hallucinated id reaches the grid
  EXPECT_GT(f.policy_steps, 0);

  // Schema-invalid answers are re-asked from the same budget, not by the transport as well.
  ASSERT_TRUE(server.control(R"({"script": [], "default": "schema_invalid"})"));
  LlmChooser invalid(client, schema, skills, tape, 2, health);
  runEpisode(c.live_pilot, c.live_pilot_adm, Method::kAdm, tape, &invalid);
  EXPECT_EQ(invalid.totals().fallbacks, invalid.totals().sessions.sessions);
  EXPECT_EQ(invalid.totals().posts, 3 * invalid.totals().sessions.sessions);
}

}  // namespace
}  // namespace adm::sim
