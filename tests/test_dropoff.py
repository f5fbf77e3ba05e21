"""Drop-off opening (paper section V): exact saddles, the convex min-width law, brute force."""
from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

from exactgrasp import load_scene
from exactgrasp import drop_off
from exactgrasp.numbers.kernel import compare, to_algebraic
from exactgrasp.geometry.vector import cross, norm2, sub
from exactgrasp.numbers import Rational as Q
from exactgrasp.testing import basket_scenes, convex_polygons

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}
EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "examples")


def min_width2(P):
    """Squared minimum width of a convex polygon: min over edges of the farthest vertex from its line."""
    best = None
    for j in range(P.n):
        V = P.edge_vector(j)
        far = max(cross(V, sub(P.vertex(i), P.vertex(j))) ** 2 / norm2(V) for i in range(P.n))
        best = far if best is None or far < best else best
    return best


def test_diamond_drops_at_its_width():
    r = drop_off(load_scene(DIAMOND), fast=True)
    assert r.basket and r.saddles[0].sigma2 == 8
    assert compare(r.margin, to_algebraic(r.sigma1) - 2) == 0
    assert {sd.kind for sd in r.saddles} == {"edge-edge"}  # parallel sides: ties reported
    assert len(r.saddles) >= 2


slow = settings(deadline=None, max_examples=25, suppress_health_check=list(HealthCheck))


@slow
@given(basket_scenes(convex_polygons()))
@example(DIAMOND)
def test_convex_parts_drop_at_their_minimum_width(data):
    s = load_scene(data)
    w2 = min_width2(s.polygon)
    r = drop_off(s, fast=True)
    assert r.basket
    if s.sigma0_squared < w2:
        assert r.sigma1 is not None and r.saddles[0].sigma2 == w2


def _t(data, fn):
    return load_scene(data).transformed(fn)


@slow
@given(basket_scenes(), st.integers(-4, 4), st.integers(-4, 4))
@example(DIAMOND, 1, -3)
def test_sigma1_invariances(data, dx, dy):
    a = drop_off(load_scene(data), fast=True)
    if a.sigma1 is None:
        return
    for fn in (lambda p: (p[0] + dx, p[1] + dy), lambda p: (-p[0], p[1])):
        b = drop_off(_t(data, fn), fast=True)
        assert b.sigma1 is not None and b.saddles[0].sigma2 == a.saddles[0].sigma2
    swapped = drop_off(load_scene(dict(data, fingers=list(reversed(data["fingers"])))), fast=True)
    assert swapped.saddles[0].sigma2 == a.saddles[0].sigma2
    k = Q(3, 2)
    scaled = drop_off(_t(data, lambda p: (k * p[0], k * p[1])), fast=True)
    assert scaled.saddles[0].sigma2 == k * k * a.saddles[0].sigma2


def test_not_a_basket_has_no_drop_off():
    r = drop_off(load_scene(os.path.join(EXAMPLES, "not-a-basket.json")), fast=True)
    assert not r.basket and "equilibrium" in r.reason


bf = pytest.importorskip("bruteforce")


@pytest.mark.parametrize("scene", [
    DIAMOND,
    {"vertices": [["0", "0"], ["16/5", "12/5"], ["2", "4"], ["-6/5", "8/5"]], "fingers": None},
])
def test_brute_force_cannot_pass_below_and_can_pass_above_sigma1(scene):
    """Independent voxel search (no gravity): the part cannot pass between fingers opened to
    0.92 sigma1 and can at 1.10 sigma1 (the voxel resolution needs the margin) (convex parts with sigma0 below their width, where the
    voxel formalisation of passing between the fingers is exact; see tests/bruteforce.py)."""
    if scene["fingers"] is None:
        s = load_scene(scene)
        from exactgrasp import layout

        from exactgrasp.numbers import rational_to_text as T

        # The basket stance with the smallest finger distance (below the part's width).
        best = None
        for p in layout(s).pieces:
            if p.stability != "basket" or p.start == p.end:
                continue
            (e1, a1), (e2, a2) = p.start
            (_, b1), (_, b2) = p.end
            for f in (Q(1, 8), Q(1, 2), Q(7, 8)):
                pts = [s.polygon.point(e1, a1 + f * (b1 - a1)), s.polygon.point(e2, a2 + f * (b2 - a2))]
                d2 = norm2(sub(pts[0], pts[1]))
                if best is None or d2 < best[0]:
                    best = (d2, pts)
        scene = dict(scene, fingers=[[T(c) for c in p] for p in best[1]])
    s = load_scene(scene)
    r = drop_off(s, fast=True)
    assert s.sigma0_squared < min_width2(s.polygon)
    s1 = float(r.sigma1)
    com = [float(c) for c in s.center_of_mass]
    assert not bf.brute_force_passes(scene["vertices"], scene["fingers"], 0.92 * s1, cells=32, com=com)
    assert bf.brute_force_passes(scene["vertices"], scene["fingers"], 1.10 * s1, cells=32, com=com)


