#!/usr/bin/env bash
# Overload: the real-time runner (`clfnav simulate --realtime`) on one
# scenario while 0, 2, 4 and 8 busy processes (plain shell loops at the same
# priority) compete for the CPU. Prints a Markdown table per load: mission
# status, reactive ticks, missed deadlines (ticks that started a whole period
# late), tick start lateness (median, p99), planner cycles and the cycles
# skipped after an overrun, stop commands and collisions (docs/reliability.md,
# "Overload").
#
# Usage: bash scripts/overload.sh [SCENARIO] [BUILD_DIR] [LOADS...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scenario="${1:-$root/scenarios/indoor_cluttered_a.yaml}"
build="${2:-$root/build}"
shift $(( $# > 2 ? 2 : $# ))
loads=("$@")
[[ ${#loads[@]} -gt 0 ]] || loads=(0 2 4 8)
[[ -x "$build/apps/clfnav" ]] || { echo "overload.sh: build $build first" >&2; exit 2; }
work="$(mktemp -d)"
busy=()
stop_busy() { for p in "${busy[@]}"; do kill "$p" 2> /dev/null || true; done; busy=(); }
trap 'stop_busy; rm -rf "$work"' EXIT

echo "| busy processes | status | ticks | missed deadlines | lateness median / p99 [us] | planner cycles | skipped cycles | stop commands | collisions |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for n in "${loads[@]}"; do
  for _ in $(seq "$n"); do
    bash -c 'while :; do :; done' &
    busy+=("$!")
  done
  "$build/apps/clfnav" simulate "$scenario" --realtime --quiet --out "$work/load$n" > /dev/null 2>&1 || true
  stop_busy
  python3 - "$work/load$n/summary.json" "$n" << 'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
j = d["reactive_jitter_us"] or {}
print(f"| {sys.argv[2]} | {d['status']} | {d['reactive_ticks']} | {d['reactive_missed_deadlines']} | "
      f"{j.get('median', float('nan')):.0f} / {j.get('p99', float('nan')):.0f} | {d['planner_cycles']} | "
      f"{d['planner_skipped_cycles']} | {d['stop_commands']} | {d['collisions']} |")
EOF
done
