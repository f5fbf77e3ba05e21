"""Layout (paper section II): exact equilibria, Lemma II.2 vs the contour's second derivative."""
from __future__ import annotations

from hypothesis import example, given, settings, strategies as st

from exactgrasp import grasp_status, layout, load_scene
from exactgrasp.contact.arc import arc_polynomials
from exactgrasp.numbers.kernel import sign
from exactgrasp.numbers.upoly import pderiv, peval
from exactgrasp.geometry.vector import sub
from exactgrasp.numbers import Rational as Q, rational_to_text
from exactgrasp.mechanics.wrench import UP_WRENCH
from exactgrasp.mechanics.stability import lemma_II2_value
from exactgrasp.mechanics.wrench import contact_wrench, net_wrench
from exactgrasp.testing import scenes, symmetric_polygons

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]}
CUP = {"vertices": [["-3", "0"], ["-2", "0"], ["-2", "3"], ["2", "3"], ["2", "0"], ["3", "0"], ["3", "5"],
                    ["-3", "5"]], "center_of_mass": ["0", "4"]}


def _columns(P, b, pos, features):
    cols = []
    for (e, u), (kind, idx) in zip(pos, features):
        if kind == "vertex":
            V = P.vertex(idx)
            cols += [contact_wrench(V, P.inward_normal(idx - 1), b), contact_wrench(V, P.inward_normal(idx), b)]
        else:
            cols.append(contact_wrench(P.point(e, u), P.inward_normal(e), b))
    return cols


def check_equilibria(data):
    s = load_scene(data)
    L = layout(s)
    P, b = s.polygon, s.center_of_mass
    for p in L.pieces:
        if p.kind == "degenerate":
            continue
        for pos, lam in ((p.start, p.multipliers), (p.end, p.end_multipliers)):
            cols = _columns(P, b, pos, p.features)
            assert all(x >= 0 for x in lam)
            assert net_wrench(cols, lam, UP_WRENCH) == (0, 0, 0), p
    return s, L


@settings(deadline=None)
@given(scenes())
@example(DIAMOND)
@example(CUP)
def test_every_stance_is_an_exact_equilibrium(data):
    check_equilibria(data)


def second_derivative_sign(P, b, j, u1, k, u2):
    """sign of h''(theta) at theta = 0 along the contour through (u1, u2), via the arc polynomials."""
    c1, c2 = P.point(j, u1), P.point(k, u2)
    a = arc_polynomials(P.vertex(j), P.edge_vector(j), P.vertex(k), P.edge_vector(k), sub(c1, c2), b, c1[1])
    assert peval(a.Q, 0) == 0  # the stance is stationary along its contour
    return sign(peval(pderiv(a.Q), 0)) * sign(a.D)


@settings(deadline=None)
@given(scenes())
@example(DIAMOND)
@example(CUP)
def test_lemma_II2_agrees_with_second_derivative(data):
    s = load_scene(data)
    P, b = s.polygon, s.center_of_mass
    for p in layout(s).pieces:
        if p.kind != "edge-edge" or p.start == p.end or 0 in p.multipliers:
            continue
        (j, a1), (k, a2) = p.start
        (_, b1), (_, b2) = p.end
        u1, u2 = (a1 + b1) / 2, (a2 + b2) / 2
        L = lemma_II2_value(P.point(j, u1), P.inward_normal(j), P.point(k, u2), P.inward_normal(k),
                            p.multipliers[0], p.multipliers[1], b)
        assert sign(L) == -second_derivative_sign(P, b, j, u1, k, u2)
        assert p.stability == {-1: "basket", 1: "unstable", 0: "degenerate"}[sign(L)]


def _signature(s, L, fn=lambda p: p):
    """Pieces as (kind, stability, set of world contact-point pairs): independent of labels."""
    P = s.polygon
    out = []
    for p in L.pieces:
        kind = p.kind.replace("edge-vertex", "vertex-edge")
        if p.region:
            (e1, _), (e2, _) = p.start
            pairs = [(fn(P.point(e1, a)), fn(P.point(e2, b))) for a, b in p.region]
        else:
            pairs = [(fn(P.point(*p.start[0])), fn(P.point(*p.start[1]))),
                     (fn(P.point(*p.end[0])), fn(P.point(*p.end[1])))]
        # Unordered in the finger labels: the layout lists both orders of every piece.
        out.append(repr((kind, p.stability, sorted(map(repr, (frozenset(q) for q in pairs))))))
    return sorted(out)