def test_a_saddle_met_only_after_a_merge_counts_at_the_merge_level(monkeypatch):
    # A saddle in another component of {sigma0 <= sigma <= c} is met when that component
    # merges with the basket's, above the saddle's own value: sigma1 is the merge level
    # (a sweep that checks each saddle only at its own value would miss it).  No generated
    # scene has one (2600 searched), so they are planted: copies of the real first saddle,
    # valued sigma0^2, first on every piece (those met at sigma0 are the basket's own
    # component), then only on the pieces outside it.
    import exactgrasp.basket.dropoff as D

    from pathlib import Path

    s = load_scene(Path(__file__).resolve().parent.parent / "examples" / "hexagon.json")
    real = drop_off(s, fast=True)
    orig = D._saddles
    skip = set()

    def planted(P, s0):
        out = orig(P, s0)
        cs = D.ContactSpaceSigma(P, s0)
        first = real.saddles[0]
        for j in range(P.n):
            for k in range(P.n):
                for i, (a, _) in enumerate(cs.pieces(j, k)):
                    if (j, k, i) not in skip:
                        out.append(D.Saddle(first.kind, first.features, s0, first.contacts, [(j, k, a)]))
        return out

    monkeypatch.setattr(D, "_saddles", planted)
    r = drop_off(s, fast=True)
    assert r.sigma1 == r.sigma0 and all(sd.reached_at is None for sd in r.saddles)
    skip.update(sd.pieces[0] for sd in r.saddles)
    r = drop_off(s, fast=True)
    sd = r.saddles[0]
    assert sd.sigma2 == s.sigma0_squared and sd.reached_at is not None
    assert s.sigma0_squared < sd.reached_at <= real.sigma1 ** 2   # met above its own value
    assert r.sigma1 ** 2 == sd.reached_at and any("merge level" in n for n in r.notes)
    # The certificate states both: sigma1^2 (the merge level) and the saddle's own sigma^2.
    from exactgrasp import depth
    from exactgrasp.io.certificate import depth_certificate
    from exactgrasp.numbers import rational_to_text

    cert = depth_certificate(s, depth(s, fast=True), r)["drop_off"]
    assert cert["sigma1_squared"] == rational_to_text(sd.reached_at)
    assert cert["saddles"][0]["sigma_squared"] == rational_to_text(s.sigma0_squared)


# A part with an L-shaped cavity: the cavity's ceiling (y = 6) lies over the left rim's
# underside (y = 0) and the cavity's left wall (x = -6) faces the same way as the outer right
# wall: parallel edges that face the same way make sigma critical but squeeze nothing.
L_CAVITY = [(-8, 0), (-2, 0), (-2, 4), (-6, 4), (-6, 6), (2, 6), (2, 0), (8, 0), (8, 9), (-8, 9)]


def test_parallel_edge_saddles_are_antipodal_squeezes():
    from exactgrasp.basket.dropoff import _saddles
    from exactgrasp.geometry.polygon import Polygon
    from exactgrasp.geometry.vector import dot

    P = Polygon.from_vertices(L_CAVITY)
    pairs = set()
    for sd in _saddles(P, Q(1)):
        if sd.kind != "edge-edge":
            continue
        (_, j), (_, k) = sd.features
        assert dot(P.edge_vector(j), P.edge_vector(k)) < 0, sd.features  # opposite inward normals
        pairs.add((j, k))
    assert pairs and all((k, j) in pairs for j, k in pairs)  # the same saddles for either finger order
    assert (0, 4) not in pairs and (7, 3) not in pairs


def test_same_facing_parallel_edges_of_two_polygons_are_no_drop_off():
    """Unequal radii: finger 1's grown rim underside (y = -1) and the cup's ceiling (y = 6) face
    the same way; sigma1 is the vertex-vertex squeeze (about 7.71), not sigma = 7 there."""
    scene = {"vertices": [["-8", "0"], ["-2", "0"], ["-2", "6"], ["2", "6"], ["2", "0"], ["8", "0"], ["8", "9"],
                          ["-8", "9"]],
             "fingers": [{"center": ["-1", "5"]}, ["2", "9/2"]], "finger_radius": ["1", "0"]}
    r = drop_off(load_scene(scene), fast=True)
    assert r.basket and r.saddles[0].kind == "vertex-vertex"
    assert 7.7 < float(r.sigma1) < 7.72


