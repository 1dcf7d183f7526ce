#!/usr/bin/env bash
# Memory over a long mission (docs/reliability.md, "Memory"): the four-block
# loop's goals repeated for about MINUTES of simulated walking (lockstep,
# `clfnav simulate`), run for a quarter of that and for all of it, each under
# /usr/bin/time -v. Prints the peak RSS of both and the growth per hour
# between them, with what the run records (trajectory samples, commands,
# planning cycles), whose history is what grows.
#
# Usage: bash scripts/memory_mission.sh [MINUTES] [BUILD_DIR]   (default 60)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
minutes="${1:-60}"
build="${2:-$root/build}"
[[ -x "$build/apps/clfnav" ]] || { echo "memory_mission.sh: build $build first" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "memory_mission.sh: needs /usr/bin/time (Debian package time)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mission() {  # $1: seconds of walking -> scenario file
  python3 - "$1" "$work/mission_$1.yaml" << 'PY'
import math, sys
seconds, out = float(sys.argv[1]), sys.argv[2]
loop = [[0, 0], [0, 9], [-14, 9], [-14, 0], [-10, 0]]
n = max(1, math.ceil(seconds / 22.0))
open(out, "w").write(f"""name: long_four_block_loop
world: {{generator: four_block_loop}}
start: [-10, 0, 0]
goals: {[loop[i % len(loop)] for i in range(n)]}
mission: waypoints
map: {{side: 9}}
seed: 32
time_limit: {seconds * 2 + 60}
""")
PY
  echo "$work/mission_$1.yaml"
}
measure() {  # $1: seconds -> "rss_kb wall_s sim_s samples commands cycles status"
  local scen out
  scen=$(mission "$1")
  out="$work/run_$1"
  /usr/bin/time -v "$build/apps/clfnav" simulate "$scen" --out "$out" --quiet > /dev/null 2> "$out.time" || true
  python3 - "$out/summary.json" "$out.time" << 'PY'
import json, re, sys
d = json.load(open(sys.argv[1]))
t = open(sys.argv[2]).read()
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", t).group(1)
parts = [float(x) for x in wall.split(":")]
wall_s = sum(v * 60 ** (len(parts) - 1 - i) for i, v in enumerate(parts))
print(rss, round(wall_s, 1), round(d["time_s"], 1), d["reactive_ticks"], d["planner_cycles"],
      d["status"], d["goals_reached"], d["collisions"])
PY
}
quarter=$((minutes * 15))
full=$((minutes * 60))
read -r rss_q wall_q sim_q ticks_q cycles_q status_q goals_q coll_q < <(measure "$quarter")
read -r rss_f wall_f sim_f ticks_f cycles_f status_f goals_f coll_f < <(measure "$full")
python3 - << PY
import json
growth = ($rss_f - $rss_q) / 1024.0 / (($sim_f - $sim_q) / 3600.0)
print(json.dumps({
  "quarter": {"sim_s": $sim_q, "wall_s": $wall_q, "peak_rss_mb": round($rss_q / 1024.0, 1),
              "reactive_ticks": $ticks_q, "planner_cycles": $cycles_q, "status": "$status_q",
              "goals_reached": $goals_q, "collisions": $coll_q},
  "full": {"sim_s": $sim_f, "wall_s": $wall_f, "peak_rss_mb": round($rss_f / 1024.0, 1),
           "reactive_ticks": $ticks_f, "planner_cycles": $cycles_f, "status": "$status_f",
           "goals_reached": $goals_f, "collisions": $coll_f},
  "growth_mb_per_hour": round(growth, 1),
  "growth_bytes_per_tick": round(($rss_f - $rss_q) * 1024.0 / max(1, $ticks_f - $ticks_q), 1)},
  separators=(",", ":")))
PY
