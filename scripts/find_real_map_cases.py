#!/usr/bin/env python3
"""Find test missions on real maps (issue 11): long problems, U-pockets, dead ends, tight starts.

Standard library only. Maps are read the way /work/shared/tools/footprint_optimum.py reads
them (Moving AI .map at --resolution with the origin at the lower-left corner and text row 0
at the top; ROS map_server YAML + PGM, trinary, unknown counted as free), so that the
coordinates printed here are the world coordinates clfnav and the referee use.

It does not plan. It screens candidates with a crude model of today's arc sub-goal finder
(src/mission/subgoal.cpp): the robot looks at points on a 3 m circle around it that it can
see with a 0.3 m clearance and walks towards the one nearest the goal (straight-line
distance), keeping the previous one unless a new one is 0.5 m better; once the goal lies in
the local map square it walks there if the square holds a way. "trapped" means the distance
to the goal got no 0.25 m smaller over 20 m of walking (the no-progress rule). A trapped
mission whose straight line start->goal is blocked is a pocket or dead-end candidate; check
it with the referee and in run.png.

Commands (coordinates in metres, world frame):
  info MAP [--resolution R]                       size, origin, occupied fraction
  greedy MAP SX SY GX GY [--side L]               run the sub-goal model, print the outcome
  scen SCEN_FILE MAP --resolution R [--min-length M] [--count N] [--side L]
                                                  problems longer than M metres (optimal
                                                  length column x R), with the model's outcome
  tight MAP [--resolution R] [--radius 0.2] [--margin 0.15] [--box X0,Y0,X1,Y1] [--count N]
                                                  free start cells whose disc does not
                                                  overlap an occupied square but whose
                                                  clearance is below radius + margin + half a
                                                  cell diagonal, with open space (clearance
                                                  >= 1 m) within 3 m; prints clearance;
                                                  --narrow: only in a street three cells wide
  pairs MAP [--resolution R] [--count N] [--seed S] [--min-dist D] [--side L]
                                                  random free start/goal pairs whose straight
                                                  line is blocked and that trap the model
  clearance MAP X Y [--resolution R]              distance from (X, Y) to the nearest
                                                  occupied cell square

Example:
  python3 scripts/find_real_map_cases.py scen ../shared/data/movingai/Boston_1_1024.map.scen \\
      ../shared/data/movingai/Boston_1_1024.map --resolution 0.2 --min-length 100 --count 20
"""
import argparse
import math
import os
import random
import sys


