"""Seeded random twin worlds, ROS-free: the arena, bins and drone of a base mission
(config/twin/mission.yaml) with 3-8 cans of the two classes, standing or lying, 0-3 pushes,
0-3 pillars and 0-2 distractor cups, placed collision-free and reachable by the robot.

`generate_world(seed, base, statics)` returns a mission dict in the format of
config/twin/mission.yaml; bullet_world builds it with `~world_seed`, so that any seed can be
replayed: `roslaunch adm twin.launch world_seed:=17`."""
from __future__ import annotations

import math
import random
from collections import deque
from typing import List, Optional, Sequence, Set, Tuple

CLASSES = ("red_can", "blue_can")
ROBOT_RADIUS = 0.22      # m: the twin's footprint_radius (0.2) and a margin
CELL = 0.05              # m: the reachability grid, as the twin's map
CAN_SPACING = 0.5        # m between objects on the floor: room for the base beside each
WALL_MARGIN = 0.4        # m from a can to a wall: the base stands between them otherwise
PILLAR_CLEARANCE = 0.6   # m from a pillar's centre to a can, the start or another pillar
START_CLEARANCE = 0.5    # m around the robot's start
BIN_CLEARANCE = 0.75     # m around a bin's centre: its standoff and the way in
GRASP_STANDOFF = 0.45    # m: the robot stands about this far from a can to pick it up
PUSH_RANGE = (0.3, 0.6)  # m a push moves a can
PUSH_TIMES = (15.0, 90.0)  # s of simulated time


def _free_cells(arena: Sequence[float], pillars: List[Tuple[float, float, float]],
                bins: List[Tuple[float, float]], bin_half: float) -> Tuple[Set[Tuple[int, int]], float, float]:
    """The cells whose centre the robot's centre may occupy: inside the walls and clear of
    pillars and bins by ROBOT_RADIUS."""
    x0, y0, x1, y1 = arena
    free = set()
    nx, ny = int(round((x1 - x0) / CELL)), int(round((y1 - y0) / CELL))
    for i in range(nx):
        for j in range(ny):
            x, y = x0 + (i + 0.5) * CELL, y0 + (j + 0.5) * CELL
            if min(x - x0, x1 - x, y - y0, y1 - y) < ROBOT_RADIUS:
                continue
            if any(max(abs(x - px), abs(y - py)) < half + ROBOT_RADIUS for px, py, half in pillars):
                continue
            if any(max(abs(x - bx), abs(y - by)) < bin_half + ROBOT_RADIUS for bx, by in bins):
                continue
            free.add((i, j))
    return free, x0, y0


def reachable_from(start: Tuple[float, float], arena: Sequence[float],
                   pillars: List[Tuple[float, float, float]], bins: List[Tuple[float, float]],
                   bin_half: float) -> Tuple[Set[Tuple[int, int]], float, float]:
    """The free cells connected to the start (4-neighbour flood fill)."""
    free, x0, y0 = _free_cells(arena, pillars, bins, bin_half)
    first = (int((start[0] - x0) / CELL), int((start[1] - y0) / CELL))
    if first not in free:
        return set(), x0, y0
    seen, todo = {first}, deque([first])
    while todo:
        i, j = todo.popleft()
        for n in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if n in free and n not in seen:
                seen.add(n)
                todo.append(n)
    return seen, x0, y0


def reachable_near(point: Tuple[float, float], distance: float, cells: Set[Tuple[int, int]],
                   x0: float, y0: float) -> bool:
    """Some reachable cell lies within `distance` of `point`."""
    px, py = point
    reach = int(math.ceil(distance / CELL)) + 1
    ci, cj = int((px - x0) / CELL), int((py - y0) / CELL)
    for i in range(ci - reach, ci + reach + 1):
        for j in range(cj - reach, cj + reach + 1):
            if (i, j) in cells and math.hypot(x0 + (i + 0.5) * CELL - px,
                                              y0 + (j + 0.5) * CELL - py) <= distance:
                return True
    return False


def _clear(point: Tuple[float, float], others: List[Tuple[float, float]], spacing: float) -> bool:
    return all(math.hypot(point[0] - ox, point[1] - oy) >= spacing for ox, oy in others)


