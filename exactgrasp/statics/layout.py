"""Layout: every two-finger equilibrium stance of the part at its pose (paper section II).

At the fixed pose the fingers may sit anywhere on the boundary; contact space
``U = [0, L]^2`` is tiled by rectangles ``R_jk`` (finger 1 on edge ``j``,
finger 2 on edge ``k``) whose bounding lines are vertex contacts.  We list

* **edge-edge** pieces (Lemma II.1): the force part ``lam_1 n_j + lam_2 n_k = e``
  fixes ``lam`` per rectangle; the moment part is linear in ``(u1, u2)``, so
  the stances form a segment with rational endpoints, split by Lemma II.2 at
  one exact point into basket / unstable parts;
* **vertex-edge** / **edge-vertex** pieces: a finger at vertex ``v`` pushes in the
  cone of the two adjacent inward normals; feasibility in ``u`` of the other
  finger is an interval union with rational endpoints (exact breakpoints of a
  parametric 3x3 system);
* **vertex-vertex** corner stances;
* **degenerate** sets: both fingers on upward horizontal edges (or an upward
  and a downward one), where the part can slide at constant height; they are
  reported as convex polygons in ``(u1, u2)`` and never as minima or maxima.

A stance with a zero multiplier on an edge contact (one finger on an upward
horizontal edge carrying the whole load, the other touching with zero force)
is unstable: the single-finger saddle of the loaded finger gives a descent
direction along which the unloaded finger separates.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

from ..geometry.polygon import Polygon
from ..geometry.problem import Problem
from ..geometry.vector import Vec, cross, norm2, sub
from ..mechanics.kinds import StanceKind
from ..mechanics.stability import Stability, classify_lemma_value, corner_stability, lemma_II2_value
from ..mechanics.wrench import E_UP, UP_WRENCH, det3, contact_wrench, solve_multipliers
from ..numbers import Rational
from .pieces import PieceTable, StancePiece  # noqa: F401  (StancePiece: re-exported)


@dataclass
class Layout:
    """The layout of a part at its pose: all equilibrium pieces (both finger orders).

    Attributes
    ----------
    polygon, polygon2 : Polygon
        Finger 1's boundary, and finger 2's when it differs (then the pieces are not
        symmetric under swapping the fingers and both orders are listed as computed).
    center_of_mass : vector
    pieces : PieceTable
        A sequence of :class:`StancePiece`, stored compactly (:mod:`exactgrasp.statics.pieces`).
    mode : str
        The number field the layout was computed in.
    filter : dict
        How its predicates were decided (:meth:`~exactgrasp.numbers.stats.FilterStats.as_dict`).
    reduction : object or None
        How the problem was made from the user's fingers (set by the front door).
    """

    polygon: Polygon
    center_of_mass: Vec
    pieces: PieceTable = field(default_factory=PieceTable)
    polygon2: Optional[Polygon] = None
    mode: str = "exact"
    filter: Dict[str, int] = field(default_factory=dict)
    reduction: Any = None

    @property
    def polygons(self) -> Tuple[Polygon, Polygon]:
        """``(P1, P2)``: finger 1's and finger 2's polygon (the same object unless unequal radii)."""
        return (self.polygon, self.polygon if self.polygon2 is None else self.polygon2)

    def by_stability(self, stability: str) -> List[StancePiece]:
        pieces = self.pieces
        if isinstance(pieces, PieceTable):
            return [pieces[i] for i in pieces.indices_with(stability=stability)]
        return [p for p in pieces if p.stability == stability]

    def counts(self) -> Dict[str, int]:
        """``{stability: number of pieces}`` (in order of first appearance)."""
        if isinstance(self.pieces, PieceTable):
            return self.pieces.stability_counts()
        out: Dict[str, int] = {}
        for p in self.pieces:
            out[p.stability] = out.get(p.stability, 0) + 1
        return out

    def pieces_holding(self, c1, c2) -> List[int]:
        """Indices of the pieces that contain the contact pair ``(c1, c2)`` (``Contact`` objects)."""
        feats = (c1.features(), c2.features())
        out = []
        pieces = self.pieces
        candidates = (pieces.indices_with(features=feats) if isinstance(pieces, PieceTable)
                      else range(len(pieces)))
        for i in candidates:
            p = pieces[i]
            if p.features != feats:
                continue
            q = (c1.u, c2.u)
            if p.region:
                from ..geometry.polygon import point_in_polygon

                if point_in_polygon(list(p.region), q, strict=False):
                    out.append(i)
                continue
            a = (p.start[0][1], p.start[1][1])
            b = (p.end[0][1], p.end[1][1])
            if cross(sub(b, a), sub(q, a)) == 0 and min(a[0], b[0]) <= q[0] <= max(a[0], b[0]) \
                    and min(a[1], b[1]) <= q[1] <= max(a[1], b[1]):
                out.append(i)
        return out


def _edge_edge(P: Polygon, b: Vec, j: int, k: int, P2: Optional[Polygon] = None) -> List[StancePiece]:
    """Edge-edge stances: finger 1 on edge ``j`` of ``P``, finger 2 on edge ``k`` of ``P2`` (default ``P``)."""
    P2 = P if P2 is None else P2
    nj, nk = P.inward_normal(j), P2.inward_normal(k)
    dn = cross(nj, nk)
    if dn == 0:
        return []
    lam1 = cross(E_UP, nk) / dn
    lam2 = cross(nj, E_UP) / dn
    if lam1 < 0 or lam2 < 0:
        return []
    Pj, Vj, Pk, Vk = P.vertex(j), P.edge_vector(j), P2.vertex(k), P2.edge_vector(k)
    alpha = lam1 * norm2(Vj)
    beta = lam2 * norm2(Vk)
    gamma = -(lam1 * cross(sub(Pj, b), nj) + lam2 * cross(sub(Pk, b), nk))
    # alpha u1 + beta u2 = gamma on the unit square.
    if alpha == 0:
        u2 = gamma / beta
        if not 0 <= u2 <= 1:
            return []
        ends = [((Rational(0)), u2), (Rational(1), u2)]
    elif beta == 0:
        u1 = gamma / alpha
        if not 0 <= u1 <= 1:
            return []
        ends = [(u1, Rational(0)), (u1, Rational(1))]
    else:
        lo = max(Rational(0), (gamma - beta) / alpha)
        hi = min(Rational(1), gamma / alpha)
        if lo > hi:
            return []
        ends = [(lo, (gamma - alpha * lo) / beta), (hi, (gamma - alpha * hi) / beta)]
    lam = (lam1, lam2)
    feats = (("edge", j), ("edge", k))

    def piece(a, c, stab):
        return StancePiece(StanceKind.EDGE_EDGE, feats, ((j, a[0]), (k, a[1])), ((j, c[0]), (k, c[1])), stab, lam,
                           end_multipliers=lam)

    if lam1 == 0 or lam2 == 0:
        return [piece(ends[0], ends[1], Stability.UNSTABLE)]

    def L(uv):
        c1, c2 = P.point(j, uv[0]), P2.point(k, uv[1])
        return lemma_II2_value(c1, nj, c2, nk, lam1, lam2, b)

    l0, l1 = L(ends[0]), L(ends[1])
    if (l0 < 0 and l1 < 0) or (l0 > 0 and l1 > 0) or (l0 == 0 and l1 == 0) or ends[0] == ends[1]:
        return [piece(ends[0], ends[1], classify_lemma_value(l0 if l0 != 0 else l1))]
    # L is affine along the segment: split at its exact zero.
    f = l0 / (l0 - l1)
    mid = (ends[0][0] + f * (ends[1][0] - ends[0][0]), ends[0][1] + f * (ends[1][1] - ends[0][1]))
    out = []
    if l0 != 0:
        out.append(piece(ends[0], mid, classify_lemma_value(l0)))
    out.append(piece(mid, mid, Stability.DEGENERATE))
    if l1 != 0:
        out.append(piece(mid, ends[1], classify_lemma_value(l1)))
    return out


def _vertex_columns(P: Polygon, b: Vec, v: int):
    V = P.vertex(v)
    return [contact_wrench(V, P.inward_normal(v - 1), b), contact_wrench(V, P.inward_normal(v), b)]


class _VertexColumns:
    """Each vertex's two wrench columns, built once per layout (every vertex meets ~n partners)."""

    def __init__(self, P: Polygon, b: Vec) -> None:
        self.P, self.b = P, b
        self._cols: dict = {}

    def __call__(self, v: int):
        v %= self.P.n
        c = self._cols.get(v)
        if c is None:
            c = self._cols[v] = _vertex_columns(self.P, self.b, v)
        return c


