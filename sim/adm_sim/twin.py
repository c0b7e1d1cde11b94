"""The twin's physics: PyBullet 3.2.7 in headless DIRECT mode at 120 Hz. The arena, its bins,
containers (standing or lying) and obstacles; the JetRover-like robot of
sim/urdf/jetrover_twin.urdf driven from a body-frame velocity (omnidirectional, or with
`base` differential as a diff-drive base); its arm and
gripper under position control; contact-gated grasps; a scripted Tello; and the cameras and
LiDAR rendered or ray-cast from the bodies' poses. ROS-free: bullet_world (adm_sim.twin_node)
puts it on ROS, and the tests drive it directly."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import pybullet as pb
import pybullet_data

from adm_sim.world import yaw_quaternion

STEP_HZ = 120.0
CAN_RADIUS, CAN_HEIGHT = 0.033, 0.12
COLOURS = {"red_can": (0.85, 0.08, 0.06, 1.0), "blue_can": (0.05, 0.2, 0.85, 1.0),
           "brown_cup": (0.45, 0.27, 0.12, 1.0)}
ARM_JOINTS = ["joint1", "joint2", "joint3", "joint4", "joint5"]
FINGERS = ("r_finger", "l_finger")  # the finger links of every robot the twin loads
SQUEEZE_TRAVEL = 0.004  # m each finger must have closed before a touch is a grip
MAX_GRIP_TRAVEL = 0.030  # m: fingers that closed further hold a chord too thin to carry
BIN_HALF = 0.15  # m from a bin's centre to its walls' centre line: three cans side by side


def steps_per_tick(clock_rate: float) -> int:
    """Physics steps per /clock tick of bullet_world; the clock's rate must divide STEP_HZ."""
    steps = STEP_HZ / clock_rate if clock_rate > 0 else 0.0
    if steps < 1 or abs(steps - round(steps)) > 1e-9:
        raise ValueError(f"~clock_rate must divide the physics' {STEP_HZ:.0f} Hz "
                         f"(120, 60, 40, 30 ...), not {clock_rate:g}")
    return int(round(steps))


@dataclass
class CanSpec:
    name: str
    cls: str
    x: float
    y: float
    lying: bool = False
    yaw: float = 0.0


@dataclass
class Camera:
    """A pinhole camera as PyBullet renders it. fx = fy from the vertical field of view."""
    width: int
    height: int
    vfov_deg: float
    near: float = 0.05
    far: float = 6.0

    @property
    def fy(self) -> float:
        return self.height / 2.0 / math.tan(math.radians(self.vfov_deg) / 2.0)

    @property
    def principal_point(self) -> Tuple[float, float]:
        # Where TinyRenderer puts the optical axis with computeProjectionMatrixFOV, in OpenCV's
        # pixel-centre convention: measured with a flat target on the axis at 960x720, 640x480
        # and 424x240 (test_twin checks it).
        return self.width / 2.0, self.height / 2.0 - 1.0

    def projection(self) -> List[float]:
        return pb.computeProjectionMatrixFOV(self.vfov_deg, self.width / self.height, self.near,
                                             self.far)


BASES = ("omnidirectional", "differential")


@dataclass
class TwinConfig:
    arena: Tuple[float, float, float, float] = (-0.5, -1.75, 3.0, 1.75)  # x0, y0, x1, y1
    obstacles: List[Tuple[float, float, float]] = field(default_factory=list)  # x, y, half size
    bins: List[Tuple[str, float, float, str]] = field(default_factory=list)    # id, x, y, class
    cans: List[CanSpec] = field(default_factory=list)
    robot_start: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    light: float = 1.0                 # ambient scale of the rendered cameras (0.2 = dim)
    light_direction: Tuple[float, float, float] = (0.3, 0.2, 1.0)
    light_colour: Tuple[float, float, float] = (1.0, 1.0, 1.0)  # the illuminant; warm: (1, .75, .45)
    # omnidirectional (the JetRover's mecanum base: cmd_vel's linear.x, linear.y, angular.z) or
    # differential (diff_drive_controller's interface: it reads linear.x and angular.z only,
    # and a linear.y is dropped without a word, as that controller does)
    base: str = "omnidirectional"
    max_speed: float = 0.5             # m/s, the base's limit
    max_turn: float = 1.5              # rad/s
    # The base stops when no command has come for this long, as ROS base controllers do
    # (diff_drive_controller's cmd_vel_timeout, 0.5 s): a controller starved of CPU then
    # cannot leave it driving on its last command.
    cmd_vel_timeout: float = 0.5       # s of simulated time


