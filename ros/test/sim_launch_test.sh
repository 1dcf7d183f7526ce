#!/usr/bin/env bash
# The complete demo as a test: roslaunch ros/launch/sim.launch on a scenario
# (the simulated ALIP biped and clfnav_node as move_base), a plain Python
# actionlib client (ros/scripts/send_goal.py) sends the scenario's goal and
# must get SUCCEEDED; the biped must not have collided.
# Usage: PACKAGE_DIR SOURCE_DIR SCENARIO WORKDIR
set -euo pipefail
package="$1"
source="$2"
scenario="$3"
work="$4"
rm -rf "$work"
mkdir -p "$work"
port=$((12511 + ($$ % 500)))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work"
export ROS_PACKAGE_PATH="$package"
export PATH="/usr/bin:$PATH"
cd "$source"
roslaunch -p "$port" ros/launch/sim.launch scenario:="$scenario" > "$work/launch.log" 2>&1 &
launch=$!
cleanup() {
  kill -INT "$launch" 2>/dev/null || true
  for _ in $(seq 1 20); do kill -0 "$launch" 2>/dev/null || break; sleep 0.5; done
  kill -9 "$launch" 2>/dev/null || true
}
trap cleanup EXIT
status=0
timeout 400 /usr/bin/python3 ros/scripts/send_goal.py --scenario-goal --timeout 300 \
  > "$work/goal.log" 2>&1 || status=$?
cat "$work/goal.log"
summary=$(timeout 10 rostopic echo -n1 /clfnav_sim/summary 2>/dev/null | head -1 || true)
echo "biped: $summary"
if [[ $status -ne 0 ]]; then
  grep -v "^ \* " "$work/launch.log" | tail -30
  echo "FAIL: the goal did not succeed"
  exit 1
fi
[[ "$summary" == *" 0 collisions"* ]] || { echo "FAIL: the biped collided"; exit 1; }
echo "sim.launch walked $scenario to its goal"
