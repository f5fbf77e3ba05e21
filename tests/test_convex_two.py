"""The convex lemma for two nested polygons (``proofs/passage.md`` section 9.1): disc fingers of
unequal radii on a convex part, reduced to point fingers on two polygons.

Independent references: the mixed width ``m`` from the Minkowski sum ``P_b + (-P_a)`` built
here as the convex hull of all vertex differences (``m`` is the distance from the origin to its
boundary); the exact disc value ``w + r1 + r2`` within the reduction's tolerance; the box proof
(``lemma=False``); and the voxel search of ``tests/bruteforce.py`` (rule ``com-gap``).  The
checker (``verify/passage.py``) decides the same hypotheses in its own code; its tampering tests
are here too.
"""
from __future__ import annotations

import copy
import json
import math
from types import SimpleNamespace

import pytest
from hypothesis import assume, given, settings

from exactgrasp import drop_off, load_scene, problem_of
from exactgrasp.basket.proved_dropoff import convex_lemma, frame_of, prove_drop_off
from exactgrasp.fingers.disc import reduce as reduce_disc_scene
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.geometry.problem import Problem
from exactgrasp.geometry.vector import cross, norm2, sub
from exactgrasp.io.certificate import dropoff_certificate, exact_text
from exactgrasp.numbers import Algebraic, Rational
from exactgrasp.numbers.kernel import compare
from exactgrasp.testing import basket_scenes, convex_polygons
from exactgrasp.verify import verify
from exactgrasp.verify.passage import convex_lemma_hypotheses

from crosscheck_passage import _min_width2 as min_width2  # squared minimum width, the tests' own

#: A square (side 2 sqrt 2, minimum width 2 sqrt 2) held as a basket by fingers on its lower sides.
SQUARE_BASKET = {"vertices": [["-2", "0"], ["0", "-2"], ["2", "0"], ["0", "2"]],
                 "fingers": [["-5/4", "-3/4"], ["5/4", "-3/4"]]}
#: A convex pentagon with disc fingers of radii [1/4, 0] (random cross-check, seed 5): the box
#: proof certifies it in about 3 s.
PENTAGON = {"vertices": [["-4", "-6"], ["7", "-5"], ["12", "0"], ["6", "5"], ["-3", "11"]],
            "fingers": [["954288/337025", "-1812842/337025"], ["-168757/47125", "52881/47125"]],
            "finger_radius": ["1/4", "0"]}


def hull(points):
    """Counter-clockwise convex hull (monotone chain, collinear points dropped)."""
    pts = sorted(set(points))
    lower, upper = [], []
    for q in pts:
        while len(lower) >= 2 and cross(sub(lower[-1], lower[-2]), sub(q, lower[-2])) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(pts):
        while len(upper) >= 2 and cross(sub(upper[-1], upper[-2]), sub(q, upper[-2])) <= 0:
            upper.pop()
        upper.append(q)
    return lower[:-1] + upper[:-1]


def mixed_width2(A, B):
    """``m^2`` for the finger at the origin on ``A`` and the other on ``B``: the squared distance
    from the origin (inside) to the boundary of ``B + (-A)``, the least over its edge lines."""
    Q = hull([(q[0] - p[0], q[1] - p[1]) for p in A for q in B])
    out = None
    for i in range(len(Q)):
        a, e = Q[i], sub(Q[(i + 1) % len(Q)], Q[i])
        assert cross(e, sub((0, 0), a)) > 0  # the origin strictly inside
        d2 = cross(e, a) ** 2 / norm2(e)
        out = d2 if out is None or d2 < out else out
    return out


def framed(p):
    """The fixed finger's polygon, the other's and the centre of mass in the normalised frame."""
    fr = frame_of(p)
    P1, P2 = p.polygons
    Pa, Pb = (P1, P2) if fr.fixed == 0 else (P2, P1)
    return [fr.point(v) for v in Pa.vertices], [fr.point(v) for v in Pb.vertices], fr.point(p.center_of_mass)


def two_polygon_problem(A, B, b):
    """A point-finger problem already in the normalised frame: the finger at the origin on ``A``,
    the one at ``(1, 0)`` on ``B``."""
    pa, pb = Polygon.from_vertices(A), Polygon.from_vertices(B)
    q = [(Rational(x), Rational(y)) for x, y in ((0, 0), (1, 0))]
    return Problem(polygons=(pa, pb), center_of_mass=(Rational(b[0]), Rational(b[1])), contacts=None,
                   finger_points=(q[0], q[1]))


def R(x):
    return Rational(x)


def pts(*xy):
    return [(R(x), R(y)) for x, y in xy]


# -- the formula -------------------------------------------------------------------------------

