#!/usr/bin/env bash
# The Debian package, as a user gets it: unpacked into a scratch root
# (dpkg -x), its clfnav runs an installed example scenario from another
# folder, a scenario whose map is missing fails with an error naming the
# file, find_package(clfnav) builds a consumer against it, the Python module
# imports, and lintian finds no error.
# Usage: package_test.sh DEB SOURCE_DIR WORKDIR
set -euo pipefail
deb="$(realpath "$1")"
src="$(realpath "$2")"
work="$3"
rm -rf "$work"
mkdir -p "$work"
work="$(realpath "$work")"
root="$work/root"
fail() { echo "FAIL: $*"; exit 1; }

dpkg-deb -c "$deb" > "$work/contents.txt"
for f in ./usr/bin/clfnav ./usr/lib/cmake/clfnav/clfnavConfig.cmake \
  ./usr/include/clfnav/planning/planner.hpp ./usr/lib/libclfnav_planning.a \
  ./usr/share/clfnav/scenarios/spiral_maze.yaml ./usr/share/clfnav/scenarios/maps/open_hall.yaml \
  ./usr/share/doc/clfnav/copyright ./usr/share/doc/clfnav/docs/wire.md \
  ./usr/share/man/man1/clfnav.1.gz; do
  grep -q " $f\$" "$work/contents.txt" || fail "the package lacks $f"
done
if grep -q "/usr/local/\|setup.bash\|real_" "$work/contents.txt"; then
  fail "the package holds files it should not: $(grep "/usr/local/\|setup.bash\|real_" "$work/contents.txt" | head -3)"
fi
dpkg-deb -f "$deb" Depends | grep -q libsodium || fail "Depends lacks libsodium"
dpkg -x "$deb" "$root"
clfnav="$root/usr/bin/clfnav"
scenarios="$root/usr/share/clfnav/scenarios"

version="$("$clfnav" --version)"
echo "$version"
[[ $version =~ ^clfnav\ [0-9]+\.[0-9]+\.[0-9]+\ \(commit\ ([0-9a-f]+(-dirty)?|unknown)\)$ ]] ||
  fail "--version: '$version'"

# Installed scenarios run from any folder: their paths are the scenario file's.
cd /
"$clfnav" simulate "$scenarios/four_block_loop.yaml" --out "$work/loop" --quiet > /dev/null ||
  fail "the installed four_block_loop scenario did not complete"
"$clfnav" simulate "$scenarios/open_hall_turn_left.yaml" --out "$work/hall" --quiet > /dev/null ||
  fail "the installed open_hall_turn_left scenario (a map file beside it) did not complete"
grep -q '"status": "completed"' "$work/hall/summary.json" || fail "open hall: not completed"
# The record names the code that made it, as --version does.
commit="${version##*(commit }"
commit="${commit%)}"
grep -q "\"commit\": \"$commit\"" "$work/hall/summary.json" ||
  fail "summary.json lacks the commit $commit"

# A real-map scenario installed without its data: a clear error naming the file.
cp "$src/scenarios/real_berlin_u_pocket.yaml" "$work/"
status=0
"$clfnav" simulate "$work/real_berlin_u_pocket.yaml" --out "$work/berlin" 2> "$work/berlin.err" ||
  status=$?
cat "$work/berlin.err"
[[ $status -eq 2 ]] || fail "a missing map file gave exit $status"
grep -q "world.file: no file at .*Berlin_0_256.map" "$work/berlin.err" ||
  fail "the error does not name the missing map"

# find_package(clfnav) from a consumer project against the unpacked root.
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$root/usr" > "$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log"; fail "the consumer did not configure"; }
grep -q "$root/usr/lib/cmake/clfnav" "$work/consumer/CMakeCache.txt" ||
  fail "the consumer found another clfnav than the package's"
cmake --build "$work/consumer" >> "$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log"; fail "the consumer did not build"; }
"$work/consumer/consumer" || fail "the consumer failed"

# The Python module, where the package has it.
if grep -q "dist-packages/clfnav" "$work/contents.txt"; then
  PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import clfnav; assert clfnav.parameter_names(); print('python module ok')" ||
    fail "the installed Python module does not import"
fi

# lintian: no errors (warnings, if any, are listed).
if command -v lintian > /dev/null; then
  lintian --allow-root "$deb" > "$work/lintian.txt" 2>&1 || true
  cat "$work/lintian.txt"
  if grep -q "^E:" "$work/lintian.txt"; then fail "lintian reports errors"; fi
fi
echo "package ok: $(basename "$deb")"
