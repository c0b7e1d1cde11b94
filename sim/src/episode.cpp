#include "adm/sim/episode.hpp"

#include <algorithm>
#include <climits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "adm/memory/absence.hpp"
#include "adm/memory/dynamic_memory.hpp"
#include "adm/planner/controller.hpp"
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

/// The controller's entity id of a method's record key (keys start at 0; 0 is no entity).

/// What a method remembers between steps, what it shows the planner, what it reports as
/// changed and where it explores. The policy, the receding-horizon controller, the executor,
/// the onboard view and the tape are the same for all methods (docs/benchmark.md, "Methods").
class MethodMemory {
 public:
  virtual ~MethodMemory() = default;
  /// Where to look while the controller waits for evidence (nothing to fetch).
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
  /// The statuses and decayed confidences the controller judges changes with. Only ADM has
  /// either; for the others a record is there until it is not.
  virtual planner::MemoryView values(int /*t*/) const { return {}; }
  /// The statuses alone: what retiring expectations needs after each outcome.
  virtual std::map<memory::EntityId, memory::Status> statuses() const { return {}; }
  /// The change set since the last call, in controller ids: what this method's memory says
  /// changed. The controller replans when it meets D(P) of the plan, or on any change while
  /// it waits for evidence.
  std::vector<planner::FieldChange> takeChanges() { return std::exchange(changes_, {}); }

 protected:
  void changed(int key, memory::Field field) { changes_.push_back({entityOf(key), field}); }

 private:
  std::vector<planner::FieldChange> changes_;
};

