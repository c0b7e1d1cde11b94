"""bullet_world: the twin on ROS. It steps the PyBullet world (adm_sim.twin) at 120 Hz and
publishes /clock, so that the graph runs on simulated time (twin.launch sets use_sim_time
before any node starts), and it stands in for the robot's drivers with their interfaces.
With `~robot jetrover` those are the stock JetRover's drivers' (adm_sim.twin_jetrover: the
servo controller, the chassis, odom_raw and the EKF, scan_raw and scan, hector's map -> odom),
and `~camera dabai` renders the wrist Dabai on /depth_cam/...; with `~robot twin` (the
default) they are these:

- the base: `cmd_vel` in, odometry as TF odom -> base_footprint, and map -> odom (hector's
  transform: the twin localizes perfectly);
- `joint_states` of the arm and the gripper servo; `arm_controller/command`
  (trajectory_msgs/JointTrajectory, its last point) and `gripper_controller/command`
  (std_msgs/Float64, each finger's inward travel in metres);
- `/scan` (sensor_msgs/LaserScan) ray-cast in the LiDAR's plane; `map`, the arena's
  occupancy grid (what hector would have built);
- with `~sensors rendered`: the D435i (`~camera d435i`) as realsense2_camera publishes it with
  align_depth:=true (`camera/color/image_raw` rgb8, `camera/aligned_depth_to_color/image_raw`
  16UC1 in millimetres, `camera/color/camera_info`), and the Tello as tello_driver publishes
  it (`tello/image_raw`, rgb8, zero stamp, empty frame_id, no camera_info); the drone's pose
  as a motion-capture system gives it (vrpn_client_ros with broadcast_tf: TF map -> tello and
  `vrpn_client_node/tello/pose`), and the camera mount as the static transform
  tello -> tello_camera;
- with `~sensors synthetic`: noisy detections straight from the physics' truth, through
  sim_world's SyntheticSensors.

Each camera is rendered only at the rate its node consumes it, the grasp camera in a second
process (adm_sim.render_worker; `~render_process false`: in the loop). Faults for tests arrive on
`twin/fault` (std_msgs/String): `slip`, `block_arm JOINT`, `unblock_arm`, `knock_over CAN [YAW]`,
`tello_silent SECONDS`, `light LEVEL`."""
from __future__ import annotations

import argparse
import math
import sys
import threading
import time
import warnings
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np
import rospy
import tf2_ros
import yaml
from adm.msg import AerialSweep, EntityRecord, MemorySnapshot
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PoseStamped, TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, JointState, LaserScan
from tf2_msgs.msg import TFMessage
from std_msgs.msg import Float64, String
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import Marker, MarkerArray

from adm_sim.absence import load_absence_rule
from adm_sim.node import SyntheticSensors, publish_sweep
from adm_sim.render_worker import RenderWorker
from adm_sim.twin import (ARM_JOINTS, BIN_HALF, STEP_HZ, Camera,
                          CanSpec, Twin, TwinConfig, steps_per_tick)
from adm_sim.twin_flight import MOUNT_OFFSET, DroneFlight, camera_pose, mount_rotation
from adm_sim.twin_jetrover import StockDrivers, full_circle_scan
from adm_sim.worlds import generate_world
from adm_sim.world import Container, Station, World, WorldConfig, laps_ended, yaw_quaternion

D435_VFOV_DEG = 42.0   # colour sensor, 16:9 modes
# The Dabai DCW's colour stream at 640 x 360: its vertical field of view is not in the facts;
# 50 degrees gives fx = fy = 386 and 79 degrees across, Orbbec's figure for the DCW.
DABAI_VFOV_DEG = 50.0
TELLO_VFOV_DEG = 55.0  # 960 x 720 stream (82.6 degrees diagonal)


@dataclass
class OnboardCamera:
    """The grasp camera as its driver publishes it: the optical frame (a link of the URDF),
    the stream's size and the topics."""
    frame: str
    camera: Camera
    color_topic: str
    depth_topic: str
    info_topics: Tuple[str, ...]


