"""Single-finger saddle stances (exactgrasp.basket.single): the shared geometry against first principles."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from exactgrasp import load_scene
from exactgrasp.basket.single import single_finger_stances, stance_geometry
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.geometry.problem import Problem
from exactgrasp.geometry.vector import cross, dot, norm2, sub
from exactgrasp.numbers import Rational as Q
from exactgrasp.numbers.kernel import sqrt, times_sqrt

EXAMPLES = Path(__file__).resolve().parent.parent / "exactgrasp" / "examples"


def _reference(P, b, x_i):
    """Every saddle stance by the definition (module docstring): ``(kind, feature, u, height, cm_above)``.

    Edges: the foot of the perpendicular from ``b`` on the edge; vertices: both sides of the
    vertex tried, a saddle when ``b`` is above a concave vertex or below a convex one, with the
    upward direction inside the cone of the two inward normals.
    """
    out = []
    for j in range(P.n):
        Pj, Vj = P.vertex(j), P.edge_vector(j)
        rel = sub(b, Pj)
        u = dot(rel, Vj) / norm2(Vj)
        if 0 <= u <= 1:
            above = cross(Vj, rel)
            out.append(("edge", j, u, x_i[1] + times_sqrt(above / norm2(Vj), norm2(Vj)), above >= 0))
    for v in range(P.n):
        r = sub(b, P.vertex(v))
        if norm2(r) == 0:
            continue
        a, c = P.inward_normal(v - 1), P.inward_normal(v)
        if cross(a, c) < 0:
            a, c = c, a
        concave = P.turn(v) < 0
        for above in (True, False):
            up = r if above else (-r[0], -r[1])
            if cross(a, up) >= 0 and cross(up, c) >= 0 and concave == above:
                d = sqrt(norm2(r))
                out.append(("vertex", v, Q(0), x_i[1] + (d if above else -d), above))
    return out


def _scenes():
    for name in ("cup", "notched-block", "hexagon", "diamond"):
        yield name, load_scene(json.loads((EXAMPLES / f"{name}.json").read_text()))
    # A concave star: saddles at concave vertices (centre of mass above) and on edges.
    star = [(Q(2), Q(0)), (Q(1, 2), Q(1, 2)), (Q(0), Q(2)), (Q(-1, 2), Q(1, 2)), (Q(-2), Q(0)),
            (Q(-1, 2), Q(-1, 2)), (Q(0), Q(-2)), (Q(1, 2), Q(-1, 2))]
    yield "star", Polygon.from_vertices(star), (Q(1, 7), Q(1, 11))
    # A U with the centre of mass above its opening (outside the part): hanging saddles, the
    # centre of mass below a convex vertex (the tops of the U's arms).
    u = [(Q(0), Q(0)), (Q(6), Q(0)), (Q(6), Q(5)), (Q(5), Q(5)), (Q(5), Q(1)), (Q(1), Q(1)), (Q(1), Q(5)), (Q(0), Q(5))]
    yield "u-hanging", Polygon.from_vertices(u), (Q(3), Q(7))


def test_the_cases_meet_both_kinds_of_vertex_saddle():
    kinds = set()
    for case in _scenes():
        if len(case) == 3:
            _, P, b = case
            kinds |= {s[4] for s in _reference(P, b, (Q(0), Q(0))) if s[0] == "vertex"}
    assert kinds == {True, False}


@pytest.mark.parametrize("case", list(_scenes()), ids=lambda c: c[0])
def test_stances_match_the_definition_for_both_fingers(case):
    if len(case) == 2:
        pr = Problem.of_points(case[1])
        P, b = pr.polygons[0], pr.center_of_mass
        x1, x2 = pr.finger_points
    else:
        _, P, b = case
        x1, x2 = (Q(3), Q(-1)), (Q(-3), Q(-1))
    geometry = stance_geometry(P, b)
    for x_i, x_o, f in ((x1, x2, 0), (x2, x1, 1)):
        want = _reference(P, b, x_i)
        for shared in (None, geometry):
            got = single_finger_stances(P, b, x_i, x_o, f, None, shared)
            assert [(s.kind, s.feature, s.u, s.height, s.cm_above) for s in got] == want
            assert all(s.finger == f and s.polygon is P for s in got)


def test_level_fingers_put_the_other_finger_on_the_edge_line():
    # Level fingers: an edge stance's pose keeps the other finger on the edge's line (and says so).
    P = Polygon.from_vertices([(Q(0), Q(0)), (Q(4), Q(0)), (Q(4), Q(1)), (Q(0), Q(1))])
    b = (Q(1), Q(1, 2))
    sts = single_finger_stances(P, b, (Q(0), Q(0)), (Q(2), Q(0)), 0)
    edge0 = next(s for s in sts if s.kind == "edge" and s.feature == 0)
    assert edge0.on_edge_line is not None and edge0.on_edge_line[0] == 0
    sts = single_finger_stances(P, b, (Q(0), Q(0)), (Q(2), Q(1)), 0)
    edge0 = next(s for s in sts if s.kind == "edge" and s.feature == 0)
    assert edge0.on_edge_line is None
