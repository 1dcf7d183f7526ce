#!/usr/bin/env bash
# `clfnav serve` and `clfnav robot` complete a scenario as two processes
# over loopback UDP (the paper's planner / whole-body-simulator split).
# With "key", both ends authenticate every packet with a key from
# `clfnav keygen` (docs/wire.md, version 2), after checking that a key file
# others can read is refused.
# Usage: serve_robot_test.sh CLFNAV SCENARIO WORKDIR [key]
set -euo pipefail
clfnav="$1"
scenario="$2"
work="$3"
mode="${4:-plain}"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
key_args=()
if [[ $mode == key ]]; then
  "$clfnav" keygen "$work/key" 2> "$work/keygen.err" || fail "keygen failed: $(cat "$work/keygen.err")"
  [[ $(stat -c %a "$work/key") == 600 ]] || fail "keygen wrote mode $(stat -c %a "$work/key")"
  status=0
  "$clfnav" keygen "$work/key" 2> "$work/keygen2.err" || status=$?
  [[ $status -eq 2 ]] || fail "keygen overwrote a key (exit $status)"
  cp "$work/key" "$work/loose_key"
  chmod 644 "$work/loose_key"
  status=0
  "$clfnav" serve "$scenario" --key-file "$work/loose_key" > /dev/null 2> "$work/loose.err" ||
    status=$?
  [[ $status -eq 2 ]] || fail "serve started with a key file others can read (exit $status)"
  grep -q "readable or writable by group or others" "$work/loose.err" ||
    fail "no clear error for a loose key file: $(cat "$work/loose.err")"
  key_args=(--key-file "$work/key")
fi
# Two ports from a range that the tests do not share.
base=$((20000 + ($$ % 20000) * 2))
robot_port=$base
serve_port=$((base + 1))
"$clfnav" robot "$scenario" --bind "127.0.0.1:$robot_port" --peer "127.0.0.1:$serve_port" \
  "${key_args[@]}" --out "$work/robot" > "$work/robot.out" 2> "$work/robot.err" &
robot=$!
trap 'kill $robot 2>/dev/null || true' EXIT
status=0
timeout 300 "$clfnav" serve "$scenario" --bind "127.0.0.1:$serve_port" \
  --peer "127.0.0.1:$robot_port" "${key_args[@]}" --out "$work/serve" > "$work/serve.out" 2> "$work/serve.err" ||
  status=$?
robot_status=0
timeout 30 tail --pid=$robot -f /dev/null || true
wait $robot || robot_status=$?
cat "$work/serve.err" "$work/robot.err"
echo "serve: $(cat "$work/serve.out")"
echo "robot: $(cat "$work/robot.out")"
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
grep -q "\"peer\":\"127.0.0.1:$robot_port\"" "$work/serve.out" || fail "serve's record lacks its peer"
if [[ $mode == key ]]; then
  grep -q '"authenticated":true' "$work/serve.out" || fail "serve did not authenticate"
  grep -q '"authenticated":true' "$work/robot.out" || fail "robot did not authenticate"
  grep -q '"tag":0' "$work/serve.out" || fail "serve refused tags with the same key"
else
  grep -q '"authenticated":false' "$work/serve.out" || fail "serve's record misreports the key"
fi
echo "serve and robot completed the scenario over loopback ($mode)"
