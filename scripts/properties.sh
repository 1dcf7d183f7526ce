#!/usr/bin/env bash
# Random property tests at scale (docs/reliability.md, "Property tests"): the
# law over 10^6 random states and parameter sets per property, the planner
# over 10^4 random worlds and problems, from seed SEED (default 1). A failure
# prints its case and the environment that runs it alone.
#
# Usage: bash scripts/properties.sh [BUILD_DIR] [SEED] [LAW_CASES] [PLANNER_CASES]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
seed="${2:-1}"
law="${3:-1000000}"
planner="${4:-10000}"
if [[ ! -x "$build/tests/clf_law_properties_test" || ! -x "$build/tests/planning_planner_properties_test" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target clf_law_properties_test planning_planner_properties_test
fi
run() {
  local name="$1" cases="$2" binary="$3" start end
  start=$(date +%s.%N)
  CLFNAV_PROPERTY_SEED="$seed" CLFNAV_PROPERTY_CASES="$cases" "$binary" --gtest_brief=1
  end=$(date +%s.%N)
  python3 -c "print('$name: $cases cases from seed $seed in %.1f s' % ($end - $start))"
}
run law "$law" "$build/tests/clf_law_properties_test"
run planner "$planner" "$build/tests/planning_planner_properties_test"