def _quat_yaw(yaw: float) -> List[float]:
    return [0.0, 0.0, *yaw_quaternion(yaw)]


SLIP_DISTANCE = 0.32  # m from the robot's centre: clear of its 0.2 m footprint and the can's radius
SLIP_CLEARANCE = 0.02  # m between a landed can and a wall, pillar, bin or other can


def landing_spot(robot: Tuple[float, float, float], config: TwinConfig,
                 others: Sequence[Tuple[float, float]]) -> Tuple[float, float]:
    """Where a slipped can lands: SLIP_DISTANCE to the robot's left, else to its right, else
    behind it, the first spot clear of the walls, pillars, bins and the other cans by
    SLIP_CLEARANCE; the left one when none is."""
    x, y, yaw = robot
    x0, y0, x1, y1 = config.arena
    reach = CAN_RADIUS + SLIP_CLEARANCE
    spots = [(x + SLIP_DISTANCE * math.cos(yaw + turn), y + SLIP_DISTANCE * math.sin(yaw + turn))
             for turn in (math.pi / 2, -math.pi / 2, math.pi)]

    def clear(px: float, py: float) -> bool:
        return (x0 + reach <= px <= x1 - reach and y0 + reach <= py <= y1 - reach
                and all(abs(px - ox) >= half + reach or abs(py - oy) >= half + reach
                        for ox, oy, half in config.obstacles)
                and all(math.dist((px, py), (bx, by)) >= BIN_HALF + 0.05 + reach
                        for _, bx, by, _ in config.bins)
                and all(math.dist((px, py), o) >= CAN_RADIUS + reach for o in others))

    return next((spot for spot in spots if clear(*spot)), spots[0])


