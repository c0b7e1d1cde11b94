#include "adm/sim/episode.hpp"

#include <algorithm>
#include <climits>
#include <deque>
#include <limits>
#include <memory>
#include <numeric>
#include <set>
#include <utility>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/planner/affects.hpp"
#include "adm/planner/policy.hpp"
#include "adm/planner/retrieval.hpp"

namespace adm::sim {

const char* const kClassNames[2] = {"red", "blue"};
namespace {
const char* const kStationNames[2] = {"bin_red", "bin_blue"};
}  // namespace

memory::StaticMemory arenaStatics(const Tape& tape) {
  std::vector<memory::Station> stations;
  for (int c = 0; c < 2; ++c) {
    stations.push_back({kStationNames[c],
                        Eigen::Vector3d(tape.stations[c].x, tape.stations[c].y, 0),
                        0.0,
                        {kClassNames[c]}});
  }
  return memory::StaticMemory({kClassNames[0], kClassNames[1]}, stations, {},
                              {"Carry at most one container at a time.",
                               "Deliver each container to the station that accepts its class."});
}

int policyChoice(const std::vector<TargetChooser::Candidate>& candidates,
                 const memory::StaticMemory& statics, const Cell& robot) {
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto &x = candidates[a], &y = candidates[b];
    return x.score > y.score || (x.score == y.score && x.key < y.key);
  });
  std::vector<planner::ScoredRecord> retrieved;  // ids are 1 + the candidate's index
  for (const std::size_t i : order) {
    const auto& c = candidates[i];
    retrieved.push_back({static_cast<memory::EntityId>(i + 1), kClassNames[c.cls],
                         Eigen::Vector3d(c.cell.x, c.cell.y, 0), memory::Status::kObserved,
                         c.confidence, c.score});
  }
  planner::ExecutionState state;
  state.robot_position = Eigen::Vector3d(robot.x, robot.y, 0);
  const planner::PolicyResult policy =
      planner::nearestConfidenceWeighted(retrieved, statics, state);
  if (policy.plan.empty()) return -1;
  return static_cast<int>(policy.plan.front().entity) - 1;
}

namespace {

using Candidate = TargetChooser::Candidate;

struct Sighting {
  int container;
  int cls;
  Cell cell;
};

double score(double confidence, const Cell& robot, const Cell& cell) {
  return confidence / (1.0 + manhattan(robot, cell));
}

/// The cells a memory saw last and the (class, cell) pairs it saw empty: what the dynamic
/// memories (unfiltered, oracle) keep between steps. ADM keeps its own in adm_memory.
class VisitMap {
 public:
  explicit VisitMap(int grid)
      : grid_(grid),
        last_seen_(static_cast<std::size_t>(grid * grid), -1),
        empty_since_(2 * static_cast<std::size_t>(grid * grid), -1) {}
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) {
    for (const auto& cell : cells) {
      last_seen_[index(cell)] = t;
      for (int cls = 0; cls < 2; ++cls) {
        const bool there = std::any_of(seen.begin(), seen.end(), [&](const Sighting& v) {
          return v.cls == cls && v.cell == cell;
        });
        if (!there)
          empty_since_[static_cast<std::size_t>(cls) * last_seen_.size() + index(cell)] = t;
      }
    }
  }
  /// A record whose cell was seen empty of its class at or after the evidence behind it.
  bool disproved(const Candidate& c) const {
    return empty_since_[static_cast<std::size_t>(c.cls) * last_seen_.size() + index(c.cell)] >=
           c.made;
  }
  /// The cell not seen for the longest time, the nearest of those.
  Cell leastRecentlySeen(const Cell& robot) const {
    Cell best{0, 0};
    int best_seen = INT_MAX, best_d = INT_MAX;
    for (int y = 0; y < grid_; ++y) {
      for (int x = 0; x < grid_; ++x) {
        const Cell c{x, y};
        const int seen_at = last_seen_[index(c)], d = manhattan(c, robot);
        if (seen_at < best_seen || (seen_at == best_seen && d < best_d)) {
          best = c;
          best_seen = seen_at;
          best_d = d;
        }
      }
    }
    return best;
  }

 private:
  std::size_t index(const Cell& c) const { return static_cast<std::size_t>(c.y * grid_ + c.x); }
  int grid_;
  std::vector<int> last_seen_;
  std::vector<int> empty_since_;
};

