"""The box classification's candidate pairs (``basket/boxes.py`` ``BoxTree._classify``).

The classification runs its per-edge tests only on the (box, edge) pairs that pass a cheaper
necessary condition, the crossing test only on the edges straddling a point's height, and the
adjacency groups its new arcs with a radix sort.  Each is pinned here against the plain
version it replaces -- every test on every pair, every edge crossed, numpy's stable sort --
which must give the same doubles, classes, targets and split coordinates, box for box.
"""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from exactgrasp import load_scene
from exactgrasp.api import problem_of
from exactgrasp.basket import boxes
from exactgrasp.basket.boxes import BLOCKED, FREE, MIXED, BoxTree
from exactgrasp.basket.proved import _Search

EX = os.path.join(os.path.dirname(__file__), "..", "examples")
TOP = os.path.join(os.path.dirname(__file__), "..", "benchmarks", "proved-top-convex-32.json")
#: Two draws of ``crosscheck_random.py escape --seed 41`` with axis-parallel edges: coarse boxes
#: meet three edges or more with shares that tie but for the sum's rounding.
L_HOOK = {"vertices": [["-3", "-3"], ["-3", "-6"], ["-2", "-6"], ["-2", "-4"], ["6", "-4"], ["6", "-3"]],
          "fingers": [["-2", "-4"], ["-3", "-45/8"]]}
NOTCH = {"vertices": [["0", "0"], ["6", "0"], ["6", "3"], ["2", "3"], ["3/2", "2"], ["1", "3"], ["0", "3"]], "fingers": [["3/2", "2"], ["663/280", "0"]]}


