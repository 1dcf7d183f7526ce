#!/usr/bin/env bash
# clfnav_node as move_base (tf2 poses, the move_base action, move_base_simple/goal)
# against ros/test/move_base_sim.py on a real roscore on loopback; the cases are
# in ros/test/move_base_client_test.py. Usage: NODE TESTDIR WORKDIR
set -euo pipefail
node="$1" here="$2" work="$3"
source "$here/roscore.sh"
begin_ros_test "$work" 11911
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