/// ADM: the real adm_memory with the real retrieval (Eq. 3-7); its change sets go to the
/// controller as memory_server's go to the planner node.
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
    // Verified absence (memory's rule): "seen whole" is a cell in view, and a sighting
    // matches the record's cell alone (half a cell). The benchmark judges a record's best
    // candidate, where onboard_detector judges each candidate.
    const memory::AbsenceRule rule{0.5, onboard_confidence_};
    std::vector<memory::Sighting> sightings;
    for (const auto& s : seen) sightings.push_back({kClassNames[s.cls], cellPosition(s.cell)});
    const auto in_view = [&](const memory::Position& p) {
      return std::find(cells.begin(), cells.end(), cellOf(p)) != cells.end();
    };
    std::vector<std::pair<int, Cell>> absent;
    for (const auto& r : memory_.records()) {
      if (r.belief.empty()) continue;
      const Cell cell = cellOf(r.position);
      if (memory::verifiedAbsent(r.status, r.class_name, cellPosition(cell), sightings, rule,
                                 in_view)) {
        absent.emplace_back(r.class_name == kClassNames[0] ? 0 : 1, cell);
      }
    }
    for (const auto& [cls, cell] : absent) {
      observe(cls, cell, rule.confidence, "onboard", t, true, t);
    }
  }

  void picked(int key, int t) override { outcome("grasp", key, true, "", t); }
  void pickFailed(int key, int t) override { outcome("grasp", key, false, "", t); }
  void delivered(int key, int cls, int t) override {
    outcome("deliver", key, true, kStationNames[cls], t);
  }

  std::vector<Candidate> present(const Cell& robot, int t) override {
    const std::vector<planner::MemoryRecord> records = plannerRecords();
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

  /// As the planner node builds its view: each record's status and decayed sigma-bar now.
  planner::MemoryView values(int t) const override {
    planner::MemoryView view;
    view.sigma_min = params_.sigma_min;
    view.status = statuses();
    planner::MemoryRecord record;  // the fields decayedConfidence reads
    for (const auto& r : memory_.records()) {
      const memory::Candidate* best = r.belief.best();
      record.support = best ? best->support : 0.0;
      record.stamp = r.belief.stamp();
      view.confidence[entityOf(static_cast<int>(r.id))] =
          planner::decayedConfidence(record, t, params_.decay_horizon);
    }
    return view;
  }

  std::map<memory::EntityId, memory::Status> statuses() const override {
    std::map<memory::EntityId, memory::Status> out;
    for (const auto& r : memory_.records()) out[entityOf(static_cast<int>(r.id))] = r.status;
    return out;
  }

 private:
  std::vector<planner::MemoryRecord> plannerRecords() const {
    std::vector<planner::MemoryRecord> records;
    records.reserve(memory_.records().size());
    for (const auto& r : memory_.records()) {
      const memory::Candidate* best = r.belief.best();
      records.push_back({r.id, r.class_name, r.position, r.status, best ? best->support : 0.0,
                         r.belief.stamp(), r.station_id});
    }
    return records;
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
  static Eigen::Vector3d cellPosition(const Cell& cell) {
    return {double(cell.x), double(cell.y), 0};
  }

  void forward(const std::vector<planner::FieldChange>& changes) {
    for (const auto& c : changes) changed(static_cast<int>(c.entity), c.field);
  }

  void observe(int cls, const Cell& cell, double confidence, const char* source, int stamp,
               bool absent, int now) {
    memory::Observation obs;
    obs.class_name = kClassNames[cls];
    obs.position = cellPosition(cell);
    obs.confidence = confidence;
    obs.source = source;
    obs.absent = absent;
    obs.stamp = stamp;
    forward(memory_.observe(obs, now).changes);
  }

  /// The outcome's own effects reach the controller too: it expects them (expectOutcomesOf).
  void outcome(const char* skill, int key, bool success, const std::string& station, int t) {
    memory::SkillOutcome o;
    o.skill = skill;
    o.entity = static_cast<memory::EntityId>(key);
    o.station_id = station;
    o.success = success;
    o.verified = true;
    o.stamp = t;
    forward(memory_.applyOutcome(o, t).changes);
  }

  AdmParameters params_;
  double onboard_confidence_;
  VisitMap visits_;  ///< for exploration only; absence lives in memory_
  Cell stations_[2];
  memory::DynamicMemory memory_;
};

/// Unfiltered dynamic memory: every accepted report is its own record, never decayed,
/// filtered or bounded; onboard sightings are appended when a container comes into view, and
/// (Scenario::unfiltered_supersedes) the view's empty cells supersede the records behind
/// them. A new record and a superseded one are its changes, not every report.
class UnfilteredMemory : public MethodMemory {
 public:
  UnfilteredMemory(const Scenario& s, double threshold)
      : threshold_(threshold),
        supersedes_(s.unfiltered_supersedes),
        onboard_confidence_(s.onboard_confidence),
        visits_(s.grid) {}
  Cell exploreTarget(const Cell& robot, int) override { return visits_.leastRecentlySeen(robot); }
  void report(const Report& r, int) override {
    if (r.confidence < threshold_) return;
    add({static_cast<int>(records_.size()), r.cls, r.cell, r.confidence, 0.0, r.made});
  }
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) override {
    visits_.view(seen, cells, t);
    std::set<int> now;
    for (const auto& s : seen) {
      now.insert(s.container);
      if (in_view_.count(s.container)) continue;
      add({static_cast<int>(records_.size()), s.cls, s.cell, onboard_confidence_, 0.0, t});
    }
    in_view_ = now;
    if (!supersedes_) return;
    for (const auto& r : records_) {
      if (!superseded_[static_cast<std::size_t>(r.key)] && visits_.disproved(r)) {
        superseded_[static_cast<std::size_t>(r.key)] = true;
        changed(r.key, memory::Field::kStatus);
      }
    }
  }
  std::vector<Candidate> present(const Cell& robot, int) override {
    std::vector<Candidate> out;
    for (const auto& r : records_) {
      if (superseded_[static_cast<std::size_t>(r.key)]) continue;
      out.push_back(r);
      out.back().score = score(r.confidence, robot, r.cell);
    }
    return out;
  }

 private:
  void add(const Candidate& record) {
    records_.push_back(record);
    superseded_.push_back(false);
    changed(record.key, memory::Field::kPose);
  }

  double threshold_;
  bool supersedes_;
  double onboard_confidence_;
  VisitMap visits_;
  std::vector<Candidate> records_;
  std::vector<bool> superseded_;  ///< by key: a later empty view of its cell
  std::set<int> in_view_;
};

