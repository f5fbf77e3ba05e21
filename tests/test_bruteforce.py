"""Validation of the independent brute-force reference (tests/bruteforce.py).

The expected values are derived by hand below (comments), never from exactgrasp.
Unmarked tests take a few seconds in total; ``slow`` ones a little longer.  The full
cells=100 comparison with the shared scene references only runs when BRUTEFORCE_FULL=1.
"""
from __future__ import annotations

import json
import math
from fractions import Fraction
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, strategies as st

sys.path.insert(0, os.path.dirname(__file__))
import bruteforce as bf  # noqa: E402

SQ3 = math.sqrt(3.0)
SCENES = Path("/work/shared/scenes")


# ----------------------------------------------------------------------------- hand derivations
#
# Wedge lemma.  A polygon whose lowest vertex P is a corner of interior angle 2*alpha with the
# bisector vertical rests on two point fingers x1 = (-a, y_f), x2 = (a, y_f) lying on the two
# edges through P.  While both fingers stay on these two edges the part is a rigid wedge
# whose sides pass through x1 and x2, so (inscribed angle theorem) P moves on the circle
# through x1, x2 on which the chord x1x2 subtends the angle 2*alpha; with the part rotated by
# theta, P(theta) = O + R (sin 2theta, -cos 2theta), R = a / sin(2 alpha),
# O = (0, y_f - R cos 2alpha).  The centre of mass lies on the bisector at distance g from P,
# so  U(theta) = O_y - R cos 2theta + g cos theta,
#     U'(theta) = sin theta (4 R cos theta - g).
# At theta_e = 90deg - alpha one wedge side is horizontal and finger 2 has reached P: the part
# lies with that side on both fingers (equilibrium iff its centre of mass is between them).
# If 4 R cos(theta_e) >= g, U increases monotonically on [0, theta_e]; from theta_e the part
# slides sideways at constant height, loses finger 2 and tips about finger 1 away from it
# (the centre of mass is inside [x1, x2]), i.e. it escapes without rising further.  Every
# other equilibrium stance (single-finger balances on a vertex, the part on any other
# horizontal edge) is at least as high, so the depth is U(theta_e) - U(0) (basket depth
# theorem of the paper: min over the two-finger maxima and the single-finger saddles).


def square_wedge(a, L=1.0):
    """Square of side L standing on a corner at the origin; fingers on its two lower edges
    at height a.  alpha = 45deg, R = a, O = (0, a), g = L/sqrt2, theta_e = 45deg:
    U(45deg) = a + L/2 (the square lies flat on both fingers), U(0) = L/sqrt2, so
    depth = a + L/2 - L/sqrt2, valid for L/4 <= a <= L/2 (monotonicity: 4 a cos45 >= L/sqrt2;
    finger 1 stays on its edge: chord 2a <= L)."""
    s = L / math.sqrt(2.0)
    V = [(0.0, 0.0), (s, s), (0.0, 2 * s), (-s, s)]
    F = [(-a, a), (a, a)]
    return V, F, a + L / 2 - s


def triangle_wedge(a, L=2.0):
    """Equilateral triangle of side L standing on a vertex at the origin; fingers on its two
    lower edges at (+-a, sqrt3 a).  alpha = 30deg, R = 2a/sqrt3, g = L/sqrt3 (centroid at 2/3
    of the altitude), theta_e = 60deg, the part then lies on a side: U = y_f + L/(2 sqrt3);
    U(0) = y_f - sqrt3 a + L/sqrt3, so depth = sqrt3 a - L/(2 sqrt3), valid for
    L/4 <= a <= L/2."""
    V = [(0.0, 0.0), (L / 2, L * SQ3 / 2), (-L / 2, L * SQ3 / 2)]
    F = [(-a, SQ3 * a), (a, SQ3 * a)]
    return V, F, SQ3 * a - L / (2 * SQ3)


def disc_triangle_wedge(a, r, L=2.0):
    """As triangle_wedge with disc fingers of radius r centred at (+-a, y_f), touching the
    lower edges: y_f = (a cos30 - r) / sin30.  Disc fingers = point fingers against the part
    grown by r.  Phase 1: both centres on the offset lines, a 60deg wedge with apex
    P'' = P - 2r e_y (r / sin30 below P); same circle as above with g = 2r + L/sqrt3.
    Phase 2: disc 2 rolls on the vertex P, disc 1 stays on the left offset line, until the
    left side is horizontal at theta = 60deg with P straight above x2:
    U = y_f + r + L/(2 sqrt3).  U(0) = y_f - sqrt3 a + 2r + L/sqrt3, so
    depth = sqrt3 a - r - L/(2 sqrt3).  Monotonicity of U on both phases is checked
    numerically from these closed forms in the test (disc_wedge_contour)."""
    yf = (a * math.cos(math.pi / 6) - r) / 0.5
    V = [(0.0, 0.0), (L / 2, L * SQ3 / 2), (-L / 2, L * SQ3 / 2)]
    F = [(-a, yf), (a, yf)]
    return V, F, yf, SQ3 * a - r - L / (2 * SQ3)


