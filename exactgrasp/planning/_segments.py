"""Basket pieces of a layout as exact segments in contact space, and their stances.

A basket piece of the layout (:mod:`exactgrasp.statics.layout`) is an edge-edge segment
(Lemma II.1: the moment balance is affine in ``(u1, u2)``) or a vertex-edge interval (one
finger fixed at a concave vertex, the other sliding on an edge).  Either way the two
contact parameters are affine in one parameter ``t`` in ``[0, 1]`` running from the
piece's ``start`` to its ``end``, so the finger points ``p1(t), p2(t)`` are affine in ``t``
and the squared opening is a quadratic

    ``sigma(t)^2 = A t^2 + 2 B t + C``      (``A = |d'|^2``, ``B = d0 . d'``, ``C = |d0|^2``),

with rational coefficients, ``d(t) = p2(t) - p1(t) = d0 + t d'``.  The stances at a given
opening ``S`` are its roots (contact space, paper section II): rational or conjugate
numbers of one real quadratic field ``Q(sqrt D)``, computed here exactly.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, List, Optional, Tuple

from ..geometry.problem import Contact, Problem
from ..geometry.vector import dot, norm2, sub
from ..mechanics.stability import lemma_II2_value
from ..mechanics.wrench import UP_WRENCH, contact_wrench, net_wrench
from ..numbers import Quadratic, Rational
from ..numbers.quadratic import sqrt_of_rational

__all__ = ["Segment", "basket_segments", "stance_problem", "rational_inside", "contact_of"]


def _is_rational(x: Any) -> bool:
    return not isinstance(x, Quadratic) or x.is_rational


def _rat(x: Any) -> Any:
    """``x`` as a plain rational when it is one (a ``Quadratic`` with ``b = 0`` included)."""
    if isinstance(x, Quadratic) and x.is_rational:
        return x.a
    return x


@dataclass(frozen=True)
class Segment:
    """One basket piece of a layout, parametrised by ``t`` in ``[0, 1]`` (start to end).

    Attributes
    ----------
    index : int
        The piece's index in ``Layout.pieces``.
    piece : StancePiece
    coefficients : (A, B, C)
        ``sigma(t)^2 = A t^2 + 2 B t + C``, exact rationals.
    """

    index: int
    piece: Any
    coefficients: Tuple[Any, Any, Any]

    @property
    def is_point(self) -> bool:
        return self.piece.start == self.piece.end

    def params(self, t: Any) -> Tuple[Any, Any]:
        """``(u1, u2)`` at ``t`` on the piece's edges (``u`` may reach 1: the next vertex)."""
        (_, a1), (_, a2) = self.piece.start
        (_, c1), (_, c2) = self.piece.end
        return (_rat(a1 + t * (c1 - a1)), _rat(a2 + t * (c2 - a2)))

    def points(self, polygons, t: Any):
        (e1, _), (e2, _) = self.piece.start
        u1, u2 = self.params(t)
        return polygons[0].point(e1, u1), polygons[1].point(e2, u2)

    def sigma2(self, t: Any) -> Any:
        A, B, C = self.coefficients
        return _rat(A * t * t + 2 * B * t + C)

    def roots(self, S2: Any) -> List[Any]:
        """The ``t`` in ``[0, 1]`` with ``sigma(t)^2 = S2`` (exact, ascending; rational or in ``Q(sqrt D)``)."""
        A, B, C = self.coefficients
        if A == 0:
            # A point piece (both fingers fixed) or a pure translation of the finger pair.
            if B == 0:
                return [Rational(0)] if C == S2 else []
            ts = [(S2 - C) / (2 * B)]
        else:
            disc = B * B - A * (C - S2)
            if disc < 0:
                return []
            if disc == 0:
                ts = [-B / A]
            else:
                r = sqrt_of_rational(disc)
                ts = [_rat((-B - r) / A), _rat((-B + r) / A)]
        return sorted(t for t in ts if 0 <= t <= 1)

    def sigma_range(self) -> Tuple[Any, Any]:
        """Exact ``(min, max)`` of ``sigma^2`` on ``[0, 1]`` (``sigma^2`` is convex in ``t``)."""
        A, B, C = self.coefficients
        vals = [self.sigma2(Rational(0)), self.sigma2(Rational(1))]
        if A != 0 and 0 < -B / A < 1:
            vals.append(self.sigma2(-B / A))
        return min(vals), max(vals)