@settings(deadline=None)
@given(scenes(shifted_com=False), st.integers(0, 20))
@example(DIAMOND, 1)
def test_layout_invariant_under_relabeling(data, shift):
    s = load_scene(data)
    verts = [[rational_to_text(x), rational_to_text(y)] for x, y in s.polygon.vertices]
    n = len(verts)
    s2 = load_scene(dict(data, vertices=verts[shift % n:] + verts[:shift % n]))
    assert _signature(s, layout(s)) == _signature(s2, layout(s2))


@settings(deadline=None)
@given(scenes())
@example(DIAMOND)
@example(CUP)
def test_layout_invariant_under_mirror(data):
    s = load_scene(data)
    m = s.transformed(lambda p: (-p[0], p[1]))
    assert _signature(s, layout(s), lambda p: (-p[0], p[1])) == _signature(m, layout(m))


@settings(deadline=None)
@given(scenes())
@example(DIAMOND)
def test_moving_a_finger_off_a_stance_breaks_equilibrium(data):
    s = load_scene(data)
    P = s.polygon
    for p in layout(s).pieces:
        if p.kind != "edge-edge" or p.start == p.end or 0 in p.multipliers:
            continue
        (j, a1), (k, a2) = p.start
        (_, b1), (_, b2) = p.end
        u1, u2 = (a1 + b1) / 2, (a2 + b2) / 2
        for du in (Q(1, 97), -Q(1, 97)):
            v2 = u2 + du * min(u2, 1 - u2)
            if not 0 < v2 < 1:
                continue
            pts = [P.point(j, u1), P.point(k, v2)]
            moved = dict(data, vertices=[[rational_to_text(x), rational_to_text(y)] for x, y in P.vertices],
                         fingers=[[rational_to_text(c) for c in q] for q in pts])
            g = grasp_status(load_scene(moved))
            assert not g.equilibrium and g.net_wrench is not None and g.net_wrench[2] != 0
        break


def test_diamond_layout_pieces():
    s = load_scene(DIAMOND)
    L = layout(s)
    kinds = {(p.kind, p.features, p.stability) for p in L.pieces}
    # The two lower edges hold a basket segment; the convex bottom vertex with a side is not a minimum.
    assert ("edge-edge", (("edge", 0), ("edge", 1)), "basket") in kinds
    assert not any(p.stability == "basket" and p.kind != "edge-edge" for p in L.pieces)


def test_cup_concave_vertex_edge_is_basket():
    s = load_scene(CUP)
    L = layout(s)
    concave = [p for p in L.pieces if p.kind == "vertex-edge" and P_concave(s, p.features[0][1])]
    assert concave and all(p.stability in ("basket", "degenerate") for p in concave)
    assert any(p.stability == "basket" for p in concave)
    convex = [p for p in L.pieces if p.kind == "vertex-edge" and not P_concave(s, p.features[0][1])]
    assert all(p.stability != "basket" for p in convex)


def P_concave(s, v):
    return s.polygon.turn(v) < 0


def test_horizontal_edges_give_degenerate_patches():
    s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "1"], ["0", "1"]]})
    L = layout(s)
    deg = [p for p in L.pieces if p.kind == "degenerate"]
    assert deg and all(p.stability == "degenerate" for p in deg)
    # Both fingers on the bottom edge, centre of mass between them.
    assert any(p.features == (("edge", 0), ("edge", 0)) for p in deg)
    g = grasp_status(load_scene(dict(s.to_mapping(), fingers=[["1", "0"], ["3", "0"]])))
    assert g.equilibrium and g.stability == "degenerate"


@settings(deadline=None)
@given(symmetric_polygons())
def test_symmetric_parts_have_mirror_symmetric_layouts(verts):
    s = load_scene({"vertices": [[rational_to_text(x), rational_to_text(y)] for x, y in verts]})
    L = layout(s)
    assert _signature(s, L) == _signature(s, L, lambda p: (-p[0], p[1]))


