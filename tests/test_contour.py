"""Contour tracing: every traced point is exactly on the sigma0-contour, for whole loops."""
from __future__ import annotations

from hypothesis import HealthCheck, example, given, settings

from exactgrasp import load_scene
from exactgrasp.basket.depth import start_walks
from exactgrasp.contact.contour import ContourTracer
from exactgrasp.numbers.kernel import compare, equal
from exactgrasp.geometry.vector import sub
from exactgrasp.testing import basket_scenes

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}
CUP = {"vertices": [["-4", "0"], ["-3", "0"], ["-3", "3"], ["3", "3"], ["3", "0"], ["4", "0"], ["4", "5"],
                    ["-4", "5"]], "fingers": [["-3", "3"], ["3", "3/4"]]}


def _check_point(tracer, scene, pt):
    P = tracer.P
    p1, p2 = P.point(*pt.f1), P.point(*pt.f2)
    assert equal(pt.c * pt.c + pt.s * pt.s, 1)
    # The rotation brings the contact chord onto the fixed fingers.
    d = sub(p1, p2)
    rd = (pt.c * d[0] - pt.s * d[1], pt.s * d[0] + pt.c * d[1])
    assert equal(rd[0], tracer.w[0]) and equal(rd[1], tracer.w[1])
    for _, u in (pt.f1, pt.f2):
        assert compare(u, 0) >= 0 and compare(u, 1) <= 0


def _walk_loop(data, limit=400):
    s = load_scene(data)
    x1, x2 = s.finger_points
    tracer = ContourTracer(s.polygon, s.center_of_mass, x1, x2)
    label, gen = start_walks(tracer, s)[1]
    n = 0
    for what, item in gen:
        n += 1
        if what == "segment":
            _check_point(tracer, s, item.start)
            _check_point(tracer, s, item.end)
        else:
            _check_point(tracer, s, item.point)
            assert compare(tracer.height(item.point), item.height) == 0
        assert n < limit
    return n


def test_diamond_loop_closes_through_plateaus():
    assert _walk_loop(DIAMOND) > 4


def test_cup_loop_closes():
    assert _walk_loop(CUP) > 4


@settings(deadline=None, max_examples=8, suppress_health_check=list(HealthCheck))
@given(basket_scenes())
@example(DIAMOND)
def test_whole_contour_loops_are_exact(data):
    _walk_loop(data, limit=4000)


def test_rational_arc_builder_is_the_general_builder(monkeypatch):
    # contact/arc.py expands the arc polynomials by hand for rational input; the general
    # builder (list operations, any field) must give the same coefficients.
    import random

    from exactgrasp.contact import arc as A
    from exactgrasp.numbers import Rational as R

    rnd = random.Random(2)

    def rq():
        return R(rnd.randrange(-50, 50), rnd.randrange(1, 20))

    for _ in range(400):
        Pj, Vj, Pk, Vk, w, com = [(rq(), rq()) for _ in range(6)]
        if rnd.random() < 0.2:
            Vj = (R(0), rq())
        if rnd.random() < 0.2:
            w = (rq(), R(0))
        chart, x1y = rnd.randrange(4), rq()
        fast = A.arc_polynomials(Pj, Vj, Pk, Vk, w, com, x1y, chart, 1, 2)
        monkeypatch.setattr(A, "_MPQ", object)  # no input is "rational": the general builder
        slow = A.arc_polynomials(Pj, Vj, Pk, Vk, w, com, x1y, chart, 1, 2)
        monkeypatch.undo()
        assert fast == slow


def _random_rational_arcs(seed: int, count: int):
    import random

    from exactgrasp.contact import arc as A
    from exactgrasp.numbers import Rational as R

    rnd = random.Random(seed)

    def rq():
        return R(rnd.randrange(-50, 50), rnd.randrange(1, 20))

    out = []
    while len(out) < count:
        Pj, Vj, Pk, Vk, w, com = [(rq(), rq()) for _ in range(6)]
        if rnd.random() < 0.2:
            Vj = (R(0), rq())
        if rnd.random() < 0.2:
            w = (rq(), R(0))
        if Vk[0] * Vj[1] - Vk[1] * Vj[0] == 0:
            continue  # parallel edges: a line segment, no arc
        out.append((A.arc_polynomials(Pj, Vj, Pk, Vk, w, com, rq(), rnd.randrange(4), 1, 2), rq, rnd))
    return out


def _exact_sign(cs, x):
    from exactgrasp.numbers import Rational as R

    acc = R(0)
    for c in reversed(cs):
        acc = acc * x + c
    return (acc > 0) - (acc < 0)