class Grid:
    """occ[r][c] with row 0 at the bottom (y up); cell (r, c) spans
    [ox + c res, ox + (c+1) res] x [oy + r res, oy + (r+1) res]."""

    def __init__(self, occ, res, origin):
        self.occ, self.res, (self.ox, self.oy) = occ, res, origin
        self.h, self.w = len(occ), len(occ[0])
        self._inflated = {}

    def cell(self, x, y):
        return int(math.floor((y - self.oy) / self.res)), int(math.floor((x - self.ox) / self.res))

    def centre(self, r, c):
        return self.ox + (c + 0.5) * self.res, self.oy + (r + 0.5) * self.res

    def inside(self, r, c):
        return 0 <= r < self.h and 0 <= c < self.w

    def clearance(self, x, y, reach=3.0):
        """Distance from (x, y) to the nearest occupied cell square (capped at reach)."""
        r0, c0 = self.cell(x, y)
        k = int(math.ceil(reach / self.res)) + 1
        best = reach
        for r in range(max(0, r0 - k), min(self.h, r0 + k + 1)):
            row = self.occ[r]
            y0 = self.oy + r * self.res
            dy = max(y0 - y, 0.0, y - (y0 + self.res))
            if dy >= best:
                continue
            for c in range(max(0, c0 - k), min(self.w, c0 + k + 1)):
                if row[c]:
                    x0 = self.ox + c * self.res
                    dx = max(x0 - x, 0.0, x - (x0 + self.res))
                    d = math.hypot(dx, dy)
                    if d < best:
                        best = d
        return best

    def inflated(self, radius):
        """blocked[r][c]: the disc of this radius at the cell centre overlaps an occupied square."""
        key = round(radius, 6)
        if key in self._inflated:
            return self._inflated[key]
        k = int(math.ceil(radius / self.res))
        disc = [(dr, dc) for dr in range(-k, k + 1) for dc in range(-k, k + 1)
                if math.hypot(max(0, abs(dr) - .5), max(0, abs(dc) - .5)) * self.res < radius]
        blocked = [row[:] for row in self.occ]
        for r in range(self.h):
            row = self.occ[r]
            for c in range(self.w):
                if not row[c]:
                    continue
                # only occupied cells next to a free one can block something new
                if all(self.inside(r + a, c + b) and self.occ[r + a][c + b]
                       for a, b in ((1, 0), (-1, 0), (0, 1), (0, -1))):
                    continue
                for dr, dc in disc:
                    rr, cc = r + dr, c + dc
                    if 0 <= rr < self.h and 0 <= cc < self.w:
                        blocked[rr][cc] = True
        self._inflated[key] = blocked
        return blocked

    def free(self, x, y, radius):
        r, c = self.cell(x, y)
        return self.inside(r, c) and not self.inflated(radius)[r][c]

    def segment_free(self, a, b, radius):
        blocked = self.inflated(radius)
        n = max(1, int(math.ceil(math.dist(a, b) / (0.5 * self.res))))
        for i in range(n + 1):
            t = i / n
            r, c = self.cell(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            if not self.inside(r, c) or blocked[r][c]:
                return False
        return True


def read_pgm(path):
    data = open(path, 'rb').read()
    toks, p = [], 0
    while len(toks) < 4:
        while data[p:p + 1].isspace():
            p += 1
        if data[p:p + 1] == b'#':
            while data[p:p + 1] != b'\n':
                p += 1
            continue
        q = p
        while not data[q:q + 1].isspace():
            q += 1
        toks.append(data[p:q])
        p = q
    p += 1
    w, h = int(toks[1]), int(toks[2])
    if toks[0] != b'P5' or int(toks[3]) > 255:
        sys.exit(f'{path}: only 8-bit P5 PGM is supported')
    return w, h, [data[p + r * w:p + (r + 1) * w] for r in range(h)]


def load(path, resolution=None):
    if path.endswith('.map'):
        lines = open(path).read().split('\n')
        h, w = int(lines[1].split()[1]), int(lines[2].split()[1])
        text = lines[4:4 + h]
        occ = [[text[h - 1 - r][c] not in '.G' for c in range(w)] for r in range(h)]
        return Grid(occ, resolution or 1.0, (0.0, 0.0))
    meta = {}
    for line in open(path):
        if ':' in line:
            k, v = line.split(':', 1)
            meta[k.strip()] = v.split('#')[0].strip()
    img = os.path.join(os.path.dirname(path), meta['image'])
    if not img.endswith('.pgm'):
        sys.exit(f'{img}: only PGM images are supported here')
    origin = [float(t) for t in meta.get('origin', '[0,0,0]').strip('[]').split(',')][:2]
    w, h, grey = read_pgm(img)
    neg = int(float(meta.get('negate', '0')))
    occ_t = float(meta.get('occupied_thresh', '0.65'))
    occ = []
    for r in range(h):
        row = grey[h - 1 - r]
        occ.append([((v / 255.0) if neg else (255 - v) / 255.0) > occ_t for v in row])
    return Grid(occ, float(meta['resolution']), tuple(origin))


def window_reachable(g, p, goal, side, radius):
    """Is the goal reachable from p inside the local square of this side (8-connected BFS)?"""
    blocked = g.inflated(radius)
    half = 0.5 * side
    r0, c0 = g.cell(p[0] - half, p[1] - half)
    r1, c1 = g.cell(p[0] + half, p[1] + half)
    s, t = g.cell(*p), g.cell(*goal)
    if not g.inside(*s) or not g.inside(*t) or blocked[t[0]][t[1]]:
        return False
    seen, todo = {s}, [s]
    while todo:
        r, c = todo.pop()
        if (r, c) == t:
            return True
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if (rr, cc) in seen or not (r0 <= rr <= r1 and c0 <= cc <= c1):
                    continue
                if g.inside(rr, cc) and not blocked[rr][cc]:
                    seen.add((rr, cc))
                    todo.append((rr, cc))
    return False


def greedy(g, start, goal, side=8.0, footprint=0.2, arc=3.0, step=0.5, patience=20.0):
    """Model of today's arc sub-goal finder; returns (outcome, where, walked)."""
    clear = footprint + 0.1
    p, target = start, None
    best, since, walked = math.dist(start, goal), 0.0, 0.0
    while walked < 4000.0:
        if math.dist(p, goal) < 0.5:
            return 'reached', p, walked
        half = 0.5 * side
        if abs(goal[0] - p[0]) < half and abs(goal[1] - p[1]) < half:
            if window_reachable(g, p, goal, side, footprint):
                return 'reached', goal, walked + math.dist(p, goal)
            cand = None  # goal in view but no way inside the window: the planner has nothing
        else:
            rad = min(arc, half - clear - g.res)
            heading = math.atan2(goal[1] - p[1], goal[0] - p[0])
            cand, cost = None, 1e18
            for k in range(-90, 91):
                b = heading + k * 0.035
                q = (p[0] + rad * math.cos(b), p[1] + rad * math.sin(b))
                if g.free(*q, clear) and g.segment_free(p, q, footprint):
                    c = math.dist(q, goal)
                    if c < cost:
                        cand, cost = q, c
            if (cand is not None and target is not None and math.dist(target, p) > 0.5 * rad
                    and g.free(*target, clear) and g.segment_free(p, target, footprint)
                    and math.dist(target, goal) <= cost + 0.5):
                cand = target
        if cand is None:
            return 'no_subgoal', p, walked
        target = cand
        d = math.dist(p, cand)
        t = min(1.0, step / d) if d > 0 else 0.0
        p = (p[0] + t * (cand[0] - p[0]), p[1] + t * (cand[1] - p[1]))
        walked += t * d
        since += t * d
        if math.dist(p, goal) < best - 0.25:
            best, since = math.dist(p, goal), 0.0
        if since > patience:
            return 'trapped', p, walked
    return 'trapped', p, walked


def cmd_info(a):
    g = load(a.map, a.resolution)
    n = sum(map(sum, g.occ))
    print(f'{g.w} x {g.h} cells at {g.res} m, origin ({g.ox}, {g.oy}), '
          f'extent x [{g.ox}, {g.ox + g.w * g.res:.2f}] y [{g.oy}, {g.oy + g.h * g.res:.2f}], '
          f'occupied {n / (g.w * g.h):.3f}')


def cmd_greedy(a):
    g = load(a.map, a.resolution)
    s, t = (a.sx, a.sy), (a.gx, a.gy)
    out, where, walked = greedy(g, s, t, a.side, a.radius)
    los = g.segment_free(s, t, a.radius)
    print(f'{out} at ({where[0]:.2f}, {where[1]:.2f}) after {walked:.1f} m; straight line '
          f'{"free" if los else "blocked"}; start clearance {g.clearance(*s):.3f} m, '
          f'distance left {math.dist(where, t):.1f} m')


def print_until(findings, count):
    """Prints the lines of `findings`, a generator (the search stops with it), until `count`
    are printed."""
    shown = 0
    for line in findings:
        print(line)
        shown += 1
        if shown >= count:
            break


def cmd_scen(a):
    g = load(a.map, a.resolution)
    lines = open(a.scen).read().split('\n')[1:]

    def findings():
        for i, line in enumerate(lines):
            f = line.split('\t')
            if len(f) < 9 or float(f[8]) * a.resolution < a.min_length:
                continue
            sx, sy, gx, gy = (int(v) for v in f[4:8])
            s = g.centre(g.h - 1 - sy, sx)
            t = g.centre(g.h - 1 - gy, gx)
            out, where, walked = greedy(g, s, t, a.side, a.radius)
            yield (f'index {i}: length {float(f[8]) * a.resolution:.1f} m, start ({s[0]:.1f}, '
                   f'{s[1]:.1f}) goal ({t[0]:.1f}, {t[1]:.1f}), model {out} at '
                   f'({where[0]:.1f}, {where[1]:.1f}) after {walked:.0f} m, start clearance '
                   f'{g.clearance(*s):.2f} m')

    print_until(findings(), a.count)


def narrow_street(g, r, c):
    """A street three cells wide across (r, c): occupied two cells away on both sides of a row
    or a column, free between."""
    occ = lambda rr, cc: not g.inside(rr, cc) or g.occ[rr][cc]
    for dr, dc in ((0, 1), (1, 0)):
        if (occ(r - 2 * dr, c - 2 * dc) and occ(r + 2 * dr, c + 2 * dc) and
                not occ(r - dr, c - dc) and not occ(r + dr, c + dc)):
            return True
    return False


def cmd_tight(a):
    g = load(a.map, a.resolution)
    limit = a.radius + a.margin + 0.5 * math.sqrt(2) * g.res
    box = [float(v) for v in a.box.split(',')] if a.box else None
    order = [(r, c) for r in range(g.h) for c in range(g.w)]
    random.Random(a.seed).shuffle(order)

    def findings():
        for r, c in order:
            if g.occ[r][c]:
                continue
            x, y = g.centre(r, c)
            if box and not (box[0] <= x <= box[2] and box[1] <= y <= box[3]):
                continue
            cl = g.clearance(x, y, 1.5)
            if not (a.radius < cl < limit):
                continue
            if a.narrow and not narrow_street(g, r, c):
                continue
            # open space within 3 m, reachable in a straight line
            ok = None
            for k in range(0, 360, 10):
                b = math.radians(k)
                for dist in (1.5, 2.0, 2.5, 3.0):
                    q = (x + dist * math.cos(b), y + dist * math.sin(b))
                    if g.clearance(*q, 1.5) >= 1.0 and g.segment_free((x, y), q, a.radius - 1e-3):
                        ok = q
                        break
                if ok:
                    break
            if ok:
                yield (f'({x:.3f}, {y:.3f}) clearance {cl:.3f} m < {limit:.3f} m; open space at '
                       f'({ok[0]:.1f}, {ok[1]:.1f})')

    print_until(findings(), a.count)


def cmd_pairs(a):
    g = load(a.map, a.resolution)
    rnd = random.Random(a.seed)
    free = g.inflated(a.radius + 0.3)
    cells = [(r, c) for r in range(g.h) for c in range(g.w) if not free[r][c]]

    def findings():
        for _ in range(a.tries):
            s = g.centre(*rnd.choice(cells))
            t = g.centre(*rnd.choice(cells))
            if math.dist(s, t) < a.min_dist or g.segment_free(s, t, a.radius):
                continue
            out, where, walked = greedy(g, s, t, a.side, a.radius)
            if out != 'reached':
                yield (f'start ({s[0]:.2f}, {s[1]:.2f}) goal ({t[0]:.2f}, {t[1]:.2f}): model '
                       f'{out} at ({where[0]:.2f}, {where[1]:.2f}) after {walked:.0f} m')

    print_until(findings(), a.count)


def cmd_clearance(a):
    g = load(a.map, a.resolution)
    print(f'{g.clearance(a.x, a.y):.3f}')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = ap.add_subparsers(dest='cmd', required=True)

    def common(p):
        p.add_argument('--resolution', type=float, default=None)
        p.add_argument('--radius', type=float, default=0.2)
        p.add_argument('--side', type=float, default=8.0)
        p.add_argument('--count', type=int, default=10)
        p.add_argument('--seed', type=int, default=1)

    p = sub.add_parser('info'); p.add_argument('map'); common(p)
    p = sub.add_parser('greedy'); p.add_argument('map'); common(p)
    for k in ('sx', 'sy', 'gx', 'gy'):
        p.add_argument(k, type=float)
    p = sub.add_parser('scen'); p.add_argument('scen'); p.add_argument('map'); common(p)
    p.add_argument('--min-length', type=float, default=0.0)
    p = sub.add_parser('tight'); p.add_argument('map'); common(p)
    p.add_argument('--margin', type=float, default=0.15); p.add_argument('--box')
    p.add_argument('--narrow', action='store_true',
                   help='only starts in a street three cells wide (one cell wider than the disc)')
    p = sub.add_parser('pairs'); p.add_argument('map'); common(p)
    p.add_argument('--min-dist', type=float, default=8.0)
    p.add_argument('--tries', type=int, default=400)
    p = sub.add_parser('clearance'); p.add_argument('map'); common(p)
    p.add_argument('x', type=float); p.add_argument('y', type=float)
    a = ap.parse_args()
    {'info': cmd_info, 'greedy': cmd_greedy, 'scen': cmd_scen, 'tight': cmd_tight,
     'pairs': cmd_pairs, 'clearance': cmd_clearance}[a.cmd](a)


if __name__ == '__main__':
    main()