/// What a method remembers between steps, what it shows the planner, when it asks for a new
/// plan and where it explores. The policy, the executor, the onboard view and the tape are
/// the same for all methods (docs/benchmark.md, "Methods").
class MethodMemory {
 public:
  virtual ~MethodMemory() = default;
  /// Where to look when nothing is presented.
  virtual Cell exploreTarget(const Cell& robot, int t) = 0;
  virtual void report(const Report& r, int t) = 0;
  virtual void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) = 0;
  virtual void picked(int /*key*/, int /*t*/) {}
  virtual void pickFailed(int /*key*/, int /*t*/) {}
  virtual void delivered(int /*key*/, int /*cls*/, int /*t*/) {}
  /// The robot reached the record's cell and the container was not there.
  virtual void missing(int /*key*/) {}
  /// The records the planner sees: n_t is their number.
  virtual std::vector<Candidate> present(const Cell& robot, int t) = 0;
  /// Whether memory changed since the last call in a way that calls for a new plan. The
  /// plan's targets: the one being fetched, then the plan's later ones.
  virtual bool wantsReplan(const std::vector<int>& target_keys, int held_key) = 0;
};

/// ADM: the real adm_memory with the real retrieval (Eq. 3-7) and Affects (rule 11).
class AdmMemory : public MethodMemory {
 public:
  AdmMemory(const Scenario& s, const AdmParameters& p, const Tape& tape)
      : params_(p),
        onboard_confidence_(s.onboard_confidence),
        visits_(s.grid),
        memory_(config(p), statics(tape)) {}

  Cell exploreTarget(const Cell& robot, int) override { return visits_.leastRecentlySeen(robot); }

  void report(const Report& r, int t) override {
    observe(r.cls, r.cell, r.confidence, "aerial", r.made, false, t);
  }

