#!/usr/bin/env python3
"""Reads compare_ompl --json output and checks issue 15's goals per problem
against the best OMPL planner there: clfnav's first solution (median) at most
1/10 of the fastest OMPL planner's, and clfnav's walked length at 50 ms
(median) no longer than the shortest OMPL planner's at 1 s. Prints a
Markdown table; recomputed from the per-run rows, not the summaries.

Usage: scripts/compare_ompl_goals.py docs/results/compare_ompl.json
"""
import json
import sys


def median(values):
    """The median as compare_ompl's table has it: the value of rank
    round(0.5 (n - 1)), halves rounded up."""
    values = sorted(v for v in values if v is not None)
    return values[int(0.5 * (len(values) - 1) + 0.5)] if values else None


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    data = json.load(open(sys.argv[1]))
    checkpoints = data["checkpoints_s"]
    i50 = checkpoints.index(0.05)
    last = len(checkpoints) - 1
    by = {}
    # The goals are for the local-map problems; whole maps (global)
    # are reported in their own table.
    runs = [r for r in data["runs"] if not r.get("global", False)]
    for run in runs:
        by.setdefault((run["problem"], run["planner"]), []).append(run)
    problems = sorted({p for p, _ in by}, key=lambda p: [r["problem"] for r in runs].index(p))
    ours = "clfnav CLF-RRT*"
    print("| problem | clfnav first [ms] | fastest OMPL first [ms] (planner) | ratio | goal <= 0.1 | "
          "clfnav length@50ms [m] | shortest OMPL length@1s [m] (planner) | goal met |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for problem in problems:
        def first_ms(planner):
            runs = by[(problem, planner)]
            return median([1e3 * r["first_solution_s"] if r["success"] else None for r in runs])

        def length_at(planner, i):
            runs = by[(problem, planner)]
            return median([r["at_checkpoints"][i][0] for r in runs])

        others = [p for (q, p) in by if q == problem and p != ours]
        firsts = {p: first_ms(p) for p in others}
        lengths = {p: length_at(p, last) for p in others}
        fastest = min((p for p in others if firsts[p] is not None), key=lambda p: firsts[p])
        shortest = min((p for p in others if lengths[p] is not None), key=lambda p: lengths[p])
        f = first_ms(ours)
        l50 = length_at(ours, i50)
        ratio = f / firsts[fastest] if f is not None else None
        fmt = lambda v, d=2: "n/a" if v is None else f"{v:.{d}f}"
        print(f"| {problem} | {fmt(f, 3)} | {fmt(firsts[fastest])} ({fastest}) | {fmt(ratio, 3)} | "
              f"{'yes' if ratio is not None and ratio <= 0.1 else 'no'} | {fmt(l50)} | "
              f"{fmt(lengths[shortest])} ({shortest}) | "
              f"{'yes' if l50 is not None and l50 <= lengths[shortest] else 'no'} |")


if __name__ == "__main__":
    main()