@settings(max_examples=25, deadline=None)
@given(basket_scenes(convex_polygons()))
def test_one_polygon_gives_the_minimum_width_as_before(data):
    # Property 3 of section 9.1: with one polygon the mixed width is the minimum width, the same
    # rational as section 9's formula (engine and checker alike).
    p = problem_of(load_scene(data))
    m2 = convex_lemma(p, frame_of(p))
    assume(m2 is not None)
    A, B, b = framed(p)
    assert A == B
    assert m2 == min_width2(list(p.polygons[0].vertices)) / p.sigma0_squared == min_width2(A)
    assert mixed_width2(A, A) == m2  # the theorem, by the Minkowski sum built here
    assert convex_lemma_hypotheses([A, B], b) == (m2, "")


@pytest.mark.parametrize("radii", [["1/4", "0"], ["0", "1/2"], ["1/2", "1/4"], ["1/10", "0"]])
def test_square_with_unequal_disc_radii(radii):
    # m on the reduced polygons (the exact formula, computed independently here) and, within the
    # reduction's tolerance, the exact disc value: the gap between the discs' centres is the
    # part's minimum width plus both radii.
    s = load_scene(dict(SQUARE_BASKET, finger_radius=radii))
    p = problem_of(s)
    A, B, b = framed(p)
    assert A != B
    m2 = convex_lemma(p, frame_of(p))
    assert m2 is not None and m2 == mixed_width2(A, B)
    assert convex_lemma_hypotheses([A, B], b) == (m2, "")
    # Section 9.1: |sigma0 m - (w + r1 + r2)| <= delta_1 + delta_2 (the reduction's sandwich).
    deltas = reduce_disc_scene(s).reduction.deltas
    r1, r2 = (float(R(r)) for r in radii)
    exact = 2 * math.sqrt(2) + r1 + r2
    got = math.sqrt(float(m2 * p.sigma0_squared))
    assert abs(got - exact) <= float(sum(deltas)) * (1 + 1e-9), (got, exact, deltas)
    res = drop_off(s)
    pr = res.passage
    assert pr.method == "convex-lemma" and pr.certified and pr.boxes == 0
    assert pr.sigma1 * pr.sigma1 == max(m2, 1) * p.sigma0_squared
    rep = verify(json.loads(json.dumps(dropoff_certificate(s, res))))
    assert rep.verdict == "verified", rep.failure
    assert rep.passage["lemma"] == "convex" and Rational(rep.passage["mu"]) == max(m2, 1)


def test_the_fingers_order_does_not_change_m():
    # Symmetry (property 2): the swap of section 1 (dx < 0) exchanges the polygons' roles.
    A = pts((0, 0), (3, -2), (5, 1), (2, 4), (-1, 2))
    B = pts((1, 0), (3, -1), (4, 1), (2, 3), (0, 1))
    assert mixed_width2(A, B) == mixed_width2([(-x, y) for x, y in reversed(B)], [(-x, y) for x, y in reversed(A)])
    s1 = load_scene(dict(SQUARE_BASKET, finger_radius=["1/4", "0"]))
    s2 = load_scene(dict(SQUARE_BASKET, finger_radius=["0", "1/4"]))
    p1, p2 = problem_of(s1), problem_of(s2)
    assert convex_lemma(p1, frame_of(p1)) == convex_lemma(p2, frame_of(p2))


# -- against the box proof and the brute force --------------------------------------------------

@pytest.mark.parametrize("k", [pytest.param("pentagon", marks=pytest.mark.slow), "random-9"])
def test_the_box_proof_certifies_the_same_value(k):
    p = problem_of(load_scene(PENTAGON if k == "pentagon" else RANDOM_R0[2]))
    assert p.polygons[0] is not p.polygons[1]
    lem = prove_drop_off(p, budget_seconds=60)
    assert lem.method == "convex-lemma" and lem.certified
    box = prove_drop_off(p, budget_seconds=120, lemma=False)
    assert box.method == "boxes" and box.certified
    assert compare(box.mu, lem.mu) == 0 and compare(box.sigma1, lem.sigma1) == 0 and lem.mu > 1