def force_cone_contains_up(normals: Sequence[Vec]) -> bool:
    """Whether ``e = +y`` is a non-negative combination of the 2-D ``normals`` (exact).

    The force part of equilibrium alone; a cheap prune before the wrench LP.

    Examples
    --------
    >>> force_cone_contains_up([(1, 1), (-1, 1)]), force_cone_contains_up([(1, 1), (2, 1)])
    (True, False)
    """
    for a in normals:
        if a[0] == 0 and a[1] > 0:
            return True
    for i, a in enumerate(normals):
        for c in normals[i + 1:]:
            d = cross(a, c)
            if d == 0:
                continue
            la = cross(E_UP, c) / d
            lc = cross(a, E_UP) / d
            if la >= 0 and lc >= 0:
                return True
    return False


def _vertex_edge(P: Polygon, b: Vec, v: int, k: int, P2: Optional[Polygon] = None,
                 columns=None) -> List[StancePiece]:
    """Feasible intervals of finger 2's parameter on edge ``k`` with finger 1 at vertex ``v``.

    Finger 1 on ``P``, finger 2 on ``P2`` (default ``P``); ``columns`` caches ``P``'s
    vertex wrench columns.
    """
    same = P2 is None or P2 is P
    P2 = P if P2 is None else P2
    nk = P2.inward_normal(k)
    if not force_cone_contains_up([P.inward_normal(v - 1), P.inward_normal(v), nk]):
        return []
    cols_v = columns(v) if columns is not None else _vertex_columns(P, b, v)

    def col_k(u):
        return contact_wrench(P2.point(k, u), nk, b)

    # The determinant and Cramer numerators of [v's two columns, col_k(u)] are
    # affine in u: their values at u = 0 and 1 give them everywhere, exactly.
    rhs = UP_WRENCH
    c0, c1 = col_k(Rational(0)), col_k(Rational(1))
    ends = [(det3(cols_v[0], cols_v[1], c), det3(rhs, cols_v[1], c), det3(cols_v[0], rhs, c))
            for c in (c0, c1)]
    n3 = det3(cols_v[0], cols_v[1], rhs)
    affine = [(ends[0][i], ends[1][i] - ends[0][i]) for i in range(3)] + [(n3, n3 - n3)]

    def feasible(u):
        det, num1, num2, num3 = (a + u * d for a, d in affine)
        if det == 0:
            return solve_multipliers(cols_v + [col_k(u)], UP_WRENCH)
        # solve_multipliers' Cramer branch, on the same exact values.
        sol = [num1 / det, num2 / det, num3 / det]
        return sol if all(x >= 0 for x in sol) else None

    # Breakpoints: zeros of the determinant and the Cramer numerators.
    cand = [Rational(0), Rational(1)]  # a list: field elements need not be hashable
    for f0, df in affine:
        if df != 0:
            r = -f0 / df
            if 0 < r < 1 and not any(r == c for c in cand):
                cand.append(r)
    pts = sorted(cand)
    # Exclude the diagonal point: finger 2 at vertex v itself.
    excluded = []
    if same and k % P.n == v % P.n:
        excluded.append(Rational(0))
    if same and (k + 1) % P.n == v % P.n:
        excluded.append(Rational(1))
    samples: List[Tuple[Any, Optional[list]]] = []
    for i, u in enumerate(pts):
        samples.append((u, None if u in excluded else feasible(u)))
        if i + 1 < len(pts):
            m = (u + pts[i + 1]) / 2
            samples.append((m, feasible(m)))
    concave = P.turn(v) < 0
    pieces: List[StancePiece] = []
    run: List[Tuple[Any, list]] = []

    def flush():
        if not run:
            return
        a, la = run[0]
        c, lc = run[-1]
        if concave:
            # A run of a concave corner is a basket iff somewhere in it the multipliers lie
            # strictly inside the cone (the corner classifier's strict minimum).
            interior_positive = any(all(x > 0 for x in lam) for _, lam in run)
            stab = Stability.BASKET if interior_positive else Stability.DEGENERATE
        else:
            # A convex vertex holds no minimum; if it carries no load at all the stance is the
            # other finger's alone (a neutral, degenerate case), not a vertex stance.
            unloaded = any(lam[0] == 0 and lam[1] == 0 for _, lam in run)
            stab = Stability.DEGENERATE if unloaded else Stability.UNSTABLE
        pieces.append(StancePiece(StanceKind.VERTEX_EDGE, (("vertex", v % P.n), ("edge", k % P2.n)),
                                  ((v % P.n, Rational(0)), (k % P2.n, a)),
                                  ((v % P.n, Rational(0)), (k % P2.n, c)), stab, tuple(la),
                                  end_multipliers=tuple(lc)))
        run.clear()

    for u, lam in samples:
        if lam is None:
            flush()
        else:
            run.append((u, lam))
    flush()
    return pieces


