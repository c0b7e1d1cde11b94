# The change set C_t of one memory update, after confidence and pose-tolerance filtering.
# Never published empty.
Header header                # stamp: when memory applied the update
uint64 seq                   # increases by one per published change set
time evidence_stamp          # stamp of the evidence that caused it
FieldChange[] changes
EntityRecord[] records       # each changed entity's record after the change set, so that a
                             # subscriber keeps memory's values without asking for a snapshot
