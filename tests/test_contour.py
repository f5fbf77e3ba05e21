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
