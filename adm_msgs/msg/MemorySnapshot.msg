# The whole dynamic memory after change set `seq`. header.frame_id is map.
Header header
uint64 seq
EntityRecord[] records
