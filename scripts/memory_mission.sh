#!/usr/bin/env bash
# Memory over a long mission (docs/reliability.md, "Memory"): the four-block
# loop's goals repeated for about MINUTES of simulated walking (lockstep,
# `clfnav simulate`, which also writes its CSVs and pictures), run for half of
# that and for all of it, each under /usr/bin/time -v. Prints the peak RSS of
# both and the growth per hour between them. The per-tick histories are
# bounded (core/history.hpp: 2^20 ticks, about 1 h at 300 Hz); the planning
# cycles' and the trajectory's records (5 Hz and 30 Hz) still grow.
#
# Usage: bash scripts/memory_mission.sh [MINUTES] [BUILD_DIR]   (default 120)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
minutes="${1:-120}"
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
half=$((minutes * 30))
full=$((minutes * 60))
read -r rss_h wall_h sim_h ticks_h cycles_h status_h goals_h coll_h < <(measure "$half")
read -r rss_f wall_f sim_f ticks_f cycles_f status_f goals_f coll_f < <(measure "$full")
python3 - << PY
import json
growth = ($rss_f - $rss_h) / 1024.0 / (($sim_f - $sim_h) / 3600.0)
def run(sim, wall, rss, ticks, cycles, status, goals, coll):
    return {"sim_s": sim, "wall_s": wall, "peak_rss_mb": round(rss / 1024.0, 1),
            "reactive_ticks": ticks, "planner_cycles": cycles, "status": status,
            "goals_reached": goals, "collisions": coll}
print(json.dumps({
  "half": run($sim_h, $wall_h, $rss_h, $ticks_h, $cycles_h, "$status_h", $goals_h, $coll_h),
  "full": run($sim_f, $wall_f, $rss_f, $ticks_f, $cycles_f, "$status_f", $goals_f, $coll_f),
  "growth_mb_per_hour": round(growth, 1),
  "growth_bytes_per_tick": round(($rss_f - $rss_h) * 1024.0 / max(1, $ticks_f - $ticks_h), 1)},
  separators=(",", ":")))
PY
