"""Launch files are code: every one parses with its defaults, and the robot's graph
(jetrover.launch) gives the shared nodes the parameters the twin (twin.launch) tests, apart
from a named list of differences, each with its reason. A parameter one file passes and the
other forgets fails here. Parsed by roslaunch itself (--dump-params), no master needed."""
from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Dict

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
LAUNCH_FILES = sorted(p.name for p in (ROOT / "launch").glob("*.launch"))
# The nodes both graphs run, from stack.launch.
SHARED_NODES = ("memory_server", "planner", "llm_client", "skill_executor", "onboard_detector",
                "tello_bridge")


def dump_params(*args: str) -> Dict[str, object]:
    run = subprocess.run(["roslaunch", "--dump-params", "adm", *args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
    assert run.returncode == 0, f"roslaunch {' '.join(args)}: {run.stderr}"
    return yaml.safe_load(run.stdout) or {}


def flat_keys(tree: Dict[str, object], prefix: str) -> set:
    keys = set()
    for key, value in tree.items():
        name = f"{prefix}/{key}"
        keys |= flat_keys(value, name) if isinstance(value, dict) else {name}
    return keys


def allowed_differences(twin_arm: bool = True) -> Dict[str, str]:
    """Parameter -> why the robot and the twin differ in it. `twin_arm`: the twin runs its
    own robot (config/twin/executor.yaml), not the stock one."""
    allowed: Dict[str, str] = {}
    if twin_arm:
        twin_executor = yaml.safe_load((ROOT / "config/twin/executor.yaml").read_text())
        allowed = {key: "the twin's arm is not Hiwonder's (config/twin/executor.yaml)"
                   for key in flat_keys(twin_executor, "/skill_executor")}
    for node in ("memory_server", "planner", "skill_executor", "tello_bridge", "onboard_detector"):
        allowed[f"/{node}/static_memory"] = "the twin's arena and bins"
    allowed["/memory_server/journal_path"] = "the robot keeps a journal across crashes"
    allowed["/memory_server/mission_id"] = "named after the journal"
    allowed["/tello_bridge/camera_info_url"] = "each camera's own calibration"
    if twin_arm:
        for node in ("tello_bridge", "onboard_detector"):
            allowed[f"/{node}/gripper_frame"] = "each URDF's name for the gripper's frame"
    return allowed


def differences(robot: Dict[str, object], twin: Dict[str, object], allowed: Dict[str, str],
                nodes=SHARED_NODES) -> list:
    found = []
    for node in nodes:
        keys = {k for k in set(robot) | set(twin) if k.split("/")[1] == node}
        assert keys, f"neither graph runs {node}"
        for key in sorted(keys):
            if key not in allowed and robot.get(key, "<unset>") != twin.get(key, "<unset>"):
                found.append(f"{key}: robot {robot.get(key, '<unset>')!r}, "
                             f"twin {twin.get(key, '<unset>')!r}")
    return found


@pytest.mark.parametrize("launch_file", LAUNCH_FILES)
def test_every_launch_file_parses_with_its_defaults(launch_file: str) -> None:
    dump_params(launch_file)


def test_the_robot_runs_the_shared_nodes_as_the_twin_tests_them() -> None:
    robot = dump_params("jetrover.launch", "camera:=d435i")  # the twin renders a D435i
    twin = dump_params("twin.launch", "sensors:=rendered")
    found = differences(robot, twin, allowed_differences())
    assert not found, "\n".join(found)


@pytest.mark.parametrize("camera", ["dabai", "d435i"])
def test_the_stock_twin_runs_the_robots_nodes_with_the_robots_parameters(camera: str) -> None:
    # twin.launch robot:=jetrover runs jetrover_graph.launch, as the robot does: the
    # executor's, the detector's, the Tello bridge's and the arm bridge's parameters are the
    # robot's, apart from the arena and the calibration files.
    robot = dump_params("jetrover.launch", f"camera:={camera}")
    twin = dump_params("twin.launch", "robot:=jetrover", "sensors:=rendered", f"camera:={camera}")
    found = differences(robot, twin, allowed_differences(twin_arm=False),
                        SHARED_NODES + ("hiwonder_arm_bridge",))
    assert not found, "\n".join(found)
    assert twin["/bullet_world/robot"] == "jetrover" and twin["/bullet_world/camera"] == camera


def test_the_stock_camera_is_the_wrist_dabai() -> None:
    robot = dump_params("jetrover.launch")
    assert robot["/onboard_detector/color_topic"] == "/depth_cam/rgb/image_raw"
    assert robot["/onboard_detector/depth_topic"] == "/depth_cam/depth/image_raw"
    assert robot["/tello_bridge/camera_info_url"].endswith("config/jetrover/tello_camera.yaml")
    assert robot["/hiwonder_arm_bridge/command_topic"] == \
        "/servo_controllers/port_id_1/multi_id_pos_dur"


@pytest.mark.parametrize("memory_mode", ["adm", "unfiltered", "static"])
def test_the_decay_horizon_has_one_home_memory_servers(memory_mode: str) -> None:
    # The planner decays the records with memory_server's own beta: none of its own to drift.
    params = dump_params("twin.launch", f"memory_mode:={memory_mode}")
    assert "/planner/decay_horizon" not in params
    assert params["/memory_server/decay_horizon"] == (18.0 if memory_mode == "adm" else 1.0e9)
