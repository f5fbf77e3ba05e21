"""Disc fingers (issue #9): scene forms, exact stability with the radius terms, the polygonal
c-obstacle, convergence to point fingers, the brute-force reference, invariances, CLI.

The depth and drop-off of disc fingers are computed on a rational polygon P approximating
B + D_r (exactgrasp/disc.py); proofs/disc_bound.md states what is proved about the error.
"""
from __future__ import annotations

import json
import math
import os
import time

import pytest

from exactgrasp import InvalidSceneError, drop_off, grasp_status, layout, load_scene
from exactgrasp import depth as _depth
from exactgrasp.fingers.disc import reduce as reduce_disc_scene
from exactgrasp.testing import disc_centers_float
from exactgrasp.numbers import Rational as Q


def depth(scene, **kw):
    """The contour search alone: this module tests it (the proof: tests/test_proved.py)."""
    return _depth(scene, fast=True, **kw)


bf = pytest.importorskip("bruteforce")

DIAMOND = [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]
SQUARE = [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]]

# Four scenes for the brute-force comparison: edge contacts (irrational centres), a disc wedged
# in a concave corner (centre form), a convex hexagon, and a disc inside a cup's corner.
SCENES = {
    "diamond": {"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]], "finger_radius": "1/4"},
    "hexagon": {"vertices": [["-4", "0"], ["-2", "-3"], ["3", "-3"], ["5", "-1"], ["4", "2"], ["-3", "3"]],
                "fingers": [["-3487/1079", "-2487/2158"], ["3817/996", "-2159/996"]], "finger_radius": "1/5"},
    "notched-block": {"vertices": [["5/13", "12/13"], ["29/13", "2/13"], ["24/13", "-10/13"], ["72/13", "-30/13"],
                                   ["87/13", "6/13"], ["15/13", "36/13"]],
                      "fingers": [{"center": ["128/65", "3/65"]}, ["13/2", "0"]],
                      "center_of_mass": ["111/26", "-2/13"], "finger_radius": "1/5"},
    "cup": {"vertices": [["-4", "0"], ["-3", "0"], ["-3", "3"], ["3", "3"], ["3", "0"], ["4", "0"], ["4", "5"],
                         ["-4", "5"]],
            "fingers": [{"center": ["-5/2", "5/2"]}, ["3", "3/4"]], "finger_radius": "1/2"},
}


def err(data) -> InvalidSceneError:
    with pytest.raises(InvalidSceneError) as ei:
        load_scene(data)
    assert "\n" not in str(ei.value)
    return ei.value


def centers_float(s):
    return disc_centers_float(s)


# ----------------------------------------------------------------------------- scene forms
def test_edge_contact_form_with_radius():
    s = load_scene({"vertices": SQUARE, "fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2"})
    assert s.finger_radius == (Q(1, 2), Q(1, 2)) and s.finger_centers is None
    red = reduce_disc_scene(s)
    # Axis-aligned edges: the centres r out along the normals are rational and exact.
    assert red.finger_points == ((Q(1), Q(-1, 2)), (Q(3), Q(-1, 2)))
    assert red.reduction.exact_centers == (True, True)


def test_centre_form_at_convex_vertex():
    s = load_scene({"vertices": DIAMOND, "fingers": [{"center": ["17/10", "-12/5"]}, ["3", "-1"]],
                    "finger_radius": "1/2", "center_of_mass": ["20/7", "0"]})
    assert s.fingers[0].is_vertex and s.fingers[0].vertex == 1
    assert s.finger_centers[0] == (Q(17, 10), Q(-12, 5)) and s.finger_centers[1] is None
    red = reduce_disc_scene(s)
    assert red.finger_points[0] == (Q(17, 10), Q(-12, 5))  # exact, on a tangent edge of P
    again = load_scene(s.to_mapping())
    assert again.finger_centers == s.finger_centers and again.fingers == s.fingers


def test_centre_form_on_edge_and_in_concave_corner():
    s = load_scene({"vertices": SQUARE, "fingers": [{"center": ["1", "-1/2"]}, ["3", "0"]], "finger_radius": "1/2"})
    assert s.fingers[0].edge == 0 and s.fingers[0].u == Q(1, 4)
    c = load_scene(SCENES["cup"])
    assert c.fingers[0].is_vertex and c.fingers[0].vertex == 2  # the disc touches both corner edges


@pytest.mark.parametrize("data, words", [
    ({"fingers": [["0", "0"], ["3", "0"]], "finger_radius": "1/2"}, "give the disc centre"),
    ({"fingers": [{"center": ["1", "-1"]}, ["3", "0"]]}, "needs finger_radius > 0"),
    ({"fingers": [{"center": ["1", "-1"]}, ["3", "0"]], "finger_radius": "1/2"}, "not finger_radius"),
    ({"fingers": [{"center": ["1", "-1/4"]}, ["3", "0"]], "finger_radius": "1/2"}, "overlaps the part"),
    ({"fingers": [{"center": ["1", "1"]}, ["3", "0"]], "finger_radius": "1/2"}, "lies in the part"),
    ({"fingers": [{"center": ["1", "-1/2"], "edge": 0}, ["3", "0"]], "finger_radius": "1/2"}, "unknown key"),
    ({"fingers": [["1", "0"], ["3", "0"]], "finger_radius": ["1/2", "-1/4"]}, "must be >= 0"),
    ({"fingers": [["1", "0"], ["2", "0"]], "finger_radius": ["1/2", "3/4"]}, "centres closer than r1 + r2"),
    ({"fingers": [["1", "0"], ["3", "0"]], "finger_radius": ["1/2", "1/8"], "disc_tolerance": "1/8"},
     "smallest positive finger_radius"),
    ({"fingers": [["1", "0"], ["3/2", "0"]], "finger_radius": "1/2"}, "discs overlap"),
    ({"fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2", "disc_tolerance": "1"}, "disc_tolerance"),
])
def test_disc_scene_errors(data, words):
    e = err(dict({"vertices": SQUARE}, **data))
    assert words in str(e), str(e)


def test_disc_overlapping_a_neighbouring_edge():
    cup = SCENES["cup"]["vertices"]
    # On the cavity ceiling 1/4 from the corner: the disc of radius 1/2 hits the cavity wall.
    e = err({"vertices": cup, "fingers": [["-11/4", "3"], ["3", "3/4"]], "finger_radius": "1/2"})
    assert "overlaps edge" in str(e)


# ----------------------------------------------------------------------------- stability (exact, on B)
def test_radius_term_makes_a_point_maximum_a_disc_basket():
    """Lemma II.2: -lam1 (rho1 + r) - lam2 (rho2 + r) + y_cm; for this tall diamond L = 1 for
    point fingers and 1 - sqrt(2) for discs of radius 1 -- and the brute force agrees."""
    base = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "6"]], "center_of_mass": ["2", "3"],
            "fingers": [["1", "-1"], ["3", "-1"]]}
    gp = grasp_status(load_scene(base))
    assert gp.stability == "unstable" and gp.lemma_value == 1
    sd = load_scene(dict(base, finger_radius="1"))
    gd = grasp_status(sd)
    assert gd.basket and abs(float(gd.lemma_value) - (1 - math.sqrt(2))) < 1e-12
    b = bf.brute_force_depth(base["vertices"], [2.0, 3.0], centers_float(sd), radius=1.0, cells=20)
    assert b["local_min_status"] == "strict"
    b0 = bf.brute_force_depth(base["vertices"], [2.0, 3.0], base["fingers"], cells=20, bracket=False)
    assert b0["local_min_status"] == "not_min"


