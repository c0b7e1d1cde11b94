# One element (z, h) of a change set C_t.
uint32 entity_id
string field                 # one of: class, pose, status, confidence, source
