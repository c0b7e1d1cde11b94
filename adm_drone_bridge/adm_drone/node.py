"""tello_bridge: Tello camera frames -> colour detections -> ground-plane projection with the
drone camera pose from TF -> observations with source `aerial`. A watchdog reports stale
frames (none received for ~frame_timeout) or a stale pose (the camera's newest transform in TF
older than ~pose_timeout) on /diagnostics, and then nothing is published; memory decay
handles the rest. Frames are processed at up to ~max_rate a second (FrameSchedule).

The common driver (anqixu/tello_driver) publishes `image_raw` as rgb8 through cv_bridge with a
zero stamp, an empty frame_id and no camera_info. For it: `~camera_info_url` names a
calibration file (camera_info_manager format), `~camera_frame` names the camera's TF frame,
and frames without a stamp are stamped on receipt (logged once, counted); since such a frame
was taken some time before, a detection is kept only when the drone's motion over
~frame_age_bound moves its ground point by at most ~motion_tolerance. Lens distortion of the
calibration is corrected before detection.

Each frame's footprint on the floor (within ~footprint_range of the camera) is put on a grid
of ~floor_cell over the box of the arena region of ~static_memory, published latched on
`aerial/floor_seen` (-1 never seen, 0 seen): the planner's exploration counts it as seen.

The same frames cut the drone's sweeps of that box (SweepTracker): a sweep ends when the floor
it covers grew by less than ~sweep/min_gain of the box over the last ~sweep/window seconds.
It covers its own footprints, and the drone's blind spots the robot's camera has seen
(`perception/floor_seen`). Each is published on
`aerial/sweeps` (adm/AerialSweep) with the share it covered; the planner's completion rule
counts those that cover enough."""
from __future__ import annotations

import argparse
import sys
import threading
from typing import Dict, List, Optional, Tuple

import cv2
import numpy as np
import rospy
import tf2_ros
import yaml
from adm.msg import AerialSweep, ObservationArray
import adm_messages
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, Image

from adm_drone.calibration import CalibrationError, load_calibration
from adm_drone.coverage import Box, FloorCoverage, SweepTracker, cells_seen_in
from adm_drone.detection import (detect_blobs, ground_shift, load_detection_config, pixel_ray,
                                 ray_passes_near, to_ground)
from adm_drone.schedule import FrameSchedule

ENCODINGS = {"bgr8": False, "rgb8": True}


def arena_box(static_memory_path: str) -> Optional[Box]:
    """The bounding box of the region named "arena" in a static memory file, or None."""
    with open(static_memory_path, encoding="utf-8") as f:
        document = yaml.safe_load(f) or {}
    for region in document.get("regions") or []:
        if region.get("name") == "arena":
            xs = [float(p[0]) for p in region["polygon"]]
            ys = [float(p[1]) for p in region["polygon"]]
            return min(xs), min(ys), max(xs), max(ys)
    return None


def quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