@pytest.mark.parametrize("name", ["star-128", "convex-generic-128"])
def test_screens_change_nothing(name, bench_scene, monkeypatch):
    # The certified double-precision screens (saddle candidates, line patterns) only skip
    # work: the saddles, the flood's events and the result are those of the exact tests.
    import exactgrasp.basket.dropoff as D
    import exactgrasp.basket.sigma_space as S
    from exactgrasp.api import problem_of

    s = load_scene(bench_scene(name))
    p = problem_of(s)

    def key(r):
        return (r.events, r.sigma1, [(sd.kind, sd.features, sd.sigma2, sd.contacts, sd.pieces) for sd in r.saddles])

    screened_saddles = D._saddles(p.polygons[0], p.sigma0_squared)
    screened = key(drop_off(s, mode="auto", fast=True))
    monkeypatch.setattr(D, "_SCREEN_PAIRS", 10**12)
    monkeypatch.setattr(S, "_VECTOR_LINES", 10**12)
    exact_saddles = D._saddles(p.polygons[0], p.sigma0_squared)
    assert [(sd.kind, sd.features, sd.sigma2, sd.contacts, sd.pieces) for sd in screened_saddles] == \
        [(sd.kind, sd.features, sd.sigma2, sd.contacts, sd.pieces) for sd in exact_saddles]
    assert key(drop_off(s, mode="auto", fast=True)) == screened


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(basket_scenes())
@example({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]})
def test_sigma1_is_the_minimax_level_of_a_full_sweep(data):
    # An independent formulation of the water filling: every merge of every rectangle --
    # along the shared bounding-line intervals *and* around every high corner -- sorted by
    # value (Kruskal); a piece joins the basket's class at the level where its component
    # meets the seeds'; sigma1^2 is the least max(saddle's sigma^2, its piece's joining level).
    import exactgrasp.basket.dropoff as D
    from exactgrasp.api import problem_of
    from exactgrasp.contact.contour import ContourTracer

    s = load_scene(data)
    r = drop_off(s, fast=True)
    if r.sigma1 is None:
        return
    p = problem_of(s)
    P, s0 = p.polygons[0], p.sigma0_squared
    cs = D.ContactSpaceSigma(P, s0)
    n = P.n
    merges = []
    for j in range(n):
        for k in range(n):
            if not cs.count(j, k):
                continue
            for side, (oj, ok, oside) in ((0, (j, (k - 1) % n, 2)), (3, ((j - 1) % n, k, 1))):
                poly, _ = cs.side_poly(j, k, side)
                for idx, (a, b, ca, cb) in enumerate(cs.intervals(j, k, side)):
                    here, there = cs.interval_piece(j, k, side, idx), cs.interval_piece(oj, ok, oside, idx)
                    if here is not None and there is not None:
                        val = s0 if (ca or cb) else D._min_on(poly, Q(a), Q(b))
                        merges.append((val, (j, k, here), (oj, ok, there)))
            corner = norm2(sub(P.vertex(j), P.vertex(k)))
            if j != k and corner >= s0:
                ids = [(rj % n, rk % n, cs.piece_at(rj % n, rk % n, Q(pos)))
                       for rj, rk, pos in ((j, k, 0), (j - 1, k, 1), (j - 1, k - 1, 2), (j, k - 1, 3))]
                ids = [i for i in ids if i[2] is not None]
                merges += [(corner, a, b) for a, b in zip(ids, ids[1:])]
    parent = {}

    def find(x):
        parent.setdefault(x, x)
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    tracer = ContourTracer(P, p.center_of_mass, *p.finger_points)
    seeds = D._seed_pieces(P, cs, tracer, p)
    joined = {}
    root = find(seeds[0])
    for sd in seeds[1:]:
        parent[find(sd)] = root
    members = {find(seeds[0]): set(seeds)}
    for sd in seeds:
        joined[sd] = s0
    for val, a, b in sorted(merges, key=lambda m: m[0]):
        ra, rb = find(a), find(b)
        if ra == rb:
            continue
        seed_root = find(seeds[0])
        ma, mb = members.pop(ra, {a}), members.pop(rb, {b})
        if seed_root in (ra, rb):
            for x in (mb if ra == seed_root else ma):
                joined.setdefault(x, val)
        parent[ra] = rb
        members[rb] = ma | mb
    best = None
    for sd in D._saddles(P, s0):
        levels = [joined[(rj % n, rk % n, pi)] for rj, rk, pos in sd.pieces
                  for pi in [cs.piece_at(rj % n, rk % n, pos)] if pi is not None and (rj % n, rk % n, pi) in joined]
        if levels:
            v = max(sd.sigma2, min(levels))
            best = v if best is None or v < best else best
    assert best is not None and compare(r.sigma1 ** 2, best) == 0