def _vertex_vertex(P: Polygon, b: Vec, v1: int, v2: int, P2: Optional[Polygon] = None,
                   columns=None) -> Optional[StancePiece]:
    P2 = P if P2 is None else P2
    if not force_cone_contains_up([P.inward_normal(v1 - 1), P.inward_normal(v1),
                                   P2.inward_normal(v2 - 1), P2.inward_normal(v2)]):
        return None
    columns = columns or _VertexColumns(P, b)
    cols = columns(v1) + (columns(v2) if P2 is P else _vertex_columns(P2, b, v2))
    lam = solve_multipliers(cols, UP_WRENCH)
    if lam is None:
        return None
    both_concave = P.turn(v1) < 0 and P2.turn(v2) < 0
    stab, _ = corner_stability(lam, cols, convex_point=not both_concave)
    pos = ((v1, Rational(0)), (v2, Rational(0)))
    return StancePiece(StanceKind.VERTEX_VERTEX, (("vertex", v1), ("vertex", v2)), pos, pos, stab, tuple(lam),
                       end_multipliers=tuple(lam))


def _clip(poly: List[Tuple[Any, Any]], a: Any, bcoef: Any, c: Any) -> List[Tuple[Any, Any]]:
    """Clip a convex polygon in (u1, u2) to the half-plane ``a u1 + b u2 <= c`` (exact)."""
    out = []
    n = len(poly)
    for i in range(n):
        p, q = poly[i], poly[(i + 1) % n]
        fp = a * p[0] + bcoef * p[1] - c
        fq = a * q[0] + bcoef * q[1] - c
        if fp <= 0:
            out.append(p)
        if (fp < 0 < fq) or (fq < 0 < fp):
            s = fp / (fp - fq)
            out.append((p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])))
    dedup = []
    for p in out:
        if not dedup or dedup[-1] != p:
            dedup.append(p)
    if len(dedup) > 1 and dedup[0] == dedup[-1]:
        dedup.pop()
    return dedup


