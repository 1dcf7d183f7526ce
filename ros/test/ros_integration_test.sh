#!/usr/bin/env bash
# clfnav_node against a small simulated robot node on a real roscore on
# loopback; the run is recorded with rosbag. Usage: NODE TESTDIR WORKDIR
set -euo pipefail
node="$1" here="$2" work="$3"
source "$here/roscore.sh"
begin_ros_test "$work" 11411
# Parameters with the scenario files' names, on the parameter server.
rosparam set /clfnav/reactive/max_pose_age 0.2
rosparam set /clfnav/planner/kappa 1.5
"$node" __name:=clfnav _pose_source:=odom > "$work/node.log" 2>&1 &
pids+=($!)
rosbag record -O "$work/run.bag" /cmd_vel /odom /clfnav/local_plan /clfnav/mission_status __name:=recorder > "$work/rosbag.log" 2>&1 &
recorder=$!
pids+=($recorder)
status=0
timeout 150 /usr/bin/python3 "$here/sim_robot.py" > "$work/sim.log" 2>&1 || status=$?
kill -INT "$recorder" 2>/dev/null || true
sleep 2
cat "$work/sim.log"
grep -E "clfnav:" "$work/node.log" | head -20 || true
[[ $status -eq 0 ]] || { echo "FAIL: the simulated robot did not reach the goal"; cat "$work/node.log"; exit 1; }
rosbag info "$work/run.bag" > "$work/bag_info.txt"
grep -q "/cmd_vel" "$work/bag_info.txt" || { cat "$work/bag_info.txt"; echo "FAIL: no cmd_vel in the bag"; exit 1; }
echo "clfnav_node drove the simulated robot to the goal; run recorded in $work/run.bag"
