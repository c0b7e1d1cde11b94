#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "adm/memory/static_memory.hpp"
#include "adm/sim/scenario.hpp"
#include "adm/sim/tape.hpp"

namespace adm::sim {

/// The class names of the grid's two container classes (tape classes 0 and 1).
extern const char* const kClassNames[2];

/// M^s of a tape's arena: the two classes and their stations bin_red and bin_blue, with the
/// rules the LLM is shown. One definition for ADM's memory, the policy and the live mode.
memory::StaticMemory arenaStatics(const Tape& tape);

enum class Method { kAdm, kUnfiltered, kStatic, kNoMemory, kOracle };
/// The initial layout as a map would give it: each container where it stood at step 0, of its
/// class, with confidence 1 (static memory's content under StaticContent::kInitialLayout).
std::vector<Report> initialLayout(const Tape& tape);

const char* toString(Method method);
std::vector<Method> allMethods();

/// What one episode measured.
struct EpisodeResult {
  bool success = false;
  int steps = 0;  ///< until success, else the budget
  int planner_calls = 0;
  long context = 0;        ///< sum over planning calls of 48 + 18 n_t
  long exposed_total = 0;  ///< sum of n_t
  int failed_actions = 0;  ///< PICKs that failed (slip or nothing there)
  int stale_visits = 0;    ///< arrivals at a target whose container is not there
  int delivered = 0;
  int model_steps = 0;     ///< dispatched steps of plans a model (a TargetChooser) made
  int policy_steps = 0;    ///< dispatched steps of the policy's plans (no model, or its fallback)
  std::vector<Cell> path;  ///< the robot's cell after each step: the trajectory to replay
};

/// Where a method without memory explores: a serpentine sweep of waypoints spaced
/// 2 x view_radius + 1 apart, advancing one waypoint per that many steps. The waypoint at
/// step t depends on t alone, so it needs no record of where the robot has been.
class CoverageSweep {
 public:
  explicit CoverageSweep(const Scenario& s);
  Cell at(int t) const;

 private:
  int spacing_;
  std::vector<Cell> waypoints_;
};

/// Where a method without memory explores under the random-walk reading: each waypoint is one
/// of the robot's in-grid 4-neighbours, drawn uniformly by a generator seeded from the tape's
/// seed (so an episode replays), whatever it has visited before.
class RandomWalk {
 public:
  RandomWalk(const Scenario& s, std::uint64_t seed);
  Cell from(const Cell& robot);

 private:
  int grid_;
  std::mt19937_64 rng_;
};

/// The planner of every method: choose a target among the presented records by the
/// attention score, then move, pick, move and place. A hook lets a live LLM plan instead: its
/// validated plan is executed as it stands, step by step, until the receding-horizon
/// controller drops it (a failed skill, or a change of the method's memory that meets D(P)).
class TargetChooser {
 public:
  virtual ~TargetChooser() = default;
  struct Candidate {
    int key = -1;  ///< method-local record key
    int cls = 0;
    Cell cell;
    double confidence = 0.0;
    double score = 0.0;
    int made = 0;  ///< step of the evidence behind it
  };
  /// One planning call's plan over the presented records (a step's entity is
  /// entityOf(candidate.key)), and whether a model made it rather than the policy. Empty:
  /// nothing to fetch. The query's exposed count n_t is candidates.size().
  struct Answer {
    planner::Plan plan;
    bool from_model = false;
  };
  virtual Answer choose(const std::vector<Candidate>& candidates, const Cell& robot, int step) = 0;
};

/// The record id a plan names for a method-local record key.
memory::EntityId entityOf(int key);

/// The policy's plan for fetching `chosen` in turn from `robot`: navigate, approach, grasp,
/// navigate and deliver each (planner::nearestConfidenceWeighted, as the planner node runs it).
planner::Plan fetchPlan(const std::vector<TargetChooser::Candidate>& chosen,
                        const memory::StaticMemory& statics, const Cell& robot);

/// The product's policy (planner::nearestConfidenceWeighted, as the planner node runs it)
/// over the presented records, best score first and ties to the lower key: the index of the
/// target, or -1 when no station accepts any of them.
int policyChoice(const std::vector<TargetChooser::Candidate>& candidates,
                 const memory::StaticMemory& statics, const Cell& robot);

/// Run one episode of `method` on `tape`. `chooser` may be null (the deterministic policy).
EpisodeResult runEpisode(const Scenario& scenario, const AdmParameters& adm, Method method,
                         const Tape& tape, TargetChooser* chooser = nullptr);

}  // namespace adm::sim
