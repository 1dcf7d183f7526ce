#!/usr/bin/env bash
# Builds the Debian package of clfnav (CPack, cmake/Packaging.cmake) and
# prints its path. Reuses BUILD-DIR when it is configured (e.g. the test
# build), else configures a Release build there without tests.
# Usage: bash scripts/package.sh [BUILD-DIR]      (default: build-package)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-package}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCLFNAV_BUILD_TESTS=OFF \
    -DCLFNAV_BUILD_BENCHMARKS=OFF >&2
fi
cmake --build "$build" --parallel >&2
rm -f "$build"/clfnav_*.deb
(cd "$build" && cpack -G DEB >&2)
deb=("$build"/clfnav_*.deb)
[[ -f ${deb[0]} ]] || { echo "package.sh: cpack wrote no .deb in $build" >&2; exit 1; }
echo "${deb[0]}"
