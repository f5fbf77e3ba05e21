"""Independent brute-force reference for two-finger basket grasps (floats, numpy).

This module deliberately does NOT import ``exactgrasp``: it checks the exact engine from
outside with a completely different method (voxelised configuration space), so that a bug
in the exact contact-space machinery cannot hide in both.

Conventions (same as the public scene format)
---------------------------------------------
* ``vertices``: the polygon B, counter-clockwise, world coordinates at the grasp pose q0.
* ``fingers``: two points x1, x2 (point fingers, or disc centres when ``radius > 0``).
* Gravity is -y.  ``com`` defaults to the area centroid.
* A configuration q = (dx, dy, theta) maps a body point b to R(theta) b + (dx, dy).
  q is *free* iff no finger lies in the interior of the moved part (discs: the distance from
  the disc centre to the moved part, interior included, is >= r).  U(q) = height of the
  centre of mass.  q0 = (0, 0, 0).

Internally the search uses COM-centred coordinates q' = (e, theta) with the part at
R(theta)(b - c) + c + e; this is the homeomorphism e = d + R(theta) c - c of configuration
space, under which U = c_y + e_y depends on e_y only.  All reported configurations are
converted back to (dx, dy, theta).

Public functions
----------------
``brute_force_depth``   minimax escape height above U(q0) (the basket depth), with a
                        rigorous resolution bracket.
``brute_force_passes``  drop-off test: can the part pass *between* the fingers opened to
                        distance sigma (no gravity)?  See its docstring for the
                        formalisation and its limits.
``load_scene``          read a scene json (exact rationals as strings) into floats.
``area_centroid``       centre of mass of a uniform polygon.
"""
from __future__ import annotations

import json
import math
import time
from fractions import Fraction

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

__all__ = ["brute_force_depth", "brute_force_passes", "load_scene", "area_centroid",
           "signed_distance"]

SQRT1_2 = math.sqrt(0.5)


# --------------------------------------------------------------------------- input helpers
def _radii(radius):
    """``(r1, r2)`` floats from one radius or a pair (finger i is a disc of radius r_i)."""
    if isinstance(radius, (tuple, list)):
        if len(radius) != 2:
            raise ValueError("expected one radius or a pair (r1, r2)")
        return (float(radius[0]), float(radius[1]))
    return (float(radius), float(radius))


def _num(v) -> float:
    if isinstance(v, str):
        return float(Fraction(v.strip()))
    return float(v)


def _pts(points) -> np.ndarray:
    a = np.array([[_num(p[0]), _num(p[1])] for p in points], dtype=float)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError("expected a list of (x, y) points")
    return a


def load_scene(path):
    """Read a scene json file -> (vertices (n,2) float array, fingers (2,2) float array)."""
    with open(path) as fh:
        data = json.load(fh)
    return _pts(data["vertices"]), _pts(data["fingers"])