def onboard_camera(kind: str, d435_width: int, d435_height: int) -> OnboardCamera:
    if kind == "d435i":  # realsense2_camera with align_depth:=true
        return OnboardCamera("camera_color_optical_frame",
                             Camera(d435_width, d435_height, D435_VFOV_DEG, near=0.1, far=6.0),
                             "camera/color/image_raw", "camera/aligned_depth_to_color/image_raw",
                             ("camera/color/camera_info",))
    if kind == "dabai":  # orbbec_camera as the JetRover's depth_cam.launch starts it
        return OnboardCamera("depth_cam_color_optical_frame",
                             Camera(640, 360, DABAI_VFOV_DEG, near=0.1, far=6.0),
                             "/depth_cam/rgb/image_raw", "/depth_cam/depth/image_raw",
                             ("/depth_cam/rgb/camera_info", "/depth_cam/depth/camera_info"))
    raise ValueError(f"~camera must be d435i or dabai, not {kind!r}")


class Rate:
    """Something done every `period` seconds of simulated time."""

    def __init__(self, hz: float) -> None:
        self.period = 1.0 / hz if hz > 0 else math.inf
        self.next = 0.0

    def due(self, t: float) -> bool:
        if t + 1e-9 < self.next:
            return False
        self.next = max(self.next + self.period, t)
        return True


def quaternion_from_matrix(R: np.ndarray) -> Tuple[float, float, float, float]:
    w = math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2.0, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2.0, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2.0, R[1, 0] - R[0, 1])
    return x, y, z, w


def load_twin_config(mission: dict, statics: dict, base: str = "omnidirectional") -> TwinConfig:
    x0, y0, x1, y1 = (float(v) for v in mission["arena"])
    bins = [(s["id"], float(s["position"][0]), float(s["position"][1]), s["accepts"][0])
            for s in statics["stations"]]
    cans = [CanSpec(c["name"], c["class"], float(c["position"][0]), float(c["position"][1]),
                    bool(c.get("lying", False)), float(c.get("yaw", 0.0))) for c in mission["cans"]]
    return TwinConfig(arena=(x0, y0, x1, y1),
                      obstacles=[tuple(float(v) for v in o) for o in mission.get("obstacles", [])],
                      bins=bins, cans=cans,
                      robot_start=tuple(float(v) for v in mission.get("robot_start", [0, 0, 0])),
                      light=float(mission.get("light", 1.0)), base=base)