/// No memory: only what is in view now, no report at all (or, Scenario::no_memory_reports,
/// also the aerial reports that arrive this step, forgotten the next). Static memory: the
/// same, plus the initial scan, never revised; a scan entry the robot delivered or found missing is
/// done (the plan's progress, not a revision), one whose pick slipped is tried again. What is in
/// view is acted on and never stored. Neither remembers where it has been: both explore by
/// the step-indexed coverage sweep (or no memory, Scenario::no_memory_random_walk, by a
/// random walk). The only change either reports is a container coming
/// into view (perception, not memory): it ends the wait for evidence, and no plan reads it.
class ViewMemory : public MethodMemory {
 public:
  ViewMemory(const Scenario& s, bool keep_initial_scan, bool shows_current_reports,
             std::optional<RandomWalk> walk = std::nullopt)
      : sweep_(s),
        walk_(std::move(walk)),
        keep_scan_(keep_initial_scan),
        current_reports_(shows_current_reports),
        onboard_confidence_(s.onboard_confidence) {}
  Cell exploreTarget(const Cell& robot, int t) override {
    return walk_ ? walk_->from(robot) : sweep_.at(t);
  }
  void report(const Report& r, int t) override {
    if (current_reports_) {
      if (reports_step_ != t) reports_now_.clear();  // the last step's are forgotten
      reports_step_ = t;
      const int key = next_view_key_++;  // nothing says it is a report seen before
      reports_now_.push_back({key, r.cls, r.cell, r.confidence, 0.0, r.made});
      changed(key, memory::Field::kPose);
    }
    if (!keep_scan_ || t != 0) return;
    scan_.push_back({static_cast<int>(scan_.size()), r.cls, r.cell, r.confidence, 0.0, r.made});
  }
  /// A container keeps its key while it stays in view; one that comes into view again is a
  /// new sighting with a new key: without memory, nothing says it is the one seen before.
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>&, int t) override {
    std::map<int, int> in_view;  // container -> key
    view_.clear();               // what is in view now is acted on, never stored
    for (const auto& s : seen) {
      const auto kept = in_view_.find(s.container);
      const int key = kept != in_view_.end() ? kept->second : next_view_key_++;
      if (kept == in_view_.end()) changed(key, memory::Field::kPose);
      in_view[s.container] = key;
      view_.push_back({key, s.cls, s.cell, onboard_confidence_, 0.0, t});
    }
    in_view_ = std::move(in_view);
  }
  void delivered(int key, int, int) override { done_.insert(key); }
  void picked(int key, int) override { done_.insert(key); }
  void missing(int key) override { done_.insert(key); }
  std::vector<Candidate> present(const Cell& robot, int t) override {
    std::vector<Candidate> out;
    for (const auto& c : scan_) {
      if (!done_.count(c.key)) out.push_back(c);
    }
    out.insert(out.end(), view_.begin(), view_.end());
    if (reports_step_ == t) out.insert(out.end(), reports_now_.begin(), reports_now_.end());
    for (auto& c : out) c.score = score(c.confidence, robot, c.cell);
    return out;
  }

 private:
  CoverageSweep sweep_;
  std::optional<RandomWalk> walk_;
  bool keep_scan_;
  bool current_reports_;
  double onboard_confidence_;
  std::vector<Candidate> scan_, view_;
  std::vector<Candidate> reports_now_;  ///< the reports of step reports_step_
  int reports_step_ = -1;
  std::map<int, int> in_view_;   ///< container -> key of its sighting
  int next_view_key_ = 1000000;  ///< sightings' keys, clear of the scan's
  std::set<int> done_;           ///< scan entries attempted: delivered, or found missing
};

/// The oracle: the true positions of every container still on the floor; a container that
/// moved is its change.
class OracleMemory : public MethodMemory {
 public:
  OracleMemory(const Scenario& s, const Tape& tape, const std::vector<bool>& on_floor)
      : tape_(tape), floor_(on_floor), visits_(s.grid) {}
  Cell exploreTarget(const Cell& robot, int) override { return visits_.leastRecentlySeen(robot); }
  void report(const Report&, int) override {}
  void view(const std::vector<Sighting>& seen, const std::vector<Cell>& cells, int t) override {
    visits_.view(seen, cells, t);
    if (t == 0) return;
    const auto& now = tape_.positions[static_cast<std::size_t>(t)];
    const auto& before = tape_.positions[static_cast<std::size_t>(t - 1)];
    for (std::size_t c = 0; c < floor_.size(); ++c) {
      if (floor_[c] && now[c] != before[c]) changed(static_cast<int>(c), memory::Field::kPose);
    }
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

 private:
  const Tape& tape_;
  const std::vector<bool>& floor_;
  VisitMap visits_;
};

Cell stepToward(const Cell& from, const Cell& to) {
  if (from.x != to.x) return {from.x + (to.x > from.x ? 1 : -1), from.y};
  if (from.y != to.y) return {from.x, from.y + (to.y > from.y ? 1 : -1)};
  return from;
}

/// How far a skill got in one step.
struct SkillProgress {
  bool acted = false;  ///< it used the step's one unit-cost action
  bool finished = false;
  bool success = true;
  std::string why;  ///< why it failed
};

/// The skill ended well; `acted`: it used the step's action on the way.
SkillProgress succeeded(bool acted) { return {acted, true, true, ""}; }
/// The skill goes on next step, having used this one's action.
SkillProgress underway() { return {true, false, true, ""}; }
/// The skill ended badly, for `why`; `acted`: it used the step's action trying.
SkillProgress failed(const std::string& why, bool acted = true) {
  return {acted, true, false, why};
}

/// The grid world and the robot in it, with the executor that carries out the plan's skills
/// one unit-cost action per step (MOVE, PICK, PLACE), as skill_executor does on the robot.
class GridExecutor {
 public:
  GridExecutor(const Scenario& s, const Tape& tape, const planner::SkillProfile& skills,
               std::vector<bool>& on_floor, MethodMemory& memory, EpisodeResult& result)
      : s_(s),
        tape_(tape),
        skills_(skills),
        memory_(memory),
        result_(result),
        on_floor_(on_floor),
        picked_at_(on_floor.size(), INT_MAX) {}