def test_disc_at_convex_vertex_is_not_a_minimum():
    """The paper's footnote: the c-obstacle is an arc there; its curvature term
    +lam rho (rho + r) / r makes this stance a maximum, although a flat contact with the same
    normal (the tangent edge of the polygonal arc) would hold it."""
    s = load_scene({"vertices": DIAMOND, "fingers": [{"center": ["17/10", "-12/5"]}, ["3", "-1"]],
                    "finger_radius": "1/2", "center_of_mass": ["20/7", "0"]})
    g = grasp_status(s)
    assert g.equilibrium and g.stability == "unstable" and g.lemma_value > 0
    assert "convex vertex" in g.reason
    red = reduce_disc_scene(s)
    assert red.reduction.approx_status.basket  # the flat tangent edge alone would say basket
    assert not depth(s).basket and not drop_off(s, fast=True).basket
    b = bf.brute_force_depth(DIAMOND, [20 / 7, 0.0], centers_float(s), radius=0.5, cells=20)
    assert b["local_min_status"] == "not_min"


# ----------------------------------------------------------------------------- r -> 0
def test_converges_to_point_fingers_as_radius_shrinks():
    point = load_scene({"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]]})
    d0, s0 = float(depth(point).depth), float(drop_off(point, fast=True).sigma1)
    errs = []
    radii = ("1/8", "1/32", "1/128")
    for r in radii:
        s = load_scene({"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]], "finger_radius": r})
        d = depth(s)
        assert d.basket and d.reduction.lower_bound is None      # no proof: no certified lower bound
        if r == radii[0]:   # Lemma 3's bound comes from the point-finger proof
            assert float(_depth(s).reduction.lower_bound) == pytest.approx(d0)
        assert float(d.depth) >= d0 - 1e-12  # Lemma 3: never below the point-finger depth
        errs.append((abs(float(d.depth) - d0), abs(float(drop_off(s, fast=True).sigma1) - s0)))
    # Linear in r: the depth grows by ~0.2929 r (1 - 1/sqrt 2 within the error terms), and
    # sigma1 by 2 r (the parallel sides' width plus two radii).
    for (e_d, e_s), r in zip(errs, radii):
        r = float(Q(r))
        assert abs(e_d / r - (1 - 1 / math.sqrt(2))) < 1e-3
        assert abs(e_s - 2 * r) <= 2 * 0.0075 * r


def test_tolerance_convergence():
    s = load_scene(SCENES["hexagon"])
    vals = []
    for tol in (Q(1, 50), Q(1, 500)):
        import dataclasses

        d = depth(dataclasses.replace(s, disc_tolerance=tol))
        vals.append((float(d.depth), d.reduction.depth_error))
    # The two approximations agree within their first-order error terms.
    assert abs(vals[0][0] - vals[1][0]) <= vals[0][1] + vals[1][1]


# ----------------------------------------------------------------------------- brute force
def _bf_compare(name, cells):
    s = load_scene(SCENES[name])
    d = depth(s)
    assert d.basket
    b = bf.brute_force_depth(SCENES[name]["vertices"], [float(c) for c in s.center_of_mass], centers_float(s),
                             radius=float(s.finger_radius[0]), cells=cells)
    return d, b


@pytest.mark.parametrize("name", sorted(SCENES))
def test_depth_inside_brute_force_bracket(name):
    t = time.perf_counter()
    d, b = _bf_compare(name, 30)
    assert b["depth_low"] <= float(d.depth) <= b["depth_high"], (name, float(d.depth), b)
    assert time.perf_counter() - t < 10


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SCENES))
def test_depth_inside_brute_force_bracket_fine(name):
    d, b = _bf_compare(name, 80)
    assert b["depth_low"] <= float(d.depth) <= b["depth_high"], (name, float(d.depth), b)


# ----------------------------------------------------------------------------- invariances
def test_translation_invariance_is_exact():
    s = load_scene(SCENES["notched-block"])
    t = s.transformed(lambda p: (p[0] + Q(7, 3), p[1] - Q(5, 2)))
    assert depth(t).depth == depth(s).depth
    assert drop_off(t, fast=True).sigma1 == drop_off(s, fast=True).sigma1


def test_finger_relabelling():
    m = dict(SCENES["hexagon"])
    m["fingers"] = list(reversed(m["fingers"]))
    a, b = load_scene(SCENES["hexagon"]), load_scene(m)
    assert depth(a).depth == depth(b).depth
    assert drop_off(a, fast=True).sigma1 == drop_off(b, fast=True).sigma1


def test_mirror_invariance_within_the_error_terms():
    s = load_scene(SCENES["diamond"])
    m = s.transformed(lambda p: (-p[0], p[1]))
    a, b = depth(s), depth(m)
    assert abs(float(a.depth) - float(b.depth)) <= a.reduction.depth_error + b.reduction.depth_error
    assert abs(float(drop_off(s, fast=True).sigma1) - float(drop_off(m, fast=True).sigma1)) <= 4 * float(a.reduction.info.eta)


# ----------------------------------------------------------------------------- layout, reports, CLI
def test_layout_and_reports_carry_the_disc_block():
    from exactgrasp.io.report import depth_json, dropoff_json, layout_json

    s = load_scene(SCENES["diamond"])
    L = layout(s)
    assert L.reduction.info.polygon.n == L.polygon.n > 4
    assert "disc" in layout_json(L)
    dj = depth_json(_depth(s))
    assert dj["disc"]["eta"] == "3/1600" and "depth_lower_bound" in dj["disc"]
    # Without a proof there is no certified lower bound to report (the contour search's value is none).
    assert "depth_lower_bound" not in depth_json(depth(s))["disc"]
    assert "sigma1_first_order_error" in dropoff_json(drop_off(s, fast=True))["disc"]


def test_bundled_disc_example_cli(capsys):
    from exactgrasp.cli import main

    path = os.path.join(os.path.dirname(__file__), "..", "examples", "disc-notched-block.json")
    assert main(["depth", path, "--json", "--fast"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["basket"] and out["disc"]["radius"] == "1/5"
    assert main(["depth", path, "--fast"]) == 0
    assert "disc fingers r = 1/5" in capsys.readouterr().out


# ----------------------------------------------------------------------------- the chain cover (P ⊂ B + D_(r+delta))
from hypothesis import HealthCheck, assume, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from exactgrasp.fingers.disc import DiscCertificateError, chain_cover, verify_chain_cover  # noqa: E402
from exactgrasp.geometry.polygon import Polygon, orientation  # noqa: E402
from exactgrasp.geometry.vector import norm2, sub  # noqa: E402
from exactgrasp.testing import convex_polygons, star_polygons  # noqa: E402

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "examples", "disc-notched-block.json")
# A C-shaped part whose mouth (width 1) is between 2(r - delta) = 0.988 and 2(r + delta) = 1.008:
# B + D_(r+delta) closes the mouth and encloses the cavity as a hole, so the old hypothesis (T)
# ("the complement of B + D_(r+delta) is connected") fails here; P must still go into the cavity.
C_SHAPE = [["0", "0"], ["10", "0"], ["10", "10"], ["11/2", "10"], ["11/2", "8"], ["8", "8"], ["8", "2"], ["2", "2"],
           ["2", "8"], ["9/2", "8"], ["9/2", "10"], ["0", "10"]]
# A U-shaped part with a slot of width 1 (slot walls x = 5/2 and x = 7/2, floor y = 1).
U_SHAPE = [["0", "0"], ["6", "0"], ["6", "4"], ["7/2", "4"], ["7/2", "1"], ["5/2", "1"], ["5/2", "4"], ["0", "4"]]


def _cover_scenes():
    out = {name: load_scene(data) for name, data in SCENES.items()}
    with open(EXAMPLE) as fh:
        out["example-disc-notched-block"] = load_scene(json.load(fh))
    out["square"] = load_scene({"vertices": SQUARE, "fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2"})
    out["diamond-vertex-centre"] = load_scene({"vertices": DIAMOND, "fingers": [{"center": ["17/10", "-12/5"]},
                                                                                 ["3", "-1"]],
                                               "finger_radius": "1/2", "center_of_mass": ["20/7", "0"]})
    out["c-shape-mouth-between"] = load_scene({"vertices": C_SHAPE, "fingers": [["3", "0"], ["5", "0"]],
                                               "finger_radius": "499/1000", "disc_tolerance": "1/100"})
    return out


COVER_SCENES = _cover_scenes()


def _dist2_to_part(B: Polygon, y) -> Q:
    """Exact squared distance from y to the closed part B (0 inside)."""
    return Q(0) if B.contains(y, strict=False) else B.distance2_to_boundary(y)


def _mutate_outward(info, k, factor=2):
    """P's vertex k moved away from the part: its offset from the generating feature scaled by factor."""
    B = info.source.polygon
    verts = list(info.polygon.vertices)
    kind, idx = info.features[k]
    p = verts[k]
    if kind == "arc":
        foot = B.vertex(idx)
    else:  # the foot on the offset edge's line
        a, b = B.edge(idx)
        d = sub(b, a)
        u = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / norm2(d)
        foot = (a[0] + u * d[0], a[1] + u * d[1])
    verts[k] = (foot[0] + factor * (p[0] - foot[0]), foot[1] + factor * (p[1] - foot[1]))
    return verts


@pytest.mark.parametrize("name", sorted(COVER_SCENES))
def test_chain_cover_verifies(name):
    s = COVER_SCENES[name]
    info = reduce_disc_scene(s).reduction
    B, P = s.polygon, info.polygon
    # Two triangles per offset edge, one per arc edge; re-verified here (reduce_disc_scene did too).
    n_off = sum(1 for k, _ in info.features if k == "offset")
    assert len(info.chain_cover) == 2 * n_off + (P.n - n_off)
    verify_chain_cover(B, P, info.chain_cover, info.radius + info.delta)
    # On these scenes the cover is a genuine tiling of P minus B: no clockwise triangle, and (by
    # the chain identity and Green's formula) the areas add up.
    assert all(orientation(*tri) >= 0 for tri, _ in info.chain_cover)
    area = sum((sub(t[1], t[0])[0] * sub(t[2], t[0])[1] - sub(t[1], t[0])[1] * sub(t[2], t[0])[0]) / 2
               for t, _ in info.chain_cover)
    assert area == P.area - B.area
    summ = info.summary()
    assert summ["sandwich_certified"] is True and summ["chain_cover_triangles"] == len(info.chain_cover)


def test_chain_cover_rejects_a_vertex_moved_outward():
    s = COVER_SCENES["diamond"]
    info = reduce_disc_scene(s).reduction
    B, reach = s.polygon, info.radius + info.delta
    for k in (0, next(i for i, f in enumerate(info.features) if f[0] == "arc")):
        bad = _mutate_outward(info, k)
        # A cover rebuilt on the mutated P satisfies the chain identity but not the reach bound ...
        with pytest.raises(DiscCertificateError) as ei:
            verify_chain_cover(B, Polygon(tuple(bad)), chain_cover(B, bad, info.features), reach)
        assert ei.value.check == "reach" and ei.value.distance2 > ei.value.bound2
        assert ei.value.vertex == bad[k]
        # ... and the original cover does not fit the mutated P's boundary.
        with pytest.raises(DiscCertificateError) as ei:
            verify_chain_cover(B, Polygon(tuple(bad)), info.chain_cover, reach)
        assert ei.value.check == "chain" and ei.value.residual
    # A vertex between two arc pieces moved outward but still within r + delta keeps the cover
    # valid: the check is no stricter than the bound it certifies.
    k = next(i for i, f in enumerate(info.features) if f[0] == "arc" and info.features[i - 1][0] == "arc")
    bad = _mutate_outward(info, k, factor=Q(1000001, 1000000))
    assert norm2(sub(bad[k], B.vertex(info.features[k][1]))) <= reach ** 2
    verify_chain_cover(B, Polygon(tuple(bad)), chain_cover(B, bad, info.features), reach)


def test_chain_cover_rejects_a_dropped_or_retagged_triangle():
    s = COVER_SCENES["notched-block"]
    info = reduce_disc_scene(s).reduction
    B, P, reach = s.polygon, info.polygon, info.radius + info.delta
    cov = list(info.chain_cover)
    for k in (0, len(cov) // 2, len(cov) - 1):
        with pytest.raises(DiscCertificateError) as ei:
            verify_chain_cover(B, P, cov[:k] + cov[k + 1:], reach)
        assert ei.value.check == "chain"
        # The residual is exactly the dropped triangle's boundary (minus its sign).
        assert sum(abs(m) for _, _, m in ei.value.residual) >= 3 or orientation(*cov[k][0]) == 0
    # Tagged with a far feature, a triangle breaks the reach bound.
    tri, (kind, j) = cov[0]
    far = ("edge", (j + B.n // 2) % B.n)
    with pytest.raises(DiscCertificateError) as ei:
        verify_chain_cover(B, P, [(tri, far)] + cov[1:], reach)
    assert ei.value.check == "reach" and ei.value.tag == far
    # A triangle plus its reverse is the zero chain: adding both changes nothing.
    verify_chain_cover(B, P, cov + [(tri, (kind, j)), ((tri[0], tri[2], tri[1]), (kind, j))], reach)
    # Subdividing an edge of P (a collinear extra vertex) is handled by the exact line ledgers.
    a, b = P.edge(0)
    mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    P2 = Polygon((a, mid) + P.vertices[1:])
    verify_chain_cover(B, P2, cov, reach)
    with pytest.raises(DiscCertificateError):
        verify_chain_cover(B, P, cov, info.radius)  # r alone is too small for the polygonal arcs


def test_reduction_raises_when_the_cover_fails(monkeypatch):
    """The reduction never falls back silently: a cover that does not verify raises."""
    import exactgrasp.fingers.disc as disc

    real = disc.chain_cover
    monkeypatch.setattr(disc, "chain_cover", lambda B, v, f: real(B, v, f)[1:])
    with pytest.raises(DiscCertificateError, match="do not add up"):
        reduce_disc_scene(COVER_SCENES["diamond"])
    with pytest.raises(AssertionError):  # also an AssertionError, as the other invariant checks
        reduce_disc_scene(COVER_SCENES["hexagon"])


def test_mouth_between_the_two_radii_c_shape():
    """(T) fails for this scene; the cover still proves P ⊂ B + D_(r+delta), and P keeps the cavity."""
    s = COVER_SCENES["c-shape-mouth-between"]
    info = reduce_disc_scene(s).reduction
    B, P = s.polygon, info.polygon
    r, delta = info.radius, info.delta
    assert 2 * (r - delta) < 1 < 2 * (r + delta)
    centre = (Q(5), Q(5))  # the cavity's centre: 3 from the part, a hole of B + D_(r+delta)
    assert _dist2_to_part(B, centre) > (r + delta) ** 2 and not P.contains(centre, strict=False)
    # The conclusion itself, on an exact grid (through the mouth and across the cavity).
    hi2, lo2 = (r + delta) ** 2, (r - delta) ** 2
    for i in range(-4, 45):
        for j in range(-4, 45):
            y = (Q(i, 4), Q(j, 4))
            d2 = _dist2_to_part(B, y)
            if P.contains(y, strict=False):
                assert d2 <= hi2, y
            if d2 < lo2:
                assert P.contains(y), y
    # The mouth stays open for the engine: a thin channel (4.999 < x < 5.001) outside P.
    assert not P.contains((Q(5), Q(9)), strict=False)
    assert P.contains((Q(4998, 1000), Q(9))) and P.contains((Q(5002, 1000), Q(9)))


@pytest.mark.parametrize("r, ok", [("499/1000", True), ("501/1000", False), ("1/2", False)])
def test_u_slot_between_the_two_radii(r, ok):
    """A slot of width 1 with 2(r - delta) < 1 < 2(r + delta): the reduction either verifies the
    cover (2 r < 1: P enters the slot as a thin channel) or refuses clearly (2 r >= 1)."""
    s = load_scene({"vertices": U_SHAPE, "fingers": [["1", "0"], ["5", "0"]], "finger_radius": r,
                    "disc_tolerance": "1/100"})
    rq, d = Q(r), Q(1, 200)
    assert 2 * (rq - d) < 1 < 2 * (rq + d)
    if ok:
        info = reduce_disc_scene(s).reduction
        verify_chain_cover(s.polygon, info.polygon, info.chain_cover, rq + d)
        # P enters the slot: a thin channel (2.999 < x < 3.001) down to y = 1.499 stays outside P.
        assert not info.polygon.contains((Q(3), Q(2)), strict=False)
        assert info.polygon.contains((Q(29, 10), Q(2))) and info.polygon.contains((Q(3), Q(14, 10)))
    else:
        with pytest.raises(InvalidSceneError, match="not a simple local offset|not simple"):
            reduce_disc_scene(s)


#: Issue #20: a nearly straight concave vertex (sin of its turn -0.0021) next to the longest
#: edge; rounding the two offset lines by up to eps/2 each slid their meeting point 0.1 along
#: them, out of reach of one edge, and the reduction failed its own reach check.
ISSUE_20_PART = [(Q(-80, 41), Q(-18, 41)), (Q(-48, 25), Q(-14, 25)), (Q(12, 5), Q(-9, 5)),
                 (Q(120, 41), Q(-27, 41)), (Q(168, 29), Q(160, 29)), (Q(40, 29), Q(42, 29))]
_SAMPLES = st.lists(st.tuples(st.integers(0, 10 ** 6), st.integers(1, 8), st.integers(1, 8)),
                    min_size=20, max_size=20)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(st.one_of(star_polygons(), convex_polygons()), st.sampled_from(["1/8", "1/3", "3/4"]),
       st.sampled_from(["1/10", "1/100"]), _SAMPLES)
@example(ISSUE_20_PART, "1/8", "1/10", [(k, 1 + k % 8, 8 - k % 8) for k in range(20)])
def test_chain_cover_property(vertices, r, rel_tol, samples):
    """Random (often non-convex) parts: whenever the reduction succeeds its cover verifies, and
    exact sample points of P lie within r + delta of the part.  A refusal is allowed only as
    unsupported input (InvalidSceneError: an offset that is not simple); a failed self-check
    (DiscCertificateError) fails the test."""
    B = Polygon.from_vertices(vertices)
    j = max(range(B.n), key=B.edge_length2)  # fingers on the longest edge, a quarter in from each end
    pts = [[str(B.point(j, Q(u, 4))[0]), str(B.point(j, Q(u, 4))[1])] for u in (1, 3)]
    try:
        s = load_scene({"vertices": [[str(x), str(y)] for x, y in B.vertices], "fingers": pts,
                        "finger_radius": r, "disc_tolerance": str(Q(r) * Q(rel_tol))})
        info = reduce_disc_scene(s).reduction
    except InvalidSceneError:
        assume(False)
    reach = info.radius + info.delta
    verify_chain_cover(s.polygon, info.polygon, info.chain_cover, reach)
    P = info.polygon
    for k, f0, f1 in samples:
        f = [Q(f0, 9), Q(f1, 9)]
        a, b, c = info.chain_cover[k % len(info.chain_cover)][0]
        y = (a[0] + f[0] * (b[0] - a[0]) + f[1] * (c[0] - a[0]) / 2,
             a[1] + f[0] * (b[1] - a[1]) + f[1] * (c[1] - a[1]) / 2)
        if P.contains(y, strict=False):
            assert _dist2_to_part(s.polygon, y) <= reach ** 2


def test_issue_20_part_reduces():
    """The part of issue #20 (fingers on its longest edge, r = 1/8, tolerance 1/80): the
    reduction succeeds, certified, and every command answers (it used to exit with the
    reduction's failed reach check)."""
    B = Polygon.from_vertices(ISSUE_20_PART)
    j = max(range(B.n), key=B.edge_length2)
    pts = [[str(c) for c in B.point(j, Q(u, 4))] for u in (1, 3)]
    s = load_scene({"vertices": [[str(x), str(y)] for x, y in B.vertices], "fingers": pts,
                    "finger_radius": "1/8", "disc_tolerance": "1/80"})
    info = reduce_disc_scene(s).reduction
    verify_chain_cover(s.polygon, info.polygon, info.chain_cover, info.radius + info.delta)
    assert grasp_status(s).basket is False  # an answer (not an equilibrium), not an error


# ----------------------------------------------------------------------------- unequal radii (one c-obstacle per finger)
import dataclasses  # noqa: E402

HEXAGON = {k: v for k, v in SCENES["hexagon"].items() if k != "finger_radius"}
DIAMOND_SCENE = {"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]]}

# Brute-force scenes with unequal radii: two discs, a point finger next to a disc (both ways round),
# a disc in a concave corner next to a smaller disc.
UNEQUAL = {
    "diamond-1/4-1/8": dict(DIAMOND_SCENE, finger_radius=["1/4", "1/8"]),
    "diamond-0-1/4": dict(DIAMOND_SCENE, finger_radius=["0", "1/4"]),
    "hexagon-1/5-1/10": dict(HEXAGON, finger_radius=["1/5", "1/10"]),
    "notched-block-1/5-0": dict(SCENES["notched-block"], finger_radius=["1/5", "0"]),
    "cup-1/2-1/4": dict(SCENES["cup"], finger_radius=["1/2", "1/4"]),
}


def test_unequal_radii_reduce_to_one_polygon_per_finger():
    s = load_scene(UNEQUAL["hexagon-1/5-1/10"])
    red = reduce_disc_scene(s)
    info = red.reduction
    P1, P2 = red.polygons
    assert P1 is not P2 and P1 is red.polygon and (P1, P2) == info.polygons
    assert info.radii == (Q(1, 5), Q(1, 10)) and info.tolerances == (Q(1, 500), Q(1, 1000))
    assert info.etas == (Q(3, 2000), Q(3, 4000)) and info.eta == max(info.etas)
    for i in range(2):
        P, r, d = info.polygons[i], info.radii[i], info.deltas[i]
        verify_chain_cover(s.polygon, P, info.chain_covers[i], r + d)
        with pytest.raises(DiscCertificateError):  # each cover certifies its own radius only
            verify_chain_cover(s.polygon, P, info.chain_covers[i], info.radii[1] + info.deltas[1] if i == 0
                               else info.radii[1] - info.deltas[1])
        c = red.fingers[i]
        assert P.point(c.edge, c.u) == red.finger_points[i]  # each centre on its own polygon
    summ = info.summary()
    assert summ["radius"] == ["1/5", "1/10"] and summ["polygon_vertices"] == [P1.n, P2.n]
    assert summ["etas"] == ["3/2000", "3/4000"] and summ["sandwich_certified"] is True
    # A point finger touches B itself: exact contact, no approximation for that finger.
    z = reduce_disc_scene(load_scene(UNEQUAL["notched-block-1/5-0"]))
    assert z.polygons[1].vertices == z.reduction.source.polygon.vertices and z.reduction.etas[1] == 0
    assert z.fingers[1] == z.reduction.source.fingers[1] and z.finger_points[1] == z.reduction.source.finger_points[1]
    assert z.reduction.chain_covers[1] == () and z.reduction.summary()["sandwich_certified"] is True


def test_pair_of_equal_radii_is_the_scalar_radius():
    for name in ("hexagon", "notched-block"):
        a = load_scene(SCENES[name])
        b = load_scene(dict(SCENES[name], finger_radius=[SCENES[name]["finger_radius"]] * 2))
        ra, rb = reduce_disc_scene(a), reduce_disc_scene(b)
        assert rb.polygons[1] is rb.polygons[0] and rb.shared
        assert rb.polygon.vertices == ra.polygon.vertices and rb.finger_points == ra.finger_points
        assert rb.reduction.summary() == ra.reduction.summary()
        da, db = depth(a), depth(b)
        assert (da.depth, da.first_puncture, da.reduction.lower_bound, da.reduction.depth_error) == \
               (db.depth, db.first_puncture, db.reduction.lower_bound, db.reduction.depth_error)
        oa, ob = drop_off(a, fast=True), drop_off(b, fast=True)
        assert (oa.sigma1, oa.margin) == (ob.sigma1, ob.margin)


def _same_pieces(L, kinds=("edge-edge", "degenerate")):
    return sorted(str((p.kind, p.features, tuple(sorted((p.start, p.end), key=str)), p.stability))
                  for p in L.pieces if p.kind in kinds)


@pytest.mark.parametrize("data", [DIAMOND_SCENE, HEXAGON])
def test_two_polygon_path_on_a_copy_reproduces_the_one_polygon_path(data):
    """Finger 2 on an equal but distinct polygon object runs every P2 code path (contour, single
    finger saddles, drop-off rectangles and saddles, layout without the prefilter): same results."""
    from exactgrasp.geometry.polygon import Polygon as Poly

    from exactgrasp import problem_of

    s = load_scene(data)
    p = problem_of(s)
    c = dataclasses.replace(p, polygons=(p.polygon, Poly(s.polygon.vertices, s.polygon.notes)))
    assert c.polygons[1] is not c.polygons[0]
    a, b = depth(s), depth(c)
    assert a.depth == b.depth and a.first_puncture == b.first_puncture
    assert [x.source for x in a.limiting] == [x.source for x in b.limiting]
    assert drop_off(s, fast=True).sigma1 == drop_off(c, fast=True).sigma1
    La, Lb = layout(s), layout(c)
    assert _same_pieces(La) == _same_pieces(Lb)
    # Vertex pieces: on a copy the two fingers may also meet at one point (the diagonal of a
    # shared contact space, excluded there), so the copy's layout contains the shared one's.
    assert {(p.kind, p.features, p.stability) for p in La.pieces} <= {(p.kind, p.features, p.stability)
                                                                      for p in Lb.pieces}
    assert grasp_status(s) == grasp_status(c)


def test_continuity_as_the_radii_become_equal():
    """[r, r + s] -> [r, r]: depth and sigma1 converge, linearly in s."""
    for base, r in ((DIAMOND_SCENE, Q(1, 4)), (HEXAGON, Q(1, 5))):
        s0 = load_scene(dict(base, finger_radius=str(r)))
        d0, o0 = depth(s0), drop_off(s0, fast=True)
        gaps = []
        for sd in (Q(1, 16), Q(1, 64), Q(1, 256)):
            s = load_scene(dict(base, finger_radius=[str(r), str(r + sd)]))
            d, o = depth(s), drop_off(s, fast=True)
            assert d.basket and o.basket
            dd = abs(float(d.depth) - float(d0.depth))
            # The opening grows by the extra radius (the fingers' centres slip past parallel sides).
            assert abs(float(o.sigma1) - float(o0.sigma1) - float(sd)) <= float(d.reduction.info.eta + d0.reduction.info.eta)
            assert dd <= float(sd)
            gaps.append(dd)
        assert gaps[2] <= gaps[0] / 8 or gaps[0] == 0


def test_point_finger_next_to_a_shrinking_disc_converges_to_point_fingers():
    """[0, r] -> point fingers as r -> 0, linearly; never below the point-finger depth (Lemma 3)."""
    for base in (DIAMOND_SCENE, HEXAGON):
        pt = load_scene(base)
        dp, op = depth(pt), drop_off(pt, fast=True)
        for r in (Q(1, 8), Q(1, 32), Q(1, 128)):
            s = load_scene(dict(base, finger_radius=["0", str(r)]))
            d, o = depth(s), drop_off(s, fast=True)
            if r == Q(1, 8):   # Lemma 3's bound: the point-finger proof's value (none with fast=True)
                assert _depth(s).reduction.lower_bound == _depth(pt).depth and float(d.depth) >= float(dp.depth) - 1e-12
            assert float(d.depth) - float(dp.depth) <= float(r) / 4
            assert abs(float(o.sigma1) - float(op.sigma1) - float(r)) <= 2 * float(d.reduction.info.eta)
    # The diamond's limiting exit is the point finger's own single-finger saddle on B: exact.
    s = load_scene(dict(DIAMOND_SCENE, finger_radius=["0", "1/8"]))
    assert depth(s).depth == depth(load_scene(DIAMOND_SCENE)).depth


@pytest.mark.parametrize("name", sorted(UNEQUAL))
def test_unequal_radii_inside_brute_force_bracket(name):
    s = load_scene(UNEQUAL[name])
    d = depth(s)
    assert d.basket
    b = bf.brute_force_depth(UNEQUAL[name]["vertices"], [float(c) for c in s.center_of_mass], centers_float(s),
                             radius=tuple(float(r) for r in s.finger_radius), cells=30)
    assert b["local_min_status"] == "strict"
    assert b["depth_low"] <= float(d.depth) <= b["depth_high"], (name, float(d.depth), b)
    if d.reduction.lower_bound is not None:
        assert float(d.reduction.lower_bound) <= float(d.depth)


def test_brute_force_blocks_each_finger_at_its_own_radius():
    """The reference itself: a pair of equal radii is the scalar radius, and each finger rests on
    the part only at its own radius (a disc that does not touch lets the part sink)."""
    s = load_scene(SCENES["hexagon"])
    args = (HEXAGON["vertices"], [float(c) for c in s.center_of_mass], centers_float(s))
    a = bf.brute_force_depth(*args, radius=0.2, cells=20, bracket=False)
    b = bf.brute_force_depth(*args, radius=(0.2, 0.2), cells=20, bracket=False)
    assert a["local_min_status"] == "strict" and a["depth"] == b["depth"]
    u = load_scene(UNEQUAL["hexagon-1/5-1/10"])
    args = (HEXAGON["vertices"], [float(c) for c in u.center_of_mass], centers_float(u))
    assert bf.brute_force_depth(*args, radius=(0.2, 0.1), cells=12, bracket=False)["local_min"]
    for radius in ((0.2, 0.05), (0.1, 0.1)):
        assert bf.brute_force_depth(*args, radius=radius, cells=12, bracket=False)["local_min_status"] == "not_min"


def test_unequal_radii_invariances():
    s = load_scene(UNEQUAL["hexagon-1/5-1/10"])
    d, o = depth(s), drop_off(s, fast=True)
    # The interval path (balls, exact fallback) carries finger 2's polygon too.
    assert depth(s, mode="auto").depth == d.depth and drop_off(s, mode="auto", fast=True).sigma1 == o.sigma1
    t = s.transformed(lambda p: (p[0] + Q(7, 3), p[1] - Q(5, 2)))
    assert depth(t).depth == d.depth and drop_off(t, fast=True).sigma1 == o.sigma1
    # Relabelling the fingers swaps their radii: the same problem, the same exact numbers.
    m = dict(UNEQUAL["hexagon-1/5-1/10"])
    m["fingers"], m["finger_radius"] = list(reversed(m["fingers"])), list(reversed(m["finger_radius"]))
    r = load_scene(m)
    assert depth(r).depth == d.depth and drop_off(r, fast=True).sigma1 == o.sigma1
    # Swapping the radii alone is another problem.
    other = load_scene(dict(UNEQUAL["hexagon-1/5-1/10"], finger_radius=["1/10", "1/5"]))
    assert depth(other).depth != d.depth
    mir = s.transformed(lambda p: (-p[0], p[1]))
    dm = depth(mir)
    assert mir.finger_radius == s.finger_radius
    assert abs(float(dm.depth) - float(d.depth)) <= dm.reduction.depth_error + d.reduction.depth_error
    assert abs(float(drop_off(mir, fast=True).sigma1) - float(o.sigma1)) <= 2 * float(sum(d.reduction.info.etas))


def test_unequal_radii_stability_uses_each_radius():
    """Lemma II.2's radius terms per finger: the tall diamond (a maximum for point fingers, a basket
    for discs of radius 1) is a basket for [1, 1] and [0, 1] only when the disc terms outweigh
    y_cm; the exact value matches the per-finger formula."""
    base = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "6"]], "center_of_mass": ["2", "3"],
            "fingers": [["1", "-1"], ["3", "-1"]]}
    # Point value 1; each unit disc adds -lam_hat r = -(1/sqrt 2) r.
    for radius, want in ((["1", "1"], 1 - math.sqrt(2)), (["0", "1"], 1 - math.sqrt(0.5)),
                         (["2", "0"], 1 - math.sqrt(2))):
        g = grasp_status(load_scene(dict(base, finger_radius=radius)))
        assert abs(float(g.lemma_value) - want) < 1e-12, radius
        assert g.basket == (want < 0)


@pytest.mark.slow  # every report and figure of a two-polygon scene: about 15 s
def test_unequal_radii_layout_reports_and_plots(tmp_path):
    from exactgrasp.contact.space import arclength_decimal
    from exactgrasp.io.certificate import depth_certificate
    from exactgrasp.io.report import depth_json, dropoff_json, layout_json
    from exactgrasp.plots import plot_depth, plot_drop_off, plot_layout

    s = load_scene(UNEQUAL["diamond-1/4-1/8"])
    red = reduce_disc_scene(s)
    L = layout(s)
    assert L.polygons == red.polygons
    held = L.pieces_holding(*red.fingers)
    assert held and all(L.pieces[i].stability == "basket" for i in held)
    lj = layout_json(L)
    assert lj["disc"]["radius"] == ["1/4", "1/8"] and len(lj["disc"]["part_features"]) == 2
    d = depth(s)
    dj = depth_json(d)
    st = d.traces[0].stop
    # Each finger's arclength is measured on its own polygon.
    want = arclength_decimal(red.polygons[1], st.point.f2[0], st.point.f2[1], 30)
    assert dj["contour"][0]["stop"]["finger2"]["s"]["decimal"] == want
    assert want != arclength_decimal(red.polygons[0], st.point.f2[0], st.point.f2[1], 30)
    oj = dropoff_json(drop_off(s, fast=True))
    assert oj["disc"]["sigma1_first_order_error"] == pytest.approx(float(sum(red.reduction.etas)))
    from exactgrasp.verify import verify

    cert = json.loads(json.dumps(depth_certificate(s, d)))
    assert cert["format"] == "exactgrasp-certificate/2" and verify(cert).ok
    for fn in (plot_layout, plot_depth, plot_drop_off):
        assert os.path.getsize(fn(s, str(tmp_path / f"{fn.__name__}.png"))) > 0


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(convex_polygons(), st.sampled_from([("0", "1/3"), ("1/8", "1/3"), ("3/4", "1/8")]), st.booleans())
def test_unequal_radii_property(vertices, radii, swap):
    """Random convex parts, fingers on the longest edge: each finger's centre is on its own polygon,
    each cover verifies, and relabelling the fingers (swapping the radii with them) keeps the status."""
    B = Polygon.from_vertices(vertices)
    j = max(range(B.n), key=B.edge_length2)
    pts = [[str(B.point(j, Q(u, 4))[0]), str(B.point(j, Q(u, 4))[1])] for u in (1, 3)]
    radii = list(reversed(radii)) if swap else list(radii)
    data = {"vertices": [[str(x), str(y)] for x, y in B.vertices], "fingers": pts, "finger_radius": radii}
    try:
        s = load_scene(data)
        red = reduce_disc_scene(s)
    except InvalidSceneError:
        assume(False)
    info = red.reduction
    for i in range(2):
        if info.radii[i] > 0:
            verify_chain_cover(s.polygon, info.polygons[i], info.chain_covers[i], info.radii[i] + info.deltas[i])
        assert red.polygons[i].locate_on_boundary(red.finger_points[i])
    other = load_scene(dict(data, fingers=pts[::-1], finger_radius=radii[::-1]))
    g, h = grasp_status(s), grasp_status(other)
    assert (g.equilibrium, g.stability) == (h.equilibrium, h.stability)
    if g.basket:
        assert g.lemma_value == h.lemma_value


def test_rational_square_root_bounds_hold_for_long_rationals():
    # A floor through a double would lose the low digits: the bounds must hold exactly.
    from exactgrasp.fingers.disc import _sqrt_approx, _sqrt_lower
    from exactgrasp.numbers import Rational

    for q in (Rational(10 ** 30 + 1, 3), Rational(2 ** 200 + 7, 2 ** 3), Rational(7, 10 ** 41)):
        lo = _sqrt_lower(q)
        assert 0 < lo * lo <= q <= 4 * lo * lo
        err = Rational(1, 10 ** 6)
        a = _sqrt_approx(q, err)
        assert max(a - err, 0) ** 2 <= q <= (a + err) ** 2
