#!/usr/bin/env python3
"""A behaviour hash of every scenario: what the robot walked and was commanded, nothing else.

    python3 scripts/run_hash.py [--clfnav build/apps/clfnav] [--scenarios scenarios]
                                [--seed N] [--jobs 2] [--set K=V ...]

Runs `clfnav simulate` (lockstep, reproducible from the seed) on every scenario YAML and hashes
its trajectory.csv and commands.csv (poses at 30 Hz, commands at every reactive tick). Prints one
line per scenario and the hash of all of them last. A restructuring that leaves behaviour alone
leaves every line identical: take the hash on the commit before and after and compare (issue 13).
summary.json is left out on purpose: its keys are the record's format, not the behaviour, and it
holds wall-clock timings.
"""
import argparse
import concurrent.futures
import hashlib
import pathlib
import subprocess
import sys
import tempfile


def scenario_hash(clfnav, scenario, seed, overrides, workdir):
    out = pathlib.Path(workdir) / scenario.stem
    cmd = [clfnav, "simulate", str(scenario), "--out", str(out)]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    for kv in overrides:
        cmd += ["--set", kv]
    run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode not in (0, 3):  # 3: the mission did not complete, still a behaviour
        sys.exit(f"{' '.join(cmd)} failed ({run.returncode}): {run.stderr.strip()}")
    h = hashlib.sha256()
    for name in ("trajectory.csv", "commands.csv"):
        h.update((out / name).read_bytes())
    return h.hexdigest()[:16]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--clfnav", default="build/apps/clfnav")
    ap.add_argument("--scenarios", default="scenarios")
    ap.add_argument("--seed", type=int, default=None, help="default: each scenario's own")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], metavar="K=V")
    args = ap.parse_args()
    scenarios = sorted(pathlib.Path(args.scenarios).glob("*.yaml"))
    if not scenarios:
        sys.exit(f"no scenario YAML in {args.scenarios}")
    with tempfile.TemporaryDirectory() as work, concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        hashes = list(pool.map(lambda s: scenario_hash(args.clfnav, s, args.seed, args.set, work), scenarios))
    total = hashlib.sha256()
    for s, h in zip(scenarios, hashes):
        print(f"{h}  {s.stem}")
        total.update(f"{s.stem} {h}\n".encode())
    print(f"{total.hexdigest()[:16]}  ALL")


if __name__ == "__main__":
    main()
