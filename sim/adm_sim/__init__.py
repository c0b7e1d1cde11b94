"""The continuous 2-D simulated world of the ADM stack (sim_world node)."""