def _horizontal_pair(P: Polygon, b: Vec, j: int, k: int, P2: Optional[Polygon] = None) -> List[StancePiece]:
    """Degenerate sets of two fingers on horizontal edges (up/up or up/down); finger 2 on ``P2``."""
    P2 = P if P2 is None else P2
    Vj, Vk = P.edge_vector(j), P2.edge_vector(k)
    if Vj[1] != 0 or Vk[1] != 0:
        return []
    up_j, up_k = Vj[0] > 0, Vk[0] > 0
    if not (up_j or up_k):
        return []
    Pj, Pk = P.vertex(j), P2.vertex(k)
    # p1x = Pj_x + u1 Vj_x, p2x = Pk_x + u2 Vk_x.
    square = [(Rational(0), Rational(0)), (Rational(1), Rational(0)), (Rational(1), Rational(1)),
              (Rational(0), Rational(1))]
    halfplanes: List[List[Tuple[Any, Any, Any]]] = []
    if up_j and up_k:
        # CM horizontally between the two supports: p1x <= bx <= p2x, or the reverse.
        halfplanes.append([(Vj[0], 0, b[0] - Pj[0]), (0, -Vk[0], Pk[0] - b[0])])
        halfplanes.append([(-Vj[0], 0, Pj[0] - b[0]), (0, Vk[0], b[0] - Pk[0])])
    else:
        # One upward support, one downward push: (p1x - bx) (p2x - p1x) >= 0 with the up finger as 1.
        if not up_j:
            return [p.mirrored() for p in (_horizontal_pair(P, b, k, j) if P2 is P
                                           else _horizontal_pair(P2, b, k, j, P))]
        # p1x >= bx and p2x >= p1x, or p1x <= bx and p2x <= p1x
        halfplanes.append([(-Vj[0], 0, Pj[0] - b[0]), (Vj[0], -Vk[0], Pk[0] - Pj[0])])
        halfplanes.append([(Vj[0], 0, b[0] - Pj[0]), (-Vj[0], Vk[0], Pj[0] - Pk[0])])
    pieces = []
    for hp in halfplanes:
        region = list(square)
        for a, bc, c in hp:
            region = _clip(region, a, bc, c)
            if not region:
                break
        if len(region) >= 1:
            lo = min(region)
            hi = max(region)
            pieces.append(StancePiece(StanceKind.DEGENERATE, (("edge", j), ("edge", k)), ((j, lo[0]), (k, lo[1])),
                                      ((j, hi[0]), (k, hi[1])), Stability.DEGENERATE, region=tuple(region)))
    return pieces


#: Parts with more vertices than this are pruned by the certified filter when numpy is loaded.
_PRUNE_FROM = 16
#: ... and parts with more than this when the filter would import numpy first: the import
#: costs about 0.14 s of CPU, more than pruning saves below about 64 edges (0.02 s at 32 edges,
#: 0.1 s at 64, 0.2-0.35 s at 96 on the benchmark families), so a process that lays out one
#: small part does not pay it.  The layout is the same either way.
_PRUNE_FROM_COLD = 64