def contact_of(polygon, edge: int, u: Any) -> Contact:
    """A contact in the scene's convention ``0 <= u < 1`` (``u = 1`` is the next vertex)."""
    if u == 1:
        return Contact((edge + 1) % polygon.n, Rational(0))
    return Contact(edge, u)


def basket_segments(L, shared: bool = True) -> List[Segment]:
    """The basket pieces of layout ``L`` as segments, one of each mirror pair when the fingers share a polygon.

    With one polygon, a piece and its mirror image are the same grasp with the fingers
    swapped; only the first of the two is kept (the layout lists them side by side).
    """
    P1, P2 = L.polygons
    out: List[Segment] = []
    seen = []
    for i, p in enumerate(L.pieces):
        if p.stability != "basket" or p.region:
            continue
        if shared and any(p.mirrored() == q for q in seen):
            continue
        seen.append(p)
        (e1, a1), (e2, a2) = p.start
        (_, c1), (_, c2) = p.end
        p1a, p2a = P1.point(e1, a1), P2.point(e2, a2)
        p1c, p2c = P1.point(e1, c1), P2.point(e2, c2)
        d0 = sub(p2a, p1a)
        dd = sub(sub(p2c, p1c), d0)
        out.append(Segment(i, p, (norm2(dd), dot(d0, dd), norm2(d0))))
    return out


def stance_problem(problem: Problem, seg: Segment, t: Any, name: str = "") -> Problem:
    """The point-finger problem with the fingers at ``t`` on ``seg`` (rational ``t`` only).

    The engine's depth and drop-off take rational contacts; this is the problem they are
    run on.
    """
    if not _is_rational(t):
        raise ValueError("stance_problem needs a rational parameter")
    t = _rat(t)
    P1, P2 = problem.polygons
    (e1, _), (e2, _) = seg.piece.start
    u1, u2 = seg.params(t)
    c1, c2 = contact_of(P1, e1, u1), contact_of(P2, e2, u2)
    pts = (P1.point(c1.edge, c1.u), P2.point(c2.edge, c2.u))
    return Problem(problem.polygons, problem.center_of_mass, (c1, c2), pts, name or problem.name, problem.notes)


def rational_inside(x: Any, lo: Any, hi: Any, bits: int = 48) -> Any:
    """A rational within ``2**-bits`` of ``x`` lying in ``[lo, hi]`` (``x`` itself when rational), or ``None``.

    Used to pick the rational stance next to an irrational one; the error is stated, the
    choice is exact (a dyadic rational, compared exactly).  ``None`` only when no rational
    that close lies in ``[lo, hi]`` (``lo == hi == x`` irrational).
    """
    import math

    x = _rat(x)
    if _is_rational(x):
        return x
    for k in range(bits, bits + 400, 16):
        a, b = x.enclosure(k + 8)
        scale = 1 << k
        # math.floor of an mpq is exact; gmpy2.floor/ceil round it through a 53-bit float (a
        # candidate one unit past the window's end, and no rational found).
        for cand in (Rational(math.floor(a * scale), scale), Rational(math.ceil(b * scale), scale)):
            if lo <= cand <= hi and abs(cand - a) <= Rational(1, 1 << bits):
                return cand
    return None


