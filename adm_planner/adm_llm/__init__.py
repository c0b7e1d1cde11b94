"""LLM client of the ADM planner: query u_t in, plan JSON (config/plan.schema.json) out."""