  const Cell& robot() const { return robot_; }
  /// The container index in the gripper and its memory key, or -1.
  int held() const { return held_; }
  memory::EntityId heldEntity() const { return held_key_ >= 0 ? entityOf(held_key_) : 0; }
  bool pickedBefore(int container, int t) const {
    return picked_at_[static_cast<std::size_t>(container)] <= t;
  }
  void explore(const Cell& toward) { robot_ = stepToward(robot_, toward); }

  /// One step of `step`; `planned` holds the records the plan names, as they were shown.
  SkillProgress perform(const planner::Step& step,
                        const std::map<memory::EntityId, Candidate>& planned, int t) {
    const std::string primitive = primitiveOf(step);
    if (primitive == "navigate") {
      const Cell goal = step.entity != 0 ? planned.at(step.entity).cell
                        : step.pose      ? cellOf(*step.pose)
                                         : station(step.station);
      if (robot_ == goal) return succeeded(false);
      robot_ = stepToward(robot_, goal);
      return robot_ == goal ? succeeded(true) : underway();
    }
    // A cell has no standoff, the view is every step's, and the grid has no arm.
    if (primitive == "approach" || primitive == "verify" || primitive == "extend_arm" ||
        primitive == "retract_arm") {
      return succeeded(false);
    }
    if (primitive == "grasp") return pick(planned.at(step.entity), t);
    if (primitive == "deliver") return place(step.station, t);
    return failed("the grid has no skill " + step.skill, false);
  }

 private:
  /// What a step runs, as skill_executor reads config/skills.yaml (runs, runs_at_station);
  /// the policy's plans name the primitives themselves.
  std::string primitiveOf(const planner::Step& step) const {
    const planner::SkillSignature* skill = skills_.find(step.skill);
    if (skill == nullptr || skill->runs.empty()) return step.skill;
    return !step.station.empty() && !skill->runs_at_station.empty() ? skill->runs_at_station
                                                                    : skill->runs;
  }

  Cell cellOf(const planner::Pose2D& pose) const {  // the grid cell of a pose, in the arena
    const auto clamp = [&](double v) {
      return std::clamp(static_cast<int>(std::lround(v)), 0, s_.grid - 1);
    };
    return {clamp(pose.x), clamp(pose.y)};
  }

  Cell station(const std::string& id) const {
    for (int c = 0; c < 2; ++c) {
      if (id == kStationNames[c]) return tape_.stations[c];
    }
    throw std::invalid_argument("the grid has no station " + id);
  }

  SkillProgress pick(const Candidate& target, int t) {
    const auto& positions = tape_.positions[static_cast<std::size_t>(t)];
    int found = -1;
    for (std::size_t c = 0; c < on_floor_.size(); ++c) {
      if (on_floor_[c] && positions[c] == robot_ && tape_.classes[c] == target.cls) {
        found = static_cast<int>(c);
        break;
      }
    }
    if (found < 0) {
      ++result_.stale_visits;  // a visit: the robot is at the cell and the can is not
      ++result_.failed_actions;
      memory_.missing(target.key);
      return failed("nothing of its class at the cell");
    }
    if (tape_.pick_draws[static_cast<std::size_t>(t)] < s_.pick_failure) {
      ++result_.failed_actions;
      memory_.pickFailed(target.key, t);
      return failed("the pick slipped");
    }
    held_ = found;
    held_key_ = target.key;
    on_floor_[static_cast<std::size_t>(found)] = false;
    picked_at_[static_cast<std::size_t>(found)] = t;
    memory_.picked(target.key, t);
    return succeeded(true);
  }

