# The current record e = (z, c, p, q, sigma, tau, o) of one entity in the dynamic memory.
uint8 OBSERVED=0
uint8 ASSIGNED=1
uint8 GRASPED=2
uint8 DELIVERED=3
uint8 FAILED=4

uint32 id                    # z, stable for the life of the memory
string class_name            # c
geometry_msgs/Pose pose      # p, in map: the argmax candidate of the belief
uint8 status                 # q
float32 confidence           # sigma = min(1, max support) at stamp
float32 support              # max support at stamp, unclamped; sigma-bar(t) = support * exp(-(t - tau) / beta)
time stamp                   # tau, time of the latest accepted evidence
string source                # o, source of the latest accepted evidence
string station_id            # station the entity was delivered to, if any
uint32 num_candidates
Candidate[] candidates