def substitution_check(problem: Problem, seg: Segment, t: Any) -> dict:
    """Exact equilibrium and stability of the stance at ``t`` by substitution (any field).

    Edge-edge: the piece's multipliers give zero net wrench at the two points and Lemma
    II.2's value is negative.  Vertex-edge: the three multipliers solved exactly at the
    point (Cramer, in the point's field) are non-negative and the net wrench is zero; all
    strictly positive is the corner classifier's strict basket.  Returns
    ``{"equilibrium": bool, "basket": bool, "lemma": value or None, "multipliers": tuple}``.
    """
    from ..mechanics.wrench import det3

    P1, P2 = problem.polygons
    b = problem.center_of_mass
    p = seg.piece
    (e1, _), (e2, _) = p.start
    u1, u2 = seg.params(t)
    c1, c2 = P1.point(e1, u1), P2.point(e2, u2)
    if p.features[0][0] == "edge" and p.features[1][0] == "edge":
        n1, n2 = P1.inward_normal(e1), P2.inward_normal(e2)
        lam = tuple(p.multipliers)
        cols = [contact_wrench(c1, n1, b), contact_wrench(c2, n2, b)]
        eq = all(_rat(x) == 0 for x in net_wrench(cols, lam, UP_WRENCH)) and all(x >= 0 for x in lam)
        L = _rat(lemma_II2_value(c1, n1, c2, n2, lam[0], lam[1], b))
        return {"equilibrium": eq, "basket": eq and L < 0, "lemma": L, "multipliers": lam}
    # One finger at a vertex: its two adjacent normals, the other finger's edge normal.
    if p.features[0][0] == "vertex":
        v, (ke, kpoly, kpt), vpoly = e1, (e2, P2, c2), P1
    else:
        v, (ke, kpoly, kpt), vpoly = e2, (e1, P1, c1), P2
    V = vpoly.vertex(v)
    cols = [contact_wrench(V, vpoly.inward_normal(v - 1), b), contact_wrench(V, vpoly.inward_normal(v), b),
            contact_wrench(kpt, kpoly.inward_normal(ke), b)]
    det = _rat(det3(*cols))
    if det == 0:
        return {"equilibrium": False, "basket": False, "lemma": None, "multipliers": ()}
    lam = (_rat(det3(UP_WRENCH, cols[1], cols[2]) / det), _rat(det3(cols[0], UP_WRENCH, cols[2]) / det),
           _rat(det3(cols[0], cols[1], UP_WRENCH) / det))
    eq = all(x >= 0 for x in lam) and all(_rat(x) == 0 for x in net_wrench(cols, lam, UP_WRENCH))
    concave = vpoly.turn(v) < 0
    return {"equilibrium": eq, "basket": eq and concave and all(x > 0 for x in lam), "lemma": None,
            "multipliers": lam}


def rotation_of(t: Any) -> Tuple[Any, Any]:
    """The exact rotation ``(cos, sin)`` of ``t = tan(theta / 2)`` (``t = None``: a half turn)."""
    if t is None:
        return (Rational(-1), Rational(0))
    t = Rational(t)
    return ((1 - t * t) / (1 + t * t), 2 * t / (1 + t * t))


def rational_rotations(k: int) -> List[Optional[Any]]:
    """``k`` rational ``t = tan(theta / 2)`` near the equally spaced angles ``2 pi i / k``.

    ``None`` stands for the half turn (``t = infinity``).  Floats only choose which exact
    rotations to try (denominators at most ``8 k``); every rotation used is exact.
    """
    import math
    from fractions import Fraction

    out: List[Optional[Any]] = []
    for i in range(k):
        theta = 2 * math.pi * i / k
        if abs(theta - math.pi) < 1e-12:
            out.append(None)
            continue
        f = Fraction(math.tan(theta / 2)).limit_denominator(8 * k)
        t = Rational(f.numerator, f.denominator)
        if t not in out:
            out.append(t)
    return out


def rotated_mapping(scene, t: Any) -> dict:
    """The scene's part (fingers dropped) rotated exactly by ``t = tan(theta/2)`` about its centre of mass."""
    from ..numbers import rational_to_text

    c, s = rotation_of(t)
    bx, by = scene.center_of_mass
    m = scene.to_mapping()
    m.pop("fingers", None)

    def rot(p):
        x, y = p[0] - bx, p[1] - by
        return (bx + c * x - s * y, by + s * x + c * y)

    m["vertices"] = [[rational_to_text(v) for v in rot(p)] for p in scene.polygon.vertices]
    m["center_of_mass"] = [rational_to_text(bx), rational_to_text(by)]
    return m
