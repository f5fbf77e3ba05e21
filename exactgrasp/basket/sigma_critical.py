"""Every candidate value of the drop-off opening: the critical values of the opening on the passage space.

The drop-off opening ``sigma1`` (``proofs/escape_critical_values.md`` section 1: the least
opening at which the part passes between the fingers, its centre of mass crossing the finger
line only in the gap) is a critical value of the opening ``lambda = sigma / sigma0`` on the
strata of the passage space ``X`` (section 2); section 4 lists the strata that can carry one:

* **class 2** -- both fingers in contact, centre of mass off the finger line: the paper's
  section V frictionless antipodal equilibria (saddles of ``sigma`` on contact space), exactly
  those :func:`exactgrasp.basket.dropoff._saddles` lists;
* **class 3** -- centre of mass on a ray of the wall (the finger line outside the gap), both
  fingers in contact: both body points lie on one ray from the centre of mass ``b``, one
  finger's feature nearer than the other's, and ``lambda sigma0`` is the distance between the
  two crossings; candidates are its stationary values over the ray's direction (two edges: the
  real roots of a quartic in the slope, :func:`_edge_edge`) and the directions through a vertex
  (:func:`_through_vertex`);
* **class 4** -- centre of mass at a ray's end (a finger *at* the body point ``b``, possible
  when ``b`` is not interior to that finger's polygon), the other finger in contact:
  ``lambda sigma0`` is the distance from ``b`` to the other finger's feature (perpendicular
  foot inside an edge, or a vertex).

Classes 3 and 4 are kept without a normal-cone filter: the list is a superset of the merge
values.  Values are returned as ``mu = lambda^2 = sigma^2 / sigma0^2`` (rationals, or algebraic
numbers of degree at most 4 for the edge--edge class 3), only those with ``mu > 1``.
``proofs/proof_sigma_critical_wall.py`` derives the class 3 quartic symbolically.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, List, Optional, Tuple

from ..geometry.polygon import Polygon, point_in_polygon
from ..geometry.problem import Problem
from ..geometry.vector import Vec, cross, dot, norm2, sub
from ..numbers import Rational
from ..numbers.kernel import OrderKey, compare, ratfun_at, real_roots, sign
from ..numbers.upoly import pmul, trim

__all__ = ["PassageKind", "PassageCritical", "passage_candidates", "distinct_values"]


class PassageKind(StrEnum):
    """The stratum a drop-off candidate lies on (``proofs/escape_critical_values.md`` section 4)."""

    SADDLE = "saddle"                # class 2: a section V frictionless equilibrium
    WALL_EDGES = "wall-edge-edge"    # class 3: two edges, stationary over the ray's direction
    WALL_VERTEX = "wall-vertex"      # class 3: the ray through a vertex
    FINGER_AT_COM = "finger-at-com"  # class 4: a finger at the centre of mass


@dataclass(frozen=True)
class PassageCritical:
    """A candidate value ``mu = lambda^2`` of the squared relative opening.

    Attributes
    ----------
    kind : PassageKind
    mu : exact number
        ``(sigma / sigma0)^2`` there.
    features : tuple
        ``(finger 1's feature, finger 2's feature)``, each ``("edge" | "vertex", index)`` on that
        finger's polygon (``None`` for a finger at the centre of mass).
    """

    kind: PassageKind
    mu: Any
    features: Tuple[Optional[Tuple[str, int]], Optional[Tuple[str, int]]]
    #: For a saddle, the two contacts ``((edge, u) of finger 1, (edge, u) of finger 2)`` (the
    #: parallel case: one pair of the segment); used only to guide the search to the pose.
    contacts: Any = field(default=None, compare=False, repr=False)


def _lin_sign_at(c0: Any, c1: Any, m: Any) -> int:
    """Sign of ``c0 + c1 m`` at an exact ``m``."""
    if c1 == 0:
        return sign(c0)
    # c0 + c1 m = c1 (m + c0 / c1)
    return sign(c1) * compare(m, -c0 / c1)


def _edge_edge(b: Vec, Pf: Polygon, j: int, Pg: Polygon, k: int) -> List[Any]:
    """Class 3, two edges: the stationary values of ``(s_g - s_f)^2`` over lines through ``b``.

    A line through ``b`` with direction ``u = (1, m)`` meets edge ``j``'s line at ``b + s_f u``,
    ``s_f = h_f / A(m)`` (``h_f = n_f . (a_f - b)``, ``A = n_f . u``), likewise ``s_g = h_g / B``.
    The squared distance between the crossings is ``F = N^2 (1 + m^2) / (A^2 B^2)`` with
    ``N = h_g A - h_f B``; ``F' = 0`` is the quartic ``N'(1+m^2) A B + m N A B - N (1+m^2)
    (A' B + A B')`` (``proofs/proof_sigma_critical_wall.py``).  A root counts when the line
    meets both closed segments, the two crossings lie on one side of ``b`` and differ.
    The vertical direction is the root at infinity (the quartic's degree drops) and is
    tested directly.
    """
    af, ef = Pf.vertex(j), Pf.edge_vector(j)
    ag, eg = Pg.vertex(k), Pg.edge_vector(k)
    nf, ng = (-ef[1], ef[0]), (-eg[1], eg[0])
    hf, hg = dot(nf, sub(af, b)), dot(ng, sub(ag, b))
    if hf == 0 or hg == 0:
        return []  # an edge line through b: the ray runs along it (a vertex direction covers it)
    A = [nf[0], nf[1]]
    B = [ng[0], ng[1]]
    N = trim([hg * A[0] - hf * B[0], hg * A[1] - hf * B[1]])
    if not N:
        return []
    one_m2 = [Rational(1), Rational(0), Rational(1)]
    AB = pmul(A, B)
    dN = [N[1]] if len(N) > 1 else [Rational(0)]
    t1 = pmul(pmul(dN, one_m2), AB)
    t2 = pmul(pmul([Rational(0), Rational(1)], N), AB)
    dAB = [A[1] * B[0] + A[0] * B[1], 2 * A[1] * B[1]]
    t3 = pmul(pmul(N, one_m2), dAB)
    n = max(len(t1), len(t2), len(t3))
    Q = trim([(t1[i] if i < len(t1) else 0) + (t2[i] if i < len(t2) else 0) - (t3[i] if i < len(t3) else 0)
              for i in range(n)])
    num = pmul(pmul(N, N), one_m2)
    den = pmul(AB, AB)
    out: List[Any] = []
    if not Q:
        return []  # F constant in the direction (a degenerate pair): its ends are vertex directions
    ends_f = (sub(af, b), sub(Pf.vertex(j + 1), b))
    ends_g = (sub(ag, b), sub(Pg.vertex(k + 1), b))

    def meets(ends, m) -> bool:
        # cross(w, u) = w_x m - w_y for u = (1, m): opposite (or zero) signs at the two ends.
        s0 = _lin_sign_at(-ends[0][1], ends[0][0], m)
        s1 = _lin_sign_at(-ends[1][1], ends[1][0], m)
        return s0 * s1 <= 0

    for m in real_roots(Q):
        sa, sb, sn = _lin_sign_at(A[0], A[1], m), _lin_sign_at(B[0], B[1], m), _lin_sign_at(N[0], N[1] if len(N) > 1 else 0, m)
        if sa == 0 or sb == 0 or sn == 0:
            continue
        if sign(hf) * sa != sign(hg) * sb:
            continue  # the crossings on opposite sides of b
        if not (meets(ends_f, m) and meets(ends_g, m)):
            continue
        out.append(ratfun_at(num, den, m))
    if len(Q) < 5:
        # The vertical direction u = (0, 1): stationary there too (root at infinity).
        Av, Bv = nf[1], ng[1]
        if Av != 0 and Bv != 0:
            sf, sg = hf / Av, hg / Bv
            if sf * sg > 0 and sf != sg:
                def meets_v(ends) -> bool:
                    return sign(ends[0][0]) * sign(ends[1][0]) <= 0  # cross(w, (0, 1)) = w_x

                if meets_v(ends_f) and meets_v(ends_g):
                    out.append((sg - sf) ** 2)
    return out


def _crossing(b: Vec, u: Vec, P: Polygon, k: int) -> Optional[Any]:
    """``s > 0`` with ``b + s u`` on the closed edge ``k`` of ``P`` (``None`` if the ray misses it
    or runs along it)."""
    a, e = P.vertex(k), P.edge_vector(k)
    den = cross(u, e)
    if den == 0:
        return None
    w = sub(a, b)
    s = cross(w, e) / den
    r = cross(w, u) / den  # a + r e = b + s u
    if s <= 0 or r < 0 or r > 1:
        return None
    return s


def _through_vertex(b: Vec, Pv: Polygon, v: int, Po: Polygon) -> List[Any]:
    """Class 3, the ray from ``b`` through vertex ``v`` of ``Pv``: its distance to each crossing
    with ``Po``'s features (edges and collinear vertices), squared."""
    V = Pv.vertex(v)
    u = sub(V, b)
    if u == (0, 0):
        return []
    L2 = norm2(u)
    out = []
    for k in range(Po.n):
        s = _crossing(b, u, Po, k)
        if s is not None and s != 1:
            out.append((s - 1) ** 2 * L2)
        W = Po.vertex(k)
        w = sub(W, b)
        if cross(w, u) == 0 and dot(w, u) > 0 and W != V:
            out.append(norm2(sub(W, V)))
    return out


def _finger_at_com(b: Vec, Pat: Polygon, Po: Polygon) -> List[Any]:
    """Class 4: a finger at ``b`` (``b`` not interior to ``Pat``), the other on ``Po``'s features."""
    if point_in_polygon(Pat.vertices, b, strict=True):
        return []
    out = []
    for k in range(Po.n):
        a, e = Po.vertex(k), Po.edge_vector(k)
        u = dot(sub(b, a), e) / norm2(e)
        if 0 < u < 1:
            out.append(cross(e, sub(b, a)) ** 2 / norm2(e))
        out.append(norm2(sub(Po.vertex(k), b)))
    return out


def passage_candidates(problem: Problem, classes: Tuple[int, ...] = (2, 3, 4)) -> List[PassageCritical]:
    """The drop-off candidates of ``problem`` (``mu = (sigma / sigma0)^2 > 1``), in the order found.

    Parameters
    ----------
    problem : Problem
        A point-finger problem (finger ``i`` against polygon ``P_i``) with its grasp.
    classes : tuple of int
        Which of section 4's classes to list (all by default).

    Notes
    -----
    ``proofs/escape_critical_values.md`` section 4 (the classes) and section 2 (why the
    drop-off opening is one of them).

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> [str(c.mu) for c in passage_candidates(p, classes=(2,))]
    ['2', '2', '2', '2']
    """
    from .dropoff import _saddles

    P1, P2 = problem.polygons
    b = problem.center_of_mass
    s0 = problem.sigma0_squared
    out: List[PassageCritical] = []
    if 2 in classes:
        sds = _saddles(P1, s0) if P2 is P1 else _saddles(P1, s0, P2)
        for sd in sds:
            mu = sd.sigma2 / s0
            if mu > 1:
                out.append(PassageCritical(PassageKind.SADDLE, mu, sd.features, sd.contacts))
    if 3 in classes:
        for j in range(P1.n):
            for k in range(P2.n):
                for mu2 in _edge_edge(b, P1, j, P2, k):
                    mu = mu2 / s0
                    if compare(mu, 1) > 0:
                        out.append(PassageCritical(PassageKind.WALL_EDGES, mu, (("edge", j), ("edge", k))))
        for v in range(P1.n):
            for d2 in _through_vertex(b, P1, v, P2):
                if d2 / s0 > 1:
                    out.append(PassageCritical(PassageKind.WALL_VERTEX, d2 / s0, (("vertex", v), None)))
        for v in range(P2.n):
            for d2 in _through_vertex(b, P2, v, P1):
                if d2 / s0 > 1:
                    out.append(PassageCritical(PassageKind.WALL_VERTEX, d2 / s0, (None, ("vertex", v))))
    if 4 in classes:
        for d2 in _finger_at_com(b, P1, P2):
            if d2 / s0 > 1:
                out.append(PassageCritical(PassageKind.FINGER_AT_COM, d2 / s0, (None, None)))
        for d2 in _finger_at_com(b, P2, P1):
            if d2 / s0 > 1:
                out.append(PassageCritical(PassageKind.FINGER_AT_COM, d2 / s0, (None, None)))
    return out


def distinct_values(cands: List[PassageCritical]) -> List[Any]:
    """The distinct ``mu`` values, ascending (exact ties merged).

    Examples
    --------
    >>> distinct_values([PassageCritical(PassageKind.SADDLE, Rational(2), (None, None)),
    ...                  PassageCritical(PassageKind.SADDLE, Rational(2), (None, None))])
    [mpq(2,1)]
    """
    vals = sorted((c.mu for c in cands), key=OrderKey)
    out: List[Any] = []
    for v in vals:
        if not out or compare(out[-1], v) != 0:
            out.append(v)
    return out
