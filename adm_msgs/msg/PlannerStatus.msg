# Mission progress and planner counters, published by the planner.
Header header
string state                 # planning, executing, waiting, done (complete), ended (not
                             # complete: the robot gave up what `completion` names)
string completion            # what holds the mission open, or why it is complete
uint32 delivered
uint32 total                 # containers memory knows: delivered, held or still to deliver
uint32 skills_executed       # skills dispatched to the executor and finished
uint32 disproved_on_the_way  # navigations toward a target preempted because memory no longer
                             # offers it (stale-target visits of the second kind)
uint32 planner_calls         # planning events (Algorithm 1, line 5)
uint32 backend_calls         # asks to the configured backend, re-asks included
uint32 reasks                # re-asks with the reasons the previous answer was rejected
uint32 fallbacks             # plans that came from the policy after the LLM failed
uint32 llm_sessions          # planning calls that asked the LLM (a session: an ask, its re-asks)
uint32 first_asks_accepted   # of them, those whose first answer was accepted
float64 ask_latency_p50      # seconds an ask took, nearest-rank median over the mission
float64 ask_latency_p95
uint32 http_posts            # HTTP POSTs llm_client made for the asks: retries and probes included
uint32 http_retries          # of them, repeats after a transient failure
uint32 rejected_plans        # plans the validator refused
uint32 snapshot_calls        # memory_server/snapshot calls: one a planning decision, and one
                             # whenever the records may miss a change (a lost change set)
string[] replan_reasons
uint32[] replan_counts
uint32 last_query_bytes
uint32 last_exposed          # n_t of the last query
uint32 last_context_proxy    # 48 + 18 n_t
uint64 context_proxy_total
uint64 input_tokens
uint64 output_tokens
uint64 total_tokens
string current_skill
string last_decision         # what the controller decided last, and why