def _vertex_piece_slopes(s, p, f):
    """One-sided slopes of the CM height along the two contour arcs through a point of a piece."""
    from exactgrasp.contact.contour import ContourPoint, ContourTracer
    from exactgrasp.numbers import Rational as R

    P = s.polygon
    (e1, a1), (e2, a2) = p.start
    (_, b1), (_, b2) = p.end
    u1, u2 = a1 + f * (b1 - a1), a2 + f * (b2 - a2)
    x1, x2 = P.point(e1, u1), P.point(e2, u2)
    tracer = ContourTracer(P, s.center_of_mass, x1, x2)
    start = ContourPoint((e1, u1), (e2, u2), R(1), R(0))
    entries = tracer.entries(start)
    assert len(entries) == 2
    return [tracer._start_slope(j, k, d, t, ContourPoint((j, v1), (k, v2), start.c, start.s))
            for j, k, d, t, (v1, v2) in entries]


@settings(deadline=None, max_examples=30)
@given(scenes())
@example(CUP)
def test_vertex_stances_force_cone_agrees_with_one_sided_derivatives(data):
    """Concave vertex-edge baskets rise along both contour arcs (a minimum along S); feasible
    convex vertex-edge stances are never minima, and fall along both arcs when the whole cone is
    loaded (a maximum): the paper's classification, checked against exact one-sided derivatives."""
    s = load_scene(data)
    P = s.polygon
    for p in layout(s).pieces:
        if p.kind != "vertex-edge" or p.start == p.end or p.stability == "degenerate":
            continue
        v = p.features[0][1]
        for f in (Q(1, 3), Q(2, 3)):
            slopes = _vertex_piece_slopes(s, p, f)
            if P.turn(v) < 0 and p.stability == "basket":
                assert slopes == [1, 1], (p, slopes)
            elif P.turn(v) > 0:
                # Never a minimum along S; strictly a maximum when the cone multipliers are positive.
                assert min(slopes) < 0, (p, slopes)
                if all(x > 0 for x in p.multipliers) and all(x > 0 for x in p.end_multipliers):
                    assert slopes == [-1, -1], (p, slopes)


def test_vertex_contact_not_in_equilibrium_reports_a_net_wrench():
    hexagon = [["-4", "0"], ["-2", "-3"], ["3", "-3"], ["5", "-1"], ["4", "2"], ["-3", "3"]]
    s = load_scene({"vertices": hexagon, "fingers": [["-4", "0"], ["-1/3", "-3"]]})
    g = grasp_status(s)
    assert not g.equilibrium and g.kind == "vertex-edge"
    assert g.net_wrench == (0, 0, Q(-182, 249))
    assert "net moment -182/249" in g.reason


@given(scenes())
@example({"vertices": [["0", "0"], ["4", "0"], ["4", "3"], ["3", "3"], ["3", "1"], ["1", "1"], ["1", "3"], ["0", "3"]]})
@example({"vertices": [["0", "0"], ["1/3", "-1/3"], ["2/3", "0"], ["1/3", "1/3"]]})
def test_certified_pruning_changes_nothing(data):
    # statics/prefilter.py drops only pairs the doubles prove cannot balance gravity (run
    # here on parts of every size: by default only parts above _PRUNE_FROM vertices are pruned, _PRUNE_FROM_COLD
    # while numpy is not imported).
    import exactgrasp.statics.layout as layout_module

    s = load_scene(data)
    saved = layout_module._PRUNE_FROM, layout_module._PRUNE_FROM_COLD
    layout_module._PRUNE_FROM = layout_module._PRUNE_FROM_COLD = 0
    try:
        a = layout(s)
    finally:
        layout_module._PRUNE_FROM, layout_module._PRUNE_FROM_COLD = saved
    b = layout(s, prune=False)
    assert [(p.kind, p.features, p.stability, p.start, p.end) for p in a.pieces] == \
           [(p.kind, p.features, p.stability, p.start, p.end) for p in b.pieces]
