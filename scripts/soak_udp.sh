#!/usr/bin/env bash
# UDP soak test on loopback: `clfnav serve` and `clfnav robot` (authenticated,
# with a fresh key) talk through udp_chaos, which loses 10 % of the datagrams,
# duplicates, reorders and corrupts 3 % each and holds everything for 0.3 s
# every 10 s; the robot's link restarts once (SIGUSR1) half-way. The mission is
# the four-block loop's goals, as many as take at least SECONDS of walking.
# Prints one JSON line (docs/reliability.md, "UDP soak"): datagrams sent,
# received and refused by cause at each end, the faults injected by kind, stop
# commands, unsafe commands (walking commands sent while the newest valid pose
# was older than reactive.max_pose_age: must be 0), whether the mission
# completed and whether the counters account for every fault. Exit 1 when
# any of those fails.
#
# Usage: bash scripts/soak_udp.sh SECONDS [BUILD_DIR] [--seed N] [--plain]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=""
build="$root/build"
seed=1
plain=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seed) seed="$2"; shift 2 ;;
    --plain) plain=1; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    -*) echo "soak_udp.sh: unknown option '$1'" >&2; exit 2 ;;
    *) if [[ -z "$seconds" ]]; then seconds="$1"; else build="$1"; fi; shift ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 20 ]] ||
  { echo "usage: soak_udp.sh SECONDS [BUILD_DIR] [--seed N] [--plain] (SECONDS >= 20)" >&2; exit 2; }

if [[ ! -x "$build/apps/clfnav" || ! -x "$build/tests/udp_chaos" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target clfnav_cli udp_chaos
fi
clfnav="$build/apps/clfnav"
chaos="$build/tests/udp_chaos"
work="$(mktemp -d)"
pids=()  # what may still run at exit (a reaped process leaves the list)
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  rm -rf "$work"
}
reaped() { local keep=(); for p in "${pids[@]}"; do [[ $p == "$1" ]] || keep+=("$p"); done; pids=("${keep[@]}"); }
trap cleanup EXIT

# 19-22 s of walking per goal of the loop, so that the mission lasts at least
# SECONDS; the time limit leaves room for the faults' stops.
goals=$(python3 -c "
import math
loop = [[0, 0], [0, 9], [-14, 9], [-14, 0], [-10, 0]]
n = max(1, math.ceil($seconds / 19.0))
print([loop[i % len(loop)] for i in range(n)])")
cat > "$work/soak.yaml" << EOF
name: soak_four_block_loop
world:
  generator: four_block_loop
start: [-10, 0, 0]
goals: $goals
mission: waypoints
map: {side: 9}
seed: $seed
time_limit: $((seconds * 3 + 60))
EOF

# Four loopback ports in a row below Linux's ephemeral range (32768-60999),
# from a pseudo-random base; a port in use stops the relay or an end at once.
base=$((20000 + (RANDOM % 12000)))
serve_port=$base robot_port=$((base + 1)) chaos_serve=$((base + 2)) chaos_robot=$((base + 3))
key_args=()
if [[ $plain -eq 0 ]]; then
  "$clfnav" keygen "$work/link.key" 2> /dev/null
  key_args=(--key-file "$work/link.key")
fi

# Datagrams the kernel got for a port nobody listened on (Udp NoPorts): what
# the relay forwards to an end that has already stopped (or not yet bound).
no_ports() { awk '/^Udp: [0-9]/ { print $3 }' /proc/net/snmp 2> /dev/null || echo 0; }
no_ports_before=$(no_ports)
"$chaos" --serve-side 127.0.0.1:$chaos_serve --serve 127.0.0.1:$serve_port \
  --robot-side 127.0.0.1:$chaos_robot --robot 127.0.0.1:$robot_port --seed "$seed" \
  --report "$work/chaos.json" 2> "$work/chaos.err" &
chaos_pid=$!; pids+=("$chaos_pid")
sleep 0.3  # the relay is bound before anything is sent to it
if ! kill -0 "$chaos_pid" 2> /dev/null; then
  echo "soak_udp.sh: the relay did not start:" >&2; cat "$work/chaos.err" >&2; exit 1
fi
"$clfnav" robot "$work/soak.yaml" --bind 127.0.0.1:$robot_port --peer 127.0.0.1:$chaos_robot \
  "${key_args[@]}" --out "$work/robot" > /dev/null 2> "$work/robot.err" &
robot_pid=$!; pids+=("$robot_pid")
sleep 0.5
start=$(date +%s.%N)
"$clfnav" serve "$work/soak.yaml" --bind 127.0.0.1:$serve_port --peer 127.0.0.1:$chaos_serve \
  "${key_args[@]}" --out "$work/serve" > /dev/null 2> "$work/serve.err" &
serve_pid=$!; pids+=("$serve_pid")

# One restart of the robot's link half-way, between two delay spikes (only
# while the robot's process is this script's child: a reused pid is not hit).
( sleep "$(python3 -c "print(max(3.0, 10.0 * round($seconds / 20.0) - 4.5))")"
  if [[ "$(ps -o ppid= -p "$robot_pid" 2> /dev/null | tr -d ' ')" == "$$" ]]; then
    kill -USR1 "$robot_pid" 2> /dev/null || true
  fi ) &
restart_pid=$!; pids+=("$restart_pid")

serve_status=0
wait "$serve_pid" || serve_status=$?
reaped "$serve_pid"
robot_status=0
for _ in $(seq 100); do kill -0 "$robot_pid" 2> /dev/null || break; sleep 0.1; done
kill -INT "$robot_pid" 2> /dev/null || true
wait "$robot_pid" || robot_status=$?
reaped "$robot_pid"
end=$(date +%s.%N)
kill -TERM "$chaos_pid" 2> /dev/null || true
wait "$chaos_pid" || true
reaped "$chaos_pid"
kill "$restart_pid" 2> /dev/null || true
wait "$restart_pid" 2> /dev/null || true
reaped "$restart_pid"

for f in serve/summary.json robot/summary.json chaos.json; do
  if [[ ! -s "$work/$f" ]]; then
    echo "soak_udp.sh: no $f; the ends said:" >&2
    cat "$work/serve.err" "$work/robot.err" "$work/chaos.err" >&2
    exit 1
  fi
done
no_ports_after=$(no_ports)
python3 "$root/scripts/soak_report.py" "$work/serve/summary.json" "$work/robot/summary.json" \
  "$work/chaos.json" --wall "$(python3 -c "print($end - $start)")" --serve-status "$serve_status" \
  --closed-port $((no_ports_after - no_ports_before)) \
  --robot-status "$robot_status" --authenticated $((1 - plain))
