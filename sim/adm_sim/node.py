"""sim_world: the simulated JetRover world on ROS. It publishes TF map -> odom -> base_link,
aerial and onboard observations (with noise, latency, false reports, relocations and
verified absences), the approach targets (every can in view, with its class, in the base
frame) and an occupancy map, and it carries out what the executor's sim backend commands."""
from __future__ import annotations

import argparse
import math
import sys
import threading
from typing import List, Optional

import rospy
import tf2_ros
import yaml
from adm.msg import AerialSweep, EntityRecord, MemorySnapshot, Observation, ObservationArray
import adm_messages
from geometry_msgs.msg import Pose2D, Quaternion, TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import Duration, Empty, String
from std_srvs.srv import Trigger, TriggerResponse

from adm_sim.absence import AbsenceRule, load_absence_rule, verified_absent
from adm_sim.world import Container, Station, World, WorldConfig, laps_ended, yaw_quaternion


def load_world(mission_path: str, static_path: str, seed: int, speed: float) -> World:
    with open(mission_path, encoding="utf-8") as f:
        mission = yaml.safe_load(f)
    with open(static_path, encoding="utf-8") as f:
        statics = yaml.safe_load(f)
    containers = [Container(c["name"], c["class"], float(c["position"][0]), float(c["position"][1]),
                            float(c.get("reveal_at", 0.0))) for c in mission["containers"]]
    stations = [Station(s["id"], float(s["position"][0]), float(s["position"][1]), list(s["accepts"]))
                for s in statics["stations"]]
    sensors = mission.get("sensors", {})
    config = WorldConfig(robot_speed=speed if speed > 0 else float(mission.get("robot_speed", 1.0)),
                         relocations=[(float(r["at"]), r["name"], float(r["to"][0]), float(r["to"][1]))
                                      for r in mission.get("relocations", []) if "at" in r],
                         pushes_on_approach=[(r["name"], float(r["to"][0]), float(r["to"][1]))
                                             for r in mission.get("relocations", [])
                                             if r.get("when") == "approached"])
    for r in mission.get("relocations", []):
        if ("at" in r) == (r.get("when") == "approached"):
            raise ValueError(f"{mission_path}: a relocation has either `at: SECONDS` or "
                             f"`when: approached`, not {r}")
    for key, value in sensors.items():
        if not hasattr(config, key):
            raise ValueError(f"unknown sensors key {key!r} in {mission_path}")
        setattr(config, key, tuple(value) if isinstance(value, list) else value)
    obstacles = [(float(o[0]), float(o[1]), float(o[2])) for o in mission.get("obstacles", [])]
    world = World(containers, stations, obstacles, config, seed)
    start = mission.get("robot_start", [0.0, 0.0, 0.0])
    world.x, world.y, world.yaw = (float(v) for v in start)
    return world


def lying_orientation(axis_yaw: Optional[float]) -> Quaternion:
    """A container's orientation as adm/Observation carries it, its axis as the pose's z:
    identity while it stands; lying with its axis at `axis_yaw`, a quarter turn about y (z onto
    x) and then axis_yaw about z."""
    if axis_yaw is None:
        return Quaternion(w=1.0)
    half = math.sqrt(0.5)
    c, s = math.cos(axis_yaw / 2), math.sin(axis_yaw / 2)
    return Quaternion(w=c * half, x=-s * half, y=c * half, z=s * half)


