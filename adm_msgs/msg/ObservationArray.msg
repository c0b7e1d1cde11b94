# A batch of observations from one sensor cycle. header.stamp is the publish time; each
# observation carries its own stamped pose.
Header header
Observation[] observations