def layout(problem: Problem, prune: bool = True) -> Layout:
    """All two-finger equilibrium stances of the part at its pose, classified.

    Parameters
    ----------
    problem : Problem
        The point-finger problem (fingers are not needed); the public entry point
        :func:`exactgrasp.layout` builds it from a scene.
    prune : bool
        Skip the pairs that a certified double-precision test proves cannot
        balance gravity (:mod:`exactgrasp.statics.prefilter`; parts of more than
        ``_PRUNE_FROM`` vertices, ``_PRUNE_FROM_COLD`` while numpy is not imported yet);
        the result is identical either way, ``False``
        only for testing that.

    Returns
    -------
    Layout
        Pieces for both finger orders (with one polygon the layout of ``U`` is symmetric
        under swapping ``s1, s2``).

    Notes
    -----
    Paper section II, Lemmas II.1 and II.2; derivations in
    ``proofs/proof_lemma_II1.py`` and ``proofs/proof_lemma_II2.py``.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> from exactgrasp.geometry.problem import Problem
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]})
    >>> L = layout(Problem.of_points(s))
    >>> [(p.features, str(p.stability)) for p in L.pieces if p.stability == "basket"]
    [((('edge', 0), ('edge', 1)), 'basket'), ((('edge', 1), ('edge', 0)), 'basket')]
    """
    P, P2 = problem.polygons
    b = problem.center_of_mass
    # Certified pruning (statics/prefilter.py, built for one polygon): only pairs the doubles
    # cannot rule out reach the exact tests; the result is the same, in the same order.
    filt = None
    # A part of a few vertices has few pairs: testing them all is cheaper than importing numpy.
    if prune and P2 is P and P.n > (_PRUNE_FROM if "numpy" in sys.modules else _PRUNE_FROM_COLD):
        from .prefilter import pair_filter

        filt = pair_filter(P, b)
    if filt is not None and not filt.valid:
        filt = None
    out = Layout(P, b, polygon2=None if P2 is P else P2)
    _enumerate(P, P2, b, filt, out.pieces)
    return out


def _enumerate(P: Polygon, P2: Polygon, b: Vec, filt, out: Optional[PieceTable] = None) -> PieceTable:
    """The one enumeration of contact space's feature pairs: finger 1 on ``P``, finger 2 on ``P2``.

    With one polygon (``P2 is P``) contact space is symmetric under swapping the fingers:
    each unordered pair is solved once and its mirror image appended next to it, and the
    optional pruner ``filt`` skips the pairs it certifies empty.  With two polygons every
    ordered pair is solved (edge-vertex pieces are the vertex-edge pieces of the swapped
    polygons, mirrored).
    """
    shared = P2 is P
    n, n2 = P.n, P2.n
    if out is None:
        out = PieceTable()

    def add(pc: StancePiece, mirror: bool) -> None:
        out.append(pc)
        if mirror:
            out.append(pc.mirrored())

    for j in range(n):
        ks = _candidates(filt.edge_edge[j] | filt.horizontal[j] if filt is not None else None, j, n) if shared \
            else range(n2)
        for k in ks:
            if not (shared and j == k) and (filt is None or filt.edge_edge[j, k]):
                for pc in _edge_edge(P, b, j, k, P2):
                    add(pc, shared)
            if filt is None or (filt.horizontal[j] and filt.horizontal[k]):
                for pc in _horizontal_pair(P, b, j, k, P2):
                    add(pc, shared and j != k)
    columns = _VertexColumns(P, b)
    for v in range(n):
        for k in (_candidates(filt.vertex_edge(v) if filt is not None else None, 0, n) if shared else range(n2)):
            for pc in _vertex_edge(P, b, v, k, P2, columns=columns):
                add(pc, shared)
        if shared:
            for v2 in _candidates(filt.vertex_vertex(v) if filt is not None else None, v + 1, n):
                pc = _vertex_vertex(P, b, v, v2, columns=columns)
                if pc is not None:
                    add(pc, True)
    if not shared:
        for v in range(n2):
            for j in range(n):
                out.extend(pc.mirrored() for pc in _vertex_edge(P2, b, v, j, P))
        for v1 in range(n):
            for v2 in range(n2):
                pc = _vertex_vertex(P, b, v1, v2, P2)
                if pc is not None:
                    out.append(pc)
    return out


def _candidates(mask, start: int, n: int):
    if mask is None:
        return range(start, n)
    import numpy as np

    return [int(k) for k in np.flatnonzero(mask[start:]) + start]