def disc_wedge_contour(a, r, yf, L=2.0, n=2001):
    """U along the two-contact curve of disc_triangle_wedge, from the closed forms above."""
    R = 2 * a / SQ3
    Oy = yf - R / 2
    out = []
    for th in np.linspace(0.0, math.pi / 3, n):
        # phase 1 valid while the foot of x2 on the right offset line is beyond the arc,
        # i.e. |P'' x2| = 2R sin(60deg - th) >= r cot30 = sqrt3 r
        if 2 * R * math.sin(math.pi / 3 - th) >= SQ3 * r:
            u = Oy - R * math.cos(2 * th) + (2 * r + L / SQ3) * math.cos(th)
        else:
            # phase 2: x2 - x1 = (2a, 0) = r u_phi - t e1 - r n1  =>  |z + t e1| = r with
            # z = (2a, 0) + r n1; P = x2 - r u_phi
            e1 = np.array([math.cos(2 * math.pi / 3 + th), math.sin(2 * math.pi / 3 + th)])
            n1 = np.array([math.cos(7 * math.pi / 6 + th), math.sin(7 * math.pi / 6 + th)])
            z = np.array([2 * a, 0.0]) + r * n1
            zn = z @ n1
            # of the two roots, the one with u_phi in the normal cone of P (between the
            # outward normals of the two edges; it starts at the right edge's normal)
            t = -(z @ e1) - math.sqrt(max(r * r - zn * zn, 0.0))
            wv = z + t * e1                       # = r u_phi
            py = yf - wv[1]
            u = py + (L / SQ3) * math.cos(th)
        out.append(u)
    return np.array(out)


def min_width(V):
    """Minimum width of a convex polygon (attained with an edge flush: rotating calipers)."""
    V = np.asarray(V, float)
    best = math.inf
    for i in range(len(V)):
        a, b = V[i], V[(i + 1) % len(V)]
        e = b - a
        nn = np.array([e[1], -e[0]]) / np.linalg.norm(e)
        best = min(best, float(np.max(np.abs((V - a) @ nn))))
    return best


def check_bracket(res, exact, slack=1e-9):
    assert res["depth_low"] - slack <= exact <= res["depth_high"] + slack, res
    assert res["depth_low"] <= res["depth"] <= res["depth_high"], res
    assert abs(res["depth"] - exact) <= res["depth_high"] - res["depth_low"], res