  SkillProgress place(const std::string& station_id, int t) {
    if (held_ < 0) return failed("nothing held");
    const int cls = tape_.classes[static_cast<std::size_t>(held_)];
    if (robot_ != tape_.stations[cls] || station_id != kStationNames[cls]) {
      return failed("not at the station of the held class");
    }
    memory_.delivered(held_key_, cls, t);
    ++result_.delivered;
    held_ = held_key_ = -1;
    return succeeded(true);
  }

  const Scenario& s_;
  const Tape& tape_;
  const planner::SkillProfile& skills_;
  MethodMemory& memory_;
  EpisodeResult& result_;
  Cell robot_{0, 0};
  int held_ = -1;                ///< container index in the gripper
  int held_key_ = -1;            ///< its memory key
  std::vector<bool>& on_floor_;  ///< by container; the oracle reads it too
  std::vector<int> picked_at_;
};

/// The product's policy while holding: deliver what is held to the nearest accepting station.
planner::Plan deliveryPlan(const GridExecutor& world, const Tape& tape,
                           const memory::StaticMemory& statics) {
  planner::ExecutionState state;
  state.robot_position = Eigen::Vector3d(world.robot().x, world.robot().y, 0);
  state.held = world.heldEntity();
  state.held_class = kClassNames[tape.classes[static_cast<std::size_t>(world.held())]];
  return planner::nearestConfidenceWeighted({}, statics, state).plan;
}

}  // namespace

memory::EntityId entityOf(int key) { return static_cast<memory::EntityId>(key) + 1; }

planner::Plan fetchPlan(const std::vector<Candidate>& chosen, const memory::StaticMemory& statics,
                        const Cell& robot) {
  planner::ExecutionState state;
  state.robot_position = Eigen::Vector3d(robot.x, robot.y, 0);
  planner::Plan plan;
  for (const auto& c : chosen) {
    const planner::ScoredRecord record{
        entityOf(c.key),           kClassNames[c.cls], Eigen::Vector3d(c.cell.x, c.cell.y, 0),
        memory::Status::kObserved, c.confidence,       c.score};
    const planner::Plan part = planner::nearestConfidenceWeighted({record}, statics, state).plan;
    plan.insert(plan.end(), part.begin(), part.end());
  }
  return plan;
}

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

RandomWalk::RandomWalk(const Scenario& s, std::uint64_t seed)
    : grid_(s.grid), rng_(seed ^ 0x9E3779B97F4A7C15ULL) {}  // a stream apart from the tape's

Cell RandomWalk::from(const Cell& robot) {
  std::vector<Cell> next;
  for (const Cell step : {Cell{1, 0}, Cell{-1, 0}, Cell{0, 1}, Cell{0, -1}}) {
    const Cell c{robot.x + step.x, robot.y + step.y};
    if (c.x >= 0 && c.y >= 0 && c.x < grid_ && c.y < grid_) next.push_back(c);
  }
  return next[static_cast<std::size_t>(rng_() % next.size())];
}