class Twin:
    """One physics world. Time advances only through step()."""

    def __init__(self, config: TwinConfig, urdf_path: str, lidar_link: str = "laser") -> None:
        if config.base not in BASES:
            raise ValueError(f"base must be one of {', '.join(BASES)}, not {config.base!r}")
        self.config = config
        self.lidar_link = lidar_link
        self.client = pb.connect(pb.DIRECT)
        pb.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        pb.setGravity(0, 0, -9.81, physicsClientId=self.client)
        pb.setTimeStep(1.0 / STEP_HZ, physicsClientId=self.client)
        self.time = 0.0
        self.steps = 0
        self.path_length = 0.0  # metres the base travelled (Table III's path)
        self.floor = pb.loadURDF("plane.urdf", physicsClientId=self.client)
        self._build_arena()
        x, y, yaw = config.robot_start
        self.robot = pb.loadURDF(urdf_path, [x, y, 0.001], _quat_yaw(yaw),
                                 physicsClientId=self.client)
        self.joints: Dict[str, int] = {}
        self.links: Dict[str, int] = {}
        for j in range(pb.getNumJoints(self.robot, physicsClientId=self.client)):
            info = pb.getJointInfo(self.robot, j, physicsClientId=self.client)
            self.joints[info[1].decode()] = j
            self.links[info[12].decode()] = j
        self.limits = {name: pb.getJointInfo(self.robot, j, physicsClientId=self.client)[8:10]
                       for name, j in self.joints.items()}
        # The gripper as the URDF has it: each finger link slides on its own joint (the
        # twin's r_joint and l_joint, or the stock robot's finger joints that mimic its
        # servo), and the hand is the link both fingers hang from.
        finger_joints = {pb.getJointInfo(self.robot, j, physicsClientId=self.client)[12].decode():
                         pb.getJointInfo(self.robot, j, physicsClientId=self.client)
                         for j in self.joints.values()}
        self.finger_joints = [finger_joints[f][1].decode() for f in FINGERS]
        hand_index = finger_joints[FINGERS[0]][16]
        self.hand_link = next(name for name, j in self.links.items() if j == hand_index)
        for link in [-1] + list(self.links.values()):  # the base slides where it is driven
            pb.changeDynamics(self.robot, link, lateralFriction=0.0, physicsClientId=self.client)
        for finger in FINGERS:
            pb.changeDynamics(self.robot, self.links[finger], lateralFriction=1.0,
                              physicsClientId=self.client)
        self.velocity = (0.0, 0.0, 0.0)           # body frame vx, vy, wz
        # Where the base stands while commanded to stand still: its wheel motors hold it, so
        # the arm's reaction and contacts do not turn or shift it (as they would a box on
        # frictional feet, by 0.25 rad over one place).
        self.standing: Optional[Tuple[float, float, float]] = None
        self.last_command = 0.0
        self.arm_goal = [0.0] * len(ARM_JOINTS)
        self.arm_speed = [1.0] * len(ARM_JOINTS)  # rad/s per joint of the current move
        self.arm_blocked: Dict[str, float] = {}   # joints held where they were (fault)
        self.gripper_goal = 0.0
        self.cans: Dict[str, int] = {}
        self.can_class: Dict[str, str] = {}
        for spec in config.cans:
            self.add_can(spec)
        self.held: Optional[str] = None
        self.grasp_constraint: Optional[int] = None
        self.delivered: Dict[str, str] = {}
        # Cans let go of (released or slipped) and not yet at rest: where, and the robot's pose.
        self.falling: Dict[str, Tuple[np.ndarray, Tuple[float, float, float]]] = {}
        # Cans that came to rest outside every bin after being let go of: the can, where it was
        # let go of, the robot's pose then, and where it came to rest.
        self.missed: List[Tuple[str, np.ndarray, Tuple[float, float, float], np.ndarray]] = []
        self.drone = self._make_drone()
        self.drone_pose = (np.zeros(3), 0.0)
        self.set_arm(self.arm_goal, 0.5)

    # --- the arena ---------------------------------------------------------------------
    def _box(self, half: Sequence[float], position: Sequence[float], rgba: Sequence[float],
             mass: float = 0.0, yaw: float = 0.0) -> int:
        collision = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba,
                                      physicsClientId=self.client)
        return pb.createMultiBody(mass, collision, visual, position, _quat_yaw(yaw),
                                  physicsClientId=self.client)

    def _build_arena(self) -> None:
        x0, y0, x1, y1 = self.config.arena
        grey = (0.75, 0.75, 0.72, 1.0)
        h = 0.15
        self._box([(x1 - x0) / 2 + 0.02, 0.02, h], [(x0 + x1) / 2, y0 - 0.02, h], grey)
        self._box([(x1 - x0) / 2 + 0.02, 0.02, h], [(x0 + x1) / 2, y1 + 0.02, h], grey)
        self._box([0.02, (y1 - y0) / 2, h], [x0 - 0.02, (y0 + y1) / 2, h], grey)
        self._box([0.02, (y1 - y0) / 2, h], [x1 + 0.02, (y0 + y1) / 2, h], grey)
        for ox, oy, half in self.config.obstacles:
            self._box([half, half, 0.25], [ox, oy, 0.25], (0.55, 0.55, 0.55, 1.0))
        self.bins: Dict[str, Tuple[float, float, str]] = {}
        for name, bx, by, cls in self.config.bins:
            # A low open box: four walls 0.08 m high around a 0.29 m square.
            rgba = COLOURS.get(cls, (0.3, 0.3, 0.3, 1.0))
            # Pastel: too pale (HSV saturation under 100) to pass for a can of its colour.
            rgba = (rgba[0] * 0.3 + 0.45, rgba[1] * 0.3 + 0.45, rgba[2] * 0.3 + 0.45, 1.0)
            side = BIN_HALF + 0.005
            for dx, dy, hx, hy in ((BIN_HALF, 0, 0.005, side), (-BIN_HALF, 0, 0.005, side),
                                   (0, BIN_HALF, side, 0.005), (0, -BIN_HALF, side, 0.005)):
                self._box([hx, hy, 0.04], [bx + dx, by + dy, 0.04], rgba)
            self.bins[name] = (bx, by, cls)

    def add_can(self, spec: CanSpec) -> None:
        rgba = COLOURS[spec.cls]
        collision = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=CAN_RADIUS, height=CAN_HEIGHT,
                                            physicsClientId=self.client)
        visual = pb.createVisualShape(pb.GEOM_CYLINDER, radius=CAN_RADIUS, length=CAN_HEIGHT,
                                      rgbaColor=rgba, physicsClientId=self.client)
        if spec.lying:
            position = [spec.x, spec.y, CAN_RADIUS]
            orientation = pb.getQuaternionFromEuler([math.pi / 2, 0.0, spec.yaw])
        else:
            position = [spec.x, spec.y, CAN_HEIGHT / 2]
            orientation = _quat_yaw(spec.yaw)
        body = pb.createMultiBody(0.05, collision, visual, position, orientation,
                                  physicsClientId=self.client)
        pb.changeDynamics(body, -1, lateralFriction=0.8, rollingFriction=0.001,
                          physicsClientId=self.client)
        self.cans[spec.name] = body
        self.can_class[spec.name] = spec.cls

    def _make_drone(self) -> int:
        visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=[0.09, 0.09, 0.02],
                                      rgbaColor=(0.9, 0.9, 0.9, 1.0), physicsClientId=self.client)
        return pb.createMultiBody(0.0, -1, visual, [0, 0, 3.0], physicsClientId=self.client)

    # --- state -------------------------------------------------------------------------
    def robot_pose(self) -> Tuple[float, float, float]:
        position, orientation = pb.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
        yaw = pb.getEulerFromQuaternion(orientation)[2]
        return position[0], position[1], yaw

    def can_pose(self, name: str) -> Tuple[np.ndarray, np.ndarray]:
        position, orientation = pb.getBasePositionAndOrientation(self.cans[name],
                                                                 physicsClientId=self.client)
        return np.array(position), np.array(orientation)

    def can_axis(self, name: str) -> np.ndarray:
        _, q = self.can_pose(name)
        return np.array(pb.getMatrixFromQuaternion(q)).reshape(3, 3)[:, 2]

    def can_lying(self, name: str) -> bool:
        return abs(self.can_axis(name)[2]) < 0.5

    def lying_axis_yaw(self, name: str) -> Optional[float]:
        """The yaw of a can's axis in the world while it lies on its side, else None."""
        axis = self.can_axis(name)
        return float(math.atan2(axis[1], axis[0])) if self.can_lying(name) else None

    def joint_positions(self) -> Dict[str, float]:
        """The arm's joints (radians) and each finger joint's inward travel (metres)."""
        names = ARM_JOINTS + self.finger_joints
        states = pb.getJointStates(self.robot, [self.joints[n] for n in names],
                                   physicsClientId=self.client)
        return {n: s[0] for n, s in zip(names, states)}

    def finger_travel(self) -> float:
        """How far each finger has closed from open, metres."""
        return pb.getJointState(self.robot, self.joints[self.finger_joints[0]],
                                physicsClientId=self.client)[0]

    def link_pose(self, link: str) -> Tuple[np.ndarray, np.ndarray]:
        state = pb.getLinkState(self.robot, self.links[link], computeForwardKinematics=True,
                                physicsClientId=self.client)
        return np.array(state[4]), np.array(state[5])

    # --- commands ----------------------------------------------------------------------
    def drive(self, vx: float, vy: float, wz: float) -> None:
        """Body-frame velocity, as cmd_vel gives it, clamped to the base's limits."""
        if self.config.base == "differential":
            vy = 0.0
        speed = math.hypot(vx, vy)
        if speed > self.config.max_speed:
            vx, vy = vx * self.config.max_speed / speed, vy * self.config.max_speed / speed
        wz = max(-self.config.max_turn, min(self.config.max_turn, wz))
        self.velocity = (vx, vy, wz)
        self.last_command = self.time

    def set_arm(self, goal: Sequence[float], duration: float) -> None:
        """Move every arm joint to `goal` (radians, clamped to the URDF limits) so that all
        arrive together after `duration` seconds."""
        state = self.joint_positions()
        self.arm_goal = [max(self.limits[n][0], min(self.limits[n][1], g))
                         for n, g in zip(ARM_JOINTS, goal)]
        # A joint that need not move still gets back quickly when something pushes it.
        self.arm_speed = [max(0.3, abs(g - state[n]) / max(duration, 0.05))
                          for n, g in zip(ARM_JOINTS, self.arm_goal)]

    def set_gripper(self, closing: float) -> None:
        """Each finger's inward travel, metres (0 open; the twin's fingers meet at 0.045)."""
        low, high = self.limits[self.finger_joints[0]]
        self.gripper_goal = max(low, min(high, closing))

    def block_joint(self, name: str) -> None:
        """The joint jams where it is now (fault); unblock_arm frees every joint."""
        self.arm_blocked[name] = self.joint_positions()[name]

    def unblock_arm(self) -> None:
        self.arm_blocked.clear()

    def push_can(self, name: str, x: float, y: float) -> bool:
        """A relocation: the can is moved by someone, standing, to (x, y). False, and nothing
        moves, when the can is in the gripper or in a bin, or over a bin's footprint (just
        released, still falling in: the bin has not counted it yet)."""
        if name == self.held or name in self.delivered:
            return False
        position, _ = self.can_pose(name)
        if any(abs(position[0] - bx) < BIN_HALF + 0.01 and abs(position[1] - by) < BIN_HALF + 0.01
               for bx, by, _cls in self.bins.values()):
            return False
        pb.resetBasePositionAndOrientation(self.cans[name], [x, y, CAN_HEIGHT / 2], _quat_yaw(0.0),
                                           physicsClientId=self.client)
        return True

    def knock_over(self, name: str, yaw: float = 0.0) -> None:
        position, _ = self.can_pose(name)
        pb.resetBasePositionAndOrientation(self.cans[name], [position[0], position[1], CAN_RADIUS],
                                           pb.getQuaternionFromEuler([math.pi / 2, 0.0, yaw]),
                                           physicsClientId=self.client)

    def slip(self) -> Optional[str]:
        """The held can slides out of the fingers (fault) and is no longer held. It lands
        upright and at rest on the floor beside the robot (landing_spot): a can let go of at
        carry height tumbles and rolls, and in one CI run it rolled 0.95 m against a wall, where
        three grasps from above failed. Where it lands is not what the fault is for (a delivery
        that fails and is heard); knock_over makes the lying cans."""
        name = self.held
        if name is None:
            return None
        self._release()
        others = [tuple(self.can_pose(n)[0][:2]) for n in self.cans if n != name]
        x, y = landing_spot(self.robot_pose(), self.config, others)
        pb.resetBasePositionAndOrientation(self.cans[name], [x, y, CAN_HEIGHT / 2],
                                           _quat_yaw(0.0), physicsClientId=self.client)
        pb.resetBaseVelocity(self.cans[name], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0],
                             physicsClientId=self.client)
        return name

    def set_drone(self, position: Sequence[float], yaw: float) -> None:
        self.drone_pose = (np.array(position, dtype=float), yaw)
        pb.resetBasePositionAndOrientation(self.drone, list(position), _quat_yaw(yaw),
                                           physicsClientId=self.client)

    # --- the step ----------------------------------------------------------------------
    def step(self) -> None:
        if self.time - self.last_command > self.config.cmd_vel_timeout:
            self.velocity = (0.0, 0.0, 0.0)
        x, y, yaw = self.robot_pose()
        vx, vy, wz = self.velocity
        c, s = math.cos(yaw), math.sin(yaw)
        linear, _ = pb.getBaseVelocity(self.robot, physicsClientId=self.client)
        # The commanded body velocity in the world (a differential base's has no vy), gravity
        # kept on z.
        pb.resetBaseVelocity(self.robot, [c * vx - s * vy, s * vx + c * vy, min(linear[2], 0.0)],
                             [0.0, 0.0, wz], physicsClientId=self.client)
        state = self.joint_positions()
        for name, goal, speed in zip(ARM_JOINTS, self.arm_goal, self.arm_speed):
            target = self.arm_blocked.get(name, goal)
            pb.setJointMotorControl2(self.robot, self.joints[name], pb.POSITION_CONTROL,
                                     targetPosition=target, maxVelocity=speed, force=6.0,
                                     physicsClientId=self.client)
        for name in self.finger_joints:
            # Closed on a held can, a finger stays where the can stopped it: the grasp
            # constraint carries the can, and a finger still squeezing would fight it.
            target = self.gripper_goal
            if self.held is not None and target > state[name]:
                target = state[name]
            pb.setJointMotorControl2(self.robot, self.joints[name], pb.POSITION_CONTROL,
                                     targetPosition=target, maxVelocity=0.06, force=8.0,
                                     physicsClientId=self.client)
        pb.stepSimulation(physicsClientId=self.client)
        self._hold_base_if_still()
        moved_x, moved_y, _ = self.robot_pose()
        self.path_length += math.hypot(moved_x - x, moved_y - y)
        self.time += 1.0 / STEP_HZ
        self.steps += 1
        self._update_grasp()
        if self.steps % 12 == 0:  # 10 Hz is plenty to see a can come to rest in a bin
            self._update_bins()

    def _hold_base_if_still(self) -> None:
        if any(self.velocity):
            self.standing = None
            return
        x, y, yaw = self.robot_pose()
        if self.standing is None:
            self.standing = (x, y, yaw)
            return
        if (x, y, yaw) != self.standing:
            position, _ = pb.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
            sx, sy, syaw = self.standing
            pb.resetBasePositionAndOrientation(self.robot, [sx, sy, position[2]], _quat_yaw(syaw),
                                               physicsClientId=self.client)

    def _touching(self, can: int, link: str) -> bool:
        return bool(pb.getContactPoints(self.robot, can, self.links[link], -1,
                                        physicsClientId=self.client))

    def _update_grasp(self) -> None:
        """Contact-gated: a can is held only while both fingers touch it."""
        if self.held is not None:
            body = self.cans[self.held]
            # The fixed constraint keeps the fingers from touching the can exactly; within
            # 6 mm of each inner face counts as a touch.
            if not all(self._near_finger(body, finger) for finger in FINGERS):
                self._release()
            return
        if self.gripper_goal <= 0.0:
            return
        # Fingers that rest on a can without having closed on it (a lying can caught by
        # its ends), or that closed on a thin chord of it, do not hold it: the same band the
        # executor reads from the servo as "closed on a can".
        if not SQUEEZE_TRAVEL <= self.finger_travel() <= MAX_GRIP_TRAVEL:
            return
        for name, body in self.cans.items():
            if name in self.delivered:
                continue
            if all(self._touching(body, finger) for finger in FINGERS):
                self._attach(name)
                return

    def _near_finger(self, body: int, link: str) -> bool:
        return bool(pb.getClosestPoints(self.robot, body, 0.006, self.links[link], -1,
                                        physicsClientId=self.client))

    def _attach(self, name: str) -> None:
        body = self.cans[name]
        gripper_position, gripper_orientation = self.link_pose(self.hand_link)
        can_position, can_orientation = self.can_pose(name)
        inverse = pb.invertTransform(gripper_position, gripper_orientation)
        local_position, local_orientation = pb.multiplyTransforms(inverse[0], inverse[1],
                                                                  can_position, can_orientation)
        self.grasp_constraint = pb.createConstraint(
            self.robot, self.links[self.hand_link], body, -1, pb.JOINT_FIXED, [0, 0, 0],
            local_position, [0, 0, 0], local_orientation, physicsClientId=self.client)
        pb.changeConstraint(self.grasp_constraint, maxForce=20.0, physicsClientId=self.client)
        self._collide_with_robot(body, False)  # a held can rides in the hand, not in the arm
        self.held = name

    def _collide_with_robot(self, body: int, enable: bool) -> None:
        for link in [-1] + list(self.links.values()):
            if link in (self.links[finger] for finger in FINGERS):
                continue  # the fingers keep touching it: that contact gates the grasp
            pb.setCollisionFilterPair(self.robot, body, link, -1, int(enable),
                                      physicsClientId=self.client)

    def _release(self) -> None:
        if self.grasp_constraint is not None:
            pb.removeConstraint(self.grasp_constraint, physicsClientId=self.client)
            self._collide_with_robot(self.cans[self.held], True)
            self.falling[self.held] = (self.can_pose(self.held)[0], self.robot_pose())
        self.grasp_constraint = None
        self.held = None

    def _update_bins(self) -> None:
        """A can at rest within a bin's walls, on its floor or on the cans already in it, is
        delivered there (right class or not)."""
        for name, body in self.cans.items():
            if name == self.held or name in self.delivered:
                continue
            position, _ = self.can_pose(name)
            velocity, _ = pb.getBaseVelocity(body, physicsClientId=self.client)
            if np.linalg.norm(velocity) > 0.05 or position[2] > 0.25:
                continue
            for bin_name, (bx, by, _cls) in self.bins.items():
                inside = BIN_HALF - 0.005
                if abs(position[0] - bx) < inside and abs(position[1] - by) < inside:
                    self.delivered[name] = bin_name
            let_go = self.falling.pop(name, None)
            if let_go is not None and name not in self.delivered:
                self.missed.append((name, let_go[0], let_go[1], position))

    def deliverable(self) -> List[str]:
        """The cans some bin accepts: what the mission must deliver (a cup is not)."""
        accepted = {cls for _x, _y, cls in self.bins.values()}
        return sorted(n for n in self.cans if self.can_class[n] in accepted)

    def correct_deliveries(self) -> int:
        return sum(1 for name, b in self.delivered.items() if self.bins[b][2] == self.can_class[name])

    # --- sensors -----------------------------------------------------------------------
    def render(self, camera: Camera, position: np.ndarray, forward: np.ndarray, up: np.ndarray,
               depth: bool) -> Tuple[np.ndarray, Optional[np.ndarray]]:
        """RGB (H x W x 3 uint8) and, if asked, metric depth (H x W float32, metres along the
        optical axis) from a camera at `position` looking along `forward`."""
        view = pb.computeViewMatrix(list(position), list(position + forward), list(up))
        light = self.config
        _, _, rgba, z_buffer, _ = pb.getCameraImage(
            camera.width, camera.height, view, camera.projection(),
            lightDirection=list(light.light_direction), lightColor=[1.0, 1.0, 1.0],
            lightAmbientCoeff=0.6 * light.light, lightDiffuseCoeff=0.5 * light.light,
            lightSpecularCoeff=0.05 * light.light, shadow=0, renderer=pb.ER_TINY_RENDERER,
            flags=pb.ER_NO_SEGMENTATION_MASK, physicsClientId=self.client)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(camera.height, camera.width, 4)[:, :, :3]
        if light.light_colour != (1.0, 1.0, 1.0):
            # The room's illuminant tints all of its light, ambient included (TinyRenderer's
            # lightColor tints only the direct part).
            rgb = np.clip(rgb * np.asarray(light.light_colour), 0, 255).astype(np.uint8)
        if not depth:
            return np.ascontiguousarray(rgb), None
        z = np.asarray(z_buffer, dtype=np.float32).reshape(camera.height, camera.width)
        near, far = camera.near, camera.far
        metric = far * near / (far - (far - near) * z)
        metric[z >= 1.0] = 0.0  # nothing hit: the D435i reports 0 (no depth)
        return np.ascontiguousarray(rgb), metric.astype(np.float32)

    def optical_pose(self, link: str) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, forward (optical z) and up (-optical y) of an optical frame link."""
        position, orientation = self.link_pose(link)
        R = np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        return position, R[:, 2], -R[:, 1]

    def scan(self, angles: np.ndarray, max_range: float) -> np.ndarray:
        """2-D LiDAR ranges from the LiDAR's link, in its plane (inf where nothing is hit)."""
        position, orientation = self.link_pose(self.lidar_link)
        yaw = pb.getEulerFromQuaternion(orientation)[2]
        directions = np.stack([np.cos(angles + yaw), np.sin(angles + yaw), np.zeros_like(angles)], 1)
        starts = np.repeat(position[None, :], len(angles), 0) + directions * 0.05
        ends = starts + directions * max_range
        hits = pb.rayTestBatch(starts.tolist(), ends.tolist(), physicsClientId=self.client)
        ranges = np.array([0.05 + h[2] * max_range if h[0] >= 0 else math.inf for h in hits])
        return ranges

    def close(self) -> None:
        pb.disconnect(physicsClientId=self.client)
