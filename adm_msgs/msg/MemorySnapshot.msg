# The whole dynamic memory. header.frame_id is map.
Header header
uint64 seq                   # journal entries applied (evidence and outcomes, changed or not)
uint64 change_seq            # the last change set (memory/changes seq) it includes
EntityRecord[] records
