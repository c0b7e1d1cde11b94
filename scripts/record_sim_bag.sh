#!/usr/bin/env bash
# Record the small bag that test/replay.test plays: one simulated mission at 3 m/s with the
# inputs of memory_server and planner (tf, observations, executed outcomes).
# Usage: bash scripts/record_sim_bag.sh [OUT.bag]   (from a sourced, built workspace)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$root/test/bags/sim_mission.bag}
mkdir -p "$(dirname "$out")"
export PATH=/usr/bin:$PATH
roslaunch adm sim.launch robot_speed:=3.0 record:="$out"
rosbag info "$out"