  void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) override {
    visits_.view(seen, cells, t);
    for (const auto& s : seen) observe(s.cls, s.cell, onboard_confidence_, "onboard", t, false, t);
    // Verified absence: a record in view whose class is not seen at its cell.
    std::vector<std::pair<int, Cell>> absent;
    for (const auto& r : memory_.records()) {
      if (r.belief.empty() || !planner::isRetrievable(r.status)) continue;
      const Cell cell = cellOf(r.position);
      if (std::find(cells.begin(), cells.end(), cell) == cells.end()) continue;
      const int cls = r.class_name == kClassNames[0] ? 0 : 1;
      const bool there = std::any_of(seen.begin(), seen.end(), [&](const Sighting& s) {
        return s.cls == cls && s.cell == cell;
      });
      if (!there) absent.emplace_back(cls, cell);
    }
    for (const auto& [cls, cell] : absent) {
      observe(cls, cell, onboard_confidence_, "onboard", t, true, t);
    }
  }

  void picked(int key, int t) override { outcome("grasp", key, true, "", t); }
  void pickFailed(int key, int t) override { outcome("grasp", key, false, "", t); }
  void delivered(int key, int cls, int t) override {
    outcome("deliver", key, true, kStationNames[cls], t);
  }

  std::vector<Candidate> present(const Cell& robot, int t) override {
    std::vector<planner::MemoryRecord> records;
    records.reserve(memory_.records().size());
    for (const auto& r : memory_.records()) {
      const memory::Candidate* best = r.belief.best();
      records.push_back({r.id, r.class_name, r.position, r.status, best ? best->support : 0.0,
                         r.belief.stamp(), r.station_id});
    }
    planner::RetrievalConfig config;
    config.k = params_.k;
    config.sigma_min = params_.sigma_min;
    config.decay_horizon = params_.decay_horizon;
    config.use_distance = params_.use_distance;
    const Eigen::Vector3d at(robot.x, robot.y, 0);
    std::vector<planner::ScoredRecord> retrieved;
    if (params_.task_relevance) {
      config.use_distance = false;  // score below with the round trip instead
      config.k = records.size();
      retrieved = planner::retrieve(records, at, t, config);
      for (auto& r : retrieved) {
        const Cell cell = cellOf(r.position);
        const Cell station = stations_[r.class_name == kClassNames[0] ? 0 : 1];
        r.score = r.confidence / (1.0 + manhattan(robot, cell) + manhattan(cell, station));
      }
      std::stable_sort(retrieved.begin(), retrieved.end(),
                       [](const auto& a, const auto& b) { return a.score > b.score; });
      if (retrieved.size() > params_.k) retrieved.resize(params_.k);
    } else {
      retrieved = planner::retrieve(records, at, t, config);
    }
    std::vector<Candidate> out;
    for (const auto& r : retrieved) {
      out.push_back({static_cast<int>(r.id), r.class_name == kClassNames[0] ? 0 : 1,
                     cellOf(r.position), r.confidence, r.score,
                     static_cast<int>(memory_.record(r.id)->belief.stamp())});
    }
    return out;
  }

  bool wantsReplan(const std::vector<int>& target_keys, int held_key) override {
    std::vector<planner::FieldChange> changes;
    changes.swap(pending_);
    if (changes.empty()) return false;
    if (target_keys.empty() && held_key < 0) return true;  // exploring: any new evidence
    const auto held = static_cast<memory::EntityId>(std::max(held_key, 0));
    const planner::Dependencies deps =
        planner::dependencies(remainingPlan(target_keys, held), params_.skills, held);
    const auto confidence = [this](memory::EntityId id) {
      const memory::EntityRecord* r = memory_.record(id);
      return r == nullptr
                 ? 0.0
                 : memory::plannerEstimate(r->belief, r->belief.stamp(), params_.decay_horizon)
                       .confidence;
    };
    return planner::affects(changes, deps, confidence, params_.sigma_min);
  }

 private:
  /// The policy's plan for what the robot is doing: deliver what it holds, then fetch each
  /// target in turn.
  planner::Plan remainingPlan(const std::vector<int>& target_keys, memory::EntityId held) const {
    planner::Plan plan;
    const auto append = [&](const std::vector<planner::ScoredRecord>& target,
                            const planner::ExecutionState& state) {
      const planner::Plan part =
          planner::nearestConfidenceWeighted(target, memory_.staticMemory(), state).plan;
      plan.insert(plan.end(), part.begin(), part.end());
    };
    if (held != 0) {
      planner::ExecutionState state;
      state.held = held;
      if (const auto* r = memory_.record(held)) state.held_class = r->class_name;
      append({}, state);
    }
    for (const int key : target_keys) {
      if (const auto* r = memory_.record(static_cast<memory::EntityId>(key))) {
        append({{r->id, r->class_name, r->position, r->status, 1.0, 1.0}}, {});
      }
    }
    return plan;
  }

  static memory::MemoryConfig config(const AdmParameters& p) {
    memory::MemoryConfig c;
    c.association_radius = p.association_radius;
    c.decay_horizon = p.decay_horizon;
    c.acceptance_threshold = p.acceptance_threshold;
    c.pose_tolerance = p.pose_tolerance;
    c.max_stamp_age = 1e9;
    c.sources = {{"aerial", {p.aerial_weight, true}}, {"onboard", {p.onboard_weight, false}}};
    return c;
  }

  memory::StaticMemory statics(const Tape& tape) {
    for (int i = 0; i < 2; ++i) stations_[i] = tape.stations[i];
    return arenaStatics(tape);
  }

  static Cell cellOf(const Eigen::Vector3d& p) {
    return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
  }

  void observe(int cls, const Cell& cell, double confidence, const char* source, int stamp,
               bool absent, int now) {
    memory::Observation obs;
    obs.class_name = kClassNames[cls];
    obs.position = Eigen::Vector3d(cell.x, cell.y, 0);
    obs.confidence = confidence;
    obs.source = source;
    obs.absent = absent;
    obs.stamp = stamp;
    const auto result = memory_.observe(obs, now);
    pending_.insert(pending_.end(), result.changes.begin(), result.changes.end());
  }

  void outcome(const char* skill, int key, bool success, const std::string& station, int t) {
    memory::SkillOutcome o;
    o.skill = skill;
    o.entity = static_cast<memory::EntityId>(key);
    o.station_id = station;
    o.success = success;
    o.verified = true;
    o.stamp = t;
    memory_.applyOutcome(o, t);
    pending_.clear();  // the expected effect of our own action is no surprise
  }

  AdmParameters params_;
  double onboard_confidence_;
  VisitMap visits_;  ///< for exploration only; absence lives in memory_
  Cell stations_[2];
  memory::DynamicMemory memory_;
  std::vector<planner::FieldChange> pending_;
};