#: Convex parts with disc fingers [r, 0] drawn by ``exactgrasp.testing``'s strategies (random
#: cross-check of convex parts with radii [r, 0] or [0, r], hypothesis seed 7: scenes 1, 3, 9, 13
#: and 25), settled by the lemma with sigma1 above sigma0 / 0.9.  The box proof stopped on the
#: first at 30 s; it certifies the others, with the lemma's values.
RANDOM_R0 = [
    {"vertices": [["-9", "-12"], ["12", "5"], ["-7", "12"], ["-8", "11"]],
     "fingers": [["11108593/4130340", "-31436797/12391020"], ["-3263597/391140", "1209569/391140"]],
     "finger_radius": ["1/10", "0"]},
    {"vertices": [["-6", "7"], ["1", "-10"], ["6", "-4"], ["11", "9"]], "center_of_mass": ["408/169", "1643/1014"],
     "fingers": [["462607/82472", "-184279/41236"], ["-4605589/2741856", "-9574765/2741856"]],
     "finger_radius": ["0", "1/2"]},
    {"vertices": [["-11", "-9"], ["-3", "-11"], ["12", "-9"], ["11", "8"], ["-5", "12"], ["-9", "3"]],
     "center_of_mass": ["6907/19848", "-11673/6616"],
     "fingers": [["191481811/199988448", "-3141519961/299982672"], ["-329290937/32312544", "-22321769/5385424"]],
     "finger_radius": ["1/2", "0"]},
    {"vertices": [["-11", "-9"], ["12", "-6"], ["11", "8"], ["-5", "12"]], "center_of_mass": ["140/137", "337/411"],
     "fingers": [["6937859/4127536", "-30320769/4127536"], ["-725047/87132", "65459/174264"]],
     "finger_radius": ["1/10", "0"]},
    {"vertices": [["-2", "-12"], ["0", "0"], ["-2", "-1"]], "fingers": [["-1079/888", "-1079/148"], ["-2", "-349/48"]],
     "finger_radius": ["1/10", "0"]},
]


@pytest.mark.parametrize("k", [0, pytest.param(1, marks=pytest.mark.slow), pytest.param(2, marks=pytest.mark.slow),
                               pytest.param(3, marks=pytest.mark.slow), 4])
def test_the_brute_force_brackets_the_lemma(k):
    bf = pytest.importorskip("bruteforce")
    from exactgrasp.testing import disc_centers_float

    data = RANDOM_R0[k]
    s = load_scene(data)
    pr = drop_off(s).passage
    assert pr.method == "convex-lemma" and pr.certified
    s1, s0 = float(pr.sigma1), float(pr.sigma0)
    rad = tuple(float(R(r)) for r in data["finger_radius"])
    com = [float(c) for c in s.center_of_mass]
    centres = disc_centers_float(s)

    def passes(sigma):
        return bf.brute_force_passes(data["vertices"], centres, sigma, cells=24, com=com, radius=rad,
                                     mode="global", rule="com-gap")

    assert passes(1.1 * s1)
    if 0.9 * s1 > s0:
        assert not passes(0.9 * s1)


# -- hypotheses, engine and checker -------------------------------------------------------------

#: In the normalised frame (fingers at (0, 0) and (1, 0)): an outer diamond for the finger at
#: the origin (on its lower-left edge) and a pentagon inside it for the finger at (1, 0) (its
#: vertex, on the diamond's boundary too), the centre of mass inside both, the support lines
#: x + y = 0 and y = (x - 1) / 2 meeting at (1/3, -1/3), below the finger line.  The mixed width
#: (m^2 = 289/200) is attained only at a reversed edge normal of the outer diamond; in the
#: mirror image only at an edge normal of the pentagon: the two candidate families each decide.
OUTER = pts(("-1/2", "1/2"), ("1/2", "-1/2"), ("3/2", "1/2"), ("1/2", "3/2"))
INNER = pts(("2/5", "-3/10"), (1, 0), ("13/10", "3/5"), ("3/5", "6/5"), ("-1/10", "3/5"))
COM = (R("16/25"), R("21/50"))


def mirror(V):
    """``x -> 1 - x`` (the fingers exchange places), counter-clockwise again."""
    return [(1 - x, y) for x, y in reversed(V)]


def test_nested_polygons_in_the_frame():
    p = two_polygon_problem(OUTER, INNER, COM)
    m2 = convex_lemma(p, frame_of(p))
    assert m2 == mixed_width2(OUTER, INNER) == Rational(289, 200)
    assert m2 < min_width2(OUTER)  # the inner polygon is the narrower
    assert convex_lemma_hypotheses([OUTER, INNER], COM) == (m2, "")
    # The other nesting order (the inner polygon at the origin's finger): the mirror image.
    A, B, b = mirror(INNER), mirror(OUTER), (1 - COM[0], COM[1])
    p2 = two_polygon_problem(A, B, b)
    assert convex_lemma(p2, frame_of(p2)) == m2 == convex_lemma_hypotheses([A, B], b)[0]


def _refused(A, B, b, why):
    p = two_polygon_problem(A, B, b)
    assert convex_lemma(p, frame_of(p)) is None
    m2, reason = convex_lemma_hypotheses([A, B], b)
    assert m2 is None and why in reason, reason