class SyntheticSensors:
    """Noisy detections straight from the truth of a World: aerial reports (detection rate,
    noise, latency and false reports of its WorldConfig), onboard detections and verified
    absences of the RealSense's view, and the approach targets. sim_world and bullet_world's
    `sensors:=synthetic` mode publish through this one class."""

    def __init__(self, world: World, absence: AbsenceRule, base_frame: str = "base_link") -> None:
        self.world = world
        self.absence = absence
        self.base_frame = base_frame
        self.aerial = rospy.Publisher("observations/aerial", ObservationArray, queue_size=10)
        self.onboard = rospy.Publisher("observations/onboard", ObservationArray, queue_size=10)
        self.target = rospy.Publisher("perception/targets", ObservationArray, queue_size=10)
        self.last_onboard = rospy.Time(0)

    @staticmethod
    def observation(cls: str, x: float, y: float, confidence: float, source: str,
                    frame: str, stamp: rospy.Time, absent: bool = False,
                    lying_yaw: Optional[float] = None) -> Observation:
        return adm_messages.observation(
            cls, x, y, confidence=confidence, source=source,
            sensor_id="tello_sim" if source == "aerial" else "d435i_sim", frame=frame, stamp=stamp,
            absent=absent, orientation=lying_orientation(lying_yaw))

    def publish(self, now: rospy.Time, records: List[EntityRecord]) -> None:
        w = self.world
        reports = w.aerial_reports()
        if reports:
            msg = ObservationArray()
            msg.header.stamp = now
            # Each report carries the time the drone saw it: memory discounts the delay.
            msg.observations = [self.observation(d.cls, d.x, d.y, d.confidence, "aerial", "map",
                                                 now - rospy.Duration(w.time - d.made))
                                for d in reports]
            self.aerial.publish(msg)
        if (now - self.last_onboard).to_sec() < 0.2:
            return
        self.last_onboard = now
        seen = w.onboard_detections()
        observations = []
        for c in seen:
            bx, by = w.to_base(c.x + w.rng.gauss(0, 0.01), c.y + w.rng.gauss(0, 0.01))
            observations.append(self.observation(c.cls, bx, by, 0.9, "onboard", self.base_frame, now))
        # Verified absence (memory's rule), per candidate of every record, as onboard_detector
        # judges: "seen whole" is in the camera's field of view and 0.2 m inside its range.
        sightings = [(c.cls, c.x, c.y) for c in seen]
        for r in records:
            if r.num_candidates == 0:
                continue
            spots = [(c.position.x, c.position.y) for c in r.candidates] or \
                [(r.pose.position.x, r.pose.position.y)]
            for px, py in spots:
                if not verified_absent(r.status, r.class_name, px, py, sightings, self.absence,
                                       lambda: w.in_camera(px, py) and
                                       math.hypot(px - w.x, py - w.y) <= w.config.camera_range - 0.2):
                    continue
                bx, by = w.to_base(px, py)
                observations.append(self.observation(r.class_name, bx, by, self.absence.confidence,
                                                     "onboard", self.base_frame, now, absent=True))
        if observations:
            msg = ObservationArray()
            msg.header.stamp = now
            msg.observations = observations
            self.onboard.publish(msg)
        if seen:  # every can in view, with its class: the approach picks the requested one
            targets = ObservationArray()
            targets.header.stamp = now
            for c in seen:
                bx, by = w.to_base(c.x, c.y)
                axis = None if c.lying_yaw is None else c.lying_yaw - w.yaw
                targets.observations.append(self.observation(c.cls, bx, by, 0.95, "onboard",
                                                             self.base_frame, now,
                                                             lying_yaw=axis))
            self.target.publish(targets)


def publish_sweep(publisher: rospy.Publisher, ended: rospy.Time, started: rospy.Time,
                  coverage: float = 1.0) -> None:
    """One pass of the drone over the arena that covered `coverage` of it."""
    msg = AerialSweep(started=started, coverage=coverage)
    msg.header.stamp = ended
    msg.header.frame_id = "map"
    publisher.publish(msg)


