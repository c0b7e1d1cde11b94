"""The Python side of the one message layer (adm_msgs/include/adm/messages.hpp is the C++
side): how every Python node and test builds an adm/Observation."""
from __future__ import annotations

from typing import Optional

import rospy
from adm.msg import Observation
from geometry_msgs.msg import Quaternion


def observation(class_name: str, x: float, y: float, z: float = 0.0, *, confidence: float,
                source: str, sensor_id: str, frame: str, stamp: rospy.Time,
                absent: bool = False, orientation: Optional[Quaternion] = None) -> Observation:
    """One detection (or, with `absent`, a verified absence) of `class_name` at (x, y, z) in
    `frame`, seen at `stamp`; upright unless `orientation` says otherwise."""
    obs = Observation()
    obs.class_name = class_name
    obs.pose.header.frame_id = frame
    obs.pose.header.stamp = stamp
    obs.pose.pose.position.x = x
    obs.pose.pose.position.y = y
    obs.pose.pose.position.z = z
    if orientation is None:
        obs.pose.pose.orientation.w = 1.0
    else:
        obs.pose.pose.orientation = orientation
    obs.confidence = confidence
    obs.source = source
    obs.sensor_id = sensor_id
    obs.absent = absent
    return obs
