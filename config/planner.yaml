# planner parameters (launch/planner.launch loads them into ~). K, sigma_min, backend and
# max_reasks are also dynamic_reconfigure parameters (cfg/Planner.cfg) with ranges. Beta is
# not here: the planner reads memory_server's decay_horizon (config/memory.yaml).
backend: policy            # policy | openai_responses | openai_chat
k: 8                       # paper, task-level study (live pilot: 6)
sigma_min: 0.1             # below this decayed confidence a record is not retrieved
max_reasks: 2              # the one re-ask budget per planning call (schema or validator
                           # rejections), then the policy answers
use_distance: true         # Eq. 6 distance term (false: ablation)
skill_profile: default     # a profile of config/skills.yaml
map_frame: map
robot_frame: base_link
# Completion is from state (adm/planner/completion.hpp): nothing held, nothing in memory left
# to deliver, and an aerial sweep (aerial/sweeps) that began after the last pickup.
expected_entities: 0       # a known count: fewer deliveries keep the mission open, more are
                           # warned about; it never ends a mission (0: unknown)
min_sweep_coverage: 0.9    # share of the arena a sweep must cover to count (chosen: a sweep
                           # that missed a tenth of the arena cannot vouch for it)
sweeps_required: 3         # sweeps begun since the last pickup before the mission is complete
                           # (chosen: the simulated drone detects a can in 80 % of sweeps, so
                           # it misses one in all three 0.8 % of the time; one sweep missed
                           # 20 %, and sim_mission_pilot declared a mission done at 4 of 5)
tick_rate: 10.0            # Hz of the receding-horizon loop
watchdog_timeout: 15.0     # s idle (no skill, no planning, no decision) before replanning
executor_lost_timeout: 5.0 # s without the executor before its goal counts as failed
in_flight_timeout: 150.0   # s a skill may stay in flight before it is given up: the longest
                           # skill timeout (navigation_timeout 90 s, config/jetrover) plus 60
llm_deadline: 150.0        # s the planner waits for llm_client (its own deadline is 120 s)
tick_stall_timeout: 180.0  # wall s one tick may take (planning waits up to llm_deadline)