def test_polygons_that_are_not_nested_are_refused():
    # The same contact line x - y = 1, a diamond that sticks out of the outer one on the right
    # while the outer one sticks out of it on the left.
    crossing = pts(("-1/10", "7/10"), ("4/5", "-1/5"), ("17/10", "7/10"), ("4/5", "8/5"))
    b = (R("1/2"), R("1/2"))
    _refused(OUTER, crossing, b, "not nested")
    _refused(mirror(crossing), mirror(OUTER), (1 - b[0], b[1]), "not nested")


def test_a_finger_off_its_own_polygon_is_refused():
    # The inner diamond moved left by 1/10: (1, 0) is still on the outer polygon's boundary but
    # outside the inner one, whose finger it is.
    left = [(x - R("1/10"), y) for x, y in INNER]
    _refused(OUTER, left, COM, "not on its own polygon's boundary")
    # The polygons exchanged: the origin is on the outer one's boundary, not on the inner one's.
    _refused(INNER, OUTER, COM, "not on its own polygon's boundary")


def test_a_contact_at_the_near_end_of_its_chord_is_refused():
    # The inner polygon lies to the right of the finger at (1, 0) (its chord is [1, 2]): the
    # outward normal found there points left.  With the normal of the outer polygon's lower edge
    # at the origin the support lines x + y = 0 and y = x - 1 meet at (1/2, -1/2), below the
    # line, yet section 9.1's lift would push that finger into the inner polygon.
    outer = pts((0, 0), ("3/2", "-3/2"), (3, 0), ("3/2", "3/2"))
    inner = pts(("3/2", "1/2"), (1, 0), ("3/2", "-1/2"), (2, 0))
    _refused(outer, inner, (R("3/2"), R("1/10")), "outer end of its polygon's chord")


def test_an_inner_polygon_below_the_line_is_refused():
    outer = pts((0, 0), (2, -3), (4, 0), (2, 1))
    inner = pts((1, 0), ("3/2", -1), (2, "-1/2"))
    _refused(outer, inner, (R("3/2"), R("-1/2")), "below the finger line")


# -- certificates ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def square_r0():
    s = load_scene(dict(SQUARE_BASKET, finger_radius=["1/4", "0"]))
    res = drop_off(s)
    assert res.passage.method == "convex-lemma"
    return json.loads(json.dumps(dropoff_certificate(s, res))), problem_of(s)


def _verdict(c):
    return verify(c).verdict


def test_a_wrong_mu_for_two_polygons_is_rejected(square_r0):
    c, p = square_r0
    assert _verdict(c) == "verified"
    A, B, b = framed(p)
    m2 = mixed_width2(A, B)
    assert Rational(c["passage"]["mu"]) == m2

    def forged(mu):
        d = copy.deepcopy(c)
        d["passage"].update(mu=exact_text(mu), sigma1=exact_text(Algebraic.sqrt(mu * p.sigma0_squared)))
        rep = verify(d)
        assert not rep.ok and "passage.convex: mu" in rep.failure, rep.failure
        return rep.verdict

    assert forged(m2 * Rational(1001, 1000)) == "rejected"
    assert forged(Rational(1)) == "rejected"
    # Each polygon's own minimum width (the one-polygon lemma's value) is not the answer.
    assert forged(min_width2(A)) == "rejected"
    assert forged(min_width2(B)) == "rejected"


def test_a_claim_for_polygons_that_are_not_nested_is_rejected(square_r0):
    # A certificate's scene may state any two polygons: here finger 2's (the part) is moved up by 1/2,
    # so that neither contains the other.  The lemma's entry is rejected on its hypotheses.
    from exactgrasp.io.certificate import _certificate_head

    c0, p0 = square_r0
    P1, P2 = p0.polygons
    up = Polygon.from_vertices([(x, y + R("1/2")) for x, y in P2.vertices])
    p = Problem(polygons=(P1, up), center_of_mass=p0.center_of_mass, contacts=p0.contacts,
                finger_points=(p0.finger_points[0], (p0.finger_points[1][0], p0.finger_points[1][1] + R("1/2"))))
    fr = frame_of(p)
    c = _certificate_head(p, "exactgrasp-certificate/3", SimpleNamespace(basket=True), p.center_of_mass[1])
    mu = Rational(c0["passage"]["mu"])
    q = exact_text
    c["passage"] = {"method": "passage-convex/1",
                    "frame": {"origin": [q(v) for v in fr.origin], "d": [q(v) for v in fr.d], "fixed": fr.fixed},
                    "mu": q(mu), "sigma1": q(Algebraic.sqrt(mu * p.sigma0_squared)), "certified": True,
                    "budget": None}
    c = json.loads(json.dumps(c))
    rep = verify(c)
    assert not rep.ok and "passage.convex" in rep.failure and "not nested" in rep.failure, rep.failure
    # The same entry with finger 2's polygon left in place verifies (the forgery is the move).
    c2 = copy.deepcopy(c0)
    assert _verdict(c2) == "verified"
