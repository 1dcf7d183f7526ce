#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each one, either
# for a time or for a number of executions, on a scratch copy of its committed
# corpus (fuzz/corpus/TARGET). With --keep, the units that add coverage are
# merged back into the committed corpus (libFuzzer -merge=1: the committed
# files stay, only new coverage is added). Every target's figures go to one
# JSON line each in --report (default: none), and a summary table to stdout.
#
# Usage:
#   bash scripts/fuzz.sh [SECONDS [BUILD_DIR]]              (CI: a short run)
#   bash scripts/fuzz.sh --time SECONDS | --runs N [--keep] [--targets "a b"]
#                        [--build DIR] [--report FILE] [--jobs J] [--timeout S]
#                        [--sanitize LIST]
# --sanitize (default address,undefined) is the build's -fsanitize list;
# `undefined` alone runs about 3x faster for the slowest targets' long
# campaigns (memory errors then show only as crashes); its default build
# folder is build-fuzz-undefined.
# Exit status: 1 if any target found a crash, a leak, a timeout or ran out of
# memory (its reproducer is kept in the work folder, whose path is printed).
# --timeout (default 60 s) is wall-clock time for one input: on a busy machine
# a 10 s limit reports the scheduler, not the parser (the slowest input of
# the first campaign ran in 25 ms alone).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=15
runs=""
keep=0
targets="pgm png ros_yaml movingai_map movingai_scen csv scenario wire"
build="$root/build-fuzz"
report=""
jobs=1
timeout=60
sanitize=address,undefined
build_given=0
positional=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --time) seconds="$2"; runs=""; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --targets) targets="$2"; shift 2 ;;
    --build) build="$2"; build_given=1; shift 2 ;;
    --sanitize) sanitize="$2"; shift 2 ;;
    --report) report="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) positional+=("$1"); shift ;;
  esac
done
if [[ ${#positional[@]} -ge 1 ]]; then seconds="${positional[0]}"; fi
if [[ ${#positional[@]} -ge 2 ]]; then build="${positional[1]}"; build_given=1; fi
if [[ $build_given -eq 0 && "$sanitize" != address,undefined ]]; then
  build="$root/build-fuzz-${sanitize//,/-}"
fi
if [[ ${#positional[@]} -ge 3 ]]; then echo "fuzz.sh: too many arguments" >&2; exit 2; fi
number='^[0-9]+$'
[[ "$seconds" =~ $number ]] || { echo "fuzz.sh: --time must be a whole number of seconds" >&2; exit 2; }
[[ -z "$runs" || "$runs" =~ $number ]] || { echo "fuzz.sh: --runs must be a whole number" >&2; exit 2; }
[[ "$jobs" =~ $number && "$jobs" -ge 1 ]] || { echo "fuzz.sh: --jobs must be >= 1" >&2; exit 2; }
[[ "$timeout" =~ $number && "$timeout" -ge 1 ]] || { echo "fuzz.sh: --timeout must be >= 1" >&2; exit 2; }

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCLFNAV_SANITIZE="$sanitize" -DCLFNAV_BUILD_FUZZERS=ON -DCLFNAV_BUILD_TESTS=OFF \
  -DCLFNAV_BUILD_BENCHMARKS=OFF -DCLFNAV_BUILD_APPS=OFF > /dev/null
cmake --build "$build" --parallel

work="$(mktemp -d)"
failed=0
cleanup() { if [[ $failed -eq 0 ]]; then rm -rf "$work"; fi; }
trap cleanup EXIT
if [[ -n "$report" ]]; then : > "$report"; fi

# One target: run, then read libFuzzer's final statistics from its log.
fuzz_one() {
  local target="$1" log="$work/$1.log" status=0 limit
  mkdir -p "$work/$target"
  cp "$root/fuzz/corpus/$target/"* "$work/$target/" 2> /dev/null || true
  if [[ -n "$runs" ]]; then limit="-runs=$runs"; else limit="-max_total_time=$seconds"; fi
  echo "== fuzz_$target ($limit)"
  local start end
  start=$(date +%s)
  (cd "$work" && "$build/fuzz/fuzz_$target" "$limit" -rss_limit_mb=2048 -timeout="$timeout" \
     -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/$target-" "$work/$target") \
     > "$log" 2>&1 || status=$?
  end=$(date +%s)
  echo "$status" > "$work/$target.status"
  echo "$((end - start))" > "$work/$target.seconds"
}

# Each gives nothing (not a failure) when the log has no such line, e.g. for
# a seed that crashes before libFuzzer's first report.
stat_of() { { grep -E "^stat::$2:" "$work/$1.log" || true; } | awk '{print $2}' | tail -1; }
# Coverage is the last "cov:" of the log (edges), "ft:" the features.
last_field() { { grep -oE " $2: [0-9]+" "$work/$1.log" || true; } | tail -1 | awk '{print $2}'; }

running=0
for target in $targets; do
  [[ -x "$build/fuzz/fuzz_$target" ]] || { echo "fuzz.sh: no target fuzz_$target" >&2; exit 2; }
  fuzz_one "$target" &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then wait -n || true; running=$((running - 1)); fi
done
wait

printf '%-14s %12s %9s %7s %7s %7s %7s %8s %s\n' target executions exec/s cov ft corpus new rss_mb result
for target in $targets; do
  status=$(cat "$work/$target.status" 2> /dev/null || echo 1)
  execs=$(stat_of "$target" number_of_executed_units); execs=${execs:-0}
  rate=$(stat_of "$target" average_exec_per_sec); rate=${rate:-0}
  rss=$(stat_of "$target" peak_rss_mb); rss=${rss:-0}
  added=$(stat_of "$target" new_units_added); added=${added:-0}
  cov=$(last_field "$target" cov); cov=${cov:-0}
  ft=$(last_field "$target" ft); ft=${ft:-0}
  corpus=$(find "$work/$target" -type f | wc -l)
  result=ok
  if [[ $status -ne 0 ]]; then
    result="failed(status $status)"
    failed=1
    tail -40 "$work/$target.log"
  fi
  printf '%-14s %12s %9s %7s %7s %7s %7s %8s %s\n' "$target" "$execs" "$rate" "$cov" "$ft" "$corpus" \
    "$added" "$rss" "$result"
  if [[ -n "$report" ]]; then
    printf '{"target":"%s","executions":%s,"exec_per_s":%s,"seconds":%s,"cov":%s,"ft":%s,"corpus":%s,"new_units":%s,"peak_rss_mb":%s,"status":%s}\n' \
      "$target" "$execs" "$rate" "$(cat "$work/$target.seconds" 2> /dev/null || echo 0)" "$cov" "$ft" "$corpus" "$added" "$rss" \
      "$status" >> "$report"
  fi
  # The corpus grown before a finding is kept too (the finding itself is an
  # artifact in the work folder, not a corpus file).
  if [[ $keep -eq 1 ]]; then
    before=$(find "$root/fuzz/corpus/$target" -type f | wc -l)
    "$build/fuzz/fuzz_$target" -merge=1 -max_len=65536 -timeout="$timeout" \
      "$root/fuzz/corpus/$target" "$work/$target" > "$work/$target.merge.log" 2>&1 ||
      echo "   merge of fuzz_$target failed: $work/$target.merge.log"
    after=$(find "$root/fuzz/corpus/$target" -type f | wc -l)
    echo "   kept: fuzz/corpus/$target $before -> $after files"
  fi
done
if [[ $failed -ne 0 ]]; then
  echo "fuzz.sh: a target failed; logs and reproducers are in $work"
  exit 1
fi