class BulletWorldNode:
    def __init__(self, mission: dict, statics: dict, urdf: str) -> None:
        self.mission = mission
        self.lock = threading.Lock()
        # twin: our interfaces (cmd_vel, arm_controller, gripper_controller, joint_states);
        # jetrover: the stock robot's drivers' (adm_sim.twin_jetrover).
        self.robot = rospy.get_param("~robot", "twin")
        if self.robot not in ("twin", "jetrover"):
            raise ValueError(f"~robot must be twin or jetrover, not {self.robot!r}")
        base = rospy.get_param("~base", "omnidirectional")
        if self.robot == "jetrover" and base != "omnidirectional":
            raise ValueError("~base differential is the twin's option: the stock JetRover's "
                             "base is mecanum (omnidirectional)")
        config = load_twin_config(mission, statics, base)
        lidar_link = "lidar_frame" if self.robot == "jetrover" else "laser"
        self.twin = Twin(config, urdf, lidar_link=lidar_link)
        self.sensors_mode = rospy.get_param("~sensors", "synthetic")
        if self.sensors_mode not in ("synthetic", "rendered"):
            raise ValueError(f"~sensors must be synthetic or rendered, not {self.sensors_mode!r}")
        # The grasp camera renders on the second core (adm_sim.render_worker); false: in the loop.
        self.renderer: Optional[RenderWorker] = None
        if self.sensors_mode == "rendered" and rospy.get_param("~render_process", True):
            self.renderer = RenderWorker(config, urdf, lidar_link)
        self.max_rtf = float(rospy.get_param("~max_real_time_factor", 10.0))
        self.base_frame = rospy.get_param("~base_frame", "base_footprint")
        self.relocations = sorted((float(r["at"]), r["name"], float(r["to"][0]), float(r["to"][1]))
                                  for r in mission.get("relocations", []))
        drone = mission["drone"]
        self.flight = DroneFlight(drone["waypoints"], float(drone["speed"]))
        self.camera_pitch = float(drone["camera_pitch"])
        self.onboard = onboard_camera(rospy.get_param("~camera", "d435i"),
                                      int(rospy.get_param("~d435_width", 424)),
                                      int(rospy.get_param("~d435_height", 240)))
        self.tello = Camera(960, 720, TELLO_VFOV_DEG, near=0.1, far=8.0)
        # The graph sees the world on clock ticks: every tick advances the physics by
        # STEP_HZ / clock_rate steps, then publishes /clock and what is due, so that nothing is
        # stamped ahead of the clock. A clock coarser than the physics is what Gazebo does
        # (100 Hz /clock, pub_clock_frequency, over 1 kHz physics): /clock goes to every node,
        # and its fan-out cost as much as the physics at 120 Hz.
        clock_rate = float(rospy.get_param("~clock_rate", 60.0))
        self.steps_per_tick = steps_per_tick(clock_rate)
        self.rates = {"tf": Rate(50.0), "joints": Rate(30.0), "odom_raw": Rate(50.0),
                      "scan": Rate(float(rospy.get_param("~scan_rate", 10.0))),
                      "onboard": Rate(float(rospy.get_param("~camera_rate", 6.0))),
                      "tello": Rate(float(rospy.get_param("~tello_rate", 5.0))),
                      "sensors": Rate(50.0), "diagnostics": Rate(1.0), "markers": Rate(5.0)}
        self.tello_silent_until = 0.0
        self.records: List[EntityRecord] = []
        self.counters: Dict[str, int] = {"steps": 0, "onboard_frames": 0, "tello_frames": 0,
                                         "rejected/fault": 0, "rejected/arm_command": 0}
        self.render_seconds = 0.0
        self.reported_deliveries: Dict[str, str] = {}
        self.synthetic: Optional[SyntheticSensors] = None
        self.world: Optional[World] = None
        if self.sensors_mode == "synthetic":
            self.world = self._synthetic_world(statics)
            self.synthetic = SyntheticSensors(self.world, load_absence_rule(rospy.get_param("~classes")),
                                              self.base_frame)
        # The streams published many times a simulated second go out synchronously
        # (queue_size None): a queued rospy publisher hands each message to a thread per
        # subscriber and sleeps(0) for it, and that switching cost more than the physics
        # (py-spy, synthetic mission: /tf at 50 Hz 15 % of the loop, /clock 22 %). /tf is
        # tf2_ros.TransformBroadcaster's own topic and message, published the same way. rospy
        # warns about a publisher without a queue; these have none on purpose.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SyntaxWarning)
            self.clock = rospy.Publisher("/clock", Clock, queue_size=None)
            self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=None)
            if self.robot == "twin":  # the stock robot's come from its drivers' stand-in
                self.joint_pub = rospy.Publisher("joint_states", JointState, queue_size=None)
                self.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=None)
        self.tf_static = tf2_ros.StaticTransformBroadcaster()
        self.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
        self.color_pub = rospy.Publisher(self.onboard.color_topic, Image, queue_size=2)
        self.depth_pub = rospy.Publisher(self.onboard.depth_topic, Image, queue_size=2)
        self.info_pubs = [rospy.Publisher(topic, CameraInfo, queue_size=2)
                          for topic in self.onboard.info_topics]
        self.tello_pub = rospy.Publisher("tello/image_raw", Image, queue_size=2)
        self.mocap_pub = rospy.Publisher("vrpn_client_node/tello/pose", PoseStamped, queue_size=10)
        self.diagnostics = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=1)
        self.truth_pub = rospy.Publisher("twin/truth", String, queue_size=1, latch=True)
        # With rendered sensors tello_bridge cuts the sweeps from the drone's frames, as on the
        # robot. The synthetic sensors have no frames: each loop of the scripted flight that
        # ends stands for a sweep of the whole arena.
        self.sweep_pub = rospy.Publisher("aerial/sweeps", AerialSweep, queue_size=10)
        self.marker_pub = rospy.Publisher("twin/markers", MarkerArray, queue_size=1)
        self.stock: Optional[StockDrivers] = None
        if self.robot == "jetrover":
            self.stock = StockDrivers(self.twin, urdf, self.lock, self.base_frame, self.counters)
        else:
            rospy.Subscriber("cmd_vel", Twist, self.on_cmd_vel, queue_size=1)
            rospy.Subscriber("arm_controller/command", JointTrajectory, self.on_arm, queue_size=1)
            rospy.Subscriber("gripper_controller/command", Float64, self.on_gripper, queue_size=1)
        rospy.Subscriber("twin/fault", String, self.on_fault, queue_size=10)
        rospy.Subscriber("memory/records", MemorySnapshot, self.on_records, queue_size=1)
        self.publish_map()
        self.publish_static()
        self.publish_truth()

    # --- set-up ------------------------------------------------------------------------
    def _synthetic_world(self, statics: dict) -> World:
        synthetic = self.mission.get("synthetic", {})
        reveal = synthetic.get("reveal_at", {})
        late = sorted(n for n, t in reveal.items() if float(t) >= self.flight.period)
        if late:
            raise ValueError(f"synthetic reveal_at of {', '.join(late)} falls after the drone's "
                             f"first loop ({self.flight.period:.1f} s)")
        containers = [Container(c.name, c.cls, c.x, c.y, float(reveal.get(c.name, 0.0)))
                      for c in self.twin.config.cans if c.cls in statics["classes"]]
        stations = [Station(s["id"], float(s["position"][0]), float(s["position"][1]),
                            list(s["accepts"])) for s in statics["stations"]]
        config = WorldConfig()
        for key, value in synthetic.get("sensors", {}).items():
            if not hasattr(config, key):
                raise ValueError(f"unknown synthetic sensors key {key!r}")
            setattr(config, key, tuple(value) if isinstance(value, list) else value)
        return World(containers, stations, [], config, int(rospy.get_param("~seed", 1)))

    def publish_map(self) -> None:
        """The arena as hector would map it: walls, pillars and bins, 5 cm cells."""
        x0, y0, x1, y1 = self.twin.config.arena
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.header.stamp = rospy.Time.now()
        grid.info.resolution = 0.05
        grid.info.origin.position.x, grid.info.origin.position.y = x0 - 0.25, y0 - 0.25
        grid.info.origin.orientation.w = 1.0
        grid.info.width = int(round((x1 - x0 + 0.5) / 0.05))
        grid.info.height = int(round((y1 - y0 + 0.5) / 0.05))
        xs = x0 - 0.25 + (np.arange(grid.info.width) + 0.5) * 0.05
        ys = y0 - 0.25 + (np.arange(grid.info.height) + 0.5) * 0.05
        X, Y = np.meshgrid(xs, ys)
        occupied = (X < x0) | (X > x1) | (Y < y0) | (Y > y1)
        for ox, oy, half in self.twin.config.obstacles:
            occupied |= (abs(X - ox) <= half) & (abs(Y - oy) <= half)
        for _name, bx, by, _cls in self.twin.config.bins:
            occupied |= (abs(X - bx) <= BIN_HALF + 0.005) & (abs(Y - by) <= BIN_HALF + 0.005)
        grid.data = np.where(occupied, 100, 0).astype(np.int8).ravel().tolist()
        self.map_pub.publish(grid)

    def publish_static(self) -> None:
        # The Tello's camera mount (the lab's calibration, published as a static transform).
        mount = TransformStamped()
        mount.header.frame_id = "tello"
        mount.child_frame_id = "tello_camera"
        mount.transform.translation.x = MOUNT_OFFSET
        R = mount_rotation(self.camera_pitch)
        (mount.transform.rotation.x, mount.transform.rotation.y, mount.transform.rotation.z,
         mount.transform.rotation.w) = quaternion_from_matrix(R)
        static = [mount]
        if self.stock is None:  # the stock robot's map -> odom is hector's, on each scan
            odom = TransformStamped()
            odom.header.frame_id = "map"
            odom.child_frame_id = "odom"
            odom.transform.rotation.w = 1.0
            static.append(odom)
        self.tf_static.sendTransform(static)

    # --- inputs ------------------------------------------------------------------------
    def on_cmd_vel(self, msg: Twist) -> None:
        with self.lock:
            self.twin.drive(msg.linear.x, msg.linear.y, msg.angular.z)

    def on_arm(self, msg: JointTrajectory) -> None:
        if not msg.points or len(msg.points[-1].positions) != len(msg.joint_names) or \
                sorted(msg.joint_names) != sorted(ARM_JOINTS):
            with self.lock:
                self.counters["rejected/arm_command"] += 1
            rospy.logwarn_throttle(5.0, "bullet_world: arm command ignored: it must name %s with "
                                        "one position each" % ", ".join(ARM_JOINTS))
            return
        goal = dict(zip(msg.joint_names, msg.points[-1].positions))
        with self.lock:
            self.twin.set_arm([goal[n] for n in ARM_JOINTS], msg.points[-1].time_from_start.to_sec())

    def on_gripper(self, msg: Float64) -> None:
        with self.lock:
            self.twin.set_gripper(msg.data)

    def on_records(self, msg: MemorySnapshot) -> None:
        with self.lock:
            self.records = list(msg.records)

    def on_fault(self, msg: String) -> None:
        words = msg.data.split()
        with self.lock:
            try:
                self.apply_fault(words)
            except (IndexError, ValueError, KeyError) as error:
                self.counters["rejected/fault"] += 1
                rospy.logwarn("bullet_world: fault %r not understood (%s); one of: slip, "
                              "block_arm JOINT, unblock_arm, knock_over CAN [YAW], tello_silent "
                              "SECONDS, light LEVEL", msg.data, error)
                return
        rospy.logwarn("bullet_world: fault injected: %s", msg.data)

    def apply_fault(self, words: List[str]) -> None:
        kind = words[0]
        if kind == "slip":
            self.twin.slip()
        elif kind == "block_arm":
            if words[1] not in ARM_JOINTS:
                raise KeyError(words[1])
            self.twin.block_joint(words[1])
        elif kind == "unblock_arm":
            self.twin.unblock_arm()
        elif kind == "knock_over":
            if words[1] not in self.twin.cans:
                raise KeyError(words[1])
            self.twin.knock_over(words[1], float(words[2]) if len(words) > 2 else 0.0)
        elif kind == "tello_silent":
            self.tello_silent_until = self.twin.time + float(words[1])
        elif kind == "light":
            self.twin.config.light = float(words[1])
        else:
            raise KeyError(kind)

    # --- outputs -----------------------------------------------------------------------
    def stamp(self) -> rospy.Time:
        return rospy.Time.from_sec(self.twin.time)

    def publish_tf(self, stamp: rospy.Time) -> None:
        if self.stock is not None:
            transforms = self.stock.ekf_transforms(stamp)
        else:
            x, y, yaw = self.twin.robot_pose()
            base = TransformStamped()
            base.header.stamp = stamp
            base.header.frame_id = "odom"
            base.child_frame_id = self.base_frame
            base.transform.translation.x, base.transform.translation.y = x, y
            base.transform.rotation.z, base.transform.rotation.w = yaw_quaternion(yaw)
            transforms = [base]
        if self.sensors_mode == "rendered" and self.twin.time >= self.tello_silent_until:
            position, drone_yaw = self.twin.drone_pose
            drone = TransformStamped()
            drone.header.stamp = stamp
            drone.header.frame_id = "map"
            drone.child_frame_id = "tello"
            (drone.transform.translation.x, drone.transform.translation.y,
             drone.transform.translation.z) = position
            drone.transform.rotation.z, drone.transform.rotation.w = yaw_quaternion(drone_yaw)
            transforms.append(drone)
            pose = PoseStamped()
            pose.header = drone.header
            pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = position
            pose.pose.orientation = drone.transform.rotation
            self.mocap_pub.publish(pose)
        self.tf_pub.publish(TFMessage(transforms=transforms))

    def publish_joints(self, stamp: rospy.Time) -> None:
        positions = self.twin.joint_positions()
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = ARM_JOINTS + self.twin.finger_joints
        msg.position = [positions[n] for n in msg.name]
        self.joint_pub.publish(msg)

    def publish_scan(self, stamp: rospy.Time) -> None:
        self.scan_pub.publish(full_circle_scan(self.twin, stamp, "laser", 0.05, 8.0))

    def image(self, rgb: np.ndarray, stamp: rospy.Time, frame: str) -> Image:
        msg = Image()
        msg.header.stamp = stamp
        msg.header.frame_id = frame
        msg.height, msg.width = rgb.shape[:2]
        msg.encoding = "rgb8"
        msg.step = msg.width * 3
        msg.data = rgb.tobytes()
        return msg

    def camera_info(self, camera: Camera, stamp: rospy.Time, frame: str) -> CameraInfo:
        info = CameraInfo()
        info.header.stamp = stamp
        info.header.frame_id = frame
        info.width, info.height = camera.width, camera.height
        cx, cy = camera.principal_point
        f = camera.fy
        info.distortion_model = "plumb_bob"
        info.D = [0.0] * 5
        info.K = [f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0]
        info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        info.P = [f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
        return info

    def render_onboard(self, stamp: rospy.Time) -> None:
        """The grasp camera's frame, rendered from its optical frame's pose now (on the
        wrist, the pose the arm gives it at this stamp), and stamped now: in the render
        process it is published once rendered (publish_rendered)."""
        position, forward, up = self.twin.optical_pose(self.onboard.frame)
        if self.renderer is not None:
            self.renderer.submit(stamp, self.twin, self.onboard.camera, position, forward, up,
                                 depth=True)
            return
        started = time.perf_counter()
        rgb, depth = self.twin.render(self.onboard.camera, position, forward, up, depth=True)
        self.render_seconds += time.perf_counter() - started
        self.publish_onboard(stamp, rgb, depth)

    def publish_rendered(self) -> None:
        if self.renderer is None:
            return
        for stamp, rgb, depth, seconds in self.renderer.finished():
            self.render_seconds += seconds
            self.publish_onboard(stamp, rgb, depth)

    def publish_onboard(self, stamp: rospy.Time, rgb: np.ndarray, depth: np.ndarray) -> None:
        frame = self.onboard.frame
        depth_msg = Image()
        depth_msg.header.stamp = stamp
        depth_msg.header.frame_id = frame
        depth_msg.height, depth_msg.width = depth.shape
        depth_msg.encoding = "16UC1"
        depth_msg.step = depth_msg.width * 2
        depth_msg.data = np.clip(depth * 1000.0, 0, 65535).astype(np.uint16).tobytes()
        info = self.camera_info(self.onboard.camera, stamp, frame)
        for pub in self.info_pubs:  # the Dabai's depth is registered: one model for both
            pub.publish(info)
        self.color_pub.publish(self.image(rgb, stamp, frame))
        self.depth_pub.publish(depth_msg)
        self.counters["onboard_frames"] += 1

    def publish_tello(self) -> None:
        R, eye = camera_pose(*self.twin.drone_pose, self.camera_pitch)
        started = time.perf_counter()
        rgb, _ = self.twin.render(self.tello, eye, R[:, 2], -R[:, 1], depth=False)
        self.render_seconds += time.perf_counter() - started
        # As tello_driver publishes it: cv_bridge's cv2_to_imgmsg without a header.
        self.tello_pub.publish(self.image(rgb, rospy.Time(0), ""))
        self.counters["tello_frames"] += 1

    def publish_markers(self, stamp: rospy.Time) -> None:
        """The drone and the floor its camera sees (the frustum's corners on z = 0), for rviz."""
        position, yaw = self.flight.pose(self.twin.time)
        R, _ = camera_pose(position, yaw, self.camera_pitch)
        drone = Marker(type=Marker.CUBE, action=Marker.ADD, ns="tello", id=0)
        drone.header.frame_id, drone.header.stamp = "map", stamp
        drone.pose.position = Point(*position)
        drone.pose.orientation.z, drone.pose.orientation.w = yaw_quaternion(yaw)
        drone.scale.x = drone.scale.y = 0.18
        drone.scale.z = 0.04
        drone.color.r = drone.color.g = drone.color.b = drone.color.a = 0.9
        view = Marker(type=Marker.LINE_LIST, action=Marker.ADD, ns="tello", id=1)
        view.header = drone.header
        view.pose.orientation.w = 1.0
        view.scale.x = 0.02
        view.color.r, view.color.g, view.color.b, view.color.a = 1.0, 0.8, 0.1, 0.9
        half_v = math.radians(TELLO_VFOV_DEG) / 2
        half_h = math.atan(math.tan(half_v) * self.tello.width / self.tello.height)
        corners = []
        for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            ray = R @ np.array([sx * math.tan(half_h), sy * math.tan(half_v), 1.0])
            reach = -position[2] / ray[2] if ray[2] < -1e-3 else 6.0
            corners.append(position + ray * min(reach, 6.0 / np.linalg.norm(ray)))
        for i, corner in enumerate(corners):
            view.points += [Point(*position), Point(*corner), Point(*corner),
                            Point(*corners[(i + 1) % 4])]
        self.marker_pub.publish(MarkerArray(markers=[drone, view]))

    def sync_synthetic_world(self) -> None:
        """Hand the physics' truth to sim_world's sensor model."""
        w = self.world
        w.time = self.twin.time
        w.x, w.y, w.yaw = self.twin.robot_pose()
        for c in w.containers:
            if c.name == self.twin.held:
                c.state = "held"
            elif c.name in self.twin.delivered:
                c.state = "delivered"
            else:
                c.state = "floor"
            position, _ = self.twin.can_pose(c.name)
            c.x, c.y = float(position[0]), float(position[1])
            c.lying_yaw = self.twin.lying_axis_yaw(c.name)

    def publish_truth(self) -> None:
        truth = {"time": round(self.twin.time, 2), "held": self.twin.held,
                 "path": round(self.twin.path_length, 2),
                 "delivered": dict(self.twin.delivered),
                 "correct": self.twin.correct_deliveries(),
                 "to_deliver": len(self.twin.deliverable()),
                 "cans": {n: [round(float(v), 3) for v in self.twin.can_pose(n)[0]]
                          + ([1] if self.twin.can_lying(n) else [0]) for n in self.twin.cans}}
        self.truth_pub.publish(String(data=yaml.safe_dump(truth, default_flow_style=True,
                                                          width=1000).strip()))

    def publish_diagnostics(self, stamp: rospy.Time, wall_elapsed: float) -> None:
        status = DiagnosticStatus(name="bullet_world: twin", hardware_id="pybullet",
                                  level=DiagnosticStatus.OK,
                                  message=f"{self.sensors_mode} sensors, "
                                          f"{self.twin.correct_deliveries()} delivered")
        rtf = self.twin.time / wall_elapsed if wall_elapsed > 0 else 0.0
        status.values = [KeyValue("real_time_factor", f"{rtf:.2f}"),
                         KeyValue("render_seconds", f"{self.render_seconds:.1f}")] + \
            [KeyValue(k, str(v)) for k, v in sorted(self.counters.items())]
        array = DiagnosticArray()
        array.header.stamp = stamp
        array.status = [status]
        self.diagnostics.publish(array)

    # --- the loop ----------------------------------------------------------------------
    def tick(self, wall_elapsed: float) -> None:
        with self.lock:
            twin = self.twin
            while self.relocations and self.relocations[0][0] <= twin.time:
                _, name, x, y = self.relocations.pop(0)
                if twin.push_can(name, x, y):
                    rospy.loginfo("bullet_world: %s pushed to (%.2f, %.2f)", name, x, y)
                else:
                    rospy.loginfo("bullet_world: %s not pushed: it is held or in a bin", name)
            before = twin.time
            for _ in range(self.steps_per_tick):
                if self.synthetic is None:  # the drone's body is only seen in the renders
                    twin.set_drone(*self.flight.pose(twin.time))
                twin.step()
            self.counters["steps"] += self.steps_per_tick
            stamp = self.stamp()
            t = twin.time
            self.clock.publish(Clock(clock=stamp))
            if self.synthetic is not None:
                for started in laps_ended(before, t, self.flight.period):
                    publish_sweep(self.sweep_pub, stamp, rospy.Time.from_sec(max(started, 1e-3)))
            if self.rates["tf"].due(t):
                self.publish_tf(stamp)
            if self.rates["markers"].due(t):
                self.publish_markers(stamp)
            if self.stock is not None:
                if self.rates["joints"].due(t):
                    self.stock.publish_servos(stamp)
                if self.rates["odom_raw"].due(t):
                    self.stock.publish_odom_raw(stamp)
                if self.rates["scan"].due(t):  # hector corrects odom on each scan
                    self.stock.publish_scans(stamp)
                    self.tf_pub.publish(TFMessage(transforms=[self.stock.hector_transform(stamp)]))
            else:
                if self.rates["joints"].due(t):
                    self.publish_joints(stamp)
                # Ray casting costs 6 % of the loop, and in the twin only rviz reads the scan.
                if self.rates["scan"].due(t) and self.scan_pub.get_num_connections() > 0:
                    self.publish_scan(stamp)
            if self.synthetic is not None:
                if self.rates["sensors"].due(t):
                    self.sync_synthetic_world()
                    self.synthetic.publish(stamp, self.records)
            else:
                self.publish_rendered()
                if self.rates["onboard"].due(t):
                    self.render_onboard(stamp)
                if self.rates["tello"].due(t) and t >= self.tello_silent_until:
                    self.publish_tello()
            if twin.delivered != self.reported_deliveries:
                for name, bin_name in twin.delivered.items():
                    if name not in self.reported_deliveries:
                        rospy.loginfo("bullet_world: %s (%s) came to rest in %s", name,
                                      twin.can_class[name], bin_name)
                self.reported_deliveries = dict(twin.delivered)
                self.publish_truth()
            while twin.missed:
                name, let_go, robot, rest = twin.missed.pop(0)
                rospy.logwarn("bullet_world: %s (%s), let go of at (%.3f, %.3f, %.3f) with the robot "
                              "at (%.3f, %.3f, yaw %.3f), came to rest outside every bin at (%.3f, "
                              "%.3f, %.3f)", name, twin.can_class[name], *let_go, *robot, *rest)
            if self.rates["diagnostics"].due(t):
                self.publish_truth()
                self.publish_diagnostics(stamp, wall_elapsed)

    def spin(self) -> None:
        started = time.perf_counter()
        while not rospy.is_shutdown():
            self.tick(time.perf_counter() - started)
            if self.max_rtf > 0:  # never run ahead of max_rtf x real time
                ahead = self.twin.time / self.max_rtf - (time.perf_counter() - started)
                if ahead > 0:
                    time.sleep(ahead)
        if self.renderer is not None:
            self.renderer.close()
        self.twin.close()


def main(argv: List[str] = sys.argv) -> int:
    argparse.ArgumentParser(description=__doc__).parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("bullet_world")
    with open(rospy.get_param("~mission"), encoding="utf-8") as f:
        mission = yaml.safe_load(f)
    with open(rospy.get_param("~static_memory"), encoding="utf-8") as f:
        statics = yaml.safe_load(f)
    world_seed = int(rospy.get_param("~world_seed", -1))
    if world_seed >= 0:
        # A generated world on the mission file's arena, bins and drone.
        mission = generate_world(world_seed, mission, statics, BIN_HALF)
        rospy.loginfo("bullet_world: world %d: %s", world_seed, yaml.safe_dump(
            {k: mission[k] for k in ("cans", "relocations", "obstacles")},
            default_flow_style=True, width=1000).strip())
    try:
        node = BulletWorldNode(mission, statics, rospy.get_param("~urdf"))
    except ValueError as error:
        rospy.logfatal("bullet_world: %s", error)
        return 2
    rospy.loginfo("bullet_world: PyBullet DIRECT at %.0f Hz, %d cans, %s sensors, at most %.0fx "
                  "real time", STEP_HZ, len(node.twin.cans), node.sensors_mode, node.max_rtf)
    node.spin()
    return 0