# ----------------------------------------------------------------------------- geometry helpers
@given(st.floats(-2, 2), st.floats(-2, 2))
def test_signed_distance_unit_square(x, y):
    V = np.array([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
    d = float(bf.signed_distance(np.array([x]), np.array([y]), V)[0])
    dx = max(-x, 0.0, x - 1.0)
    dy = max(-y, 0.0, y - 1.0)
    if 0 < x < 1 and 0 < y < 1:
        expected = -min(x, 1 - x, y, 1 - y)
    else:
        expected = math.hypot(dx, dy)
    assert abs(d - expected) <= 1e-12


BOOT = np.array([(0, 0), (4.8, 3.6), (4.2, 4.4), (1, 2), (-1.4, 5.2), (-3, 4)], float)


@given(st.floats(-4, 6), st.floats(-1, 6), st.floats(-4, 6), st.floats(-1, 6),
       st.sampled_from([0.0, 0.3]))
def test_segment_clear_agrees_with_dense_sampling(ax, ay, bx, by, r):
    a, b = np.array([ax, ay]), np.array([bx, by])
    ts = np.linspace(0, 1, 4001)
    pts = a[None, :] + ts[:, None] * (b - a)[None, :]
    sd = bf.signed_distance(pts[:, 0], pts[:, 1], BOOT)
    clear = bf._segment_clear(a, b, BOOT, r, 1e-9)
    if clear:
        assert sd.min() >= r - 1e-7
    step = float(np.linalg.norm(b - a)) / 4000
    if sd.min() >= r + step:        # clearly clear at sampling resolution
        assert clear


def test_curve_clear_arc():
    # a point at distance 2 from the origin rotating about the origin around the unit
    # square [-0.5, 0.5]^2 never enters it; one rotating at radius 0.6 does (corners at 0.707)
    V = np.array([(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)])
    crit = bf._crit_set(V, 0.0)
    assert bf._curve_clear("arc", (np.zeros(2), np.array([2.0, 0.0]), 6.0), V, 0.0, crit, 1e-12)
    assert not bf._curve_clear("arc", (np.zeros(2), np.array([0.6, 0.0]), 1.5), V, 0.0, crit,
                               1e-12)
    # discs: radius-0.5 disc at distance 1.2 from the centre clears the square (need > 0.707+0.5)
    crit = bf._crit_set(V, 0.5)
    assert bf._curve_clear("arc", (np.zeros(2), np.array([1.3, 0.0]), 6.0), V, 0.5, crit, 1e-12)
    assert not bf._curve_clear("arc", (np.zeros(2), np.array([1.1, 0.0]), 1.0), V, 0.5, crit,
                               1e-12)


# ----------------------------------------------------------------------------- depth: exact cases
def test_square_wedge_depth():
    V, F, exact = square_wedge(0.4)          # exact = 0.4 + 0.5 - 0.7071 = 0.19289
    res = bf.brute_force_depth(V, None, F, cells=30)
    assert res["local_min_status"] == "strict"
    check_bracket(res, exact)
    assert abs(res["depth_refined"] - exact) < 0.01
    # the puncture is the square lying flat on the fingers: theta = +-45deg
    assert abs(abs(res["escape_config"][2]) - math.pi / 4) < 0.1


def test_triangle_wedge_depth():
    V, F, exact = triangle_wedge(0.75)       # exact = 1.29904 - 0.57735 = 0.72169
    res = bf.brute_force_depth(V, None, F, cells=30)
    assert res["local_min_status"] == "strict"
    check_bracket(res, exact)
    assert abs(res["depth_refined"] - exact) < 0.01
    assert abs(abs(res["escape_config"][2]) - math.pi / 3) < 0.1


def test_disc_triangle_wedge_depth():
    a, r = 0.75, 0.1
    V, F, yf, exact = disc_triangle_wedge(a, r)   # exact = 0.62169
    u = disc_wedge_contour(a, r, yf)
    assert np.all(np.diff(u) >= -1e-12)           # monotone: the maximum is at 60deg
    assert abs((u[-1] - u[0]) - exact) < 1e-9     # closed forms agree with the formula
    res = bf.brute_force_depth(V, None, F, radius=r, cells=30)
    assert res["local_min_status"] == "strict"
    check_bracket(res, exact)
    assert abs(res["depth_refined"] - exact) < 0.01


def test_bracket_shrinks_with_resolution():
    V, F, exact = triangle_wedge(0.6)        # exact = 1.03923 - 0.57735 = 0.46188
    widths = []
    for cells in (16, 32):
        res = bf.brute_force_depth(V, None, F, cells=cells)
        check_bracket(res, exact)
        widths.append(res["depth_high"] - res["depth_low"])
    assert widths[1] < 0.7 * widths[0]


# ----------------------------------------------------------------------------- depth: zero cases
def test_not_a_local_minimum_fingers_near_apex():
    # square wedge with a < L/(4 sqrt2): U''(0) = 2a - g/2 < 0 along the two-contact curve
    # (U(theta) - U(0) = 2a sin^2 theta - 2 g sin^2(theta/2)), so q0 is not a minimum
    V, F, _ = square_wedge(0.15)
    res = bf.brute_force_depth(V, None, F, cells=20)
    assert res["local_min_status"] == "not_min"
    assert res["depth"] == 0.0 and res["depth_high"] == 0.0


def test_triangle_on_its_base_vertices_falls_through():
    # fingers exactly at the two base vertices of a triangle: the triangle narrows upwards,
    # so translating it straight down is free and lowers U: depth 0
    V = [(-1.0, 0.0), (1.0, 0.0), (0.0, 1.5)]
    F = [(-1.0, 0.0), (1.0, 0.0)]
    res = bf.brute_force_depth(V, None, F, cells=20)
    assert res["local_min_status"] == "not_min"
    assert res["depth"] == 0.0


def test_flat_square_slides_off():
    # unit square lying on fingers at (+-0.3, 0): it can slide left at constant height until
    # finger 2 passes its corner, then tips about finger 1 (centre of mass right of it) and
    # falls: minimax rise 0 (q0 is a non-strict minimum)
    V = [(-0.5, 0.0), (0.5, 0.0), (0.5, 1.0), (-0.5, 1.0)]
    F = [(-0.3, 0.0), (0.3, 0.0)]
    res = bf.brute_force_depth(V, None, F, cells=30)
    assert res["local_min_status"] == "flat"
    assert res["depth_low"] == 0.0
    assert res["depth"] <= 2 * res["h"]


# ----------------------------------------------------------------------------- invariances
def _hexagon():
    # the shared convex-hexagon-0 scene, written out
    V = np.array([(-3, 1), (-1, -2), (2, -2), (4, 0), (3, 3), (-2, 3)], float)
    F = np.array([(-2, -0.5), (379 / 132, -149 / 132)])
    return V, F


def test_translation_invariance():
    V, F, _ = triangle_wedge(0.8)
    V, F = np.array(V), np.array(F)
    base = bf.brute_force_depth(V, None, F, cells=16)
    shift = np.array([12.375, -7.25])
    moved = bf.brute_force_depth(V + shift, None, F + shift, cells=16)
    for k in ("depth", "depth_low", "depth_high"):
        assert abs(base[k] - moved[k]) < 1e-9, k


def test_mirror_invariance():
    V, F = _hexagon()
    mirror = np.array([-1.0, 1.0])
    Vm = (V * mirror)[::-1]                   # keep counter-clockwise order
    Fm = (F * mirror)[::-1]
    a = bf.brute_force_depth(V, None, F, cells=16)
    b = bf.brute_force_depth(Vm, None, Fm, cells=16)
    for k in ("depth", "depth_low", "depth_high"):
        assert abs(a[k] - b[k]) < 1e-9, k


def test_scale_invariance():
    V, F, _ = square_wedge(0.35)
    V, F = np.array(V), np.array(F)
    a = bf.brute_force_depth(V, None, F, cells=16)
    b = bf.brute_force_depth(2.5 * V, None, 2.5 * F, cells=16)
    for k in ("depth", "depth_low", "depth_high"):
        assert abs(2.5 * a[k] - b[k]) < 1e-9, k


def test_theta_window_gives_upper_bound():
    V, F, exact = triangle_wedge(0.75)
    full = bf.brute_force_depth(V, None, F, cells=20)
    win = bf.brute_force_depth(V, None, F, cells=20, theta_window=1.3)   # escape at 60deg
    assert win["depth_high"] >= exact - 1e-9
    assert abs(win["depth"] - full["depth"]) < 1e-9


# ----------------------------------------------------------------------------- drop-off
def test_dropoff_rectangle():
    # 2x1 rectangle lying on fingers at (+-0.4, 0): min width 1 (> sigma0 = 0.8)
    V = [(-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0)]
    F = [(-0.4, 0.0), (0.4, 0.0)]
    assert min_width(V) == 1.0
    assert not bf.brute_force_passes(V, F, 0.8, cells=24)
    assert bf.brute_force_passes(V, F, 1.25, cells=24)
    assert bf.brute_force_passes(V, F, 1.25, cells=24, mode="covered")


def test_dropoff_com_gap_rule():
    # The definition the engine proves (proofs/passage.md section 1): the centre of mass crosses
    # the finger line only between the fingers.  On a convex part it agrees with the word rule
    # (passes iff the opening exceeds the width); on the deep cup, whose centre of mass is in
    # its cavity, the centre of mass crosses the gap while the fingers stay inside the cavity,
    # so the part passes without an opening, where no interior point can.
    V = [(-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0)]
    F = [(-0.4, 0.0), (0.4, 0.0)]
    assert not bf.brute_force_passes(V, F, 0.8, cells=16, rule="com-gap")
    assert not bf.brute_force_passes(V, F, 0.9, cells=16, rule="com-gap")
    assert bf.brute_force_passes(V, F, 1.25, cells=16, rule="com-gap")
    cup = [(-8, 0), (-2, 0), (-2, 6), (2, 6), (2, 0), (8, 0), (8, 9), (-8, 9)]
    fingers = [(-2, 6), (2, 4.5)]
    s0 = float(np.hypot(4, 1.5))
    com = bf.area_centroid(np.array(cup, float))
    assert bf.brute_force_passes(cup, fingers, 1.1 * s0, cells=16, com=com, rule="com-gap")
    assert not bf.brute_force_passes(cup, fingers, 1.1 * s0, cells=16, com=com, rule="word")
    with pytest.raises(ValueError):
        bf.brute_force_passes(V, F, 1.0, cells=8, rule="gap")


def test_dropoff_triangle():
    # equilateral triangle (side 2) on a vertex, fingers on the lower edges, sigma0 = 1.2;
    # min width = altitude = sqrt3 = 1.732
    V, F, _ = triangle_wedge(0.6)
    w = min_width(V)
    assert abs(w - SQ3) < 1e-12
    d = bf.brute_force_passes(V, F, 0.85 * w, cells=24, details=True)
    assert not d["passes"]
    assert "R1" in d["reached_end_words"] and "R2" in d["reached_end_words"]  # around is fine
    assert bf.brute_force_passes(V, F, 1.15 * w, cells=24)


@pytest.mark.slow
@pytest.mark.parametrize("shape", ["pentagon", "kite"])
def test_dropoff_convex_min_width(shape):
    if shape == "pentagon":
        V = np.array([(0, 0), (1.5, 0.8), (1.2, 2.1), (-0.6, 2.3), (-1.3, 0.9)], float)
    else:
        V = np.array([(0, 0), (1.0, 1.2), (0, 3.0), (-1.0, 1.2)], float)
    # fingers on the two edges at the lowest vertex (0, 0)
    e1 = V[1] - V[0]
    e2 = V[-1] - V[0]
    F = np.array([V[0] + 0.45 * e2, V[0] + 0.45 * e1])
    w = min_width(V)
    s0 = float(np.linalg.norm(F[1] - F[0]))
    assert s0 < 0.8 * w
    modes = ("global", "covered") if shape == "kite" else ("global",)
    for mode in modes:
        assert not bf.brute_force_passes(V, F, 0.85 * w, cells=20, mode=mode)
        assert bf.brute_force_passes(V, F, 1.2 * w, cells=20, mode=mode)


# ----------------------------------------------------------------------------- shared scenes
def _scene_names():
    if not (SCENES / "references.json").exists():
        return []
    return sorted(json.loads((SCENES / "references.json").read_text()))


@pytest.mark.slow
@pytest.mark.parametrize("name", _scene_names())
def test_scene_reference_brackets_overlap(name):
    refs = json.loads((SCENES / "references.json").read_text())[name]
    V, F = bf.load_scene(SCENES / f"{name}.json")
    res = bf.brute_force_depth(V, None, F, cells=50)
    assert res["local_min_status"] == "strict"
    assert res["depth_low"] <= refs["depth_high"] and refs["depth_low"] <= res["depth_high"]
    assert res["depth_low"] <= refs["depth"] <= res["depth_high"]


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("BRUTEFORCE_FULL") != "1", reason="set BRUTEFORCE_FULL=1")
@pytest.mark.parametrize("name", _scene_names())
def test_scene_reference_full_resolution(name):
    refs = json.loads((SCENES / "references.json").read_text())[name]
    V, F = bf.load_scene(SCENES / f"{name}.json")
    res = bf.brute_force_depth(V, None, F, cells=100)
    assert res["depth_low"] <= refs["depth"] <= res["depth_high"]
    assert abs(res["depth"] - refs["depth"]) < 0.02


# A finger in a reflex corner and the other on a nearly parallel wall: the two feature *lines*
# meet again far away, at a lower but contact-free configuration.  That is no local descent;
# the exact engine calls this stance a basket (depth ~0.538).
REFLEX_NEAR_PARALLEL = {
    "vertices": [["-48/25", "-14/25"], ["-6", "-8"], ["-63/41", "-280/41"], ["42/29", "-40/29"],
                 ["60/37", "175/37"], ["-63/25", "216/25"], ["-72/37", "210/37"], ["-480/41", "108/41"],
                 ["-6", "0"]],
    "center_of_mass": ["-40107949480437/11012696421340", "-16610852023441/11012696421340"],
    "fingers": [["-48/25", "-14/25"], ["-8743497/11834320", "-794773/147929"]],
}


def test_local_test_ignores_far_line_solutions():
    com = [float(Fraction(c)) for c in REFLEX_NEAR_PARALLEL["center_of_mass"]]
    b = bf.brute_force_depth(REFLEX_NEAR_PARALLEL["vertices"], com, REFLEX_NEAR_PARALLEL["fingers"], cells=30)
    assert b["local_min"] and b["local_min_status"] == "strict", b["local_witness"]
    assert b["depth_low"] <= 0.5382 <= b["depth_high"]