class TelloBridge:
    def __init__(self) -> None:
        self.detector_config = load_detection_config(rospy.get_param("~classes"))
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.max_rate = float(rospy.get_param("~max_rate", 5.0))
        self.frame_timeout = float(rospy.get_param("~frame_timeout", 1.0))
        self.pose_timeout = float(rospy.get_param("~pose_timeout", 0.5))
        self.tf_timeout = float(rospy.get_param("~tf_timeout", 0.1))
        self.sensor_id = rospy.get_param("~sensor_id", "tello0")
        self.camera_frame = rospy.get_param("~camera_frame", "tello_camera")
        # The drone sees the can the robot carries; projected to the floor it lands up to
        # half a metre past the gripper, a can that is not there. A blob whose line of sight
        # passes within ~gripper_radius of the gripper's frame is that can: the can's centre
        # is up to 0.07 m along the fingers from it, and the blob's centroid up to its half
        # height (0.06 m) from the centre. Empty frame: no check.
        # The check needs the gripper where it was at the frame's stamp, never its newest pose:
        # the gripper's TF comes through the arm's joint_states and robot_state_publisher, up
        # to 0.37 s behind the drone's in a busy twin run, and the arm swings a can 0.1 m or
        # more in that time. So the bridge waits up to ~gripper_timeout for that transform,
        # and refuses the frame when it has not come.
        self.gripper_frame = rospy.get_param("~gripper_frame", "")
        self.gripper_radius = float(rospy.get_param("~gripper_radius", 0.2))
        self.gripper_timeout = float(rospy.get_param("~gripper_timeout", 0.5))
        # A frame stamped on receipt was taken up to ~frame_age_bound before it: the video's
        # latency, which load stretches (in busy twin runs a frame's ground points fit the
        # drone's pose 0.1 to 0.5 s before receipt). While the drone flies and turns, where a
        # blob lands on the floor depends on that moment, by up to 0.25 m. So a detection
        # is kept only when its ground point moves at most ~motion_tolerance between the
        # camera's poses at the two ends of that window: all of it while the drone hovers,
        # about half of it in flight. 0: no check.
        self.frame_age_bound = float(rospy.get_param("~frame_age_bound", 0.3))
        self.motion_tolerance = float(rospy.get_param("~motion_tolerance", 0.1))
        # The floor the camera has seen, for exploration: where a can would still be found.
        # 3.5 m: a 0.066 m can is about 15 px across there at the Tello's 920 px focal length
        # (chosen, not measured on a real Tello).
        self.footprint_range = float(rospy.get_param("~footprint_range", 3.5))
        self.floor: Optional[FloorCoverage] = None
        self.sweeps: Optional[SweepTracker] = None
        static_memory = rospy.get_param("~static_memory", "")
        box = arena_box(static_memory) if static_memory else None
        if box is not None:
            cell = float(rospy.get_param("~floor_cell", 0.05))
            self.floor = FloorCoverage(box, cell)
            # 10 s: longer than the twin's 3 s hovers, shorter than a lap of a small arena;
            # 0.01: 1 % of the box (both chosen; on the twin's flight a sweep takes about 25 s
            # and covers 93 %).
            self.sweeps = SweepTracker(box, cell, float(rospy.get_param("~sweep/window", 10.0)),
                                       float(rospy.get_param("~sweep/min_gain", 0.01)))
        else:
            rospy.logwarn("tello_bridge: no arena region in ~static_memory: no aerial/floor_seen "
                          "and no aerial/sweeps")
        self.floor_pub = rospy.Publisher("aerial/floor_seen", OccupancyGrid, queue_size=1,
                                         latch=True)
        self.sweep_pub = rospy.Publisher("aerial/sweeps", AerialSweep, queue_size=10)
        self.last_sweep: Optional[AerialSweep] = None
        self.lock = threading.Lock()
        self.info: Optional[CameraInfo] = None
        self.calibrated = False  # intrinsics from ~camera_info_url, not from the topic
        url = rospy.get_param("~camera_info_url", "")
        if url:
            self.info = load_calibration(url)
            self.calibrated = True
            rospy.loginfo("tello_bridge: intrinsics from %s (%dx%d)", url, self.info.width,
                          self.info.height)
        self.restamp_logged = False
        self.last_frame = rospy.Time(0)
        self.camera_frame_seen: Optional[str] = None  # the TF frame of the newest frame
        self.schedule = FrameSchedule(self.max_rate)
        self.counters: Dict[str, int] = {"frames": 0, "published": 0, "restamped": 0,
                                         "rate_limited": 0, "dropped": 0, "superseded": 0}
        self.frame_ready = threading.Condition(self.lock)
        self.pending = None  # the newest frame not yet processed, with its stamp
        self.last_seq: Optional[int] = None
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.pub = rospy.Publisher("observations/aerial", ObservationArray, queue_size=10)
        self.diagnostics = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=1)
        rospy.Subscriber(rospy.get_param("~camera_info_topic", "tello/camera_info"), CameraInfo,
                         self.on_info, queue_size=1)
        rospy.Subscriber(rospy.get_param("~image_topic", "tello/image_raw"), Image, self.on_image,
                         queue_size=1, buff_size=2 ** 24)
        rospy.Timer(rospy.Duration(0.5), self.watchdog)
        if self.floor is not None:
            rospy.Timer(rospy.Duration(1.0), self.publish_floor)
            rospy.Subscriber("perception/floor_seen", OccupancyGrid, self.on_robot_floor,
                             queue_size=1)
        threading.Thread(target=self.process_frames, name="tello_detection", daemon=True).start()

    def reject(self, reason: str, warn: bool = True, what: str = "a frame") -> None:
        with self.lock:
            self.counters["rejected/" + reason] = self.counters.get("rejected/" + reason, 0) + 1
        if warn:
            rospy.logwarn_throttle(5.0, f"tello_bridge: skipped {what} ({reason})")

    def on_info(self, msg: CameraInfo) -> None:
        with self.lock:
            if not self.calibrated:
                self.info = msg

    def stale(self, now: rospy.Time) -> Optional[str]:
        """Why the link is stale at `now`, or None. The pose's age is that of the camera's
        newest transform in TF, so it does not depend on how many frames were processed."""
        with self.lock:
            last_frame, frame = self.last_frame, self.camera_frame_seen
        if frame is None or (now - last_frame).to_sec() > self.frame_timeout:
            return "stale frames"
        try:
            newest = self.tf_buffer.lookup_transform(self.map_frame, frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException):
            return "stale pose"
        # A chain of static transforms (a fixed camera) has no stamp and never goes stale.
        if not newest.header.stamp.is_zero() and \
                (now - newest.header.stamp).to_sec() > self.pose_timeout:
            return "stale pose"
        return None

    def on_image(self, msg: Image) -> None:
        now = rospy.Time.now()
        restamped = msg.header.stamp.is_zero()  # tello_driver: cv2_to_imgmsg leaves it empty
        stamp = now if restamped else msg.header.stamp
        if stamp.is_zero():
            # Simulated time before the first /clock: no moment to place the frame at.
            self.reject("no_clock")
            return
        with self.lock:
            self.counters["frames"] += 1
            self.counters["restamped"] += int(restamped)
            # queue_size 1 keeps only the newest frame; the publisher's header.seq (rospy and
            # roscpp set it) tells how many were dropped before this one.
            if self.last_seq is not None and msg.header.seq > self.last_seq + 1:
                self.counters["dropped"] += msg.header.seq - self.last_seq - 1
            self.last_seq = msg.header.seq
            self.last_frame = stamp
            info = self.info
        if restamped and not self.restamp_logged:
            self.restamp_logged = True
            rospy.loginfo("tello_bridge: image_raw carries no stamp (as tello_driver publishes "
                          "it): frames are stamped on receipt")
        frame = msg.header.frame_id or (info.header.frame_id if info else "") or self.camera_frame
        with self.lock:
            self.camera_frame_seen = frame
        # Rate limit: a Tello streams 30 fps; memory needs a few reports a second.
        if not self.schedule.take(stamp.to_sec()):
            with self.lock:
                self.counters["rate_limited"] += 1
            return
        # The detection runs on its own thread. Done here, it would hold back the next frame's
        # callback, and so its stamp on receipt, by as long as it takes (under load, long
        # enough for the drone to fly on and the can in the gripper to escape its filter).
        with self.frame_ready:
            if self.pending is not None:
                self.counters["superseded"] += 1  # a newer frame came before it was taken
            self.pending = (msg, stamp, now, info, frame)
            self.frame_ready.notify()

    def process_frames(self) -> None:
        while not rospy.is_shutdown():
            with self.frame_ready:
                if self.pending is None:
                    self.frame_ready.wait(0.5)
                    continue
                msg, stamp, now, info, frame = self.pending
                self.pending = None
            try:
                self.process(msg, stamp, now, info, frame)
            except Exception as error:  # pylint: disable=broad-except
                # A frame this code cannot handle must not end the thread, and every later
                # frame with it: it is refused, counted and said.
                self.reject("internal_error", warn=False)
                rospy.logerr_throttle(10.0, f"tello_bridge: a frame failed: {error!r}")

    def process(self, msg: Image, stamp: rospy.Time, now: rospy.Time,
                info: Optional[CameraInfo], frame: str) -> None:
        if info is None:
            self.reject("no_camera_info")
            return
        if msg.encoding not in ENCODINGS or msg.height * msg.step != len(msg.data) or msg.width == 0:
            self.reject("bad_image")
            return
        if (info.width, info.height) != (msg.width, msg.height):
            self.reject("size_mismatch")
            return
        pose = self.camera_pose(frame, stamp)
        if pose is None:
            return
        R, t = pose
        # The camera where the frame may have been taken earliest, for the motion check.
        earliest = None
        if msg.header.stamp.is_zero() and self.frame_age_bound > 0.0:
            if stamp.to_sec() <= self.frame_age_bound:  # the clock has not run that long yet
                self.reject("no_pose")
                return
            earliest = self.camera_pose(frame, stamp - rospy.Duration(self.frame_age_bound))
            if earliest is None:
                return
        if self.stale(now) is not None:
            return
        K = np.array(info.K, dtype=float).reshape(3, 3)
        if self.floor is not None and self.sweeps is not None:
            with self.lock:
                self.floor.add_view(K, msg.width, msg.height, R, t, self.footprint_range)
                sweep = self.sweeps.add_view(stamp.to_sec(), K, msg.width, msg.height, R, t,
                                             self.footprint_range)
            if sweep is not None:
                self.publish_sweep(sweep.started, sweep.ended, sweep.coverage)
        image = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, : msg.width * 3]
        image = image.reshape(msg.height, msg.width, 3)
        if ENCODINGS[msg.encoding]:
            image = image[:, :, ::-1]
        if any(info.D):  # detect on the ideal pinhole image that K describes
            image = cv2.undistort(np.ascontiguousarray(image), K, np.array(info.D, dtype=float))
        gripper = self.gripper_position(stamp) if self.gripper_frame else None
        if self.gripper_frame and gripper is None:
            self.reject("no_gripper_pose")  # a can the robot carries would pass as one on the floor
            return
        out = ObservationArray()
        out.header.stamp = stamp
        for blob in detect_blobs(np.ascontiguousarray(image), self.detector_config):
            if blob.at_border:  # cut by the frame's edge: its centroid is not the can's
                self.reject("at_border", warn=False)
                continue
            if gripper is not None and ray_passes_near(t, R @ pixel_ray(blob.u, blob.v, K),
                                                       gripper, self.gripper_radius):
                self.reject("in_gripper", warn=False)  # expected while the robot carries a can
                continue
            if earliest is not None and ground_shift(blob.u, blob.v, K, blob.cls.height, (R, t),
                                                     earliest) > self.motion_tolerance:
                self.reject("camera_moving", warn=False)  # expected while the drone flies on
                continue
            detection, reason = to_ground(blob, K, R, t, self.detector_config.size_tolerance)
            if detection is None:
                self.reject(reason)
                continue
            out.observations.append(adm_messages.observation(
                detection.cls, detection.x, detection.y, confidence=detection.confidence,
                source="aerial", sensor_id=self.sensor_id, frame=self.map_frame, stamp=stamp))
        if out.observations:
            self.pub.publish(out)
            with self.lock:
                self.counters["published"] += len(out.observations)

    def camera_pose(self, frame: str, stamp: rospy.Time) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        """The camera's rotation and position in the map at `stamp`; None (the frame refused,
        counted as no_pose) when TF has no transform there."""
        try:
            transform = self.tf_buffer.lookup_transform(self.map_frame, frame, stamp,
                                                        rospy.Duration(self.tf_timeout)).transform
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException) as error:
            self.reject("no_pose")
            rospy.logwarn_throttle(5.0, f"tello_bridge: no camera pose: {error}")
            return None
        q, p = transform.rotation, transform.translation
        return quaternion_matrix(q.x, q.y, q.z, q.w), np.array([p.x, p.y, p.z])

    def gripper_position(self, stamp: rospy.Time) -> Optional[np.ndarray]:
        """The robot's gripper (~gripper_frame) in the map at `stamp`, waiting up to
        ~gripper_timeout for its transform; None when TF has none by then."""
        try:
            p = self.tf_buffer.lookup_transform(self.map_frame, self.gripper_frame, stamp,
                                                rospy.Duration(self.gripper_timeout)).transform.translation
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                tf2_ros.ConnectivityException) as error:
            rospy.logwarn_throttle(10.0, f"tello_bridge: no gripper pose ({self.map_frame} -> "
                                         f"{self.gripper_frame}) at the frame's stamp: frame "
                                         f"refused, lest a can the robot carries be reported "
                                         f"as one on the floor: {error}")
            return None
        return np.array([p.x, p.y, p.z])

    def publish_floor(self, _event: rospy.timer.TimerEvent) -> None:
        assert self.floor is not None
        msg = OccupancyGrid()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.map_frame
        msg.info.map_load_time = msg.header.stamp
        msg.info.resolution = self.floor.cell
        msg.info.width, msg.info.height = self.floor.width, self.floor.height
        msg.info.origin.position.x, msg.info.origin.position.y = self.floor.origin
        msg.info.origin.orientation.w = 1.0
        with self.lock:
            msg.data = self.floor.grid().tolist()
        self.floor_pub.publish(msg)

    def on_robot_floor(self, msg: OccupancyGrid) -> None:
        """The floor the robot's camera has seen (onboard_detector's perception/floor_seen)."""
        info = msg.info
        if msg.header.frame_id not in ("", self.map_frame) or not info.resolution > 0.0 or \
                len(msg.data) != info.width * info.height:
            self.reject("bad_robot_floor", what="the robot's floor_seen grid")
            return
        assert self.floor is not None and self.sweeps is not None
        seen = cells_seen_in(np.asarray(msg.data, dtype=np.int8), info.width, info.height,
                             info.resolution, (info.origin.position.x, info.origin.position.y),
                             self.floor.centres)
        with self.lock:
            self.sweeps.set_robot_seen(seen)

    def publish_sweep(self, started: float, ended: float, coverage: float) -> None:
        msg = AerialSweep(started=rospy.Time.from_sec(started), coverage=coverage)
        msg.header.stamp = rospy.Time.from_sec(ended)
        msg.header.frame_id = self.map_frame
        self.sweep_pub.publish(msg)
        with self.lock:
            self.counters["sweeps"] = self.counters.get("sweeps", 0) + 1
            self.last_sweep = msg
        rospy.loginfo("tello_bridge: sweep of %.1f s ended, coverage %.3f", ended - started,
                      coverage)

    def watchdog(self, _event: rospy.timer.TimerEvent) -> None:
        now = rospy.Time.now()
        problem = self.stale(now)
        with self.lock:
            values = [KeyValue(k, str(v)) for k, v in sorted(self.counters.items())]
            if self.floor is not None and self.sweeps is not None:
                values.append(KeyValue("floor_seen_share", f"{self.floor.share():.3f}"))
                values.append(KeyValue("sweep_share_now", f"{self.sweeps.share():.3f}"))
            if self.last_sweep is not None:
                values.append(KeyValue("last_sweep_coverage", f"{self.last_sweep.coverage:.3f}"))
        status = DiagnosticStatus(name="tello_bridge: link", hardware_id=self.sensor_id,
                                  level=DiagnosticStatus.ERROR if problem else DiagnosticStatus.OK,
                                  message=problem or "frames and pose are fresh", values=values)
        array = DiagnosticArray()
        array.header.stamp = now
        array.status = [status]
        self.diagnostics.publish(array)


def main(argv: List[str] = sys.argv) -> int:
    argparse.ArgumentParser(description=__doc__).parse_args(rospy.myargv(argv)[1:])
    rospy.init_node("tello_bridge")
    try:
        TelloBridge()
    except (CalibrationError, ValueError, OSError, KeyError,
            yaml.YAMLError) as error:  # a bad calibration or static memory file, or parameter
        print(f"tello_bridge: refusing to start: {error}", file=sys.stderr)
        rospy.logfatal("tello_bridge: refusing to start: %s", error)
        return 1
    rospy.spin()
    return 0