class SimWorldNode:
    def __init__(self, world: World, rate: float) -> None:
        self.world = world
        self.lock = threading.Lock()
        self.rate = rate
        self.records: List[EntityRecord] = []
        self.tf = tf2_ros.TransformBroadcaster()
        self.sensors = SyntheticSensors(world, load_absence_rule(rospy.get_param("~classes")))
        self.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
        self.sweep_pub = rospy.Publisher("aerial/sweeps", AerialSweep, queue_size=10)
        self.truth_pub = rospy.Publisher("sim_world/truth", String, queue_size=1, latch=True)
        self.last_truth: dict = {}
        self.last_truth_time = -1.0
        rospy.Subscriber("sim_world/goal", Pose2D, self.on_goal)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd_vel)
        rospy.Subscriber("sim_world/stop", Empty, self.on_stop)
        rospy.Subscriber("memory/records", MemorySnapshot, self.on_records)
        rospy.Service("sim_world/grasp", Trigger, self.on_grasp)
        rospy.Service("sim_world/release", Trigger, self.on_release)
        rospy.Service("sim_world/place", Trigger, self.on_place)
        # Fault injection for tests: no TF map -> odom -> base_link for the given duration.
        rospy.Subscriber("sim_world/tf_blackout", Duration, self.on_tf_blackout)
        self.tf_blackout_until = rospy.Time(0)
        self.publish_map()

    # --- commands -----------------------------------------------------------------------
    def on_goal(self, msg: Pose2D) -> None:
        with self.lock:
            self.world.goal = (msg.x, msg.y, msg.theta)

    def on_tf_blackout(self, msg: Duration) -> None:
        with self.lock:
            self.tf_blackout_until = rospy.Time.now() + msg.data
        rospy.logwarn("sim_world: no TF for %.1f s (fault injection)", msg.data.to_sec())

    def on_cmd_vel(self, msg: Twist) -> None:
        with self.lock:
            self.world.goal = None
            self.world.velocity = (msg.linear.x, msg.linear.y)

    def on_stop(self, _msg: Empty) -> None:
        with self.lock:
            self.world.goal = None
            self.world.velocity = (0.0, 0.0)

    def on_records(self, msg: MemorySnapshot) -> None:
        with self.lock:
            self.records = list(msg.records)

    def on_grasp(self, _req) -> TriggerResponse:
        with self.lock:
            ok, message = self.world.grasp()
        return TriggerResponse(success=ok, message=message)

    def on_release(self, _req) -> TriggerResponse:
        with self.lock:
            self.world.release()
        return TriggerResponse(success=True, message="released")

    def on_place(self, _req) -> TriggerResponse:
        with self.lock:
            ok, message = self.world.place()
        return TriggerResponse(success=ok, message=message)

    # --- outputs ------------------------------------------------------------------------
    def publish_map(self) -> None:
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.header.stamp = rospy.Time.now()
        grid.info.resolution = 0.05
        grid.info.width, grid.info.height = 140, 120
        grid.info.origin.position.x, grid.info.origin.position.y = -1.5, -3.0
        grid.info.origin.orientation.w = 1.0
        data = []
        for j in range(grid.info.height):
            for i in range(grid.info.width):
                x = grid.info.origin.position.x + (i + 0.5) * grid.info.resolution
                y = grid.info.origin.position.y + (j + 0.5) * grid.info.resolution
                occupied = any(math.hypot(x - ox, y - oy) <= r for ox, oy, r in self.world.obstacles)
                data.append(100 if occupied else 0)
        grid.data = data
        self.map_pub.publish(grid)

    def publish_tf(self, now: rospy.Time) -> None:
        w = self.world
        odom = TransformStamped()
        odom.header.stamp = now
        odom.header.frame_id = "map"
        odom.child_frame_id = "odom"
        odom.transform.rotation.w = 1.0
        base = TransformStamped()
        base.header.stamp = now
        base.header.frame_id = "odom"
        base.child_frame_id = "base_link"
        base.transform.translation.x, base.transform.translation.y = w.x, w.y
        base.transform.rotation.z, base.transform.rotation.w = yaw_quaternion(w.yaw)
        self.tf.sendTransform([odom, base])

    def tick(self, now: rospy.Time) -> None:
        with self.lock:
            before = self.world.time
            self.world.step(1.0 / self.rate)
            for started in laps_ended(before, self.world.time, self.world.config.aerial_period):
                # The world's clock runs beside ROS time; the sweep began this long ago.
                publish_sweep(self.sweep_pub, now, now - rospy.Duration(self.world.time - started),
                              self.world.sweep_coverage(started))
            if now >= self.tf_blackout_until:
                self.publish_tf(now)
            self.sensors.publish(now, self.records)
            truth = self.world.truth()
            changed = {k: v for k, v in truth.items() if k != "time"} != self.last_truth
            if changed or self.world.time - self.last_truth_time >= 1.0:
                self.last_truth = {k: v for k, v in truth.items() if k != "time"}
                self.last_truth_time = self.world.time
                self.truth_pub.publish(String(data=yaml.safe_dump(
                    truth, default_flow_style=True, width=1000).strip()))

    def spin(self) -> None:
        rate = rospy.Rate(self.rate)
        while not rospy.is_shutdown():
            self.tick(rospy.Time.now())
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


def main(argv: List[str] = sys.argv) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("sim_world")
    world = load_world(rospy.get_param("~mission"), rospy.get_param("~static_memory"),
                       int(rospy.get_param("~seed", 1)), float(rospy.get_param("~robot_speed", 0.0)))
    rospy.loginfo("sim_world: %d containers, %d stations", len(world.containers), len(world.stations))
    SimWorldNode(world, float(rospy.get_param("~rate", 50.0))).spin()
    return 0
