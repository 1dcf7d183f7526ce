#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for a
# bounded time on a scratch copy of its seed corpus.
# Usage: bash scripts/fuzz.sh [seconds-per-target] [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-15}"
build="${2:-$root/build-fuzz}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCLFNAV_SANITIZE=address,undefined -DCLFNAV_BUILD_FUZZERS=ON -DCLFNAV_BUILD_TESTS=OFF \
  -DCLFNAV_BUILD_BENCHMARKS=OFF -DCLFNAV_BUILD_APPS=OFF
cmake --build "$build" --parallel
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for target in pgm png ros_yaml movingai_map movingai_scen csv scenario wire; do
  mkdir -p "$work/$target"
  cp "$root/fuzz/corpus/$target/"* "$work/$target/"
  echo "== fuzz_$target for ${seconds}s"
  status=0
  (cd "$work" && "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -rss_limit_mb=2048 \
     -max_len=65536 -print_final_stats=1 "$work/$target") > "$work/$target.log" 2>&1 || status=$?
  grep -E "^stat::(number_of_executed_units|new_units_added)" "$work/$target.log" || true
  if [[ $status -ne 0 ]]; then
    tail -40 "$work/$target.log"
    echo "fuzz_$target failed (status $status)"
    exit 1
  fi
done