/// Unfiltered dynamic memory: every accepted report is its own record, never decayed,
/// filtered or bounded; onboard sightings are appended when a container comes into view, and
/// the view's empty cells supersede the records behind them. It replans at decision points
/// (no plan; exploring and a new record arrived) and when its target is superseded, not on
/// every report.
class UnfilteredMemory : public MethodMemory {
 public:
  UnfilteredMemory(const Scenario& s, double threshold)
      : threshold_(threshold), onboard_confidence_(s.onboard_confidence), visits_(s.grid) {}
  Cell exploreTarget(const Cell& robot, int) override { return visits_.leastRecentlySeen(robot); }
  void report(const Report& r, int) override {
    if (r.confidence < threshold_) return;
    records_.push_back(
        {static_cast<int>(records_.size()), r.cls, r.cell, r.confidence, 0.0, r.made});
    added_ = true;
  }
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) override {
    visits_.view(seen, cells, t);
    std::set<int> now;
    for (const auto& s : seen) {
      now.insert(s.container);
      if (in_view_.count(s.container)) continue;
      records_.push_back(
          {static_cast<int>(records_.size()), s.cls, s.cell, onboard_confidence_, 0.0, t});
      added_ = true;
    }
    in_view_ = now;
  }
  std::vector<Candidate> present(const Cell& robot, int) override {
    std::vector<Candidate> out;
    for (const auto& r : records_) {
      if (visits_.disproved(r)) continue;
      out.push_back(r);
      out.back().score = score(r.confidence, robot, r.cell);
    }
    return out;
  }
  bool wantsReplan(const std::vector<int>& target_keys, int held_key) override {
    const bool added = std::exchange(added_, false);
    if (target_keys.empty()) return held_key < 0 && added;
    return std::any_of(target_keys.begin(), target_keys.end(), [this](int key) {
      return visits_.disproved(records_[static_cast<std::size_t>(key)]);
    });
  }

 private:
  double threshold_;
  double onboard_confidence_;
  VisitMap visits_;
  std::vector<Candidate> records_;
  std::set<int> in_view_;
  bool added_ = false;
};

/// No memory: only what is in view now, no report at all. Static memory: the same, plus the
/// initial scan, never revised; a scan entry the robot delivered or found missing is done
/// (the plan's progress, not a revision), one whose pick slipped is tried again. What is in
/// view is acted on and never stored. Neither remembers where it has been: both explore by
/// the step-indexed coverage sweep, and both replan at decision points only (no plan, or
/// exploring with something in view).
class ViewMemory : public MethodMemory {
 public:
  ViewMemory(const Scenario& s, bool keep_initial_scan)
      : sweep_(s), keep_scan_(keep_initial_scan), onboard_confidence_(s.onboard_confidence) {}
  Cell exploreTarget(const Cell&, int t) override { return sweep_.at(t); }
  void report(const Report& r, int t) override {
    if (!keep_scan_ || t != 0) return;
    scan_.push_back({static_cast<int>(scan_.size()), r.cls, r.cell, r.confidence, 0.0, r.made});
  }
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>&, int t) override {
    view_.clear();  // what is in view now is acted on, never stored
    for (const auto& s : seen) {
      view_.push_back({1000000 + s.container, s.cls, s.cell, onboard_confidence_, 0.0, t});
    }
  }
  void delivered(int key, int, int) override { done_.insert(key); }
  void picked(int key, int) override { done_.insert(key); }
  void missing(int key) override { done_.insert(key); }
  std::vector<Candidate> present(const Cell& robot, int) override {
    std::vector<Candidate> out;
    for (const auto& c : scan_) {
      if (!done_.count(c.key)) out.push_back(c);
    }
    out.insert(out.end(), view_.begin(), view_.end());
    for (auto& c : out) c.score = score(c.confidence, robot, c.cell);
    return out;
  }
  /// Exploring, plan as soon as something is in view (perception, not memory).
  bool wantsReplan(const std::vector<int>& target_keys, int held_key) override {
    return target_keys.empty() && held_key < 0 && !view_.empty();
  }

 private:
  CoverageSweep sweep_;
  bool keep_scan_;
  double onboard_confidence_;
  std::vector<Candidate> scan_, view_;
  std::set<int> done_;  ///< scan entries attempted: delivered, or found missing
};

