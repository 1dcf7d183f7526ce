#!/usr/bin/env bash
# clfnav_node as move_base (tf2 poses, the move_base action, move_base_simple/goal)
# against ros/test/move_base_sim.py on a real roscore on loopback; the cases are
# in ros/test/move_base_client_test.py. Usage: NODE TESTDIR WORKDIR
set -euo pipefail
node="$1"
here="$2"
work="$3"
rm -rf "$work"
mkdir -p "$work/ros_home"
port=$((11911 + ($$ % 500)))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work/ros_home"
export PATH="/usr/bin:$PATH"  # roscore and rospy live with Debian's python3
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
roscore -p "$port" > "$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do
  if rosparam list > /dev/null 2>&1; then break; fi
  sleep 0.5
done
rosparam list > /dev/null || { cat "$work/roscore.log"; echo "FAIL: roscore did not start"; exit 1; }
/usr/bin/python3 "$here/move_base_sim.py" > "$work/sim.log" 2>&1 &
sim=$!
pids+=($sim)
"$node" __name:=move_base > "$work/node.log" 2>&1 &
pids+=($!)
status=0
timeout 400 /usr/bin/python3 "$here/move_base_client_test.py" > "$work/client.log" 2>&1 || status=$?
cat "$work/client.log"
kill -INT "$sim" 2>/dev/null || true
wait "$sim" || status=1
cat "$work/sim.log" | grep -v "^\[INFO\]" || true
if [[ $status -ne 0 ]]; then
  echo "FAIL: see the node's log:"
  tail -40 "$work/node.log"
  exit 1
fi
echo "clfnav_node answered as move_base in every case"