def test_rectangle_double_balls_decide_as_exact_arithmetic():
    # contact/contour.py converts each rectangle's exact polynomials to double balls once
    # (_RectDoubles) for the walk's filters.  Independent check by exact rational arithmetic: a
    # sign they certify at a parameter is the exact sign there, and each exit root's double ball
    # holds a sign change of the exact exit quadratic (so the exact root: a quadratic's two roots
    # are in the two disjoint balls).
    from exactgrasp.contact.contour import _RectDoubles
    from exactgrasp.numbers import Rational as R
    from exactgrasp.numbers.ball import Ball
    from exactgrasp.numbers.field import LazyField, using

    decided = {"q": 0, "lead": 0, "roots": 0}
    with using(LazyField()):
        for a, rq, rnd in _random_rational_arcs(3, 300):
            rd = _RectDoubles(a)
            assert rd.ok and rd.sD == (a.D > 0) - (a.D < 0)
            for _ in range(3):
                x = rq() / rnd.randrange(1, 7)
                t = Ball.lazy(x)
                s = rd.q_sign(t)
                if s is not None:
                    decided["q"] += 1
                    assert s == _exact_sign(a.Q, x)
                for i, N in ((0, a.N1), (1, a.N2)):
                    for val in (0, 1):
                        s = rd.leaving_sign(i, val, t)
                        if s is None:
                            continue
                        decided["lead"] += 1
                        q = [N[0] - val * a.D, N[1], N[2] - val * a.D]
                        assert s == _exact_sign([q[1], 2 * q[2]], x)
            exits = rd.exits()
            if exits is None:
                continue
            for i, val, cs, rs in exits:
                N = a.N1 if i == 0 else a.N2
                c, b, q2 = N[0] - val * a.D, N[1], N[2] - val * a.D
                if rs is None:
                    assert b * b - 4 * q2 * c < 0
                    continue
                assert list(cs) == [c, b, q2]
                for m, r in rs:
                    lo, hi = R(m) - R(r), R(m) + R(r)
                    assert _exact_sign(cs, lo) * _exact_sign(cs, hi) < 0
                    decided["roots"] += 1
    # The filters decide almost everything on these short rationals.
    assert decided["q"] > 700 and decided["lead"] > 1500 and decided["roots"] > 300, decided


def test_rectangle_double_balls_leave_rational_exits_to_the_exact_search():
    # A perfect-square discriminant (rational roots: the contour through a rectangle corner) is
    # the general search's, with its exact ties; the double-ball exits say so (None).
    from exactgrasp.contact.arc import arc_polynomials
    from exactgrasp.contact.contour import _RectDoubles, _square
    from exactgrasp.numbers import Rational as R

    # The unit square's bottom-left corner, fingers a unit apart.
    a = arc_polynomials((R(0), R(0)), (R(1), R(0)), (R(0), R(1)), (R(0), R(-1)), (R(1), R(-1)),
                        (R(1, 2), R(1, 2)), R(0))
    discs = [N[1] ** 2 - 4 * (N[2] - v * a.D) * (N[0] - v * a.D) for N in (a.N1, a.N2) for v in (0, 1)]
    assert any(d == 0 or (d > 0 and _square(d)) for d in discs)
    assert _RectDoubles(a).exits() is None


def test_walk_reuses_exact_entry_parameters_and_exit_slopes():
    # The fast walk takes the next arc's entry parameter from the exit's ball when both arcs share
    # a chart, and an arc's exit slope from the stationary-point search's sign of Q over the arc.
    # Both against exact recomputation from the exact contour points, along a long convex walk.
    import json
    from pathlib import Path

    from exactgrasp.contact.contour import _t_from_rotation
    from exactgrasp.numbers.ball import Ball
    from exactgrasp.numbers.field import LazyField, using
    from exactgrasp.numbers.kernel import sign_beside

    # benchmarks/scenes.py's seeded convex part, 64 edges: a walk over dozens of rectangles.
    s = load_scene(json.loads((Path(__file__).resolve().parent / "data" / "convex-64-walk.json").read_text()))
    x1, x2 = s.finger_points
    checked = {"same chart": 0, "chart change": 0, "slopes": 0}
    with using(LazyField()):
        tracer = ContourTracer(s.polygon, s.center_of_mass, x1, x2)
        _, gen = start_walks(tracer, s)[1]
        prev = None
        for n, (what, seg) in enumerate(gen):
            if n > 400:
                break
            if what != "segment" or seg.kind != "arc":
                continue
            a = tracer.arc(seg.j, seg.k)
            if prev is not None and (prev.j, prev.k) != (seg.j, seg.k) and type(seg.t_start) is Ball:
                # A rectangle's entry: exactly the parameter the rotation gives in its chart.
                t = seg.t_start
                assert t.root is None
                assert equal(t.exact(), _t_from_rotation(seg.chart, seg.start.c.exact(), seg.start.s.exact()))
                checked["same chart" if prev.chart == seg.chart else "chart change"] += 1
            rd = tracer.doubles(a)
            if rd.hull is not None and rd.hull[1 if seg.direction > 0 else 0] is seg.t_end:
                # The sign reused for the exit slope is Q's sign just before the exit (exact).
                d = seg.direction
                assert rd.hull[2] == sign_beside(a.Q, seg.t_end.exact(), -d)
                checked["slopes"] += 1
            prev = seg
    assert checked["same chart"] > 20 and checked["chart change"] > 0 and checked["slopes"] > 20, checked
