# memory_mode:=unfiltered, the unfiltered dynamic baseline of Table III (Wang et al. 2026),
# loaded over config/memory.yaml and config/planner.yaml by launch/stack.launch. Memory takes
# every accepted report (acceptance 0.55, as ADM) and keeps it: nothing decays, so a false
# report or a can's old place stays until the robot's own view shows it empty. The planner
# is shown every record (K at its limit), and replans at the same decision points as ADM.
memory_server:
  decay_horizon: 1.0e+9      # seconds: no decay within any mission
planner:
  decay_horizon: 1.0e+9
  k: 64                     # the dynamic_reconfigure maximum: every record of the twin
