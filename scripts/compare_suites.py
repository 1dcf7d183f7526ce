#!/usr/bin/python3
"""Side-by-side table of `clfnav suite` runs (suite.json files), one column per
variant: completion, collisions, time, and the smoothness and walk-and-stop
measures of summary.json averaged over the runs the variants share.

    python3 scripts/compare_suites.py NAME=DIR [NAME=DIR ...] > table.md
"""
import json
import statistics
import sys


def load(path):
    with open(f"{path}/suite.json") as f:
        return {(r["scenario"], r["seed"]): r for r in json.load(f)["runs"]}


def value(run, key):
    """A run record's number (docs/run_record.md); 0 when null or absent (a run not started)."""
    v = run.get(key)
    return 0 if v is None else v


def main(argv):
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        print(__doc__, file=sys.stderr)
        return 2
    variants = [(a.split("=", 1)[0], load(a.split("=", 1)[1])) for a in argv[1:]]
    shared = set.intersection(*(set(runs) for _, runs in variants))
    rows = [
        ("runs", lambda rs: f"{len(rs)}"),
        ("completed", lambda rs: f"{sum(r['status'] == 'completed' for r in rs)}"),
        ("collisions", lambda rs: f"{sum(value(r, 'collisions') for r in rs)}"),
        ("mean mission time [s]", lambda rs: f"{statistics.mean(value(r, 'time_s') for r in rs):.1f}"),
        ("mean max abs dv_x between ticks [m/s]",
         lambda rs: f"{statistics.mean(value(r, 'max_abs_dvx') for r in rs):.3f}"),
        ("mean max abs d yaw rate between ticks [rad/s]",
         lambda rs: f"{statistics.mean(value(r, 'max_abs_dyaw_rate') for r in rs):.3f}"),
        ("mean command jump at a waypose switch",
         lambda rs: f"{statistics.mean(value(r, 'waypose_switch_jump_mean') for r in rs):.3f}"),
        ("mean largest jump at a waypose switch",
         lambda rs: f"{statistics.mean(value(r, 'waypose_switch_jump_max') for r in rs):.3f}"),
        ("mean stop-and-go events per run",
         lambda rs: f"{statistics.mean(value(r, 'stop_and_go_events') for r in rs):.1f}"),
    ]
    print("| measure (over the " + str(len(shared)) + " runs all variants share) | " +
          " | ".join(n for n, _ in variants) + " |")
    print("| --- |" + " --- |" * len(variants))
    for label, f in rows:
        cells = [f([runs[k] for k in sorted(shared)]) for _, runs in variants]
        print(f"| {label} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
