#!/usr/bin/env python3
"""Mutation check: does the test suite catch small faults planted in the code?

Each mutant below replaces one exact piece of text in one source file (the
replacement must match exactly once, or the mutant is reported as stale). The
script copies the repository's tracked files into a work tree (outside the
repository), then for each mutant: applies it, builds, runs the tests, records
whether some test failed (killed) or none did (survived), and restores the
file. The work tree keeps its build directory between mutants (ccache helps
the first build), so a mutant costs an incremental build and one suite run.

    python3 scripts/mutation_check.py                 # every mutant, full suite
    python3 scripts/mutation_check.py --only rng_,crc # mutants whose names start so
    python3 scripts/mutation_check.py --tests Planner # ctest -R Planner (quicker, weaker)

Prints a Markdown table (mutant, file, what it plants, killed by / survived)
and exits 1 when a mutant survived or is stale. docs/testing.md keeps the
current table.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

# (name, file, original text, mutated text, what it plants)
MUTANTS = [
    ("clf_omega_sign", "src/clf/clf.cpp",
     "control.omega = r * c * (r * v_d * c - v_r * s) / denominator;",
     "control.omega = -r * c * (r * v_d * c - v_r * s) / denominator;",
     "the closed-form omega (eq. CLFOmega) with the wrong sign"),
    ("yaw_rate_sign", "include/clfnav/clf/clf.hpp",
     "return {control.v_x, control.v_y, -control.omega};",
     "return {control.v_x, control.v_y, control.omega};",
     "the paper's omega taken as the REP-103 yaw rate"),
    ("sample_spacing", "src/planning/planner_steer.cpp",
     "const double required = std::min(r + 0.5 * spacing, q);",
     "const double required = std::min(r, q);",
     "ObstacleFree without the half gap between samples"),
    ("lower_bound_doubled", "src/planning/planner_iterate.cpp",
     "return params_.metric == EdgeCostMetric::kLyapunov ? 0.5 * r * r : r;",
     "return 2.0 * (params_.metric == EdgeCostMetric::kLyapunov ? 0.5 * r * r : r);",
     "a ChooseParent/ReWire lower bound that over-estimates"),
    ("rewire_inverted", "src/planning/planner_rewire.cpp",
     "if (!(new_cost < tree_.node(target).cost)) return;",
     "if (!(new_cost < tree_.node(target).cost + 1.0)) return;",
     "ReWire accepts a parent up to 1 m costlier"),
    ("yaw_ramp_limit", "src/reactive/controller.cpp",
     "fit(u.yaw_rate - previous_.yaw_rate, params_.max_yaw_acceleration);",
     "fit(u.yaw_rate - previous_.yaw_rate, params_.max_acceleration);",
     "the yaw ramp limited by the linear acceleration"),
    ("stale_pose_watchdog", "src/reactive/controller.cpp",
     "if (now - pose_time > params_.max_pose_age) return stop(StopCause::kStalePose);",
     "if (now - pose_time > 10.0 * params_.max_pose_age) return stop(StopCause::kStalePose);",
     "the stale-pose watchdog ten times late"),
    ("rng_rotation", "src/core/random.cpp",
     "s_[3] = rotl(s_[3], 45);",
     "s_[3] = rotl(s_[3], 44);",
     "one rotation constant of xoshiro256**"),
    ("crc_polynomial", "src/link/wire.cpp",
     "0xEDB88320U ^ (c >> 1)",
     "0xEDB88321U ^ (c >> 1)",
     "the CRC-32 polynomial off by one bit"),
    ("sequence_replay", "src/link/wire.cpp",
     "if (ahead == 0 || ahead >= 0x80000000U) return false;",
     "if (ahead >= 0x80000000U) return false;",
     "the sequence filter accepts a replayed packet"),
    ("terrain_cost_kr", "src/map/terrain.cpp",
     "double cost = (1.0 + params.k_r) * (e - static_cast<double>(reference)) +",
     "double cost = (params.k_r) * (e - static_cast<double>(reference)) +",
     "the traversability integrand without C_e"),
    ("distance_transform", "src/map/terrain.cpp",
     "d[q] = static_cast<Int>(diff * diff + f[v[j]]);",
     "d[q] = static_cast<Int>(diff + f[v[j]]);",
     "the row pass adds the offset, not its square"),
    ("step_threshold", "src/map/terrain.cpp",
     "const int stepped = flag(std::abs(left - v) > max_step) | flag(std::abs(right - v) > max_step) |",
     "const int stepped = flag(std::abs(left - v) > 2.0f * max_step) | flag(std::abs(right - v) > max_step) |",
     "a step to the left neighbour tested against twice the height"),
    ("slope_central", "src/map/terrain.cpp",
     "return (hi - lo) * (both != 0 ? 0.5 * inv_span : inv_span);",
     "return (hi - lo) * (both != 0 ? inv_span : inv_span);",
     "the central difference not halved"),
    ("repair_no_dilation", "src/global/cost_to_go_repair.cpp",
     "const int r = flipped[k] != 0 ? reach_ : 0;",
     "const int r = 0;",
     "the field repair forgets the clearances round a flipped cell"),
    ("alip_flow", "src/sim/alip.cpp",
     "return {ch * state.position + sh / rho * state.velocity + (1.0 - ch) * foot,",
     "return {ch * state.position + sh * rho * state.velocity + (1.0 - ch) * foot,",
     "the ALIP map's velocity term with rho instead of 1/rho"),
    ("movingai_rows", "src/io/map_formats.cpp",
     "if (!mai.passable(x, row)) m.at(obstacle, {x, mai.height - 1 - row}) = 1.0f;",
     "if (!mai.passable(x, row)) m.at(obstacle, {x, row}) = 1.0f;",
     "a Moving AI map not flipped to y up"),
]


def run(cmd, cwd, log):
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        return subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT).returncode


def failed_tests(log_text):
    names = []
    for line in log_text.splitlines():
        line = line.strip()
        # ctest's summary lines: "  12 - Suite.Name (Failed)"
        if line.endswith("(Failed)") or line.endswith("(SEGFAULT)") or "(Subprocess aborted)" in line:
            parts = line.split(" - ", 1)
            if len(parts) == 2:
                names.append(parts[1].rsplit(" (", 1)[0])
    return names


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", default="/tmp/clfnav-mutation", help="work tree (default %(default)s)")
    ap.add_argument("--only", default="",
                    help="comma-separated name prefixes: run only the mutants whose name starts so")
    ap.add_argument("--tests", default="", help="ctest -R regex (default: every test)")
    args = ap.parse_args()
    repo = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                          check=True).stdout.strip()
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    # A copy of the tracked files (the build directory is kept between runs).
    files = subprocess.run(["git", "ls-files"], cwd=repo, capture_output=True, text=True,
                           check=True).stdout.split("\n")
    for rel in filter(None, files):
        dst = os.path.join(work, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(os.path.join(repo, rel), dst)
    # ../shared beside the work tree, as beside the repository.
    shared = os.path.join(os.path.dirname(work), "shared")
    if not os.path.exists(shared):
        os.symlink(os.path.join(os.path.dirname(repo), "shared"), shared)
    build = os.path.join(work, "build")
    log = os.path.join(work, "mutation.log")
    open(log, "w").close()
    if run(["cmake", "-S", ".", "-B", "build", "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
            "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"], work, log) != 0:
        sys.exit("mutation_check: cmake failed, see " + log)
    if run(["cmake", "--build", "build"], work, log) != 0:
        sys.exit("mutation_check: the unmutated tree does not build, see " + log)
    ctest = ["ctest", "--test-dir", "build", "--parallel", "2", "--timeout", "600"]
    if args.tests:
        ctest += ["-R", args.tests]
    if run(ctest, work, log) != 0:
        sys.exit("mutation_check: the unmutated tree fails its tests, see " + log)

    rows = []
    bad = 0
    for name, rel, old, new, what in MUTANTS:
        if args.only and not any(name.startswith(p) for p in args.only.split(",")):
            continue
        path = os.path.join(work, rel)
        text = open(path).read()
        if text.count(old) != 1:
            rows.append((name, rel, what, "stale (text not found once)"))
            bad += 1
            continue
        t0 = time.time()
        open(path, "w").write(text.replace(old, new, 1))
        try:
            start = os.path.getsize(log)
            built = run(["cmake", "--build", "build"], work, log) == 0
            if not built:
                verdict = "killed (does not build)"
            else:
                rc = run(ctest, work, log)
                with open(log) as f:
                    f.seek(start)
                    tail = f.read()
                if rc != 0:
                    names = failed_tests(tail)
                    shown = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
                    verdict = "killed by " + (shown or "a failing test")
                else:
                    verdict = "**survived**"
                    bad += 1
        finally:
            open(path, "w").write(text)
        rows.append((name, rel, what, verdict))
        print(f"{name}: {verdict} ({time.time() - t0:.0f} s)", file=sys.stderr, flush=True)
    # Rebuild the unmutated tree, so that the work tree is left as it was.
    run(["cmake", "--build", "build"], work, log)
    print("| mutant | file | what it plants | result |")
    print("| --- | --- | --- | --- |")
    for name, rel, what, verdict in rows:
        print(f"| `{name}` | {rel} | {what} | {verdict} |")
    killed = sum(1 for r in rows if r[3].startswith("killed"))
    print(f"\n{killed} of {len(rows)} mutants killed.")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