std::vector<Report> initialLayout(const Tape& tape) {
  std::vector<Report> layout;
  for (std::size_t c = 0; c < tape.classes.size(); ++c) {
    layout.push_back({0, 0, static_cast<int>(c), tape.classes[c], tape.positions.at(0)[c], 1.0});
  }
  return layout;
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
  std::unique_ptr<MethodMemory> memory;
  switch (method) {
    case Method::kAdm:
      memory = std::make_unique<AdmMemory>(s, adm, tape);
      break;
    case Method::kUnfiltered:
      memory = std::make_unique<UnfilteredMemory>(
          s, s.unfiltered_threshold ? adm.acceptance_threshold : 0.0);
      break;
    case Method::kStatic:
      memory = std::make_unique<ViewMemory>(s, true, false);
      break;
    case Method::kNoMemory:
      memory = std::make_unique<ViewMemory>(
          s, false, s.no_memory_reports,
          s.no_memory_random_walk ? std::optional<RandomWalk>(RandomWalk(s, tape.seed))
                                  : std::nullopt);
      break;
    case Method::kOracle:
      memory = std::make_unique<OracleMemory>(s, tape, on_floor);
      break;
  }

  const memory::StaticMemory statics = arenaStatics(tape);
  EpisodeResult result;
  result.steps = s.budget;
  result.path.reserve(static_cast<std::size_t>(s.budget));
  GridExecutor world(s, tape, adm.skills, on_floor, *memory, result);
  // The planner node's loop: the same controller, fed memory's change sets and the skills'
  // outcomes, decides when to plan, dispatch and preempt.
  planner::RecedingHorizon loop(adm.skills);
  std::map<memory::EntityId, Candidate> planned;  // the records the plan names, as shown
  bool plan_from_model = false;                   // the plan in hand is a model's
  bool exploring = false;                         // nothing to fetch: look elsewhere
  Cell explore;

  const auto passChanges = [&](int t) {
    const std::vector<planner::FieldChange> changes = memory->takeChanges();
    if (changes.empty()) return;
    planner::MemoryView view;  // values only when the changes meet the plan, as in the node
    if (loop.needsValues(changes, world.heldEntity())) view = memory->values(t);
    view.held = world.heldEntity();
    loop.onChanges(changes, view);
  };
  const auto finish = [&](bool success, const std::string& why, int t) {
    passChanges(t);  // the outcome's effect on memory arrives first, as memory_server's does
    loop.onOutcome(success, why);
    loop.retireExpectations(memory->statuses());
  };
  const auto plan = [&](int t) {
    ++result.planner_calls;
    const std::vector<Candidate> candidates = memory->present(world.robot(), t);
    result.exposed_total += static_cast<long>(candidates.size());
    result.context += 48 + 18 * static_cast<long>(candidates.size());
    planner::Plan next;
    planned.clear();
    plan_from_model = false;
    if (world.held() >= 0) {
      next = deliveryPlan(world, tape, statics);
    } else if (chooser != nullptr) {
      TargetChooser::Answer answer = chooser->choose(candidates, world.robot(), t);
      next = std::move(answer.plan);
      plan_from_model = answer.from_model;
      for (const auto& c : candidates) planned[entityOf(c.key)] = c;  // what the plan may name
    } else if (const int i = policyChoice(candidates, statics, world.robot()); i >= 0) {
      const Candidate& chosen = candidates[static_cast<std::size_t>(i)];
      planned[entityOf(chosen.key)] = chosen;
      next = fetchPlan({chosen}, statics, world.robot());
    }
    exploring = next.empty();
    if (exploring) {
      loop.planRejected("nothing presented to fetch");
      explore = memory->exploreTarget(world.robot(), t);
    } else {
      loop.setPlan(std::move(next));
    }
  };

  for (int t = 0; t < s.budget; ++t) {
    const auto& positions = tape.positions[static_cast<std::size_t>(t)];
    if (t == 0) {
      const bool layout =
          method == Method::kStatic && s.static_content == StaticContent::kInitialLayout;
      for (const auto& r : layout ? initialLayout(tape) : tape.initial_scan) memory->report(r, 0);
    }
    for (const auto& r : tape.arrivals[static_cast<std::size_t>(t)]) {
      // The drone cannot have seen a container the robot had already picked up.
      if (r.container >= 0 && world.pickedBefore(r.container, r.made)) continue;
      memory->report(r, t);
    }
    const Cell robot = world.robot();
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
    passChanges(t);

    // Decide and act until the step's one action is spent or the loop waits. Skills that need
    // no action (approach, a navigation already there) finish at once; the bound only guards
    // against a loop that never settles.
    bool acted = false;
    for (int decision = 0; decision < 16 && !acted; ++decision) {
      const planner::Decision d = loop.decide(t);
      if (d.action == planner::Decision::Action::kReplan) {
        plan(t);
      } else if (d.action == planner::Decision::Action::kDispatch) {
        ++(plan_from_model ? result.model_steps : result.policy_steps);
        loop.expectOutcomesOf(loop.next(), world.heldEntity());
      } else if (d.action == planner::Decision::Action::kPreempt) {
        finish(false, "preempted: " + d.why, t);  // stopped where it was, no action spent
      } else if (d.action == planner::Decision::Action::kWait && loop.inFlight()) {
        const SkillProgress p = world.perform(loop.next(), planned, t);
        acted = p.acted;
        if (p.finished) finish(p.success, loop.next().skill + " failed: " + p.why, t);
      } else {
        if (exploring && d.action == planner::Decision::Action::kWait) {
          if (world.robot() == explore) explore = memory->exploreTarget(world.robot(), t);
          world.explore(explore);
          acted = true;
        }
        break;
      }
    }
    result.path.push_back(world.robot());
    if (result.delivered == s.containers) {
      result.success = true;
      result.steps = t + 1;
      break;
    }
  }
  return result;
}

}  // namespace adm::sim