def generate_world(seed: int, base: dict, statics: dict, bin_half: float = 0.15) -> dict:
    """A mission dict for bullet_world: `base`'s arena, start and drone; the seed's objects.
    Deterministic for a seed; raises RuntimeError if no valid world comes in 200 tries."""
    rng = random.Random(seed)
    arena = [float(v) for v in base["arena"]]
    x0, y0, x1, y1 = arena
    start = (float(base["robot_start"][0]), float(base["robot_start"][1]))
    bins = [(float(s["position"][0]), float(s["position"][1])) for s in statics["stations"]]
    for _attempt in range(200):
        world = _try_world(rng, arena, start, bins, bin_half)
        if world is not None:
            cans, pillars, pushes = world
            break
    else:
        raise RuntimeError(f"seed {seed}: no valid world in 200 tries")
    mission = {
        "arena": arena,
        "robot_start": list(base["robot_start"]),
        "cans": cans,
        "relocations": pushes,
        "obstacles": [list(p) for p in pillars],
        "drone": base["drone"],
        "synthetic": {
            # Revealed in the drone's first loop, one every 4 s, in a seeded order.
            "reveal_at": {c["name"]: 4.0 * i for i, c in enumerate(
                rng.sample([c for c in cans if c["class"] in CLASSES], k=sum(
                    1 for c in cans if c["class"] in CLASSES)))},
            "sensors": dict(base.get("synthetic", {}).get("sensors", {})),
        },
        "world_seed": seed,
    }
    return mission


def _try_world(rng: random.Random, arena: List[float], start: Tuple[float, float],
               bins: List[Tuple[float, float]], bin_half: float) -> Optional[tuple]:
    x0, y0, x1, y1 = arena
    pillars: List[Tuple[float, float, float]] = []
    for _ in range(rng.randint(0, 3)):
        for _try in range(50):
            p = (round(rng.uniform(x0 + 0.6, x1 - 0.6), 2), round(rng.uniform(y0 + 0.6, y1 - 0.6), 2))
            if (_clear(p, [start], PILLAR_CLEARANCE) and _clear(p, bins, BIN_CLEARANCE)
                    and _clear(p, [(q[0], q[1]) for q in pillars], PILLAR_CLEARANCE + 0.2)):
                pillars.append((p[0], p[1], 0.1))
                break
    cells, gx0, gy0 = reachable_from(start, arena, pillars, bins, bin_half)
    if not all(reachable_near(b, 0.5, cells, gx0, gy0) for b in bins):
        return None
    taken: List[Tuple[float, float]] = []
    pillar_centres = [(q[0], q[1]) for q in pillars]

    def floor_spot_ok(p: Tuple[float, float], others: List[Tuple[float, float]]) -> bool:
        """Where a can may stand: clear of the other objects, the start, the bins and the
        pillars, and reachable for a grasp (the wall margin is the caller's)."""
        return (_clear(p, others, CAN_SPACING) and _clear(p, [start], START_CLEARANCE)
                and _clear(p, bins, BIN_CLEARANCE)
                and _clear(p, pillar_centres, PILLAR_CLEARANCE)
                and reachable_near(p, GRASP_STANDOFF, cells, gx0, gy0))

    def place() -> Optional[Tuple[float, float]]:
        for _try in range(100):
            p = (round(rng.uniform(x0 + WALL_MARGIN, x1 - WALL_MARGIN), 2),
                 round(rng.uniform(y0 + WALL_MARGIN, y1 - WALL_MARGIN), 2))
            if floor_spot_ok(p, taken):
                return p
        return None

    cans = []
    n_cans = rng.randint(3, 8)
    classes = [CLASSES[i % 2] for i in range(n_cans)]  # both classes whenever there are two
    rng.shuffle(classes)
    for i, cls in enumerate(classes):
        p = place()
        if p is None:
            return None
        taken.append(p)
        can = {"name": f"c{i + 1}", "class": cls, "position": list(p)}
        if rng.random() < 0.3:
            can.update(lying=True, yaw=round(rng.uniform(-math.pi, math.pi), 2))
        cans.append(can)
    for k in range(rng.randint(0, 2)):
        p = place()
        if p is None:
            return None
        taken.append(p)
        cans.append({"name": f"cup{k + 1}", "class": "brown_cup", "position": list(p)})
    pushes = []
    standing = [c for c in cans[:n_cans] if not c.get("lying")]
    for can in rng.sample(standing, k=min(len(standing), rng.randint(0, 3))):
        others = [tuple(c["position"]) for c in cans if c is not can] + \
            [tuple(r["to"]) for r in pushes]
        for _try in range(50):
            distance, heading = rng.uniform(*PUSH_RANGE), rng.uniform(-math.pi, math.pi)
            p = (round(can["position"][0] + distance * math.cos(heading), 2),
                 round(can["position"][1] + distance * math.sin(heading), 2))
            if (x0 + WALL_MARGIN <= p[0] <= x1 - WALL_MARGIN
                    and y0 + WALL_MARGIN <= p[1] <= y1 - WALL_MARGIN and floor_spot_ok(p, others)):
                pushes.append({"at": round(rng.uniform(*PUSH_TIMES), 1), "name": can["name"],
                               "to": list(p)})
                break
    pushes.sort(key=lambda r: r["at"])
    return cans, pillars, pushes

