#!/usr/bin/env bash
# `clfnav serve` and `clfnav robot` complete a scenario as two processes
# over loopback UDP (the paper's planner / whole-body-simulator split).
# Usage: serve_robot_test.sh CLFNAV SCENARIO WORKDIR
set -euo pipefail
clfnav="$1"
scenario="$2"
work="$3"
rm -rf "$work"
mkdir -p "$work"
# Two ports from a range that the tests do not share.
base=$((20000 + ($$ % 20000) * 2))
robot_port=$base
serve_port=$((base + 1))
"$clfnav" robot "$scenario" --bind "127.0.0.1:$robot_port" --peer "127.0.0.1:$serve_port" \
  --out "$work/robot" > "$work/robot.out" 2> "$work/robot.err" &
robot=$!
trap 'kill $robot 2>/dev/null || true' EXIT
status=0
timeout 300 "$clfnav" serve "$scenario" --bind "127.0.0.1:$serve_port" \
  --peer "127.0.0.1:$robot_port" --out "$work/serve" > "$work/serve.out" 2> "$work/serve.err" ||
  status=$?
robot_status=0
timeout 30 tail --pid=$robot -f /dev/null || true
wait $robot || robot_status=$?
cat "$work/serve.err" "$work/robot.err"
echo "serve: $(cat "$work/serve.out")"
echo "robot: $(cat "$work/robot.out")"
fail() { echo "FAIL: $*"; exit 1; }
[[ $status -eq 0 ]] || fail "serve exited with $status"
[[ $robot_status -eq 0 ]] || fail "robot exited with $robot_status"
grep -q '"status":"completed"' "$work/serve.out" || fail "serve did not complete the mission"
grep -q '"status":"completed"' "$work/robot.out" || fail "robot did not reach the goals"
grep -q '"collisions":0' "$work/robot.out" || fail "the robot collided"
grep -q '"refused_total":0' "$work/serve.out" || fail "serve refused packets on a clean link"
grep -q '"refused_total":0' "$work/robot.out" || fail "robot refused packets on a clean link"
[[ -f "$work/serve/summary.json" && -f "$work/robot/summary.json" ]] || fail "summary.json missing"
# Both ends write the run record (docs/run_record.md), each with its end of the link.
grep -q '"mode":"realtime"' "$work/serve.out" || fail "serve's record is not a real-time one"
grep -q '"end":"serve"' "$work/serve.out" || fail "serve's record lacks its link end"
grep -q '"end":"robot"' "$work/robot.out" || fail "robot's record lacks its link end"
grep -q '"distance_travelled_m":null' "$work/serve.out" || fail "serve cannot see the true path"
echo "serve and robot completed the scenario over loopback"
