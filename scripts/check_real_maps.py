#!/usr/bin/env python3
"""Check the real-map runs of a `clfnav suite` output folder against the independent referees.

    python3 scripts/check_real_maps.py SUITE_DIR [--scenarios DIR] [--referees DIR]
                                       [--max-ratio 1.3] [--jobs N]

For every run in SUITE_DIR (suite.json, or else every SCENARIO_seedN/summary.json folder) whose
scenario's world is a real map (a ROS map_server YAML or a Moving AI .map), it reads the run's
summary.json and trajectory.csv and runs, from the shared referees folder,

  footprint_optimum.py  the shortest 8-connected path for the scenario's footprint disc from the
                        start to the goal (for waypoints missions the sum of the legs; for
                        return_to_start the way back is added),
  true_clearance.py     the smallest distance from the trajectory to an occupied cell square and
                        the number of samples whose disc overlaps one,

and prints one row per run: scenario, seed, completed, distance, optimum, ratio (distance /
optimum), the referee's min clearance (centre to the nearest occupied cell square), overlaps,
summary.json's min_clearance (clfnav's own measure, minus the footprint radius: the exact
distance to the nearest blocked cell's square within footprint + 0.5 m, at every reactive tick,
where the referee sees the trajectory.csv samples, every tenth tick; so summary + footprint is at
most the referee's number), verdict.

Exit status 1 when a run did not complete, a completed run has ratio > --max-ratio, the
referee's min clearance and summary.json's plus the footprint differ by more than
--clearance-agreement (0.01 m; compared where both lie within footprint + 0.5 m, the
distance both search), or any trajectory overlaps an occupied cell (also when the optimum is inf: the referee finds no way);
0 otherwise; 2 on usage errors. Scenarios on generated worlds are skipped (listed at the end).

The scenario files are looked up by the run's scenario name (the file stem, as suite names its
folders) in --scenarios (default: the scenarios/ folder next to this script); their relative
paths are resolved against that folder, as clfnav does. Referee results are cached in
SUITE_DIR/referee_cache.json: optimum lengths per (map, start, goal, radius, resolution) and
clearance results per trajectory (size and modification time), since the pure-Python referees
take many seconds on the big maps.

Standard library only; the scenario YAML is read with a small parser for the subset the
scenario files use (block mappings, flow lists and mappings, scalars, comments).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import threading
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SCENARIOS = os.path.join(os.path.dirname(HERE), 'scenarios')
DEFAULT_REFEREES = os.path.normpath(os.path.join(HERE, '..', '..', 'shared', 'tools'))


# --- minimal YAML (the subset of scenarios/*.yaml) -------------------------------------------

class YamlError(Exception):
    pass


def _strip_comment(line):
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in '"\'':
            quote = ch
        elif ch == '#' and (i == 0 or line[i - 1] in ' \t'):
            return line[:i]
    return line


def _scalar(text):
    t = text.strip()
    if len(t) >= 2 and t[0] == t[-1] and t[0] in '"\'':
        return t[1:-1]
    low = t.lower()
    if low in ('true', 'false'):
        return low == 'true'
    if low in ('null', '~', ''):
        return None
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def _flow(text, i=0):
    """Parses a flow value ([...], {...} or a scalar) at text[i:]; returns (value, next i)."""
    while i < len(text) and text[i] == ' ':
        i += 1
    if i < len(text) and text[i] in '[{':
        close = ']' if text[i] == '[' else '}'
        out = [] if close == ']' else {}
        i += 1
        while True:
            while i < len(text) and text[i] in ' ,':
                i += 1
            if i >= len(text):
                raise YamlError(f'unclosed flow collection: {text}')
            if text[i] == close:
                return out, i + 1
            if close == ']':
                v, i = _flow(text, i)
                out.append(v)
            else:
                j = text.index(':', i)
                key = _scalar(text[i:j])
                v, i = _flow(text, j + 1)
                out[key] = v
    j = i
    while j < len(text) and text[j] not in ',]}':
        j += 1
    return _scalar(text[i:j]), j


def _depth(text):
    """How many flow brackets ([ and {) text leaves open, outside quotes."""
    depth, quote = 0, None
    for ch in text:
        if quote:
            quote = None if ch == quote else quote
        elif ch in '"\'':
            quote = ch
        elif ch in '[{':
            depth += 1
        elif ch in ']}':
            depth -= 1
    return depth


def parse_yaml(text):
    lines = []
    for raw in text.split('\n'):
        line = _strip_comment(raw).rstrip()
        if not line.strip():
            continue
        if lines and _depth(lines[-1][1]) > 0:  # a flow collection goes on
            lines[-1] = (lines[-1][0], lines[-1][1] + ' ' + line.strip())
        else:
            lines.append((len(line) - len(line.lstrip(' ')), line.strip()))

    def block(k, indent):
        if lines[k][1].startswith('- '):
            out = []
            while k < len(lines) and lines[k][0] == indent and lines[k][1].startswith('- '):
                rest = lines[k][1][2:].strip()
                if rest.startswith(('[', '{')) or ':' not in rest:
                    out.append(_flow(rest)[0])
                    k += 1
                else:  # "- key: value" opens a mapping item
                    lines[k] = (indent + 2, rest)
                    v, k = block(k, indent + 2)
                    out.append(v)
            return out, k
        out = {}
        while k < len(lines) and lines[k][0] == indent:
            line = lines[k][1]
            if ':' not in line:
                raise YamlError(f'expected "key: value": {line}')
            key, rest = line.split(':', 1)
            rest = rest.strip()
            k += 1
            if rest:
                out[key.strip()] = _flow(rest)[0] if rest[0] in '[{' else _scalar(rest)
            elif k < len(lines) and lines[k][0] > indent:
                out[key.strip()], k = block(k, lines[k][0])
            else:
                out[key.strip()] = None
        return out, k

    if not lines:
        return {}
    value, k = block(0, lines[0][0])
    if k != len(lines):
        raise YamlError(f'unexpected indentation at: {lines[k][1]}')
    return value


# --- scenarios -------------------------------------------------------------------------------

def real_map_kind(path, fmt):
    if fmt in ('ros', 'movingai'):
        return fmt
    if fmt not in (None, 'auto'):
        return None
    if path.endswith('.map'):
        return 'movingai'
    if path.endswith(('.yaml', '.yml')):
        return 'ros'
    return None


def mission_of(scenario_path):
    """The referee's view of a scenario: map, resolution, origin, radius, legs; or None."""
    base = os.path.dirname(scenario_path)
    s = parse_yaml(open(scenario_path).read())
    world = s.get('world') or {}
    if not isinstance(world, dict) or 'file' not in world:
        return None
    wfile = os.path.join(base, str(world['file']))
    kind = real_map_kind(wfile, world.get('format'))
    if kind is None:
        return None
    res = float(world.get('resolution', 0.05)) if kind == 'movingai' else None
    origin = [float(v) for v in world.get('origin', [0.0, 0.0])] if kind == 'movingai' else [0, 0]
    radius = float((s.get('robot') or {}).get('footprint_radius', 0.2))
    mission = s.get('mission', 'go_to_goal')
    if s.get('problem'):
        p = s['problem']
        scen = os.path.join(base, str(p['scen']))
        f = open(scen).read().split('\n')[1 + int(p.get('index', 0))].split('\t')
        h = int(f[3])
        cell = lambda x, y: (origin[0] + (int(x) + 0.5) * res, origin[1] + (h - 1 - int(y) + 0.5) * res)
        start, goals = cell(f[4], f[5]), [cell(f[6], f[7])]
    else:
        start = tuple(float(v) for v in s['start'][:2])
        goals = [tuple(float(v) for v in g) for g in (s.get('goals') or [s['goal']])] \
            if (s.get('goals') or s.get('goal')) else []
    if mission == 'return_to_start':
        goals = goals + [start]
    legs = list(zip([start] + goals, goals)) if mission not in ('turn_left', 'turn_right') else []
    return dict(map=wfile, kind=kind, res=res, origin=origin, radius=radius, legs=legs,
                name=s.get('name'))


# --- referees --------------------------------------------------------------------------------

class Cache:
    def __init__(self, path):
        self.path, self.lock = path, threading.Lock()
        try:
            self.data = json.load(open(path))
        except (OSError, ValueError):
            self.data = {}

    def get(self, key):
        with self.lock:
            return self.data.get(key)

    def put(self, key, value):
        with self.lock:
            self.data[key] = value
            tmp = self.path + '.tmp'
            with open(tmp, 'w') as f:
                json.dump(self.data, f, indent=1, sort_keys=True)
            os.replace(tmp, self.path)


def run_referee(args):
    out = subprocess.run([sys.executable, *args], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f'{" ".join(args)}: {out.stderr.strip()[-300:]}')
    return out.stdout.strip()


def optimum(m, refs, cache):
    total = 0.0
    ox, oy = m['origin']
    for a, b in m['legs']:
        # the referee puts a Moving AI map's origin at (0, 0): shift the points
        pts = [a[0] - ox, a[1] - oy, b[0] - ox, b[1] - oy]
        key = '|'.join([os.path.realpath(m['map'])] + [f'{v:.4f}' for v in pts] +
                       [f'r{m["radius"]:.4f}', f'res{m["res"]}'])
        value = cache.get(key)
        if value is None:
            args = [os.path.join(refs, 'footprint_optimum.py'), m['map'], *map(str, pts),
                    '--radius', str(m['radius'])]
            if m['res']:
                args += ['--resolution', str(m['res'])]
            value = run_referee(args)
            cache.put(key, value)
        total += float(value)
    return total


def clearance(m, trajectory, refs, cache):
    st = os.stat(trajectory)
    key = f'clearance|{os.path.realpath(trajectory)}|{st.st_size}|{st.st_mtime_ns}|r{m["radius"]}'
    value = cache.get(key)
    if value is None:
        path, tmp = trajectory, None
        if m['origin'] != [0.0, 0.0] and m['kind'] == 'movingai':
            tmp = tempfile.NamedTemporaryFile('w', suffix='.csv', delete=False)
            rows = csv.DictReader(open(trajectory))
            w = csv.DictWriter(tmp, fieldnames=['x', 'y'])
            w.writeheader()
            for row in rows:
                w.writerow({'x': float(row['x']) - m['origin'][0], 'y': float(row['y']) - m['origin'][1]})
            tmp.close()
            path = tmp.name
        args = [os.path.join(refs, 'true_clearance.py'), m['map'], path, '--radius', str(m['radius'])]
        if m['res']:
            args += ['--resolution', str(m['res'])]
        try:
            value = run_referee(args)  # "MIN HITS of N"
        finally:
            if tmp:
                os.unlink(tmp.name)
        cache.put(key, value)
    f = value.split()
    # true_clearance.py looks radius + 0.5 m (plus a cell) around each sample and prints 1e9
    # when it finds nothing there
    best = float(f[0])
    return (best if best < 1e8 else -(m['radius'] + 0.5)), int(f[1]), int(f[3])


# --- main ------------------------------------------------------------------------------------

def runs_of(suite_dir):
    try:
        runs = json.load(open(os.path.join(suite_dir, 'suite.json')))['runs']
        return [(r['scenario'], r['seed'], r.get('status'), r.get('reason', '')) for r in runs]
    except (OSError, ValueError, KeyError):
        out = []
        for d in sorted(os.listdir(suite_dir)):
            if '_seed' in d and os.path.isfile(os.path.join(suite_dir, d, 'summary.json')):
                name, seed = d.rsplit('_seed', 1)
                out.append((name, int(seed), None, ''))
        return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('suite_dir')
    ap.add_argument('--scenarios', default=DEFAULT_SCENARIOS,
                    help='folder of the scenario files the suite ran (default: %(default)s)')
    ap.add_argument('--referees', default=DEFAULT_REFEREES,
                    help='folder of footprint_optimum.py and true_clearance.py (default: %(default)s)')
    ap.add_argument('--max-ratio', type=float, default=1.3)
    ap.add_argument('--jobs', type=int, default=2, help='referees run in parallel (default 2)')
    ap.add_argument('--clearance-agreement', type=float, default=0.01,
                    help='largest gap [m] between the referee\'s min clearance and summary.json\'s '
                         'plus the footprint (default %(default)s)')
    a = ap.parse_args(argv)
    for tool in ('footprint_optimum.py', 'true_clearance.py'):
        if not os.path.isfile(os.path.join(a.referees, tool)):
            ap.error(f'{tool} not found in {a.referees} (give --referees)')
    if not os.path.isdir(a.suite_dir):
        ap.error(f'{a.suite_dir}: not a folder')
    runs = runs_of(a.suite_dir)
    if not runs:
        ap.error(f'{a.suite_dir}: no suite.json and no SCENARIO_seedN/summary.json folders')
    cache = Cache(os.path.join(a.suite_dir, 'referee_cache.json'))
    skipped = []

    def check(run):
        name, seed, status, reason = run
        path = os.path.join(a.scenarios, name + '.yaml')
        if not os.path.isfile(path):
            return dict(name=name, seed=seed, error=f'no scenario file {path}')
        try:
            m = mission_of(path)
        except (YamlError, KeyError, ValueError, IndexError, OSError) as e:
            return dict(name=name, seed=seed, error=f'cannot read {path}: {e}')
        if m is None:
            skipped.append(name)
            return None
        row = dict(name=name, seed=seed)
        run_dir = os.path.join(a.suite_dir, f'{name}_seed{seed}')
        try:
            summary = json.load(open(os.path.join(run_dir, 'summary.json')))
        except (OSError, ValueError):
            row['error'] = f'no summary.json in {run_dir} ({status}: {reason})'
            return row
        row['completed'] = summary.get('status') == 'completed'
        row['reason'] = summary.get('reason', '')
        distance = summary.get('distance_travelled_m')  # null when the robot never walked
        row['distance'] = float('nan') if distance is None else distance
        row['summary_clearance'] = summary.get('min_clearance_m')
        row['radius'] = m['radius']
        try:
            row['optimum'] = optimum(m, a.referees, cache) if m['legs'] else None
            traj = os.path.join(run_dir, 'trajectory.csv')
            row['clearance'], row['overlaps'], row['samples'] = clearance(m, traj, a.referees, cache)
        except (RuntimeError, OSError, ValueError) as e:
            row['error'] = str(e)
        return row

    with ThreadPoolExecutor(max(1, a.jobs)) as ex:
        rows = [r for r in ex.map(check, runs) if r is not None]

    fmt = lambda v, p=2: '-' if v is None or (isinstance(v, float) and math.isnan(v)) else f'{v:.{p}f}'
    header = ['scenario', 'seed', 'completed', 'distance [m]', 'optimum [m]', 'ratio',
              'referee min clearance [m]', 'overlaps', 'summary min_clearance [m]',
              'referee - (summary + footprint) [m]', 'verdict']
    print('| ' + ' | '.join(header) + ' |')
    print('|' + ' --- |' * len(header))
    bad = 0
    for r in rows:
        if 'error' in r:
            bad += 1
            print(f'| {r["name"]} | {r["seed"]} | - | - | - | - | - | - | - | - | ERROR: {r["error"]} |')
            continue
        opt = r['optimum']
        ratio = r['distance'] / opt if opt and math.isfinite(opt) and opt > 0 else None
        problems = []
        if not r['completed']:
            problems.append('not completed' + (f' ({r["reason"]})' if r['reason'] else ''))
        elif opt is not None and not math.isfinite(opt):
            problems.append('referee finds no way (optimum inf)')
        elif ratio is not None and ratio > a.max_ratio:
            problems.append(f'ratio > {a.max_ratio}')
        if r['overlaps']:
            problems.append(f'{r["overlaps"]} of {r["samples"]} samples overlap')
        gap = None
        if (r['summary_clearance'] is not None and 0 <= r['clearance'] <= r['radius'] + 0.5
                and r['summary_clearance'] <= 0.5):
            # clfnav sees every tick, the referee every tenth: the gap is >= 0
            # up to float rounding; more than the tolerance either way fails.
            # Both search footprint + 0.5 m round each sample, so beyond that
            # neither number is a minimum and they are not compared.
            gap = r['clearance'] - (r['summary_clearance'] + r['radius'])
            if gap < -1e-3 or gap > a.clearance_agreement:
                problems.append(f'min clearances disagree by {gap:.3f} m')
        bad += bool(problems)
        verdict = 'ok' if not problems else 'FAIL: ' + '; '.join(problems)
        clear = fmt(r['clearance'], 3) if r['clearance'] >= 0 else f'> {-r["clearance"]:.1f}'
        print(f'| {r["name"]} | {r["seed"]} | {"yes" if r["completed"] else "no"} | '
              f'{fmt(r["distance"], 1)} | {fmt(opt, 1)} | {fmt(ratio)} | {clear} | '
              f'{r["overlaps"]} | {fmt(r["summary_clearance"], 3)} | {fmt(gap, 3)} | {verdict} |')
    print(f'\n{len(rows) - bad} of {len(rows)} real-map runs pass', end='')
    if skipped:
        print(f'; skipped (not on a real map): {", ".join(sorted(set(skipped)))}', end='')
    print()
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
