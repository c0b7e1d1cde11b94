"""move_base for the twin: move_base's action server (move_base_msgs/MoveBaseAction) on
adm_sim.navigation's planner and follower, driving the base through cmd_vel."""
from __future__ import annotations

import math
from typing import List, Optional, Tuple

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from move_base_msgs.msg import MoveBaseAction
from nav_msgs.msg import OccupancyGrid, Path

from adm.msg import EntityRecord, MemorySnapshot

from adm_sim.navigation import (Point, follow, follow_differential, inflate, mark_discs,
                                occupied_centres, plan_path, simplify)

CAN_RADIUS = 0.033
ON_THE_FLOOR = (EntityRecord.OBSERVED, EntityRecord.ASSIGNED, EntityRecord.FAILED)


def yaw_of(q) -> float:
    """The heading of a quaternion (geometry_msgs Quaternion) about z."""
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class TwinMoveBase:
    """move_base's action server for the twin: plan on `map`, on the containers memory
    knows on the floor, and on what the depth camera saw below the LiDAR's plane
    (`perception/low_obstacles`, onboard_detector's; jetrover.launch gives the same grid to
    move_base's global costmap as a second static layer), all inflated by ~footprint_radius;
    follow with cmd_vel, succeed within ~xy_goal_tolerance and ~yaw_goal_tolerance, abort
    when no path exists or ~timeout passes. The plan is published on ~plan for rviz.
    ~max_vel_y is TEB's: 0 means a differential base, which turns toward its waypoints and,
    with ~latch_xy_goal_tolerance (move_base's local planners' parameter), turns in place at
    the goal without going back for the position it has already reached."""

    def __init__(self) -> None:
        self.map_frame = rospy.get_param("~global_frame", "map")
        self.base_frame = rospy.get_param("~robot_base_frame", "base_footprint")
        self.radius = float(rospy.get_param("~footprint_radius", 0.2))
        self.speed = float(rospy.get_param("~max_vel_x", 0.4))
        self.xy_tolerance = float(rospy.get_param("~xy_goal_tolerance", 0.03))
        self.yaw_tolerance = float(rospy.get_param("~yaw_goal_tolerance", 0.05))
        self.timeout = float(rospy.get_param("~timeout", 60.0))
        self.differential = float(rospy.get_param("~max_vel_y", self.speed)) == 0.0
        self.latch_xy = bool(rospy.get_param("~latch_xy_goal_tolerance", False))
        self.grid = None
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.plan_pub = rospy.Publisher("~plan", Path, queue_size=1, latch=True)
        self.containers: List[Point] = []
        self.low_obstacles: Tuple[List[Point], float] = ([], 0.0)  # cell centres, cell size
        rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
        rospy.Subscriber("perception/low_obstacles", OccupancyGrid, self.on_low_obstacles,
                         queue_size=1)
        rospy.Subscriber("memory/records", MemorySnapshot, self.on_records, queue_size=1)
        self.server = actionlib.SimpleActionServer("move_base", MoveBaseAction, self.execute, False)
        self.server.start()

    def on_map(self, msg) -> None:
        occupied = np.array(msg.data, dtype=np.int16).reshape(msg.info.height, msg.info.width) >= 50
        cells = int(math.ceil(self.radius / msg.info.resolution))
        self.grid = (inflate(occupied, cells), msg.info.resolution, msg.info.origin.position.x,
                     msg.info.origin.position.y)

    def on_low_obstacles(self, msg: OccupancyGrid) -> None:
        info = msg.info
        if len(msg.data) != info.width * info.height or not info.resolution > 0.0:
            rospy.logwarn_throttle(10.0, "move_base (twin): a low-obstacle grid whose size does "
                                         "not match its data: ignored")
            return
        origin = (info.origin.position.x, info.origin.position.y)
        self.low_obstacles = (occupied_centres(msg.data, info.width, info.height,
                                               info.resolution, origin), info.resolution)

    def on_records(self, msg: MemorySnapshot) -> None:
        self.containers = [(r.pose.position.x, r.pose.position.y) for r in msg.records
                           if r.status in ON_THE_FLOOR and r.num_candidates > 0]

    def pose(self) -> Optional[Tuple[float, float, float]]:
        try:
            t = self.tf_buffer.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0),
                                                rospy.Duration(0.5))
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException):
            return None
        return t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)

    def waypoints(self, start: Point, goal: Point, containers: List[Point],
                  low_obstacles: Tuple[List[Point], float] = ([], 0.0)) -> Optional[List[Point]]:
        walls, resolution, ox, oy = self.grid
        blocked = mark_discs(walls, containers, CAN_RADIUS + self.radius, resolution, (ox, oy))
        cells, size = low_obstacles
        blocked = mark_discs(blocked, cells, self.radius + size / 2, resolution, (ox, oy))

        def cell(p: Point) -> Tuple[int, int]:
            return (min(max(int((p[1] - oy) / resolution), 0), blocked.shape[0] - 1),
                    min(max(int((p[0] - ox) / resolution), 0), blocked.shape[1] - 1))

        def blocked_at(x: float, y: float) -> bool:
            return bool(blocked[cell((x, y))])

        path = plan_path(blocked, cell(start), cell(goal))
        if path is None:
            return None
        points = [start] + [(ox + (c + 0.5) * resolution, oy + (r + 0.5) * resolution)
                            for r, c in path[1:-1]] + [goal]
        return simplify(points, blocked_at) if not blocked_at(*start) else points

    def execute(self, goal) -> None:
        target = goal.target_pose.pose
        gx, gy = target.position.x, target.position.y
        gyaw = yaw_of(target.orientation)
        robot = self.pose()
        if robot is None or self.grid is None:
            self.server.set_aborted(text="no map or no robot pose")
            return
        route = self.waypoints(robot[:2], (gx, gy), list(self.containers), self.low_obstacles)
        # move_base's recovery: clear a layer and plan again; the camera's low obstacles first
        # (their 5 cm cells, inflated, can close a bin's standoff), then memory's containers.
        if route is None and self.low_obstacles[0]:
            rospy.logwarn("move_base (twin): no path around the low obstacles; planning "
                          "without them")
            route = self.waypoints(robot[:2], (gx, gy), list(self.containers))
        if route is None and self.containers:
            rospy.logwarn("move_base (twin): no path around the containers; planning on the map")
            route = self.waypoints(robot[:2], (gx, gy), [])
        if route is None:
            self.server.set_aborted(text="no path to the goal")
            return
        self.publish_plan(route)
        deadline = rospy.Time.now() + rospy.Duration(self.timeout)
        rate = rospy.Rate(20.0)
        index = 1
        arrived = False  # within ~xy_goal_tolerance once, with the tolerance latched
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.cmd.publish(Twist())
                self.server.set_preempted()
                return
            if rospy.Time.now() > deadline:
                self.cmd.publish(Twist())
                self.server.set_aborted(text="timed out")
                return
            robot = self.pose()
            if robot is None:
                self.cmd.publish(Twist())
                rate.sleep()
                continue
            while index < len(route) - 1 and math.dist(robot[:2], route[index]) < 0.1:
                index += 1
            last = index == len(route) - 1
            yaw_error = abs(math.atan2(math.sin(gyaw - robot[2]), math.cos(gyaw - robot[2])))
            at_goal = last and math.dist(robot[:2], (gx, gy)) < self.xy_tolerance
            arrived = at_goal or (arrived and self.latch_xy)
            if arrived and yaw_error < self.yaw_tolerance:
                self.cmd.publish(Twist())
                self.server.set_succeeded(text="goal reached")
                return
            if self.differential:
                vx, vy, wz = follow_differential(robot, route[index], gyaw, last, arrived,
                                                 self.speed)
            else:
                vx, vy, wz = follow(robot, route[index], gyaw, last, self.speed)
            cmd = Twist()
            cmd.linear.x, cmd.linear.y, cmd.angular.z = vx, vy, wz
            self.cmd.publish(cmd)
            rate.sleep()

    def publish_plan(self, route: List[Point]) -> None:
        path = Path()
        path.header.frame_id = self.map_frame
        path.header.stamp = rospy.Time.now()
        for x, y in route:
            pose = PoseStamped()
            pose.header = path.header
            pose.pose.position.x, pose.pose.position.y = x, y
            pose.pose.orientation.w = 1.0
            path.poses.append(pose)
        self.plan_pub.publish(path)


def main() -> int:
    rospy.init_node("move_base")
    TwinMoveBase()
    rospy.spin()
    return 0