def area_centroid(vertices) -> np.ndarray:
    V = _pts(vertices)
    x, y = V[:, 0], V[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cr = x * yn - xn * y
    a = cr.sum() / 2.0
    if a <= 0:
        raise ValueError("polygon must be counter-clockwise with positive area")
    return np.array([((x + xn) * cr).sum() / (6 * a), ((y + yn) * cr).sum() / (6 * a)])


# --------------------------------------------------------------------------- geometry
def signed_distance(px, py, V):
    """Signed distance from points (px, py) (arrays, any equal shape) to the polygon V:
    negative inside, positive outside (exact up to float rounding)."""
    px = np.asarray(px, dtype=float)
    py = np.asarray(py, dtype=float)
    shape = np.broadcast(px, py).shape
    d2 = np.full(shape, np.inf)
    inside = np.zeros(shape, dtype=bool)
    n = len(V)
    for i in range(n):
        ax, ay = V[i]
        bx, by = V[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        l2 = ex * ex + ey * ey
        dx = px - ax
        dy = py - ay
        t = (dx * ex + dy * ey) * (1.0 / l2)
        np.clip(t, 0.0, 1.0, out=t)
        qx = dx - t * ex
        qy = dy - t * ey
        np.minimum(d2, qx * qx + qy * qy, out=d2)
        if ey != 0.0:
            cond = (ay > py) != (by > py)
            xi = ax + (py - ay) * (ex / ey)
            inside ^= cond & (px < xi)
    d = np.sqrt(d2)
    return np.where(inside, -d, d)


def _sd1(p, V) -> float:
    """Scalar signed_distance for one point (pure Python, same formulas)."""
    px, py = float(p[0]), float(p[1])
    n = len(V)
    d2 = math.inf
    inside = False
    for i in range(n):
        ax, ay = V[i]
        bx, by = V[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        dx, dy = px - ax, py - ay
        t = (dx * ex + dy * ey) / (ex * ex + ey * ey)
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        qx, qy = dx - t * ex, dy - t * ey
        q = qx * qx + qy * qy
        if q < d2:
            d2 = q
        if ey != 0.0 and ((ay > py) != (by > py)):
            if px < ax + (py - ay) * (ex / ey):
                inside = not inside
    d = math.sqrt(d2)
    return -d if inside else d


def _rot(th):
    c, s = math.cos(th), math.sin(th)
    return np.array([[c, -s], [s, c]])


def _crit_set(V, r):
    """Pieces of the boundary of {p : sd(p) >= r}: line segments (a, b) and circles (o, r)."""
    n = len(V)
    segs, circs = [], []
    for i in range(n):
        a = V[i]
        b = V[(i + 1) % n]
        if r > 0:
            e = b - a
            nout = np.array([e[1], -e[0]]) / np.linalg.norm(e)
            segs.append((a + r * nout, b + r * nout))
            circs.append((a, r))
        else:
            segs.append((a, b))
    return segs, circs


def _line_circle_params(a, D, o, rad):
    """s with |a + s D - o| = rad."""
    w = a - o
    A = D @ D
    B = 2 * (w @ D)
    C = w @ w - rad * rad
    disc = B * B - 4 * A * C
    if A == 0:
        return []
    if disc < 0:
        if disc > -1e-12 * (B * B + abs(4 * A * C) + 1e-300):
            disc = 0.0
        else:
            return []
    sq = math.sqrt(disc)
    return [(-B - sq) / (2 * A), (-B + sq) / (2 * A)]


def _curve_params(kind, geo, crit):
    """Curve parameters s in [0, 1] where a segment / arc meets the critical set.
    kind 'seg': geo = (a, b); kind 'arc': geo = (centre, start point, sweep angle)."""
    segs, circs = crit
    ss = [0.0, 1.0]
    if kind == "seg":
        a, b = geo
        D = b - a
        for (A, B) in segs:
            E = B - A
            den = D[0] * E[1] - D[1] * E[0]
            w = A - a
            if abs(den) <= 1e-14 * (np.linalg.norm(D) * np.linalg.norm(E) + 1e-300):
                if abs(w[0] * D[1] - w[1] * D[0]) <= 1e-12 * (np.linalg.norm(D) * (np.linalg.norm(w) + 1) + 1e-300):
                    dd = D @ D
                    if dd > 0:
                        ss += [(A - a) @ D / dd, (B - a) @ D / dd]
                continue
            t = (w[0] * E[1] - w[1] * E[0]) / den
            s = (w[0] * D[1] - w[1] * D[0]) / den
            if -1e-12 <= s <= 1 + 1e-12:
                ss.append(t)
        for (o, rad) in circs:
            ss += _line_circle_params(a, D, o, rad)
    else:
        ctr, p0, sweep = geo
        R0 = float(np.linalg.norm(p0 - ctr))
        if R0 == 0 or sweep == 0:
            return [0.0, 1.0]
        phi0 = math.atan2(p0[1] - ctr[1], p0[0] - ctr[0])
        pts = []
        for (A, B) in segs:
            E = B - A
            for s in _line_circle_params(A, E, ctr, R0):
                if -1e-12 <= s <= 1 + 1e-12:
                    pts.append(A + s * E)
        for (o, rad) in circs:
            d = o - ctr
            dl = float(np.linalg.norm(d))
            if dl == 0 or dl > R0 + rad or dl < abs(R0 - rad):
                continue
            aa = (R0 * R0 - rad * rad + dl * dl) / (2 * dl)
            hh = math.sqrt(max(R0 * R0 - aa * aa, 0.0))
            base = ctr + aa * d / dl
            perp = np.array([-d[1], d[0]]) / dl
            pts += [base + hh * perp, base - hh * perp]
        for P in pts:
            ang = math.atan2(P[1] - ctr[1], P[0] - ctr[0]) - phi0
            # map to the sweep direction
            if sweep > 0:
                ang = ang % (2 * math.pi)
            else:
                ang = -((-ang) % (2 * math.pi))
            ss.append(ang / sweep)
            if abs(ang) > math.pi:  # numerically next to the start
                ss.append((ang - math.copysign(2 * math.pi, ang)) / sweep)
    return sorted(s for s in ss if 0.0 <= s <= 1.0)


def _curve_point(kind, geo, s):
    if kind == "seg":
        a, b = geo
        return a + s * (b - a)
    ctr, p0, sweep = geo
    c_, s_ = math.cos(s * sweep), math.sin(s * sweep)
    d = p0 - ctr
    return ctr + np.array([c_ * d[0] - s_ * d[1], s_ * d[0] + c_ * d[1]])


def _curve_clear(kind, geo, V, r, crit, tol) -> bool:
    """Exact test that a finger (body frame) moving along a segment or a circular arc stays
    free: signed distance >= r - tol everywhere.  The curve is cut at its intersections
    with the boundary of {sd >= r} (edges, or offset edges and vertex circles for discs);
    each piece is then entirely free or entirely blocked and is tested at its midpoint."""
    ss = _curve_params(kind, geo, crit)
    for s0, s1 in zip(ss[:-1], ss[1:]):
        if s1 - s0 <= 1e-13:
            continue
        if _sd1(_curve_point(kind, geo, 0.5 * (s0 + s1)), V) < r - tol:
            return False
    return _sd1(_curve_point(kind, geo, 1.0), V) >= r - tol


def _segment_clear(a, b, V, r, tol) -> bool:
    return _curve_clear("seg", (np.asarray(a, float), np.asarray(b, float)), V, r,
                        _crit_set(V, r), tol)


# --------------------------------------------------------------------------- union-find
class _UF:
    __slots__ = ("parent", "flag")

    def __init__(self):
        self.parent = [0]
        self.flag = [False]

    def add(self, n):
        base = len(self.parent)
        self.parent.extend(range(base, base + n))
        self.flag.extend([False] * n)
        return base

    def find(self, x):
        p = self.parent
        root = x
        while p[root] != root:
            root = p[root]
        while p[x] != root:
            p[x], x = root, p[x]
        return root

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return ra
        if ra < rb:
            ra, rb = rb, ra
        self.parent[ra] = rb
        self.flag[rb] = self.flag[rb] or self.flag[ra]
        return rb


def _unique_pairs(a, b, na, nb):
    """Unique (a, b) pairs of positive local labels."""
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    a = a.astype(np.int64)
    b = b.astype(np.int64)
    size = (na + 1) * (nb + 1)
    code = a * (nb + 1) + b
    if size <= 2_000_000:
        cnt = np.bincount(code, minlength=size)
        code = np.flatnonzero(cnt)
    else:
        code = np.unique(code)
    return np.stack([code // (nb + 1), code % (nb + 1)], axis=1)


_S2 = ndimage.generate_binary_structure(2, 1)


# --------------------------------------------------------------------------- grid classification
class _Grid:
    """The voxel grid in COM-centred coordinates (e_x, e_y, theta).

    x centres: e_x = (ix + ix0) h  (q0 is the centre of a column);
    y centres: e_y = (iy + iy0 + 1/2) h  (q0 lies on the face between two rows);
    theta centres: theta_k (full turn, periodic, or a window around 0)."""

    def __init__(self, Vc, W, r, cells, n_theta, theta_window, pad_extra=0.0):
        self.rho = float(np.max(np.hypot(Vc[:, 0], Vc[:, 1])))
        self.h = h = self.rho / cells
        if n_theta is None:
            n_theta = 4 * math.ceil(2 * math.pi * cells / 4)
        self.n_full = int(n_theta)
        self.delta = 2 * math.pi / self.n_full
        if theta_window is None:
            self.thetas = np.arange(self.n_full) * self.delta
            self.wrap = True
        else:
            K = int(math.floor(theta_window / self.delta + 1e-9))
            self.thetas = np.arange(-K, K + 1) * self.delta
            self.wrap = False
        M = self.rho + max(_radii(r)) + 2.0 * h + pad_extra
        lo = W.min(axis=0) - M
        hi = W.max(axis=0) + M
        self.ix0 = int(math.floor(lo[0] / h))
        ix1 = int(math.ceil(hi[0] / h))
        self.iy0 = int(math.floor(lo[1] / h - 0.5))
        iy1 = int(math.ceil(hi[1] / h - 0.5))
        self.xs = (np.arange(self.ix0, ix1 + 1)) * h
        self.ys = (np.arange(self.iy0, iy1 + 1) + 0.5) * h
        self.shape = (len(self.ys), len(self.thetas), len(self.xs))

    def voxel_of(self, e):
        ix = int(round(e[0] / self.h)) - self.ix0
        iy = int(math.floor(e[1] / self.h)) - self.iy0
        return iy, ix

    def box(self, iy, ix):
        h = self.h
        x = self.xs[ix]
        y = self.ys[iy]
        return (x - h / 2, x + h / 2, y - h / 2, y + h / 2)


def _classify(grid, Vc, W, r, kinds=("nom", "cert", "poss")):
    """Boolean free masks of shape (ny, nt, nx):
    nom  : the voxel centre is free (classic voxel test);
    cert : every configuration of the closed voxel is free (certainly free);
    poss : some configuration of the closed voxel may be free (not certainly blocked).
    The margins use |p(q) - p(q_c)| <= |e - e_c| + 2 sin(|dtheta|/2) |w - e_c| for the
    finger's body-frame point p = R(theta)^T (w - e)."""
    ny, nt, nx = grid.shape
    h, rho = grid.h, grid.rho
    out = {k: np.ones(grid.shape, dtype=bool) for k in kinds}
    s2 = 2.0 * math.sin(grid.delta / 4.0)
    eps = 1e-9 * rho
    tiny = 1e-12 * rho
    for w, r in zip(W, _radii(r)):
        rcut = (rho + r + h * SQRT1_2 + eps) / (1.0 - s2) + 2.0 * h
        ix0 = int(np.searchsorted(grid.xs, w[0] - rcut))
        ix1 = int(np.searchsorted(grid.xs, w[0] + rcut, side="right"))
        iy0 = int(np.searchsorted(grid.ys, w[1] - rcut))
        iy1 = int(np.searchsorted(grid.ys, w[1] + rcut, side="right"))
        if ix1 <= ix0 or iy1 <= iy0:
            continue
        ax = (w[0] - grid.xs[ix0:ix1])[None, :]
        ay = (w[1] - grid.ys[iy0:iy1])[:, None]
        dist = np.hypot(ax, ay)
        m = h * SQRT1_2 + s2 * dist + eps
        for k, th in enumerate(grid.thetas):
            c, s = math.cos(th), math.sin(th)
            px = c * ax + s * ay
            py = -s * ax + c * ay
            sd = signed_distance(px, py, Vc)
            if "nom" in out:
                out["nom"][iy0:iy1, k, ix0:ix1] &= sd >= r - tiny
            if "cert" in out:
                out["cert"][iy0:iy1, k, ix0:ix1] &= sd >= r + m
            if "poss" in out:
                out["poss"][iy0:iy1, k, ix0:ix1] &= sd >= r - m
    return out


# --------------------------------------------------------------------------- seeds (lift from q0)
def _theta_slice(grid, th):
    k = int(round(th / grid.delta))
    if grid.wrap:
        return k % grid.n_full
    k += grid.k0
    return k if 0 <= k < len(grid.thetas) else None


def _lift_seeds(grid, free, Vc, W, r, ndir=48, max_cells=10.0):
    """Certified connections from q0 into voxels marked free.

    Candidate motions: a rotation by alpha (0 or +-{1/2, 1, 2, 3, 4, 6, 8, 11, 15} theta
    steps) about a pivot (the centre of mass, finger 1 or finger 2), followed by a straight
    translation along one of ``ndir`` directions until a free voxel of the slice containing
    alpha is entered.  In the body frame each finger then moves on a circular arc followed
    by a segment; both are checked exactly (_curve_clear).  Rotation sizes are tried in
    increasing order and the search stops one size after the first success.  Returns a
    list of (iy, k, ix, cost) where cost = max of U - U0 along the certified motion."""
    h = grid.h
    tol = 1e-9 * grid.rho
    rs = _radii(r)
    crits = [_crit_set(Vc, ri) for ri in rs]
    ny, nt, nx = grid.shape
    seeds = {}
    phis = np.array([math.pi / 2] + [2 * math.pi * i / ndir + 1e-3 for i in range(ndir)])
    D = np.stack([np.cos(phis), np.sin(phis)], axis=1)              # (nd, 2)
    steps = np.arange(0, int(max_cells * 8) + 1) * (h / 8.0)       # (ns,)
    pivots = [np.zeros(2), W[0], W[1]]
    levels = [[0.0]] + [[sg * mm * grid.delta for sg in (1, -1)]
                        for mm in (0.5, 1, 2, 3, 4, 6, 8, 11, 15)]
    success_level = None
    for li, lev in enumerate(levels):
        if success_level is not None and li > success_level + 1:
            break
        for al in lev:
            k = _theta_slice(grid, al)
            if k is None:
                continue
            R = _rot(al)
            for pi_, P in enumerate(pivots):
                if al == 0.0 and pi_ > 0:
                    continue
                e_al = P - R @ P
                if not all(_curve_clear("arc", (P, w, -al), Vc, ri, crit, tol)
                           for w, ri, crit in zip(W, rs, crits)):
                    continue
                aa = np.linspace(0.0, al, 201)
                arc_u = float(np.max(P[1] - (np.sin(aa) * P[0] + np.cos(aa) * P[1])))
                arc_u = max(arc_u + float(np.linalg.norm(P)) * (al / 200.0) ** 2, 0.0)
                p0 = [R.T @ (w - e_al) for w in W]
                E = e_al[None, None, :] + steps[None, :, None] * D[:, None, :]   # (nd, ns, 2)
                IX = np.rint(E[..., 0] / h).astype(np.int64) - grid.ix0
                IY = np.floor(E[..., 1] / h).astype(np.int64) - grid.iy0
                inside = (IX >= 0) & (IX < nx) & (IY >= 0) & (IY < ny)
                fr = np.zeros(IX.shape, dtype=bool)
                fr[inside] = free[IY[inside], k, IX[inside]]
                # a direction is only followed while it stays inside the grid
                outside_before = np.cumsum(~inside, axis=1) > 0
                fr &= ~outside_before
                for di in np.flatnonzero(fr.any(axis=1)):
                    si = int(np.argmax(fr[di]))
                    t = float(steps[si])
                    v = D[di]
                    iy, ix = int(IY[di, si]), int(IX[di, si])
                    x0, x1, y0, y1 = grid.box(iy, ix)
                    tmin = 0.0
                    for lo_, hi_, ee, vv in ((x0, x1, e_al[0], v[0]), (y0, y1, e_al[1], v[1])):
                        if abs(vv) < 1e-15:
                            continue
                        ta, tb = (lo_ - ee) / vv, (hi_ - ee) / vv
                        tmin = max(tmin, min(ta, tb))
                    te = min(max(tmin, 0.0), t)
                    vb = R.T @ v
                    if te > 0 and not all(_curve_clear("seg", (pp, pp - te * vb), Vc, ri, crit,
                                                       tol) for pp, ri, crit in zip(p0, rs, crits)):
                        continue
                    cost = max(arc_u, e_al[1], e_al[1] + te * v[1])
                    key = (iy, k, ix)
                    if key not in seeds or seeds[key] > cost:
                        seeds[key] = cost
                    if success_level is None:
                        success_level = li
    return [(iy, k, ix, cst) for (iy, k, ix), cst in seeds.items()]


# --------------------------------------------------------------------------- local minimum test
def _features(Vc, w, r, tol):
    """Contact features of a finger (body frame, theta = 0): list of ('edge', a, n) with the
    outward unit normal n (constraint n.p = n.a + r) and ('vertex', v) for discs touching a
    vertex (constraint |p - v| = r)."""
    feats = []
    n = len(Vc)
    for i in range(n):
        a = Vc[i]
        b = Vc[(i + 1) % n]
        e = b - a
        L = np.linalg.norm(e)
        t = (w - a) @ e / (L * L)
        nout = np.array([e[1], -e[0]]) / L
        dist = (w - a) @ nout
        if abs(dist - r) <= tol and -tol / L <= t <= 1 + tol / L:
            feats.append(("edge", a, nout))
    if r > 0:
        for i in range(n):
            if abs(np.linalg.norm(w - Vc[i]) - r) <= tol:
                feats.append(("vertex", Vc[i]))
    return feats


def _solve_two(f1, w1, f2, w2, th, r):
    """Translations e with both fingers on their features at rotation th (r: one radius or a pair)."""
    R = _rot(th)
    lines, circles = [], []
    for f, w, r in ((f1, w1, _radii(r)[0]), (f2, w2, _radii(r)[1])):
        if f[0] == "edge":
            g = R @ f[2]
            lines.append((g, g @ w - (f[2] @ f[1] + r)))   # g.e = const
        else:
            circles.append((w - R @ f[1], r))               # |e - centre| = r
    sols = []
    if len(lines) == 2:
        A = np.array([lines[0][0], lines[1][0]])
        if abs(np.linalg.det(A)) < 1e-12:
            return []
        sols.append(np.linalg.solve(A, np.array([lines[0][1], lines[1][1]])))
    elif len(lines) == 1:
        g, cst = lines[0]
        ctr, rad = circles[0]
        foot = ctr + (cst - g @ ctr) * g
        dd = rad * rad - np.sum((foot - ctr) ** 2)
        if dd < 0:
            return []
        tvec = np.array([-g[1], g[0]])
        sols += [foot + math.sqrt(dd) * tvec, foot - math.sqrt(dd) * tvec]
    else:
        (c1, r1), (c2, r2) = circles
        dvec = c2 - c1
        dl = np.linalg.norm(dvec)
        if dl == 0 or dl > r1 + r2:
            return []
        a = (r1 * r1 - r2 * r2 + dl * dl) / (2 * dl)
        hh = max(r1 * r1 - a * a, 0.0)
        base = c1 + a * dvec / dl
        perp = np.array([-dvec[1], dvec[0]]) / dl
        sols += [base + math.sqrt(hh) * perp, base - math.sqrt(hh) * perp]
    return sols


def _config_free(Vc, W, r, e, th, tol):
    R = _rot(th)
    for w, r in zip(W, _radii(r)):
        p = R.T @ (w - e)
        if _sd1(p, Vc) < r - tol:
            return False
    return True


def _local_min_test(Vc, W, r, rho):
    """Classify q0: 'strict' (no lower or equal free configuration found nearby),
    'flat' (a free configuration at the same height exists nearby) or 'not_min' (a
    strictly lower free configuration exists nearby).  Samples: a dense sphere of
    directions (first-order descents), every two-contact curve through q0 and the
    single-contact surfaces (second-order descents)."""
    tol_free = 1e-12 * rho
    tol_u = 1e-11 * rho
    status = "strict"
    witness = None

    def check(e, th):
        nonlocal status, witness
        if not _config_free(Vc, W, r, e, th, tol_free):
            return
        u = e[1]
        if u < -tol_u:
            status, witness = "not_min", (float(e[0]), float(e[1]), float(th))
        elif u <= tol_u and status == "strict":
            status, witness = "flat", (float(e[0]), float(e[1]), float(th))

    # dense directions in (e_x, e_y, rho*theta)
    npts = 3000
    i = np.arange(npts) + 0.5
    zz = 1 - 2 * i / npts
    phi = i * math.pi * (3 - math.sqrt(5))
    rr = np.sqrt(1 - zz * zz)
    dirs = np.stack([rr * np.cos(phi), rr * np.sin(phi), zz], axis=1)
    axes = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    dirs = np.concatenate([axes, dirs])
    def free_many(E, TH):
        ok = np.ones(len(TH), dtype=bool)
        cth, sth = np.cos(TH), np.sin(TH)
        for w, ri in zip(W, _radii(r)):
            ax = w[0] - E[:, 0]
            ay = w[1] - E[:, 1]
            ok &= signed_distance(cth * ax + sth * ay, -sth * ax + cth * ay, Vc) >= ri - tol_free
        return ok

    for eps in (1e-3 * rho, 1e-4 * rho):
        E = eps * dirs[:, :2]
        TH = eps * dirs[:, 2] / rho
        ok = free_many(E, TH)
        for f in (0.25, 0.5, 0.75):
            ok &= free_many(f * E, f * TH)
        low = ok & (E[:, 1] < -tol_u)
        if low.any():
            k = int(np.flatnonzero(low)[0])
            return "not_min", (float(E[k, 0]), float(E[k, 1]), float(TH[k]))
        flat = ok & (np.abs(E[:, 1]) <= tol_u)
        if flat.any() and status == "strict":
            k = int(np.flatnonzero(flat)[0])
            status, witness = "flat", (float(E[k, 0]), float(E[k, 1]), float(TH[k]))
    tol_feat = 1e-9 * rho
    feats = [_features(Vc, w, ri, tol_feat) for w, ri in zip(W, _radii(r))]

    def in_contact(e, th):
        # A point of the two-contact curve through q0 keeps both fingers on the part's
        # boundary; a solution of the two feature *lines* can be a far, contact-free
        # configuration that is lower but not a local descent.
        R = _rot(th)
        return all(abs(_sd1(R.T @ (w - e), Vc) - ri) <= 1e-7 * rho for w, ri in zip(W, _radii(r)))

    for eth in (1e-3, 3e-4):
        for f1 in feats[0]:
            for f2 in feats[1]:
                for th in (eth, -eth):
                    for e in _solve_two(f1, W[0], f2, W[1], th, r):
                        if np.linalg.norm(e) < 30 * eth * rho and in_contact(e, th):
                            check(e, th)
        # single-contact surfaces
        for fi, (fl, w, ri) in enumerate(zip(feats, W, _radii(r))):
            for f in fl:
                for th in (eth, -eth, 0.0):
                    R = _rot(th)
                    if f[0] == "edge":
                        g = R @ f[2]
                        cst = g @ w - (f[2] @ f[1] + ri)
                        tv = np.array([-g[1], g[0]])
                        for s in (-1.0, -0.3, 0.3, 1.0):
                            check(cst * g + s * eth * rho * tv, th)
                    else:
                        ctr = w - R @ f[1]
                        for ang in np.linspace(0, 2 * np.pi, 24, endpoint=False):
                            check(ctr + ri * np.array([math.cos(ang), math.sin(ang)]), th)
        if status == "not_min":
            return status, witness
    return status, witness


# --------------------------------------------------------------------------- minimax row sweep
def _sweep(grid, free, seeds, level_of_row, stop_row=None):
    """Bottom-up row sweep (union-find over 2-D labelled rows, 4-connectivity in a row,
    theta periodic, 6-connectivity between rows).

    Returns the smallest row J such that an active seed is connected, through free voxels
    of rows <= J, to the outer layer of the grid (None: no escape, caged).  seeds: list of
    (iy, k, ix, cost); a seed becomes active at the first row j >= iy with
    level_of_row(j) >= cost.  With stop_row the sweep stops after that row and returns the
    state (uf, active ids, last row labels, their base)."""
    ny, nt, nx = free.shape
    uf = _UF()
    prev = None
    prev_base = 0
    prev_n = 0
    pending = sorted(seeds, key=lambda s: s[0])
    seed_rows = {s[0] for s in seeds}
    labs_hist = {}
    active = []
    last = ny - 1 if stop_row is None else stop_row
    for j in range(last + 1):
        lab, n = ndimage.label(free[j], structure=_S2)
        base = uf.add(n) if n else len(uf.parent)
        if j in seed_rows:
            labs_hist[j] = (lab, base)
        if n:
            if grid.wrap:
                a, b = lab[0, :], lab[-1, :]
                sel = (a > 0) & (b > 0)
                for pa, pb in _unique_pairs(a[sel], b[sel], n, n):
                    uf.union(base + int(pa) - 1, base + int(pb) - 1)
            bl = np.unique(np.concatenate([lab[:, 0], lab[:, -1]] +
                                          ([lab.ravel()] if j in (0, ny - 1) else [])))
            for l_ in bl[bl > 0]:
                rt = uf.find(base + int(l_) - 1)
                uf.flag[rt] = True
            if prev is not None and prev_n:
                sel = (lab > 0) & (prev > 0)
                for pa, pb in _unique_pairs(lab[sel], prev[sel], n, prev_n):
                    uf.union(base + int(pa) - 1, prev_base + int(pb) - 1)
        keep = []
        for s in pending:
            iy, k, ix, cost = s
            if iy <= j and level_of_row(j) >= cost:
                lab_s, base_s = labs_hist[iy]
                l_ = lab_s[k, ix]
                if l_ > 0:
                    active.append(base_s + int(l_) - 1)
            else:
                keep.append(s)
        pending = keep
        if stop_row is None:
            for s in active:
                if uf.flag[uf.find(s)]:
                    return j
        prev, prev_base, prev_n = lab, base, n
    if stop_row is not None:
        return uf, active, prev, prev_base, labs_hist
    return None


def _escape_point(grid, free, seeds, J, Vc, W, r, level_of_row):
    """Locate the puncture of the nominal run at row J.

    The sweep is replayed up to row J-1, which tells for every label of row J-1 whether it
    belongs to the seed side A or touches the outer layer (escape side B).  In row J the
    exact lowest free height ("floor") of each column (x, theta) above a blocked voxel is
    found by bisection between the row centres J-1 and J (columns above free voxels get
    the floor y_{J-1}).  A binary search on a threshold tau finds the smallest tau for
    which the row-J voxels with floor <= tau join A and B (through in-row adjacency and the
    labels underneath).  The voxel with floor tau is the bottleneck: (x, floor, theta) is the
    estimated puncture and tau a sub-row estimate of the escape level."""
    ny, nt, nx = free.shape
    row = free[J]
    A_roots, B_below = set(), np.zeros((nt, nx), bool)
    A_below = np.zeros((nt, nx), bool)
    A_row = np.zeros((nt, nx), bool)
    below_root = np.zeros((nt, nx), np.int64)
    if J > 0:
        uf, active, prev, prev_base, labs_hist = _sweep(grid, free, seeds, level_of_row,
                                                        stop_row=J - 1)
        for s in seeds:
            iy, k, ix, cost = s
            if iy < J and level_of_row(J) >= cost:
                l_ = labs_hist[iy][0][k, ix]
                if l_ > 0:
                    active.append(labs_hist[iy][1] + int(l_) - 1)
        A_roots = {uf.find(a) for a in active}
        ul = np.unique(prev[prev > 0])
        roots = np.array([uf.find(prev_base + int(l_) - 1) for l_ in ul], dtype=np.int64)
        lut_root = np.zeros(int(prev.max()) + 1, dtype=np.int64)
        lut_A = np.zeros(int(prev.max()) + 1, dtype=bool)
        lut_B = np.zeros(int(prev.max()) + 1, dtype=bool)
        lut_root[ul] = roots + 1
        lut_A[ul] = [rt in A_roots for rt in roots]
        lut_B[ul] = [uf.flag[rt] for rt in roots]
        below_root = lut_root[prev]
        A_below = lut_A[prev]
        B_below = lut_B[prev]
    for (iy, k, ix, cost) in seeds:
        if iy == J and level_of_row(J) >= cost:
            A_row[k, ix] = True
    # floors
    floor = np.full((nt, nx), np.inf)
    if J > 0:
        floor[row & (below_root > 0)] = grid.ys[J - 1]
        cols = np.nonzero(row & (below_root == 0))
        if len(cols[0]):
            th = grid.thetas[cols[0]]
            ex = grid.xs[cols[1]]
            lo = np.full(len(th), grid.ys[J - 1])
            hi = np.full(len(th), grid.ys[J])
            cth, sth = np.cos(th), np.sin(th)
            for _ in range(30):
                mid = 0.5 * (lo + hi)
                ok = np.ones(len(th), bool)
                for w, ri in zip(W, _radii(r)):
                    ax = w[0] - ex
                    ay = w[1] - mid
                    ok &= signed_distance(cth * ax + sth * ay, -sth * ax + cth * ay, Vc) >= ri
                hi = np.where(ok, mid, hi)
                lo = np.where(ok, lo, mid)
            floor[cols] = hi
    else:
        floor[row] = grid.ys[J]
    edge_B = np.zeros((nt, nx), bool)
    edge_B[:, 0] = edge_B[:, -1] = True
    if J in (0, ny - 1):
        edge_B[:] = True

    def joined(tau):
        m = row & (floor <= tau)
        lab, n = ndimage.label(m, structure=_S2)
        if n == 0:
            return False
        parent = list(range(n + 1))

        def find(x):
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        def union(a, b):
            ra, rb = find(a), find(b)
            if ra != rb:
                parent[ra] = rb
        if grid.wrap:
            a, b = lab[0, :], lab[-1, :]
            sel = (a > 0) & (b > 0)
            for pa, pb in _unique_pairs(a[sel], b[sel], n, n):
                union(int(pa), int(pb))
        # labels underneath: group row labels sharing a lower root
        sel = m & (below_root > 0)
        if sel.any():
            pairs = np.unique(np.stack([lab[sel], below_root[sel]], axis=1), axis=0)
            first = {}
            for l_, rt in pairs.tolist():
                if rt in first:
                    union(l_, first[rt])
                else:
                    first[rt] = l_
        la = {find(int(x)) for x in np.unique(lab[m & (A_below | A_row)])}
        lb = {find(int(x)) for x in np.unique(lab[m & (B_below | edge_B)])}
        return bool(la & lb)

    vals = np.unique(floor[row])
    if len(vals) == 0 or not joined(vals[-1]):
        return None
    lo_i, hi_i = 0, len(vals) - 1
    while lo_i < hi_i:
        mid_i = (lo_i + hi_i) // 2
        if joined(vals[mid_i]):
            hi_i = mid_i
        else:
            lo_i = mid_i + 1
    tau = vals[lo_i]
    ks, ixs = np.nonzero(row & (floor == tau))
    k, ix = int(ks[0]), int(ixs[0])
    return float(grid.xs[ix]), float(tau), float(grid.thetas[k])


def _label3_wrap(mask, wrap, axis=1):
    """ndimage.label (face connectivity) with the given axis periodic when wrap."""
    st = ndimage.generate_binary_structure(mask.ndim, 1)
    if not wrap:
        return ndimage.label(mask, structure=st)
    first = np.take(mask, [0], axis=axis)
    padded = np.concatenate([mask, first], axis=axis)
    lab, n = ndimage.label(padded, structure=st)
    a = np.take(lab, [0], axis=axis).ravel()
    b = np.take(lab, [padded.shape[axis] - 1], axis=axis).ravel()
    lab = np.take(lab, np.arange(mask.shape[axis]), axis=axis)
    sel = (a > 0) & (b > 0)
    if n == 0:
        return lab, 0
    if sel.any():
        g = coo_matrix((np.ones(int(sel.sum())), (a[sel], b[sel])), shape=(n + 1, n + 1))
    else:
        g = coo_matrix((n + 1, n + 1))
    nc, cc = connected_components(g, directed=False)
    _, inv = np.unique(cc[1:], return_inverse=True)
    remap = np.zeros(n + 1, dtype=np.int64)
    remap[1:] = inv + 1
    return remap[lab], int(inv.max()) + 1


# --------------------------------------------------------------------------- depth
def brute_force_depth(vertices, com, fingers, radius=0.0, cells=100, n_theta=None,
                      theta_window=None, bracket=True):
    """Brute-force basket-grasp depth by voxel search of (x, y, theta) configuration space.

    Parameters
    ----------
    vertices : CCW polygon at the grasp pose (numbers or rational strings).
    com      : centre of mass (None -> area centroid).
    fingers  : the two finger points (disc centres when radius > 0).
    radius   : finger radius r (0 = point fingers), or a pair (r1, r2): finger i is blocked
               where its centre is closer than its own r_i to the part.
    cells    : grid cells per part radius rho = max |vertex - com| in x and y (h = rho/cells).
    n_theta  : number of theta slices over a full turn; default 4*ceil(2 pi cells / 4), i.e.
               the farthest vertex moves about one cell (rho*dtheta <= h) per step.
    theta_window : if given, restrict theta to [-w, w] (no wrap).  The result is then the
               depth of the *restricted* problem: depth_high is still an upper bound of the
               true depth, depth_low is a lower bound only if the whole minimax escape path
               stays in the window (the caller's assumption).  Beware: the path must stay in
               the window all the way to the box boundary, not just at the puncture (for
               the convex-hexagon example the puncture is at theta ~ -0.55 but the path
               then keeps rotating; with a window of 1.8 rad the depth found is 0.87
               instead of 0.59).
    bracket  : also compute the rigorous bracket (two more sweeps).

    Method
    ------
    COM-centred configuration space (U depends only on e_y) is voxelised over a box whose
    outer layer means escape (COM farther than rho + r + 1.5 h outside the fingers'
    bounding box: the part is then entirely left / right / above / below every finger and
    can fall away without rising).  Per theta slice the finger's body-frame point
    p = R^T (w - e) is classified by its exact signed distance to B.  The minimax escape
    level is found by a bottom-up row sweep (union-find over 2-D labelled rows, theta
    periodic) = the smallest row J such that the seed is connected to the outer layer
    through free voxels of rows <= J.

    Three runs of the sweep:
    * nominal (``depth``): voxel centre free, U = U(centre), seeds: free voxels reached from
      q0 by exactly-checked lifts (see _lift_seeds: a small rotation about the centre of
      mass or a finger, then a straight translation; finger arcs and segments are checked
      exactly against the polygon).
    * ``depth_high`` (rigorous upper bound): voxels whose *whole* closed box is free
      (margin |de| + 2 sin(dtheta/2)|w - e| on the signed distance), U = sup over the voxel,
      seeds reached by exactly-checked lifts.  A chain of face-adjacent entirely-free boxes
      contains a genuine free path, so the true depth is <= depth_high.
    * ``depth_low`` (rigorous lower bound): voxels not certainly blocked, U = inf over the
      voxel, seeds = the voxels containing q0.  Every voxel met by a true escape path (and,
      for corner/edge passages, every voxel sharing that point) is in this set, so the true
      depth is >= depth_low.
    The bracket is therefore a rigorous resolution-error estimate (up to floating point
    rounding), not a comparison of two runs.  Its width is roughly 2*(1.2 h)*(sum of the
    contact force multipliers at the puncture) + h, plus the rise needed to lift a wedged
    grasp (e.g. a finger in a concave corner) into an entirely free voxel (upper side).  The
    lower bound becomes weak (down to 0) when a c-obstacle is only a few cells thick, e.g.
    a finger close to a vertex of the part or a thin wall: the shrunk obstacle then leaks.

    If q0 is not a local minimum (a strictly lower free configuration is found next to q0 by
    the sampled local test), depth = depth_low = depth_high = 0 and ``local_min`` is False.
    ``local_min_status`` 'flat' means a free configuration at the same height was found next
    to q0 (not a strict minimum, e.g. an edge resting on both fingers); the depth is then
    still computed (it is ~0 when the part can slide off).

    ``depth_refined`` is a sub-row estimate of the nominal escape level: inside the critical
    row the exact lowest free height of every (x, theta) column is found by bisection and the
    bottleneck is located by a threshold search (see _escape_point); it is usually much
    closer to the exact depth than ``depth`` but carries no guarantee.  ``depth_high`` is
    inf when no certified lift into an entirely free voxel was found (very tight grasps at
    coarse resolution).

    Returns a dict with depth, depth_low, depth_high, depth_refined, escape_config (dx, dy,
    theta of the located puncture of the nominal run), escape_level (= U0 + depth), U0,
    local_min, local_min_status ('strict' | 'flat' | 'not_min'), local_witness, caged (no
    escape even at the top of the box: depth = inf), depth_in_bracket, h, n_theta, cells,
    grid_shape (ny, n_theta_used, nx), n_lift_seeds, n_cert_seeds and times (seconds per
    stage and 'total').
    """
    t_start = time.perf_counter()
    V = _pts(vertices)
    X = _pts(fingers)
    if len(X) != 2:
        raise ValueError("two fingers expected")
    c = area_centroid(V) if com is None else np.array([_num(com[0]), _num(com[1])])
    r = _radii(radius)
    Vc = V - c
    W = X - c
    U0 = float(c[1])
    rho = float(np.max(np.hypot(Vc[:, 0], Vc[:, 1])))
    times = {}

    t0 = time.perf_counter()
    status, witness = _local_min_test(Vc, W, r, rho)
    times["local_test"] = time.perf_counter() - t0

    grid = _Grid(Vc, W, r, cells, n_theta, theta_window)
    grid.k0 = int(np.argmin(np.abs(grid.thetas)))
    res = {"U0": U0, "local_min": status != "not_min", "local_min_status": status,
           "local_witness": witness, "h": grid.h, "n_theta": grid.n_full,
           "grid_shape": grid.shape, "theta_window": theta_window, "cells": cells}
    if status == "not_min":
        res.update(depth=0.0, depth_low=0.0, depth_high=0.0, escape_config=None,
                   depth_refined=0.0, escape_level=U0, caged=False, depth_in_bracket=True)
        times["total"] = time.perf_counter() - t_start
        res["times"] = times
        return res

    t0 = time.perf_counter()
    kinds = ("nom", "cert", "poss") if bracket else ("nom",)
    masks = _classify(grid, Vc, W, r, kinds)
    times["classify"] = time.perf_counter() - t0
    h = grid.h

    def level_fn(kind):
        if kind == "nom":
            return lambda j: float(grid.ys[j])
        if kind == "cert":
            return lambda j: float(grid.ys[j]) + h / 2
        return lambda j: float(grid.ys[j]) - h / 2

    def run(kind):
        free = masks[kind]
        if kind == "poss":
            iyq = -grid.iy0 - 1
            seeds = [(iy, grid.k0, -grid.ix0, -math.inf) for iy in (iyq, iyq + 1)]
        else:
            seeds = _lift_seeds(grid, free, Vc, W, r)
        if not seeds:
            return None, None, seeds
        lf = level_fn(kind)
        J = _sweep(grid, free, seeds, lf)
        if J is None:
            return math.inf, None, seeds
        level = lf(J)
        if kind == "cert":
            level = max(level, min(s[3] for s in seeds))
        return level, J, seeds

    t0 = time.perf_counter()
    lev, J, seeds = run("nom")
    times["sweep_nominal"] = time.perf_counter() - t0
    if lev is None:
        raise RuntimeError("no free voxel reachable from q0 by a certified lift; "
                           "increase cells")
    caged = math.isinf(lev)
    esc = None
    refined = None
    if not caged:
        t0 = time.perf_counter()
        pt = _escape_point(grid, masks["nom"], seeds, J, Vc, W, r, level_fn("nom"))
        if pt is not None:
            ex, ey, th = pt
            Rm = _rot(th)
            d = np.array([ex, ey]) + c - Rm @ c
            th_out = math.remainder(th, 2 * math.pi)
            esc = (float(d[0]), float(d[1]), float(th_out))
            refined = max(0.0, ey)
        times["escape_point"] = time.perf_counter() - t0
    depth = max(0.0, lev)
    lo, hi = None, None
    n_cert_seeds = None
    if bracket:
        t0 = time.perf_counter()
        lev_hi, _, cseeds = run("cert")
        n_cert_seeds = len(cseeds)
        lev_lo, _, _ = run("poss")
        times["sweep_bracket"] = time.perf_counter() - t0
        hi = math.inf if lev_hi is None else max(0.0, lev_hi)
        lo = 0.0 if lev_lo is None else max(0.0, lev_lo)
    res.update(depth=depth, depth_low=lo, depth_high=hi, escape_config=esc,
               depth_refined=refined, escape_level=U0 + depth, caged=caged,
               n_lift_seeds=len(seeds), n_cert_seeds=n_cert_seeds)
    if bracket:
        res["depth_in_bracket"] = bool(lo <= depth <= hi)
    times["total"] = time.perf_counter() - t_start
    res["times"] = times
    return res


# --------------------------------------------------------------------------- drop-off
def _deep_point(V, n, m, res=160):
    """An interior point of V on the side n.(x - m) > 0, as far from the boundary as
    possible (grid search).  Returns (point, clearance)."""
    lo = V.min(axis=0)
    hi = V.max(axis=0)
    gx = np.linspace(lo[0], hi[0], res)
    gy = np.linspace(lo[1], hi[1], res)
    PX, PY = np.meshgrid(gx, gy)
    sd = signed_distance(PX, PY, V)
    side = n[0] * (PX - m[0]) + n[1] * (PY - m[1])
    score = np.where((sd < 0) & (side > 0), -sd, -np.inf)
    k = int(np.argmax(score))
    if not np.isfinite(score.ravel()[k]):
        raise ValueError("the part has no interior on the basket side of the finger line")
    return np.array([PX.ravel()[k], PY.ravel()[k]]), float(score.ravel()[k])


def _bar_covered(grid, Vc, Wk, u_body_shrink, tol, mask=None):
    """(ny, nt, nx) mask: the moved part meets the open finger bar: the bar properly crosses
    an edge, or the bar shrunk by ``u_body_shrink`` at both ends comes within ``tol`` of
    the part's boundary (so that resting on / sliding along the bar counts, while hugging
    a finger from outside does not).  Only voxels in ``mask`` are evaluated."""
    out = np.zeros(grid.shape, dtype=bool)
    if mask is None:
        mask = np.ones(grid.shape, dtype=bool)
    iy, k, ix = np.nonzero(mask)
    if len(iy) == 0:
        return out
    th = grid.thetas[k]
    c, s = np.cos(th), np.sin(th)
    ex_, ey_ = grid.xs[ix], grid.ys[iy]
    L = float(np.linalg.norm(Wk[1] - Wk[0]))
    f = min(u_body_shrink / L, 0.5) if L > 0 else 0.5
    pts = []
    for w in (Wk[0], Wk[1], Wk[0] + f * (Wk[1] - Wk[0]), Wk[1] - f * (Wk[1] - Wk[0])):
        ax = w[0] - ex_
        ay = w[1] - ey_
        pts.append((c * ax + s * ay, -s * ax + c * ay))
    (p1x, p1y), (p2x, p2y), (q1x, q1y), (q2x, q2y) = pts
    dx, dy = p2x - p1x, p2y - p1y
    qx, qy = q2x - q1x, q2y - q1y
    qq = np.maximum(qx * qx + qy * qy, 1e-300)
    acc = np.zeros(len(iy), dtype=bool)
    tol2 = tol * tol
    n = len(Vc)
    for i in range(n):
        ax_, ay_ = Vc[i]
        bx_, by_ = Vc[(i + 1) % n]
        ex, ey = bx_ - ax_, by_ - ay_
        o1 = ex * (p1y - ay_) - ey * (p1x - ax_)
        o2 = ex * (p2y - ay_) - ey * (p2x - ax_)
        o3 = dx * (ay_ - p1y) - dy * (ax_ - p1x)
        o4 = dx * (by_ - p1y) - dy * (bx_ - p1x)
        acc |= (o1 * o2 < 0) & (o3 * o4 < 0)
        ll = ex * ex + ey * ey
        for (px, py) in ((q1x, q1y), (q2x, q2y)):
            t = np.clip(((px - ax_) * ex + (py - ay_) * ey) / ll, 0.0, 1.0)
            acc |= (px - ax_ - t * ex) ** 2 + (py - ay_ - t * ey) ** 2 <= tol2
        t = np.clip(((ax_ - q1x) * qx + (ay_ - q1y) * qy) / qq, 0.0, 1.0)
        acc |= (ax_ - q1x - t * qx) ** 2 + (ay_ - q1y - t * qy) ** 2 <= tol2
    out[iy, k, ix] = acc
    return out


def _line_hits(grid, Vc, mid, u, iy, k, ix):
    """Sorted parameters lam (world length, from the fixed midpoint ``mid`` along ``u``) where
    the finger line meets the boundary of the part moved to the voxel centres (iy, k, ix);
    NaN padded, shape (len(iy), n).  Edges are half-open [C, D) so that a transversal
    crossing at a vertex counts once (voxel centres are in general position)."""
    th = grid.thetas[k]
    c, s = np.cos(th), np.sin(th)
    ax, ay = mid[0] - grid.xs[ix], mid[1] - grid.ys[iy]
    mx, my = c * ax + s * ay, -s * ax + c * ay          # body frame R^T (mid - e)
    ux, uy = c * u[0] + s * u[1], -s * u[0] + c * u[1]  # body frame R^T u
    n = len(Vc)
    lam = np.full((len(iy), n), np.nan)
    for i in range(n):
        cx, cy = Vc[i]
        qx, qy = Vc[(i + 1) % n][0] - cx, Vc[(i + 1) % n][1] - cy
        den = ux * qy - uy * qx
        rx, ry = cx - mx, cy - my
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (rx * qy - ry * qx) / den
            w = (rx * uy - ry * ux) / den
        ok = (np.abs(den) > 1e-14) & (w >= 0.0) & (w < 1.0)
        lam[:, i] = np.where(ok, t, np.nan)
    lam.sort(axis=1)
    return lam


def _some_opening(lo, hi, fs, fe):
    """Whether [lo, hi] (arrays) contains a point outside every open interval (fs, fe)
    (arrays of shape (N, m), rows sorted by fs, unused slots fs = +inf)."""
    cur = lo.copy()
    ok = np.zeros(lo.shape, dtype=bool)
    for j in range(fs.shape[1]):
        gap = fs[:, j] >= cur
        ok |= gap & (cur <= hi)
        cur = np.where(gap, cur, np.maximum(cur, fe[:, j]))
    ok |= cur <= hi
    return ok & (lo <= hi)


def _disc_line_hits(grid, Vc, mid, u, iy, k, ix, r, lam0=None):
    """Like _line_hits, for a disc finger of radius ``r``: the sorted parameters where the finger
    line meets the boundary of the (exact, rounded) c-obstacle {p : sd(p) < r} of the part moved
    to the voxel centres, NaN padded; consecutive pairs are the inside intervals.  The obstacle
    is the part's interior together with the open capsules {dist(p, edge) < r} of its edges; its
    trace on the line is the union of the part's inside intervals (``lam0``, from _line_hits)
    and one open interval per capsule (a capsule is convex: the union of the traces of its two
    end discs and of its rectangle), merged.  r == 0 returns _line_hits itself."""
    if lam0 is None:
        lam0 = _line_hits(grid, Vc, mid, u, iy, k, ix)
    if r == 0.0:
        return lam0
    th = grid.thetas[k]
    c, s = np.cos(th), np.sin(th)
    ax, ay = mid[0] - grid.xs[ix], mid[1] - grid.ys[iy]
    mx, my = c * ax + s * ay, -s * ax + c * ay
    ux, uy = c * u[0] + s * u[1], -s * u[0] + c * u[1]
    N = len(iy)
    n = len(Vc)
    inf = np.inf
    los, his = [], []

    def disc_iv(cx, cy):
        wx, wy = mx - cx, my - cy
        b = wx * ux + wy * uy
        dd = b * b - (wx * wx + wy * wy - r * r)
        ok = dd > 0
        sq = np.sqrt(np.where(ok, dd, 0.0))
        return np.where(ok, -b - sq, inf), np.where(ok, -b + sq, -inf)

    def clip(lo, hi, a, b, vmin, vmax):
        # restrict (lo, hi) to {lam : vmin < a + lam b < vmax}
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (vmin - a) / b
            t2 = (vmax - a) / b
        small = np.abs(b) <= 1e-15
        inside = (a > vmin) & (a < vmax)
        lo2 = np.where(small, np.where(inside, lo, inf), np.maximum(lo, np.minimum(t1, t2)))
        hi2 = np.where(small, np.where(inside, hi, -inf), np.minimum(hi, np.maximum(t1, t2)))
        return lo2, hi2

    for i in range(n):
        Cx, Cy = Vc[i]
        Dx, Dy = Vc[(i + 1) % n]
        ex, ey = Dx - Cx, Dy - Cy
        L = math.hypot(ex, ey)
        ex, ey = ex / L, ey / L
        lo, hi = disc_iv(Cx, Cy)
        lo_d, hi_d = disc_iv(Dx, Dy)
        wx, wy = mx - Cx, my - Cy
        rlo, rhi = clip(np.full(N, -inf), np.full(N, inf), wx * ex + wy * ey, ux * ex + uy * ey,
                        0.0, L)
        rlo, rhi = clip(rlo, rhi, wx * ey - wy * ex, ux * ey - uy * ex, -r, r)
        rempty = rhi <= rlo
        rlo, rhi = np.where(rempty, inf, rlo), np.where(rempty, -inf, rhi)
        cl, ch = [lo], [hi]
        for a_, b_ in ((lo_d, hi_d), (rlo, rhi)):
            cl.append(a_)
            ch.append(b_)
        lo = np.minimum.reduce(cl)
        hi = np.maximum.reduce(ch)
        empty = hi <= lo
        los.append(np.where(empty, inf, lo))
        his.append(np.where(empty, inf, hi))
    a_, b_ = lam0[:, 0::2], lam0[:, 1::2]
    m = b_.shape[1]
    a_ = a_[:, :m]
    okb = np.isfinite(a_) & np.isfinite(b_) & (b_ > a_)
    S = np.concatenate([np.stack(los, axis=1), np.where(okb, a_, inf)], axis=1)
    E = np.concatenate([np.stack(his, axis=1), np.where(okb, b_, inf)], axis=1)
    order = np.argsort(S, axis=1)
    S = np.take_along_axis(S, order, axis=1)
    E = np.take_along_axis(E, order, axis=1)
    valid = np.isfinite(S)
    M = np.maximum.accumulate(np.where(valid, E, -inf), axis=1)
    newc = valid.copy()
    newc[:, 1:] &= S[:, 1:] > M[:, :-1]
    last = valid.copy()
    last[:, :-1] &= newc[:, 1:] | ~valid[:, 1:]
    pts = np.concatenate([np.where(newc, S, np.nan), np.where(last, M, np.nan)], axis=1)
    pts.sort(axis=1)
    ncol = int(np.isfinite(pts).sum(axis=1).max()) if len(pts) else 0
    return pts[:, :ncol + (ncol % 2)]   # drop the all-NaN padding (pairs of points)


def _carried_allowed(grid, Vc, mid, u, ranges, sigma0, ext, tol, pen, plus, chunk=400_000,
                     radius=0.0):
    """Allowed voxels of the "carried" drop-off search, shape (len(ranges),) + grid.shape.

    A voxel (e, theta) is allowed in slice k iff some opening s in ranges[k] gives either
    (carried) both fingers outside the part and a chord >= sigma0 - tol spanned by the bar
    extended by ``ext`` at both ends, or (released) both fingers outside the part while the
    reference point lies in H- (``plus`` False).  The fingers sit at mid -+ (s/2) u.

    Disc fingers (``radius``: one radius or a pair): finger i is a point on the c-obstacle
    P_i = {sd < r_i} (the part grown by its own radius, exact), so "outside the part" means
    outside P_i and the chord runs from a point of the boundary of P_1 to a point of the
    boundary of P_2 (its end on finger 1's side is on P_1, the other on P_2); with equal radii
    this is the point-finger search on the one grown part."""
    r1, r2 = _radii(radius)
    ns = len(ranges)
    out = np.zeros((ns,) + grid.shape, dtype=bool)
    ny, nt, nx = grid.shape
    idx = np.arange(ny * nt * nx)
    for a0 in range(0, len(idx), chunk):
        sl = idx[a0:a0 + chunk]
        iy, k, ix = np.unravel_index(sl, grid.shape)
        lam0 = _line_hits(grid, Vc, mid, u, iy, k, ix)
        lam1 = _disc_line_hits(grid, Vc, mid, u, iy, k, ix, r1, lam0)
        lam2 = lam1 if r2 == r1 else _disc_line_hits(grid, Vc, mid, u, iy, k, ix, r2, lam0)
        # inside intervals (lam_1, lam_2), (lam_3, lam_4), ... -> forbidden openings
        # (finger 2 at +s/2 on P_2, finger 1 at -s/2 on P_1)
        a1, b1 = lam1[:, 0::2], lam1[:, 1::2]
        a1 = a1[:, :b1.shape[1]]
        a2, b2 = lam2[:, 0::2], lam2[:, 1::2]
        a2 = a2[:, :b2.shape[1]]
        fs = np.concatenate([2 * a2, -2 * b1], axis=1) + 2 * pen
        fe = np.concatenate([2 * b2, -2 * a1], axis=1) - 2 * pen
        bad = ~np.isfinite(fs) | ~np.isfinite(fe) | (fe <= 0) | (fe <= fs)
        fs = np.where(bad, np.inf, fs)
        fe = np.where(bad, np.inf, fe)
        order = np.argsort(fs, axis=1)
        fs = np.take_along_axis(fs, order, axis=1)
        fe = np.take_along_axis(fe, order, axis=1)
        # smallest opening at which the extended bar spans a chord >= sigma0 - tol
        sc = np.full(len(sl), np.inf)
        if lam2 is lam1:
            n1 = lam1.shape[1]
            pairs = ((i, j) for i in range(n1) for j in range(i + 1, n1))
        else:
            pairs = ((i, j) for i in range(lam1.shape[1]) for j in range(lam2.shape[1]))
        for i, j in pairs:
            okp = (lam2[:, j] - lam1[:, i]) >= sigma0 - tol
            need = 2 * np.maximum(lam2[:, j], -lam1[:, i]) - 2 * ext
            sc = np.where(okp & (need < sc), need, sc)
        pl = plus[iy, k, ix]
        for kk, (lo, hi) in enumerate(ranges):
            lo_a = np.full(len(sl), lo)
            hi_a = np.full(len(sl), hi)
            okc = _some_opening(np.maximum(lo_a, sc), hi_a, fs, fe)
            okf = _some_opening(lo_a, hi_a, fs, fe) & ~pl
            out[kk].reshape(-1)[sl] = okc | okf
    return out


def _word_search(start, adj_p, adj_m, end_comps, max_word):
    """The reduced-word search of ``brute_force_passes`` (rule "word"): states (side, component,
    reduced word); returns (passes, seen states, the words reaching an end component)."""
    seen = set()
    frontier = [("+", s, ()) for s in start]
    seen.update(frontier)
    reached_end_words = set()
    while frontier:
        nxt = []
        for sd_, comp, word in frontier:
            for other, le in (adj_p if sd_ == "+" else adj_m).get(comp, ()):
                w2 = word[:-1] if word and word[-1] == le else word + (le,)
                if len(w2) > max_word:
                    continue
                st = ("-" if sd_ == "+" else "+", other, w2)
                if st not in seen:
                    seen.add(st)
                    nxt.append(st)
                    if sd_ == "+" and other in end_comps:
                        reached_end_words.add(w2)
        frontier = nxt
    return (0,) in reached_end_words, seen, reached_end_words


def brute_force_passes(vertices, fingers, sigma, cells=24, com=None, radius=0.0,
                       n_theta=None, details=False, max_word=4, mode="global", carry_ext=1.5,
                       carry_tol=2.0, carry_pen=0.75, rule="word"):
    """Drop-off test (paper section V, no gravity): can the part pass BETWEEN the two
    fingers once they are opened symmetrically to distance ``sigma``?

    Disc fingers: ``radius`` is one radius or a pair (r1, r2) (finger i is a disc of radius
    r_i centred at ``fingers[i]``; sigma and sigma0 are distances between the centres).  A
    finger is blocked where its centre is closer than its own r_i to the part, i.e. finger i
    is a point moving outside the exact grown part P_i = B + D_{r_i} (the engine uses a
    certified polygon within eta_i of it).  In mode="carried" the chord is measured between
    the boundaries of P_1 and P_2 (see below).  A pair of equal radii is the scalar radius
    (same numbers); radius 0 (the default) is point fingers.  In mode="covered" the bar test
    still looks at the part itself, not at P_i.

    Formalisation (mode="global", the default)
    -------------------------------------------
    Let l be the finger line, m the fixed midpoint, u the unit vector from finger 1 to
    finger 2 and n the unit normal of l pointing up (n_y > 0; for a vertical finger line,
    towards the centre of mass).  H+ = {n.(x - m) > 0} is the basket side, H- the drop side.
    At opening s the fingers are f1 = m - (s/2) u, f2 = m + (s/2) u; l minus the fingers
    consists of the open bar S = (f1, f2) and the two outer rays R1 (beyond f1) and R2
    (beyond f2).

    Fix an interior reference point b* of the part (the deepest interior point on the H+
    side at q0).  Along any free motion b* never meets a finger (a finger is never in the
    part's interior), so its trajectory is a path in the twice-punctured plane, and the
    sequence of its crossings of l, read as letters S / R1 / R2 and reduced by cancelling
    equal adjacent letters (H+ and H- are simply connected), is a homotopy invariant of the
    motion.  The part *passes between the fingers* iff it can reach a configuration lying
    entirely in the open half-plane H- with reduced crossing word exactly "S" (it went
    through the gap, not around the outside of a finger: "R1" / "R2", nor a mixture).  For a
    convex part (or whenever int B meets H+ in a connected set at q0) the word is the same for
    every interior point, so the choice of b* does not matter.  In the body frame this is
    the dumbbell picture: the two fingers (a rigid dumbbell of length s) move in the
    complement of the part and the bar sweeps across b* exactly once, net.

    The part may use any opening s in [sigma0, sigma] (sigma0 = |x2 - x1|; the fingers open
    along l with the midpoint fixed while the part moves freely, and may close again): the
    search runs in the 4-D space (e, theta, s), so the start region is the genuine
    continuation of the basket configuration q0 (lifted slightly, by an exactly checked
    motion) and not a guess; passes(sigma) is monotone in sigma by construction.  On the
    grid, free = voxel centre free (nominal test), 6-connectivity, theta periodic, the
    opening discretised in steps of about 2 cells (each finger moves about one cell).

    For a convex part with sigma0 < min width w this gives: passes iff sigma > w (up to the
    grid resolution: answers within a few cells of w are not reliable).

    mode="covered" adds one condition: until the part lies entirely in H-, it must keep
    meeting the open bar (the bar properly crosses the part's boundary, or the bar shortened
    by 2 cells at both ends is within 0.75 cell of the part, so that resting on or sliding
    along the bar counts but hugging a finger from outside does not).  For convex parts this
    changes nothing (a convex part touching the open bar and overlapping an outer ray would
    contain a finger in its interior), so both modes agree there.  For non-convex parts it
    forbids the global "threading" motions described below and is closer to the local
    drop-off puncture of the paper (a passage that opens *between* the two finger
    c-obstacles next to the basket grasp).

    mode="carried" is the paper's section V model (the contact-space water filling over
    {sigma0 <= sigma(s1, s2) <= sigma}).  A configuration (q, s) of the part and the opening is
    *carried* when both fingers are outside the part and the bar [f1, f2] spans a chord of the
    part at least sigma0 long: the first and the last point where the bar meets the part's
    boundary are >= sigma0 apart (disc fingers: the line's first point on the boundary of P_1
    and its last on the boundary of P_2, a point of the contact space of P_1 and P_2).  These
    two points p(s1), p(s2) are a point of contact space
    with sigma0 <= sigma(s1, s2) <= s, and over every such point the carried configurations
    form a convex set of (slide along the bar, opening) containing the two-finger contact with
    opening sigma(s1, s2); so the carried set is, up to the resolution and the exception below,
    the water-filling region of the paper thickened by slack, and it excludes exactly what the
    paper's model excludes: chords shorter than sigma0 (the part lifted off the fingers or
    hanging on a short chord) and the part leaving the fingers to go around or thread through.
    The search: the part stays carried while its reference point b* is in H+ (basket side);
    once b* has crossed to H- it may leave the fingers (released); it passes iff it reaches a
    configuration entirely in H- with reduced crossing word exactly "S".  So below the paper's
    sigma1 the part cannot pass, and above it, it passes (for a convex part with sigma0 below
    its width, both happen at the width: the same answer as mode="global").
    The opening is searched per slice k over a range around sigma_k (ranges of neighbouring
    slices overlap by 2 cells): a voxel (e, theta) is allowed in slice k if some opening s of the
    range makes its centre configuration carried (or released); this is decided exactly per
    voxel centre from the sorted intersections of the finger line with the moved part.
    Tolerances (all in cells h, parameters): the bar is extended by ``carry_ext`` beyond each
    finger when the chord is measured, the chord may be short by ``carry_tol``, and a finger
    may be up to ``carry_pen`` inside the part along the finger line (so that the thin carried
    set stays connected on the grid).  Limits of "carried": (a) the finger line is the line of
    the disc centres (the fingers open along it, as in the engine); (b) the
    released phase is triggered by the reference point: on a non-convex part whose carried
    chords reach b* before sigma1 the search could release early (not seen on the tested
    scenes); (c) the "jump" of the outermost chord when the bar touches the part from outside
    between a finger and the chord (the bar bridging an exterior pocket) connects contact
    points that the paper's region may not connect; (d) walls thinner than about 2 carry_pen
    cells along the finger line are not resolved; (e) answers within a few cells of the
    critical opening are not reliable.  Important: the paper's model itself has a gap that this
    mode exposes rather than hides: on some non-convex parts (examples/notched-block.json,
    examples/cup.json) the basket's own sigma0-contour already leads, with no opening, to
    two-finger contacts where the part hangs below the fingers (both fingers on a convex-hull
    edge of length >= sigma0), so the part passes at about sigma0 although the first saddle
    of sigma is higher.

    Limits: (1) nominal voxel-centre test: the answer can be wrong when sigma is within O(h)
    of the critical opening or when the part has walls thinner than about a cell.  (2) For
    non-convex parts the word is that of b*; when int B meets H+ in several pieces at q0,
    another reference point could give another word.  (3) mode="global" is global and
    gravity-free: a non-convex part can thread or snake between the fingers at openings
    well below its convex-hull width; e.g. the upturned cup hanging on fingers inside its
    cavity and the tilted boot resting on the two edges at its heel both pass already at
    sigma0.  Such motions are genuine gravity-free passages between the fingers, but they
    are not the paper's local drop-off puncture, which appears only at some sigma1 > sigma0.
    (4) mode="covered" answers False for parts that hang on the fingers inside a cavity
    (the bar does not meet the part at q0 and cannot start to without leaving the basket),
    for which "dropping between the fingers" in the covered sense is not defined; and it
    treats the covered/not-covered boundary at a resolution of about one cell.  (5) Reduced
    words longer than ``max_word`` letters are not explored.

    rule="com-gap" replaces the reference point and the word by the definition of issue 14
    (exactgrasp's ``proofs/passage.md`` section 1): the reference point is the centre of mass
    ``com`` (interior to the part or not), it may cross the finger line only through the open
    bar S (never through R1 or R2), any number of times, and the part passes iff it reaches a
    configuration entirely in H-.  The search is then over (side, component) states joined by
    S crossings only.  Where the centre of mass is interior and int B meets H+ in one piece,
    both rules agree up to the cancelling R crossings the word rule allows.

    ``details="debug"`` returns the internal arrays (for diagnosis).

    Returns a bool, or (with details=True) a dict with passes, sigma0, the opening slices,
    the reachable words and timings.
    """
    t_start = time.perf_counter()
    V = _pts(vertices)
    X = _pts(fingers)
    c = area_centroid(V) if com is None else np.array([_num(com[0]), _num(com[1])])
    r = _radii(radius)
    r = r[0] if r[0] == r[1] else r
    sigma = float(sigma)
    x1, x2 = X[0], X[1]
    sigma0 = float(np.linalg.norm(x2 - x1))
    u = (x2 - x1) / sigma0
    mid = 0.5 * (x1 + x2)
    nrm = np.array([-u[1], u[0]])
    if abs(nrm[1]) < 1e-12:
        if nrm @ (c - mid) < 0:
            nrm = -nrm
    elif nrm[1] < 0:
        nrm = -nrm
    Vc = V - c
    rho = float(np.max(np.hypot(Vc[:, 0], Vc[:, 1])))
    h = rho / cells
    smin, smax = min(sigma0, sigma), max(sigma0, sigma)
    nsig = max(1, int(math.ceil((smax - smin) / (2.0 * h) - 1e-9)))
    sigmas = np.linspace(smin, smax, nsig + 1) if smax > smin else np.array([smin])
    k_start = 0 if sigma >= sigma0 else len(sigmas) - 1
    Wmax = np.array([mid - smax / 2 * u, mid + smax / 2 * u]) - c
    grid = _Grid(Vc, Wmax, r, cells, n_theta, None)
    grid.k0 = 0
    ny, nt, nx = grid.shape
    ns = len(sigmas)
    if mode not in ("global", "covered", "carried"):
        raise ValueError("mode must be 'global', 'covered' or 'carried'")
    free = np.empty((ns,) + grid.shape, dtype=bool) if mode != "carried" else None
    covered = np.empty((ns,) + grid.shape, dtype=bool) if mode == "covered" else None
    t0 = time.perf_counter()
    for k, s in enumerate(sigmas):
        if mode == "carried":
            break
        Wk = np.array([mid - s / 2 * u, mid + s / 2 * u]) - c
        free[k] = _classify(grid, Vc, Wk, r, ("nom",))["nom"]
        if mode == "covered":
            covered[k] = _bar_covered(grid, Vc, Wk, 2.0 * h, 0.75 * h, mask=free[k])
    t_classify = time.perf_counter() - t0

    # reference point and its side / position along l for every (y, theta, x)
    if rule not in ("word", "com-gap"):
        raise ValueError("rule must be 'word' or 'com-gap'")
    if rule == "com-gap":
        bstar, clear = np.array(c, dtype=float), float("nan")
    else:
        bstar, clear = _deep_point(V, nrm, mid)
    bb = bstar - c
    cth, sth = np.cos(grid.thetas), np.sin(grid.thetas)
    rbx = cth * bb[0] - sth * bb[1]
    rby = sth * bb[0] + cth * bb[1]
    # world position of b*: c + e + R b'
    side_y = nrm[1] * (c[1] + grid.ys - mid[1])
    side_t = nrm[0] * rbx + nrm[1] * rby
    side_x = nrm[0] * (c[0] + grid.xs - mid[0])
    along_y = u[1] * (c[1] + grid.ys - mid[1])
    along_t = u[0] * rbx + u[1] * rby
    along_x = u[0] * (c[0] + grid.xs - mid[0])
    SIDE = side_y[:, None, None] + side_t[None, :, None] + side_x[None, None, :]
    ALONG = along_y[:, None, None] + along_t[None, :, None] + along_x[None, None, :]
    plus = SIDE > 0
    # part entirely in H-: max over vertices of n.(c + e + R v' - m) < 0
    vx = np.outer(cth, Vc[:, 0]) - np.outer(sth, Vc[:, 1])
    vy = np.outer(sth, Vc[:, 0]) + np.outer(cth, Vc[:, 1])
    g = (nrm[0] * vx + nrm[1] * vy).max(axis=1)
    ENDQ = (nrm[1] * (c[1] + grid.ys - mid[1]))[:, None, None] + g[None, :, None] + \
        (nrm[0] * (c[0] + grid.xs - mid[0]))[None, None, :] < 0

    slice0 = free[k_start].copy() if free is not None else None
    if mode == "covered":
        free &= covered | ENDQ[None]
        del covered
    elif mode == "carried":
        half = 0.5 * (sigmas[1] - sigmas[0]) if ns > 1 else 0.0
        ranges = [(max(smin, sk - half - h), min(smax, sk + half + h)) for sk in sigmas]
        free = _carried_allowed(grid, Vc, mid - c, u, ranges, sigma0, carry_ext * h,
                                carry_tol * h, carry_pen * h, plus, radius=r)
        slice0 = free[k_start].copy()
        t_classify = time.perf_counter() - t0
    t0 = time.perf_counter()
    fp = free & plus[None]
    fm = free & ~plus[None]
    labp, npl = _label3_wrap(fp, True, axis=2)
    labm, nmi = _label3_wrap(fm, True, axis=2)
    # crossing edges between a '+' voxel and a '-' neighbour along y, theta (periodic), x
    edges = set()
    for axis in (1, 2, 3):
        if axis == 2:
            nb = lambda a: np.roll(a, -1, axis=2)   # noqa: E731
            sl = (slice(None),) * 4
        else:
            def nb(a, axis=axis):
                idx = [slice(None)] * 4
                idx[axis] = slice(1, None)
                return a[tuple(idx)]
            sl = [slice(None)] * 4
            sl[axis] = slice(0, -1)
            sl = tuple(sl)
        fA, fB = free[sl], nb(free)
        pA = np.broadcast_to(plus[None], free.shape)[sl]
        pB = nb(np.broadcast_to(plus[None], free.shape))
        both = fA & fB & (pA != pB)
        if not both.any():
            continue
        idx = np.nonzero(both)
        SA = np.broadcast_to(SIDE[None], free.shape)[sl][idx]
        SB = nb(np.broadcast_to(SIDE[None], free.shape))[idx]
        TA = np.broadcast_to(ALONG[None], free.shape)[sl][idx]
        TB = nb(np.broadcast_to(ALONG[None], free.shape))[idx]
        f = SA / (SA - SB)
        tc = TA + f * (TB - TA)
        half = sigmas[idx[0]] / 2.0
        letter = np.where(np.abs(tc) < half, 0, np.where(tc < 0, 1, 2))
        LA_p = labp[sl][idx]
        LB_p = nb(labp)[idx]
        LA_m = labm[sl][idx]
        LB_m = nb(labm)[idx]
        lp = np.where(LA_p > 0, LA_p, LB_p)
        lm = np.where(LA_m > 0, LA_m, LB_m)
        trip = np.unique(np.stack([lp, lm, letter], axis=1), axis=0)
        edges.update(map(tuple, trip.tolist()))
    names = {0: "S", 1: "R1", 2: "R2"}
    adj_p, adj_m = {}, {}
    for lp, lm, le in edges:
        adj_p.setdefault(lp, []).append((lm, le))
        adj_m.setdefault(lm, []).append((lp, le))
    end_comps = set(np.unique(labm[free & ENDQ[None] & ~plus[None]]).tolist()) - {0}

    # start: q0 lifted, at the first opening slice
    W0 = np.array([mid - sigmas[k_start] / 2 * u, mid + sigmas[k_start] / 2 * u]) - c
    seeds = _lift_seeds(grid, slice0, Vc, W0, r)
    start = set()
    for iy, k, ix, _ in seeds:
        if plus[iy, k, ix] and labp[k_start, iy, k, ix] > 0:
            start.add(int(labp[k_start, iy, k, ix]))
    if rule == "com-gap":
        # States (side, component); only S crossings join them; any end component passes.
        start_m = {int(labm[k_start, iy, k, ix]) for iy, k, ix, _ in seeds
                   if not plus[iy, k, ix] and labm[k_start, iy, k, ix] > 0}
        seen = {("+", c_) for c_ in start} | {("-", c_) for c_ in start_m}
        frontier = list(seen)
        passes = bool(start_m & end_comps)
        while frontier and not passes:
            nxt = []
            for sd_, comp in frontier:
                for other, le in (adj_p if sd_ == "+" else adj_m).get(comp, ()):
                    st = ("-" if sd_ == "+" else "+", other)
                    if le == 0 and st not in seen:
                        seen.add(st)
                        nxt.append(st)
                        passes |= st[0] == "-" and other in end_comps
            frontier = nxt
        start |= start_m
        reached_end_words = None
    else:
        passes, seen, reached_end_words = _word_search(start, adj_p, adj_m, end_comps, max_word)
    t_search = time.perf_counter() - t0
    if details == "debug":
        return dict(passes=passes, grid=grid, sigmas=sigmas, free=free, plus=plus, labp=labp,
                    labm=labm, start=start, seen=seen, ENDQ=ENDQ, c=c, bstar=bstar)
    if not details:
        return passes
    return {"passes": passes, "sigma0": sigma0, "sigmas": sigmas.tolist(), "rule": rule,
            "reached_end_words": None if reached_end_words is None
            else sorted("".join(names[x] for x in w) for w in reached_end_words),
            "b_star": bstar.tolist(), "b_star_clearance": clear, "h": h,
            "n_theta": grid.n_full, "grid_shape": (ns,) + grid.shape,
            "start_components": len(start),
            "times": {"classify": t_classify, "search": t_search,
                      "total": time.perf_counter() - t_start}}
