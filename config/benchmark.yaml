# The task-level benchmark (DESIGN.md section 6, the paper's "Task-Level Memory Evaluation").
# Every value the paper leaves open is chosen here once, with its reason, and used by all
# methods and seeds alike. docs/benchmark.md describes each event and how it is generated.

scenarios:
  # The paper gives S-6 and DN-14; D-10 takes the midpoints.
  S-6:   {containers: 6,  grid: 5, budget: 80,  relocation: 0.0,    false_report: 0.05,  latency: 2, detection: 0.85}
  D-10:  {containers: 10, grid: 7, budget: 150, relocation: 0.0125, false_report: 0.175, latency: 3, detection: 0.765}
  DN-14: {containers: 14, grid: 8, budget: 240, relocation: 0.025,  false_report: 0.30,  latency: 4, detection: 0.68}

# Shared by all scenarios.
report_period: 4          # the drone sweeps the arena every 4 steps (a Tello lap of a small arena)
relocation_unit: container  # "relocation 0 to 0.025" is per container a step (our reading); arena: one container a step
static_content: sweep     # static memory's "initial map": the step-0 sweep, misses and false reports kept (our reading); layout: where every container stood
no_memory_reports: none   # no memory sees only its view (our reading); current: and the aerial reports of this step, forgotten the next
no_memory_exploration: sweep  # no memory explores by the step-indexed serpentine sweep (our reading); random_walk: to a random neighbour each step
unfiltered:               # "appending every observation ... retains mutually inconsistent records", our reading:
  threshold: true         #   only reports at or above the acceptance threshold are appended
  supersedes: true        #   a record the robot's own view disproves is dropped
relocation_radius: 2      # a relocated container lands within 2 cells (pushed, not teleported)
pick_failure: 0.05        # PICK fails with this probability (gripper slip), drawn on the tape
view_radius: 1            # onboard camera: the robot's cell and its 8 neighbours
# Aerial confidences, uniform. A detector's score does not tell a real report from a false one:
# in the rendered twin, tello_bridge scored its real reports 0.61-0.81 and its mislocated ones
# 0.68-0.83, on clean frames. Real Tello video (blur, compression, far and partly seen cans)
# scores lower, so real reports reach 0.10 below the acceptance threshold: at 0.55, a fifth of
# them are refused and half of the false ones, and the threshold has something to trade.
true_confidence: [0.45, 0.95]
false_confidence: [0.30, 0.80]
onboard_confidence: 0.95        # onboard detections are verified

# ADM (paper): K = 8, acceptance threshold 0.55, beta = 18 steps.
adm:
  k: 8
  acceptance_threshold: 0.55
  decay_horizon: 18.0
  sigma_min: 0.1
  aerial_weight: 0.8
  onboard_weight: 1.0
  association_radius: 0.5   # cells: reports of one container share its cell
  pose_tolerance: 0.1

# Live-LLM pilot, as the paper ran it ("Live LLM Planning"): 6x6 grid, 6 containers, a
# 110-step budget, 0.02 relocation, 0.80 detection, 0.25 false-report probability, two-step
# latency; attention K = 6, threshold 0.55, 16-step decay. (Not D-10's midpoints.)
live_pilot: {containers: 6, grid: 6, budget: 110, relocation: 0.02, false_report: 0.25,
             latency: 2, detection: 0.80, k: 6, decay_horizon: 16.0}
