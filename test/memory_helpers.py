"""Shared helpers of the memory_server rostests."""
from __future__ import annotations

import time
import xmlrpc.client
from typing import Callable, Dict, List, Optional

import rosgraph
import rospy
from adm.msg import AerialSweep, MemoryChange, Observation, ObservationArray
import adm_messages
from adm.srv import GetSnapshot
from diagnostic_msgs.msg import DiagnosticArray


def observation(cls: str = "red_can", x: float = 0.0, y: float = 0.0, z: float = 0.0,
                confidence: float = 0.9, source: str = "aerial", frame: str = "map",
                stamp: Optional[rospy.Time] = None, absent: bool = False) -> Observation:
    return adm_messages.observation(cls, x, y, z, confidence=confidence, source=source,
                                    sensor_id="test", frame=frame,
                                    stamp=rospy.Time.now() if stamp is None else stamp,
                                    absent=absent)


def sweep_continuously(period: float = 2.0) -> rospy.Timer:
    """The test as the drone: announce a whole-arena sweep (adm/AerialSweep) every `period`
    seconds, as the twin's flight does at the end of each loop."""
    publisher = rospy.Publisher("aerial/sweeps", AerialSweep, queue_size=10)

    def announce(event: rospy.timer.TimerEvent) -> None:
        msg = AerialSweep(started=event.current_real - rospy.Duration(period), coverage=1.0)
        msg.header.stamp = event.current_real
        msg.header.frame_id = "map"
        publisher.publish(msg)

    return rospy.Timer(rospy.Duration(period), announce)


def node_pid(name: str) -> int:
    """The process id of a running node, 0 while it is down (to kill it in restart tests)."""
    try:
        uri = rosgraph.Master("/test").lookupNode(name)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/test")
        return pid if code == 1 else 0
    except (OSError, rosgraph.MasterError, xmlrpc.client.Error):
        return 0


def wait_for(predicate: Callable[[], bool], timeout: float = 10.0, period: float = 0.05) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not rospy.is_shutdown():
        if predicate():
            return True
        time.sleep(period)
    return predicate()


def wait_for_sim(predicate: Callable[[], bool], timeout: float) -> bool:
    """wait_for in simulated time (the twin's /clock), which runs at its own pace."""
    deadline = rospy.get_time() + timeout
    while not rospy.is_shutdown() and rospy.get_time() < deadline:
        if predicate():
            return True
        rospy.sleep(0.5)
    return predicate()


class MemoryClient:
    """Publishes observations and watches change sets and memory diagnostics."""

    def __init__(self) -> None:
        self.aerial = rospy.Publisher("observations/aerial", ObservationArray, queue_size=100)
        self.onboard = rospy.Publisher("observations/onboard", ObservationArray, queue_size=100)
        self.changes: List[MemoryChange] = []
        self.counters: Dict[str, int] = {}
        rospy.Subscriber("memory/changes", MemoryChange, self.changes.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_diagnostics)
        rospy.wait_for_service("memory_server/snapshot", timeout=30.0)
        self.snapshot_proxy = rospy.ServiceProxy("memory_server/snapshot", GetSnapshot)
        wait_for(lambda: self.aerial.get_num_connections() > 0 and
                 self.onboard.get_num_connections() > 0, timeout=10.0)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.endswith("memory"):
                counters = {}
                for kv in status.values:
                    if kv.key.startswith(("accepted", "rejected")):
                        counters[kv.key] = int(kv.value)
                self.counters = counters

    def publish(self, observations: List[Observation], onboard: bool = False) -> None:
        msg = ObservationArray()
        msg.header.stamp = rospy.Time.now()
        msg.observations = observations
        (self.onboard if onboard else self.aerial).publish(msg)

    def rejected(self, reason: str) -> int:
        return self.counters.get("rejected/" + reason, 0)

    def snapshot(self):
        return self.snapshot_proxy().snapshot