def _dense_inside(px, py, A, E):
    """Crossing parity over every edge (the plain test)."""
    ay = A[None, :, 1]
    by = ay + E[None, :, 1]
    straddle = (ay > py[:, None]) != (by > py[:, None])
    ey = E[None, :, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        xint = A[None, :, 0] + (py[:, None] - ay) * (E[None, :, 0] / np.where(ey == 0, 1.0, ey))
    cross = straddle & (px[:, None] < xint)
    return (cross.sum(axis=1) % 2) == 1


def _dense_classify(self, Lx, I, Ly, J, Lt, K):
        n = len(Lx)
        d = self.domain
        size = float(d.size)
        wx = size / np.exp2(Lx)
        wy = size / np.exp2(Ly)
        cylo = float(d.y0) + J * wy
        cyhi = cylo + wy
        cx = float(d.x0) + (I + 0.5) * wx
        cy = cylo + 0.5 * wy
        ax, ay = wx / 2, wy / 2
        chart = K >> Lt
        kk = K - (chart << Lt)
        wt = 2.0 / np.exp2(Lt)
        tm = -1.0 + (kk + 0.5) * wt
        dth = wt  # |theta - theta_m| <= 2 |t - t_m| <= 2 (wt / 2)
        m = 1 + tm * tm
        sgn = np.where(chart == 0, 1.0, -1.0)
        co, si = sgn * (1 - tm * tm) / m, sgn * 2 * tm / m
        err = self.err
        hd = np.hypot(ax, ay)
        free = np.ones(n, dtype=bool)
        blocked = np.zeros(n, dtype=bool)
        # Per box, how much each coordinate's half-width contributes to the undecided edges.
        contrib = np.zeros((n, 3))
        bx, by = float(self.b[0]), float(self.b[1])
        # Per finger, for the pair test: the one edge it may meet (-1: none or several may),
        # its signed normal coordinate at the centre, and the finger's lever.
        gov, gsig, levers = [], [], []
        for f in (0, 1):
            xf = self.x[f]
            vx, vy = float(xf[0]) - cx, float(xf[1]) - cy
            lever = np.hypot(vx, vy) + hd
            levers.append(lever)
            # m = b + R^T v
            px = bx + co * vx + si * vy
            py = by - si * vx + co * vy
            A, E, E2, Nlen = self._poly_arrays[f]
            # Edge-frame coordinates of m, and the world images w = R_m n, w' = R_m e.  With
            # n = rot90(e) = (-e_y, e_x): R_m n = (-(R_m e)_y, (R_m e)_x), so |w_x| = |w'_y| and
            # |w_y| = |w'_x| (the same doubles: negation and commutation are exact).
            dx = px[:, None] - A[None, :, 0]
            dy = py[:, None] - A[None, :, 1]
            ex, ey = E[None, :, 0], E[None, :, 1]
            Gs = -ey * dx + ex * dy
            G = np.abs(Gs)
            S = ex * dx + ey * dy
            aex = np.abs(co[:, None] * ex - si[:, None] * ey)
            aey = np.abs(si[:, None] * ex + co[:, None] * ey)
            rot = dth[:, None] * Nlen[None, :] * lever[:, None]
            tol = err * (Nlen[None, :] + 1.0)
            rg = aey * ax[:, None] + aex * ay[:, None] + rot
            rg += tol
            rs = aex * ax[:, None] + aey * ay[:, None] + rot
            meets = (G <= rg) & (S + rs + tol >= 0) & (S - rs - tol <= E2[None, :])
            missed = ~meets.any(axis=1)
            # The crossing test only where it decides (every edge missed).
            inside = np.zeros(n, dtype=bool)
            sel = np.flatnonzero(missed)
            if len(sel):
                inside[sel] = _dense_inside(px[sel], py[sel], A, E)
            free &= missed & ~inside
            blocked |= missed & inside
            # Governed by edge j (proofs/box_filter.md, Lemma 4): only j may be met, the
            # tangential coordinate stays strictly inside the edge, and the centre is not on
            # the inner side of j's line while outside the polygon.
            one = meets.sum(axis=1) == 1
            j = np.argmax(meets, axis=1)
            r_ = np.arange(n)
            gs = Gs[r_, j]
            sj, rsj, tj = S[r_, j], rs[r_, j], tol[0, j]
            ok = one & (sj - rsj - tj > 0) & (sj + rsj + tj < E2[j])
            pos = ok & (gs > tj)
            ok &= gs < -tj
            sel = np.flatnonzero(pos)
            if len(sel):
                ok[sel] = _dense_inside(px[sel], py[sel], A, E)
            gov.append(np.where(ok, j, -1))
            gsig.append(gs)
            # Which half-width to halve: the largest share of r over the undecided edges.
            wsum = meets.astype(np.float64)
            contrib[:, 0] += np.einsum("ij,ij->i", wsum, aey) * ax
            contrib[:, 1] += np.einsum("ij,ij->i", wsum, aex) * ay
            contrib[:, 2] += np.einsum("ij,ij->i", wsum, rot)
        pair, near, terms = self._pair_blocked(gov, gsig, levers, co, si, ax, ay, dth)
        blocked |= pair & ~free
        cls = np.where(blocked, BLOCKED, np.where(free, FREE, MIXED)).astype(np.int8)
        hint = np.argmax(contrib, axis=1).astype(np.int8)
        if len(near):
            # A box on a thin wall (both fingers governed, their depths summing positive) that
            # the pair test does not decide yet: its own bound says which half-width keeps it
            # from deciding -- the rotation's when the edges face each other, while the fingers'
            # own contributions would pick a translation, which the pair's sum cancels.
            und = cls[near] == MIXED
            hint[near[und]] = np.argmax(terms[und], axis=1)
        lower = np.ones(n, dtype=bool)
        upper = free.copy()
        tcontrib = np.zeros((n, 3))
        touches = (I == 0) | (J == 0) | (I == np.exp2(Lx) - 1) | (J == np.exp2(Ly) - 1)
        for f in (0, 1):
            V = self._verts[f]
            rot = dth[:, None] * self._vlen[f][None, :]
            # World vertex positions at the centre: c + R_m (v - b).
            vy_ = cy[:, None] + si[:, None] * V[None, :, 0] + co[:, None] * V[None, :, 1]
            xf, yf = float(self.x[f][0]), float(self.x[f][1])
            lower &= (vy_ - ay[:, None] - rot).max(axis=1) < yf + err
            # Only a free box can be an upper target: the x extents for those alone.
            up = np.flatnonzero(upper)
            if len(up):
                r_, ax_ = rot[up], ax[up][:, None]
                vx_ = cx[up][:, None] + co[up][:, None] * V[None, :, 0] - si[up][:, None] * V[None, :, 1]
                below = (vy_[up] + ay[up][:, None] + r_).max(axis=1) < yf - err
                beside = ((vx_ + ax_ + r_).max(axis=1) < xf - err) | ((vx_ - ax_ - r_).min(axis=1) > xf + err)
                upper[up] = below | beside
            tcontrib[:, 0] += ax
            tcontrib[:, 1] += ay
            # max_v (dth |v - b|) = dth max_v |v - b| (rounding is monotone).
            tcontrib[:, 2] += dth * self._vlen[f].max()
        lower |= touches
        thint = np.argmax(tcontrib, axis=1).astype(np.int8)
        return cls, lower, upper, cylo, cyhi, hint, thint


def _tree(path, boxes_budget):
    """The subdivision a short proof leaves (boxes on contact surfaces, thin walls, targets)."""
    s = _Search(problem_of(load_scene(path)), deadline=math.inf, max_boxes=10 ** 7)
    s.uniform(3)
    level = s.U0 + (s.reach / 8)
    level = type(s.U0)(math.floor(float(level) * 1024), 1024)
    while s.tree.n < boxes_budget:
        path_ = s.lower_path(level)
        if path_ is None or s.refine_path(path_, level, leak=True) == 0:
            leaves = s.tree.leaves()
            s.tree.split(leaves[:: max(1, len(leaves) // 200)])
    return s.tree


def _keys(t):
    return [getattr(t, c)[:t.n].astype(np.int64) for c in ("Lx", "I", "Ly", "J", "Lt", "K")]


@pytest.mark.parametrize("path", [os.path.join(EX, f"{n}.json") for n in ("diamond", "cup", "disc-notched-block")]
                         + [TOP, L_HOOK, NOTCH],
                         ids=["diamond", "cup", "disc-notched-block", "top-convex-32", "l-hook", "notch"])
def test_the_candidate_pairs_classify_every_box_as_every_pair_does(path):
    t = _tree(path, 6000)
    keys = _keys(t)
    got = t._classify(*keys)
    want = _dense_classify(t, *keys)
    for g, w in zip(got, want):
        assert g.dtype == w.dtype and np.array_equal(g, w)
    # The sample holds what the candidate test must not lose: boxes each class, met edges
    # (mixed), governed pairs (a split coordinate from the pair bound) and targets.
    assert {FREE, BLOCKED, MIXED} <= set(got[0].tolist())
    assert got[1].any() and (~got[1]).any()


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), lx=st.integers(2, 24), lt=st.integers(1, 24))
def test_random_boxes_classify_as_every_pair_does(seed, lx, lt):
    t = BoxTree(problem_of(load_scene(TOP)))
    rng = np.random.default_rng(seed)
    n = 300
    Lx = rng.integers(max(1, lx - 3), lx + 1, n)
    Ly = rng.integers(max(1, lx - 6), lx + 1, n)
    Lt = rng.integers(max(0, lt - 3), lt + 1, n)
    # Centres near the grasp (the centre of mass's cell), where the edges are met.
    d = t.domain
    u = (float(t.b[0]) - float(d.x0)) / float(d.size)
    v = (float(t.b[1]) - float(d.y0)) / float(d.size)
    I = np.clip(np.floor((u + rng.normal(0, 0.05, n)) * np.exp2(Lx)), 0, np.exp2(Lx) - 1).astype(np.int64)
    J = np.clip(np.floor((v + rng.normal(0, 0.1, n)) * np.exp2(Ly)), 0, np.exp2(Ly) - 1).astype(np.int64)
    K = rng.integers(0, np.left_shift(2, Lt))
    keys = [Lx, I, Ly, J, Lt, K]
    for g, w in zip(t._classify(*keys), _dense_classify(t, *keys)):
        assert np.array_equal(g, w)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), m=st.integers(3, 40))
def test_the_straddling_edges_cross_as_every_edge(seed, m):
    rng = np.random.default_rng(seed)
    ang = np.sort(rng.uniform(0, 2 * np.pi, m))
    r = rng.uniform(0.2, 2.0, m)
    # A star-shaped polygon, some edges horizontal (a vertex's height repeated).
    V = np.stack([r * np.cos(ang), np.round(r * np.sin(ang), 1)], axis=1)
    E = np.roll(V, -1, axis=0) - V
    px, py = rng.uniform(-2.5, 2.5, 500), np.round(rng.uniform(-2.5, 2.5, 500), 1)
    assert np.array_equal(boxes._inside(px, py, V, E), _dense_inside(px, py, V, E))


@settings(max_examples=60, deadline=None)
@given(keys=st.lists(st.one_of(st.integers(0, 40), st.integers(0, 2 ** 20), st.integers(0, 2 ** 33)),
                     max_size=300))
def test_the_radix_order_is_the_stable_sort(keys):
    a = np.asarray(keys, dtype=np.int64)
    assert np.array_equal(boxes._stable_order(a), np.argsort(a, kind="stable"))
