#!/usr/bin/env bash
# Installs the dependencies, builds clfnav and runs the demo: the paper's
# Fig. 5 and Fig. 6 closed-loop families, the Wave Field's map layers, a
# CLF-RRT* plan in the cluttered lab, and a simulated walk across the Wave
# Field (run.png, commands.png), as PNG files (paths printed).
# Usage: bash scripts/demo.sh [output-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/demo}"
build="$root/build"
bash "$root/scripts/install_deps.sh"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build "$build" --parallel --target clfnav_cli
"$build/apps/clfnav" steer --figure 5 --out "$out"
"$build/apps/clfnav" steer --figure 6 --out "$out"
"$build/apps/clfnav" steer --pose -6,-3,2.5 --target 0,0 --model alip \
  --csv "$out/steer_alip.csv" --png "$out/steer_alip.png" 2>/dev/null
echo "$out/steer_alip.png"
"$build/apps/clfnav" map "$root/scenarios/wave_field.yaml" --png "$out/wave_field_map.png" --pose 5,10,0
"$build/apps/clfnav" plan "$root/scenarios/indoor_cluttered_a.yaml" --iterations 20000 \
  --png "$out/plan_indoor.png" --json "$out/plan_indoor.json" >/dev/null
echo "$out/plan_indoor.png"
# The reactive planning system walking the ALIP biped across the Wave Field.
"$build/apps/clfnav" simulate "$root/scenarios/wave_field.yaml" --animate --out "$out/wave_field_run"