/// The oracle: the true positions of every container still on the floor.
class OracleMemory : public MethodMemory {
 public:
  OracleMemory(const Scenario& s, const Tape& tape, const std::vector<bool>& on_floor)
      : tape_(tape), floor_(on_floor), visits_(s.grid) {}
  Cell exploreTarget(const Cell& robot, int) override { return visits_.leastRecentlySeen(robot); }
  void report(const Report&, int) override {}
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) override {
    visits_.view(seen, cells, t);
    t_ = t;
  }
  std::vector<Candidate> present(const Cell& robot, int t) override {
    std::vector<Candidate> out;
    for (std::size_t c = 0; c < floor_.size(); ++c) {
      if (!floor_[c]) continue;
      const Cell cell = tape_.positions[static_cast<std::size_t>(t)][c];
      out.push_back({static_cast<int>(c), tape_.classes[c], cell, 1.0, score(1.0, robot, cell), t});
    }
    return out;
  }
  bool wantsReplan(const std::vector<int>& target_keys, int) override {
    if (target_keys.empty() || t_ == 0) return false;
    const auto& now = tape_.positions[static_cast<std::size_t>(t_)];
    const auto& before = tape_.positions[static_cast<std::size_t>(t_ - 1)];
    return std::any_of(target_keys.begin(), target_keys.end(), [&](int c) {
      return now[static_cast<std::size_t>(c)] != before[static_cast<std::size_t>(c)];
    });
  }

 private:
  const Tape& tape_;
  const std::vector<bool>& floor_;
  VisitMap visits_;
  int t_ = 0;
};

Cell stepToward(const Cell& from, const Cell& to) {
  if (from.x != to.x) return {from.x + (to.x > from.x ? 1 : -1), from.y};
  if (from.y != to.y) return {from.x, from.y + (to.y > from.y ? 1 : -1)};
  return from;
}

}  // namespace

CoverageSweep::CoverageSweep(const Scenario& s) : spacing_(2 * s.view_radius + 1) {
  for (int y = s.view_radius, row = 0; y < s.grid + s.view_radius; y += spacing_, ++row) {
    const int wy = std::min(y, s.grid - 1);
    std::vector<int> xs;
    for (int x = s.view_radius; x < s.grid + s.view_radius; x += spacing_)
      xs.push_back(std::min(x, s.grid - 1));
    if (row % 2 == 1) std::reverse(xs.begin(), xs.end());
    for (const int x : xs) waypoints_.push_back({x, wy});
  }
}

Cell CoverageSweep::at(int t) const {
  return waypoints_[static_cast<std::size_t>((t / spacing_) % static_cast<int>(waypoints_.size()))];
}

const char* toString(Method method) {
  switch (method) {
    case Method::kAdm:
      return "adm";
    case Method::kUnfiltered:
      return "unfiltered_dynamic";
    case Method::kStatic:
      return "static_memory";
    case Method::kNoMemory:
      return "no_memory";
    case Method::kOracle:
      return "oracle_state";
  }
  return "unknown";
}

std::vector<Method> allMethods() {
  return {Method::kNoMemory, Method::kStatic, Method::kUnfiltered, Method::kAdm, Method::kOracle};
}

EpisodeResult runEpisode(const Scenario& s, const AdmParameters& adm, Method method,
                         const Tape& tape, TargetChooser* chooser) {
  const auto n = static_cast<std::size_t>(s.containers);
  std::vector<bool> on_floor(n, true);
  std::vector<int> picked_at(n, INT_MAX);
  std::unique_ptr<MethodMemory> memory;
  switch (method) {
    case Method::kAdm:
      memory = std::make_unique<AdmMemory>(s, adm, tape);
      break;
    case Method::kUnfiltered:
      memory = std::make_unique<UnfilteredMemory>(s, adm.acceptance_threshold);
      break;
    case Method::kStatic:
      memory = std::make_unique<ViewMemory>(s, true);
      break;
    case Method::kNoMemory:
      memory = std::make_unique<ViewMemory>(s, false);
      break;
    case Method::kOracle:
      memory = std::make_unique<OracleMemory>(s, tape, on_floor);
      break;
  }

  const memory::StaticMemory statics = arenaStatics(tape);
  EpisodeResult result;
  result.steps = s.budget;
  result.path.reserve(static_cast<std::size_t>(s.budget));
  Cell robot{0, 0};
  int held = -1;      // container index in the gripper
  int held_key = -1;  // its memory key
  bool has_plan = false;
  Candidate target;  // valid while has_target
  bool has_target = false;
  std::deque<Candidate> later_targets;  // the plan's next fetches (a live plan may hold several)
  Cell explore;                         // valid while exploring
  bool exploring = false;

  for (int t = 0; t < s.budget; ++t) {
    const auto& positions = tape.positions[static_cast<std::size_t>(t)];
    if (t == 0) {
      for (const auto& r : tape.initial_scan) memory->report(r, 0);
    }
    for (const auto& r : tape.arrivals[static_cast<std::size_t>(t)]) {
      // The drone cannot have seen a container the robot had already picked up.
      if (r.container >= 0 && picked_at[static_cast<std::size_t>(r.container)] <= r.made) continue;
      memory->report(r, t);
    }
    std::vector<Sighting> seen;
    std::vector<Cell> cells;
    for (int x = robot.x - s.view_radius; x <= robot.x + s.view_radius; ++x) {
      for (int y = robot.y - s.view_radius; y <= robot.y + s.view_radius; ++y) {
        if (x < 0 || y < 0 || x >= s.grid || y >= s.grid) continue;
        cells.push_back({x, y});
      }
    }
    for (std::size_t c = 0; c < n; ++c) {
      if (on_floor[c] && chebyshev(positions[c], robot) <= s.view_radius) {
        seen.push_back({static_cast<int>(c), tape.classes[c], positions[c]});
      }
    }
    memory->view(seen, cells, t);

    // Decide: plan exactly when there is none, or when the method's memory asks for it.
    bool replan = !has_plan;
    std::vector<int> target_keys;
    if (has_target) target_keys.push_back(target.key);
    for (const auto& later : later_targets) target_keys.push_back(later.key);
    const bool memory_wants = memory->wantsReplan(target_keys, held_key);
    replan = replan || memory_wants;
    if (replan) {
      ++result.planner_calls;
      std::vector<Candidate> candidates = memory->present(robot, t);
      result.exposed_total += static_cast<long>(candidates.size());
      result.context += 48 + 18 * static_cast<long>(candidates.size());
      has_plan = true;
      exploring = false;
      later_targets.clear();
      if (held < 0) {
        std::vector<int> choices;
        if (chooser != nullptr) {
          choices = chooser->choose(candidates, robot, t, -1);
        } else if (const int choice = policyChoice(candidates, statics, robot); choice >= 0) {
          choices = {choice};
        }
        has_target = !choices.empty();
        if (has_target) {
          target = candidates[static_cast<std::size_t>(choices.front())];
          for (std::size_t i = 1; i < choices.size(); ++i) {
            later_targets.push_back(candidates[static_cast<std::size_t>(choices[i])]);
          }
        } else {
          explore = memory->exploreTarget(robot, t);  // nothing to fetch: look elsewhere
          exploring = true;
        }
      }
    }

    // Act: one unit-cost action.
    if (held >= 0) {
      const int cls = tape.classes[static_cast<std::size_t>(held)];
      const Cell station = tape.stations[cls];
      if (robot == station) {
        memory->delivered(held_key, cls, t);
        ++result.delivered;
        held = held_key = -1;
        // The plan goes on with its next fetch; without one, the loop plans again.
        has_target = !later_targets.empty();
        has_plan = has_target;
        if (has_target) {
          target = later_targets.front();
          later_targets.pop_front();
        }
      } else {
        robot = stepToward(robot, station);
      }
    } else if (has_target) {
      if (robot != target.cell) {
        robot = stepToward(robot, target.cell);
      } else {
        int found = -1;
        for (std::size_t c = 0; c < n; ++c) {
          if (on_floor[c] && positions[c] == robot && tape.classes[c] == target.cls) {
            found = static_cast<int>(c);
            break;
          }
        }
        if (found < 0) {
          ++result.stale_visits;  // a visit: the robot is at the cell and the can is not
          ++result.failed_actions;
          memory->missing(target.key);
          has_plan = false;
        } else if (tape.pick_draws[static_cast<std::size_t>(t)] < s.pick_failure) {
          ++result.failed_actions;
          memory->pickFailed(target.key, t);
          has_plan = false;
        } else {
          held = found;
          held_key = target.key;
          on_floor[static_cast<std::size_t>(found)] = false;
          picked_at[static_cast<std::size_t>(found)] = t;
          memory->picked(target.key, t);
        }
        has_target = false;
      }
    } else if (exploring) {
      robot = stepToward(robot, explore);
      if (robot == explore) has_plan = false;
    }
    result.path.push_back(robot);
    if (result.delivered == s.containers) {
      result.success = true;
      result.steps = t + 1;
      break;
    }
  }
  return result;
}

}  // namespace adm::sim
