"""Tracing the sigma0-contour of the inter-finger distance through contact space.

Paper section III, Lemma III.1 and Eq. (1).  The fingers are fixed supports
at ``x1, x2``; a point of the contour is a pair of contacts ``(s1, s2)`` with
``|p(s1) - p(s2)| = sigma0`` together with the unique part orientation that
brings them onto the fingers.  Inside a rectangle ``R_jk`` of non-parallel
edges the contour is an elliptic arc, parametrised by ``t = tan(phi/2)`` in a
quarter-turn chart (:mod:`exactgrasp.contact.arc`); for parallel or
same-edge pairs it is a straight segment at fixed orientation.  Arcs end on
bounding lines (a finger reaching a vertex) at roots of rational quadratics,
so every crossing point is exact in a quadratic field; the stationary points
of the centre-of-mass height inside an arc are roots of a quartic.

Degenerate passages are handled explicitly: through a rectangle corner (both
fingers reach vertices at once), tangent to a bounding line from inside (a
*touch*: the finger visits a vertex without leaving the edge), along a
linear segment at constant height (a neutral *plateau*).  A contour cannot run
along a bounding line for point fingers on straight edges (the distance from
a vertex to a line is not constant).  When the level set branches (a
critical point of sigma lies exactly on the contour) the tracer raises
:class:`DegenerateContourError` instead of guessing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import gmpy2
from typing import Any, Dict, List, Optional, Tuple

from ..errors import DegenerateContourError
from ..geometry.polygon import Polygon
from ..geometry.vector import Vec, cross, dot, norm2, sub
from ..numbers import Rational
from ..numbers._dball import INFLATE as _INFLATE, TINY as _TINY, U2 as _U2, dadd, dcmp, dmul, dpoly, dq, dquot
from ..numbers.ball import (Ball, dball_hull, double_ball, no_root_between, quadratic_root_ball, quadratic_root_dballs_of,
                            ratfun_ball_doubles, real_roots_between_doubles, the_one_meeting)
from ..numbers.context import active_stats
from ..numbers.field import current
from ..mechanics.wrench import (certainly_feasible_doubles, certainly_infeasible, certainly_infeasible_doubles,
                                contact_wrench, solve_multipliers)
from .arc import M_POLY, QUARTER, ArcPolynomials, arc_polynomials, quarter_inverse_apply
from ..mechanics.kinds import Role, StanceKind
from ..numbers.kernel import (OrderKey, compare, equal, poly_sign_at, quadratic_roots, ratfun_at, real_roots, sign,
                              sign_beside, vanishing_order)
from ..numbers.upoly import pmul, pscale, trim

_MPQ = type(Rational(0))


@dataclass(frozen=True, init=False)
class ContourPoint:
    """A point of the contour: both contacts ``(edge, u)`` and the part rotation ``(c, s)``.

    ``u`` values are exact (rational, Quadratic or Algebraic); a contact with
    ``u == 0`` is at vertex ``edge``.  ``c, s`` are cosine and sine of the part's
    orientation relative to the grasp pose.
    """

    f1: Tuple[int, Any]
    f2: Tuple[int, Any]
    c: Any
    s: Any

    def __init__(self, f1: Tuple[int, Any], f2: Tuple[int, Any], c: Any, s: Any) -> None:
        # The fields written into the instance dict: a frozen dataclass's generated __init__
        # sets each through object.__setattr__ (twice the cost; the walk makes several per
        # rectangle crossed).
        d = self.__dict__
        d["f1"], d["f2"], d["c"], d["s"] = f1, f2, c, s

    def contact(self, i: int) -> Tuple[int, Any]:
        return self.f1 if i == 0 else self.f2


@dataclass
class Segment:
    """One traversed piece of the contour inside one rectangle."""

    j: int
    k: int
    kind: str  # "arc" or "line"
    direction: int
    start: ContourPoint
    end: ContourPoint
    chart: int = 0
    t_start: Any = None
    t_end: Any = None
    # line segments: u-values advance by delta * (du1, du2), delta in [0, delta_end]
    du: Tuple[Any, Any] = (0, 0)
    delta_end: Any = None


@dataclass
class ContourStance:
    """A two-finger equilibrium met on the contour (or a neutral plateau)."""

    kind: StanceKind
    features: Tuple[Tuple[str, int], Tuple[str, int]]
    point: ContourPoint
    height: Any
    role: Role
    multipliers: Tuple[Any, ...]
    t: Any = None
    chart: int = 0
    segment_index: int = -1
    slopes: Tuple[int, int] = (0, 0)
    feasible: bool = True
    notes: List[str] = field(default_factory=list)

    @property
    def is_saddle(self) -> bool:
        """A feasible equilibrium that is not a strict minimum along the contour (a barrier)."""
        return self.feasible and self.role in (Role.MAX, Role.DEGENERATE)

    @property
    def is_basket(self) -> bool:
        return self.feasible and self.role is Role.MIN


@dataclass
class Trace:
    """The contour walked from one basket in one direction up to a barrier (or closure)."""

    label: str
    segments: List[Segment] = field(default_factory=list)
    passed: List[ContourStance] = field(default_factory=list)
    stop: Optional[ContourStance] = None
    closed: bool = False
    notes: List[str] = field(default_factory=list)


def _rotation_from_t(chart: int, t: Any) -> Tuple[Any, Any]:
    m = 1 + t * t
    cphi = (1 - t * t) / m
    sphi = (2 * t) / m
    cq, sq = QUARTER[chart]
    return (cq * cphi - sq * sphi, sq * cphi + cq * sphi)


def _t_from_rotation(chart: int, c: Any, s: Any) -> Any:
    cp, sp = quarter_inverse_apply(chart, (c, s))
    t = sp / (1 + cp)
    if type(t) is Ball and type(c) is Ball and type(s) is Ball and c.d is not None and s.d is not None:
        # The parameter's double ball from the rotation's (every contour point on the fast path
        # has them), rather than from the arb enclosure: the next rectangle's filters read it.
        cd, sd = quarter_inverse_apply(chart, (c.d, s.d)) if chart == 0 else _quarter_dballs(chart, c.d, s.d)
        td = dquot(sd, dadd(_D_ONE, cd))
        if td is not None:
            t.d = td
    return t


_D_ONE = (1.0, 0.0)


def _same_value(x: Ball) -> Ball:
    """``x`` again as a fresh ball (``x + 0``: the same enclosure and exact value) without its root
    data: ``x.root`` says that ``x`` is a root of *its* exit polynomial, which the next arc's filters
    would read as a possible exact zero of theirs."""
    y = x + 0
    y.d = x.d
    return y


def _quarter_dballs(q: int, x, y):
    """:func:`~exactgrasp.contact.arc.quarter_inverse_apply` on double balls (negation is exact)."""
    if q == 1:
        return y, (-x[0], x[1])
    if q == 2:
        return (-x[0], x[1]), (-y[0], y[1])
    return (-y[0], y[1]), x


class ContourTracer:
    """Follows the sigma0-contour of one grasp; see the module docstring.

    Parameters
    ----------
    polygon : Polygon
        The boundary finger 1 touches (body frame).
    com : vector
        Centre of mass (body frame = world frame at the grasp pose).
    x1, x2 : vectors
        The fixed finger points (world).
    polygon2 : Polygon, optional
        The boundary finger 2 touches, when it differs (disc fingers of unequal radii);
        default ``polygon``.  Rectangle ``(j, k)`` is finger 1 on edge ``j`` of ``P`` and
        finger 2 on edge ``k`` of ``P2``.
    """

    def __init__(self, polygon: Polygon, com: Vec, x1: Vec, x2: Vec, polygon2: Optional[Polygon] = None) -> None:
        self.P = polygon
        self.P2 = polygon if polygon2 is None else polygon2
        self.b = com
        self.x1 = x1
        self.x2 = x2
        self.w = sub(x1, x2)
        self.sigma2 = norm2(self.w)
        self._arcs: Dict[Tuple[int, int], ArcPolynomials] = {}
        self._linear: Dict[Tuple[int, int], bool] = {}
        self.max_segments = 8 * polygon.n * self.P2.n + 32
        self._dcols: Dict[Tuple[int, int, str], Any] = {}  # double-ball wrench columns (filters)
        self._drects: Dict[Tuple[int, int], _RectDoubles] = {}  # double balls of the arcs (filters)
        self._exit_memo: Optional[Tuple[ContourPoint, int, Ball]] = None  # the walk's last arc exit

    def __getstate__(self):
        # The per-rectangle double balls are a filter cache, rebuilt on demand: results that
        # carry the tracer (DepthResult.tracer) travel without them.
        state = dict(self.__dict__)
        state["_drects"] = {}
        state["_exit_memo"] = None
        return state

    def polygon_of(self, finger: int) -> Polygon:
        """The boundary finger ``finger`` (0 or 1) touches."""
        return self.P if finger == 0 else self.P2

    # -- rectangles ------------------------------------------------------------------
    def is_linear(self, j: int, k: int) -> bool:
        key = (j, k)
        lin = self._linear.get(key)
        if lin is None:
            lin = self._linear[key] = cross(self.P2.edge_vector(k), self.P.edge_vector(j)) == 0
        return lin

    def chart_for(self, j: int, k: int) -> int:
        """A quarter-turn chart whose singular orientation the rectangle's contour avoids.

        Exact: chart ``q`` is singular at ``theta = q pi/2 + pi`` where
        ``p1 - p2 = -R0^T w``; it is usable iff that vector is outside the
        parallelogram of differences of points of the two edges.  The
        admissible orientations of one rectangle span less than ``pi``, so
        at least two charts are always usable.
        """
        Pj, Vj = self.P.vertex(j), self.P.edge_vector(j)
        Pk, Vk = self.P2.vertex(k), self.P2.edge_vector(k)
        D = cross(Vk, Vj)
        dx, dy = Pj[0] - Pk[0], Pj[1] - Pk[1]
        lo, hi = (0, D) if D > 0 else (D, 0)
        for q in (0, 1, 3, 2):
            x = quarter_inverse_apply(q, self.w)
            y0, y1 = -x[0] - dx, -x[1] - dy
            # a = cross(y, -V_k) / D and b = cross(V_j, y) / D in [0, 1], compared without dividing.
            aD = y1 * Vk[0] - y0 * Vk[1]
            bD = Vj[0] * y1 - Vj[1] * y0
            if not (lo <= aD <= hi and lo <= bD <= hi):
                return q
        raise AssertionError("no usable chart")  # impossible: see docstring

    def arc(self, j: int, k: int) -> ArcPolynomials:
        key = (j, k)
        a = self._arcs.get(key)
        if a is None:
            q = self.chart_for(j, k)
            a = arc_polynomials(self.P.vertex(j), self.P.edge_vector(j), self.P2.vertex(k),
                                self.P2.edge_vector(k), self.w, self.b, self.x1[1], q, j, k)
            self._arcs[key] = a
        return a

    def doubles(self, a: ArcPolynomials) -> "_RectDoubles":
        """The double balls of arc ``a``'s polynomials, converted once per rectangle (filters)."""
        got = self._drects.get((a.j, a.k))
        if got is None or got.a is not a:
            got = self._drects[(a.j, a.k)] = _RectDoubles(a)
        return got

    # -- points ----------------------------------------------------------------------
    def height(self, pt: ContourPoint) -> Any:
        """Centre-of-mass height ``x1_y + (R (b - p1))_y`` at a contour point."""
        j, u = pt.f1
        p1 = self.P.point(j, u)
        rel = sub(self.b, p1)
        return self.x1[1] + pt.s * rel[0] + pt.c * rel[1]

    def point_on_arc(self, a: ArcPolynomials, t: Any, leaving=()) -> ContourPoint:
        """The contour point at parameter ``t``; a finger in ``leaving`` (``(finger, value)``
        pairs: it reaches ``u = value`` at ``t``) gets that exact value, not computed."""
        known = dict(leaving)
        if type(t) is Ball:
            got = self._point_doubles(a, t, known)
            if got is not None:
                return got
        den = pscale(a.D, M_POLY)
        u1 = Rational(known[0]) if 0 in known else ratfun_at(a.N1, den, t)
        u2 = Rational(known[1]) if 1 in known else ratfun_at(a.N2, den, t)
        c, s = _rotation_from_t(a.chart, t) if not _is_alg(t) else (
            ratfun_at(_c_num(a.chart), M_POLY, t), ratfun_at(_s_num(a.chart), M_POLY, t))
        return ContourPoint((a.j, u1), (a.k, u2), c, s)

    def _point_doubles(self, a: ArcPolynomials, t: Ball, known) -> Optional[ContourPoint]:
        """:meth:`point_on_arc` at a ball parameter from the arc's cached double-ball
        coefficients: the same balls' recipes (``ratfun`` on the same exact lists), or
        ``None`` when a denominator is not bounded away from zero on doubles."""
        (N1, N2, den, cn, sn), (dN1, dN2, dden, dcn, dsn) = self.doubles(a).points
        if not (dN1 and dN2 and dden):  # no double balls, or an identically zero numerator
            return None
        u1 = Rational(known[0]) if 0 in known else ratfun_ball_doubles(N1, den, dN1, dden, t)
        u2 = Rational(known[1]) if 1 in known else ratfun_ball_doubles(N2, den, dN2, dden, t)
        tb = double_ball(t)
        if tb is None:
            return None
        mt = dpoly(_D_M_POLY, tb[0], tb[1])  # m(t), the denominator of both c and s
        c = ratfun_ball_doubles(cn, M_POLY, dcn, _D_M_POLY, t, mt)
        s = ratfun_ball_doubles(sn, M_POLY, dsn, _D_M_POLY, t, mt)
        if u1 is None or u2 is None or c is None or s is None:
            return None
        return ContourPoint((a.j, u1), (a.k, u2), c, s)

    def _options(self, contact: Tuple[int, Any], finger: int) -> List[Tuple[int, Any]]:
        """The rectangle coordinates a contact can take: a vertex is the end of two edges."""
        e, u = contact
        n = self.polygon_of(finger).n
        if _is_value(u, 0):
            return [(e % n, Rational(0)), ((e - 1) % n, Rational(1))]
        if _is_value(u, 1):
            return [((e + 1) % n, Rational(0)), (e % n, Rational(1))]
        return [(e % n, u)]

    def entries(self, pt: ContourPoint, skip: Optional[Tuple[int, int]] = None
                ) -> List[Tuple[int, int, int, Any, Tuple[Any, Any]]]:
        """Every ``(j, k, direction, t, (u1, u2))`` along which the contour leaves ``pt`` into a rectangle.

        ``skip`` names a rectangle not to try (the one the walk arrives from).
        """
        out = []
        ts: Dict[int, Any] = {}  # the point's parameter in each chart, computed once
        same = self.P2 is self.P
        for j, u1 in self._options(pt.f1, 0):
            for k, u2 in self._options(pt.f2, 1):
                # Both fingers at one point of one boundary (meaningful only on a shared polygon).
                if (same and j == k and equal(u1, u2)) or (j, k) == skip:
                    continue
                for d in (1, -1):
                    t = self._enters(j, k, d, pt, u1, u2, ts)
                    if t is not False:
                        out.append((j, k, d, t, (u1, u2)))
        return out

    def _enters(self, j: int, k: int, d: int, pt: ContourPoint, u1: Any, u2: Any, ts: Optional[Dict] = None):
        if self.is_linear(j, k):
            du = self._line_direction(j, k, d)
            for u, dv in ((u1, du[0]), (u2, du[1])):
                if u == 0 and not dv > 0:
                    return False
                if u == 1 and not dv < 0:
                    return False
            return None
        a = self.arc(j, k)
        t = None if ts is None else ts.get(a.chart)
        if t is None:
            memo = self._exit_memo
            if memo is not None and memo[0] is pt and memo[1] == a.chart:
                # The walk's exit point, in the chart of the arc it leaves: the same rotation has
                # the same parameter there (theta = q pi/2 + phi), no ball arithmetic needed.
                t = _same_value(memo[2])
            else:
                t = _t_from_rotation(a.chart, pt.c, pt.s)
            if ts is not None:
                ts[a.chart] = t
        rd = self.doubles(a) if type(t) is Ball else None
        sD = sign(a.D) if rd is None else rd.sD
        # A finger at u == 0 / 1 puts t on that bounding line: the exit polynomial vanishes there.
        for i, u in ((0, u1), (1, u2)):
            if type(u) is Ball:
                continue  # :meth:`_options` has decided it is neither 0 nor 1
            for val in (0, 1):
                if not u == val:
                    continue
                s = None if rd is None else rd.leaving_sign(i, val, t)  # the first derivative's
                side = s * d if s is not None else sign_beside(a.exit_polynomial(i, val), t, d, vanishes=True)
                if (side * sD <= 0) if val == 0 else (side * sD >= 0):
                    return False
        return t

    def _line_direction(self, j: int, k: int, d: int) -> Tuple[Any, Any]:
        Vj, Vk = self.P.edge_vector(j), self.P2.edge_vector(k)
        mu = dot(Vk, Vj) / norm2(Vj)
        return (d * mu, Rational(d))

    # -- stepping --------------------------------------------------------------------
    def step_arc(self, j: int, k: int, d: int, t_in: Any, start: ContourPoint):
        """Follow the arc of ``R_jk`` from ``t_in`` in direction ``d`` to its exit.

        Returns ``(t_exit, exiting_fingers, touches, stationary)`` where
        ``touches`` are tangencies to a bounding line strictly inside and
        ``stationary`` the real roots of ``Q`` strictly between entry and exit.
        """
        a = self.arc(j, k)
        fast = _double_exit(self.doubles(a), d, t_in, start) if t_in is not None and current().builds_balls \
            else None
        if fast is not None:
            t_exit, leaving = fast
            touches: List[Tuple[Any, int, int]] = []
            return a, t_exit, leaving, touches, self._stationary_between(a, d, t_in, t_exit)
        exits: List[Tuple[Any, int, int]] = []
        touches = []
        for i in (0, 1):
            for val in (0, 1):
                roots = quadratic_roots(a.exit_polynomial(i, val))
                at_entry = start.contact(i)[1] == val and t_in is not None
                for r, mult in roots:
                    if at_entry and _is_entry_root(r, t_in, roots):
                        continue
                    if compare(r, t_in) * d <= 0:
                        continue
                    (touches if mult == 2 else exits).append((r, i, val))
        if not exits:
            raise DegenerateContourError(f"the contour in rectangle ({j}, {k}) has no exit", j=j, k=k)
        first = exits[0][0]
        for r, _, _ in exits[1:]:
            if compare(r, first) * d < 0:
                first = r
        t_exit = first
        leaving = sorted({(i, val) for r, i, val in exits if equal(r, t_exit)})
        touches = [(r, i, val) for r, i, val in touches if compare(r, t_exit) * d < 0]
        return a, t_exit, leaving, touches, self._stationary_between(a, d, t_in, t_exit)

    def _stationary_between(self, a: ArcPolynomials, d: int, t_in: Any, t_exit: Any) -> List[Any]:
        """The real roots of ``Q`` strictly between entry and exit, in the order of travel."""
        stationary = []
        lo, hi = (t_in, t_exit) if d > 0 else (t_exit, t_in)
        if t_in is not None and current().builds_balls:
            rd = self.doubles(a)
            if rd.no_root_on_hull(lo, hi):
                return []
            got = real_roots_between_doubles(a.Q, lo, hi, rd.dQ)
            if got is not None:
                return got[::-1] if d < 0 else got
        # Most arcs have no stationary point: a certified interval evaluation of Q over the
        # arc says so without isolating Q's roots (t_in is None only at the contour's start).
        if trim(a.Q) and (t_in is None or not no_root_between(a.Q, lo, hi)):
            for r in real_roots(a.Q):
                if compare(r, lo) > 0 and compare(r, hi) < 0:
                    stationary.append(r)
            if d < 0:
                stationary.reverse()
        return stationary

    def slope_after(self, a: ArcPolynomials, t: Any, d: int) -> int:
        """Sign of d(height)/d(travel) just after ``t`` moving in direction ``d``."""
        if type(t) is Ball:
            rd = self.doubles(a)
            s = rd.q_sign(t)
            if s is not None:  # Q(t) != 0: the height is monotone through t
                return d * rd.sD * s
        return d * sign(a.D) * sign_beside(a.Q, t, d)

    def slope_before(self, a: ArcPolynomials, t: Any, d: int) -> int:
        """Sign of d(height)/d(travel) just before arriving at ``t`` in direction ``d``."""
        if type(t) is Ball:
            rd = self.doubles(a)
            hull = rd.hull
            if hull is not None and (hull[0] is t or hull[1] is t):
                # The arc's stationary-point search certified Q != 0 over the hull of its entry
                # and exit, of this sign: the height is monotone up to its end.
                return d * rd.sD * hull[2]
            s = rd.q_sign(t)
            if s is not None:
                return d * rd.sD * s
        return d * sign(a.D) * sign_beside(a.Q, t, -d)

    # -- equilibrium at a point with a vertex contact --------------------------------
    def vertex_equilibrium(self, pt: ContourPoint) -> Optional[List[Any]]:
        """Feasible multipliers for the point's contacts (vertex cones), or ``None``."""
        verdict = self._doubles_verdict(pt) if type(pt.c) is Ball else None
        if verdict is True:
            return None
        cols = []
        for P, (e, u) in ((self.P, pt.f1), (self.P2, pt.f2)):
            if u == 0 or u == 1:
                v = e if u == 0 else e + 1
                V = P.vertex(v)
                cols.append(contact_wrench(V, P.inward_normal(v - 1), self.b))
                cols.append(contact_wrench(V, P.inward_normal(v), self.b))
            else:
                cols.append(contact_wrench(P.point(e, u), P.inward_normal(e), self.b))
        zero = 0 * pt.c
        target = (pt.s, pt.c, zero)
        # Most vertex crossings cannot balance gravity; on balls the enclosures usually show it
        # (not asked when the double balls have shown the opposite).
        if verdict is None and type(pt.c) is Ball and certainly_infeasible(cols, target):
            return None
        return solve_multipliers(cols, target)

    def _doubles_verdict(self, pt: ContourPoint) -> Optional[bool]:
        """:meth:`vertex_equilibrium`'s filter in double balls (no ball is built): ``True`` -- no
        compressive multipliers balance gravity; ``False`` -- Cramer's solution is certainly
        non-negative; ``None`` -- not decided here.

        A vertex contact's two columns and an edge contact's ``(n, A + u B)`` (``A, B`` the
        exact moments of the edge's start and direction) are exact rationals up to ``u``; a
        point with one vertex contact has three columns, where Cramer decides."""
        cols = []
        for f, (e, u) in enumerate((pt.f1, pt.f2)):
            at0 = _is_value(u, 0)
            if at0 or _is_value(u, 1):
                got = self._dvertex_cols(f, e if at0 else e + 1)
                if got is None:
                    return None
                cols.extend(got)
            else:
                ub = double_ball(u)
                got = self._dedge_col(f, e)
                if ub is None or got is None:
                    return None
                nx, ny, A, B = got
                cols.append((nx, ny, dadd(A, dmul(ub, B))))
        if len(cols) != 3:
            return None
        s, c = double_ball(pt.s), double_ball(pt.c)
        if s is None or c is None:
            return None
        target = (s, c, (0.0, 0.0))
        if certainly_infeasible_doubles(cols, target):
            return True
        return False if certainly_feasible_doubles(cols, target) else None

    def _dvertex_cols(self, f: int, v: int):
        P = self.P if f == 0 else self.P2
        key = (f, v % P.n, "v")
        got = self._dcols.get(key, False)
        if got is False:
            # contact_wrench(V, n, b)'s moment cross(V - b, n) for both normals, V - b formed once
            # (a vertex is new at nearly every crossing of a long walk).
            V, b = P.vertex(v), self.b
            rx, ry = V[0] - b[0], V[1] - b[1]
            got = []
            for e in (v - 1, v):
                nrm = P.inward_normal(e)
                dn = self._dnormal(f, e, nrm)
                w = dq(rx * nrm[1] - ry * nrm[0])  # the moment; the force is the normal
                if dn is None or w is None:
                    got = None
                    break
                got.append((dn[0], dn[1], w))
            self._dcols[key] = got
        return got

    def _dnormal(self, f: int, e: int, nrm):
        """The double balls of edge ``e``'s inward normal (each normal serves two vertices and its edge)."""
        key = (f, e % self.polygon_of(f).n, "n")
        got = self._dcols.get(key, False)
        if got is False:
            x, y = dq(nrm[0]), dq(nrm[1])
            got = self._dcols[key] = None if x is None or y is None else (x, y)
        return got

    def _dedge_col(self, f: int, e: int):
        key = (f, e % self.polygon_of(f).n, "e")
        got = self._dcols.get(key, False)
        if got is False:
            P = self.polygon_of(f)
            nrm = P.inward_normal(e)
            dn = self._dnormal(f, e, nrm)
            vals = [None, None] if dn is None else list(dn)
            vals += [dq(cross(sub(P.vertex(e), self.b), nrm)), dq(cross(P.edge_vector(e), nrm))]
            got = self._dcols[key] = None if None in vals else tuple(vals)
        return got

    def features_of(self, pt: ContourPoint) -> Tuple[Tuple[str, int], Tuple[str, int]]:
        out = []
        for n, (e, u) in ((self.P.n, pt.f1), (self.P2.n, pt.f2)):
            if _is_value(u, 0):
                out.append(("vertex", e % n))
            elif _is_value(u, 1):
                out.append(("vertex", (e + 1) % n))
            else:
                out.append(("edge", e % n))
        return tuple(out)

    def kind_of(self, feats) -> StanceKind:
        return StanceKind.of(*feats)

    # -- the walk -------------------------------------------------------------------
    def walk(self, j: int, k: int, d: int, t_in: Any, start: ContourPoint, origin: ContourPoint,
             origin_interior: Optional[Tuple[int, int, Any]] = None):
        """Walk the contour from ``start`` into rectangle ``(j, k)`` in direction ``d``.

        A generator of ``("segment", Segment)`` and ``("event", ContourStance)``
        items in the order met.  Segments are split at events, so the items
        between two events describe exactly the contour piece between them.
        Events are the stationary points of the height inside arcs (feasible
        or not: ``feasible`` says whether compressive multipliers hold the
        stance), vertex contacts (crossings and touches) where the vertex
        cone balances gravity or where the height has a kink minimum, and
        neutral plateaus.  The walk ends when it returns to ``origin``.
        """
        pt = start
        cur = (j, k, d, t_in)
        count = 0
        while True:
            count += 1
            if count > self.max_segments:
                raise DegenerateContourError("contour tracing did not terminate", segments=count)
            j, k, d, t_in = cur
            if self.is_linear(j, k):
                seg, plateau, exit_pt, _ = self._walk_line(j, k, d, pt, count)
                yield ("segment", seg)
                if plateau is not None:
                    yield ("event", plateau)
                prev_end_slope = self._line_slope(j, seg.du, pt)
            else:
                a, t_exit, leaving, touches, stationary = self.step_arc(j, k, d, t_in, pt)
                t_stop = t_exit
                closing = False
                if origin_interior is not None and (j, k) == origin_interior[:2] and count > 1:
                    t0 = origin_interior[2]
                    if compare(t0, t_in) * d > 0 and compare(t0, t_exit) * d <= 0:
                        t_stop, closing = t0, True
                events: List[Tuple[Any, str, Any]] = [(r, "stat", None) for r in stationary
                                                      if compare(r, t_stop) * d < 0]
                events += [(r, "touch", (i, val)) for r, i, val in touches if compare(r, t_stop) * d < 0]
                events.sort(key=lambda ev: OrderKey(ev[0], d))
                t_prev, p_prev = t_in, pt
                for r, what, info in events:
                    if what == "stat":
                        st = self._stationary_stance(a, r, count)
                    else:
                        tpt = self.point_on_arc(a, r)
                        st = self._vertex_stance(tpt, self.slope_before(a, r, d), self.slope_after(a, r, d), count)
                        if st is not None:
                            st.t, st.chart = r, a.chart
                    if st is None:
                        continue
                    yield ("segment", Segment(j, k, "arc", d, p_prev, st.point, a.chart, t_prev, r))
                    yield ("event", st)
                    t_prev, p_prev = r, st.point
                if closing:
                    yield ("segment", Segment(j, k, "arc", d, p_prev, origin, a.chart, t_prev, t_stop))
                    return
                exit_pt = self.point_on_arc(a, t_exit, leaving)
                self._exit_memo = (exit_pt, a.chart, t_exit) if type(t_exit) is Ball else None
                yield ("segment", Segment(j, k, "arc", d, p_prev, exit_pt, a.chart, t_prev, t_exit))
                prev_end_slope = self.slope_before(a, t_exit, d)
            if origin_interior is None and self._same_point(exit_pt, origin):
                return
            # The rectangle just left is not tried: backwards is where the walk came from,
            # and forwards it ends here (its exit is a simple root of an exit polynomial).
            entries = self.entries(exit_pt, skip=(j, k))
            if not entries:
                raise DegenerateContourError(
                    "the contour ends at a point of a bounding line: sigma0 equals a critical value of sigma",
                    point=exit_pt)
            nj, nk, nd, nt, (u1, u2) = entries[0]
            nxt = ContourPoint((nj, u1), (nk, u2), exit_pt.c, exit_pt.s)
            slope_out = self._start_slope(nj, nk, nd, nt, nxt)
            st = self._vertex_stance(exit_pt, prev_end_slope, slope_out, count)
            if st is not None:
                if len(entries) > 1:
                    st.notes.append(f"branch point: the level set continues in {len(entries)} ways")
                yield ("event", st)
            elif len(entries) > 1:
                raise DegenerateContourError(
                    f"the sigma0-contour branches at a vertex contact ({len(entries)} continuations): "
                    "sigma0 equals a critical value of sigma there", point=exit_pt)
            pt = nxt
            cur = (nj, nk, nd, nt)

    def _same_point(self, p: ContourPoint, q: ContourPoint) -> bool:
        def norm(c, n):
            e, u = c
            if _is_value(u, 1):
                return ((e + 1) % n, 0)
            return (e % n, u)

        n1, n2 = self.P.n, self.P2.n
        a1, a2, b1, b2 = norm(p.f1, n1), norm(p.f2, n2), norm(q.f1, n1), norm(q.f2, n2)
        return a1[0] == b1[0] and a2[0] == b2[0] and equal(a1[1], b1[1]) and equal(a2[1], b2[1])

    def _start_slope(self, j: int, k: int, d: int, t: Any, pt: ContourPoint) -> int:
        if self.is_linear(j, k):
            du = self._line_direction(j, k, d)
            return self._line_slope(j, du, pt)
        return self.slope_after(self.arc(j, k), t, d)

    def _line_slope(self, j: int, du: Tuple[Any, Any], pt: ContourPoint) -> int:
        Vj = self.P.edge_vector(j)
        # h = x1_y + g.(b - P_j - u1 V_j), g = (s, c): dh/d(delta) = -(g.V_j) du1
        return -sign(pt.s * Vj[0] + pt.c * Vj[1]) * sign(du[0])

    def _walk_line(self, j: int, k: int, d: int, pt: ContourPoint, idx: int):
        du = self._line_direction(j, k, d)
        u1, u2 = pt.f1[1], pt.f2[1]
        limits = []
        for i, (u, dv) in enumerate(((u1, du[0]), (u2, du[1]))):
            target = 1 if dv > 0 else 0
            limits.append(((target - u) / dv, i, target))
        delta = limits[0][0] if compare(limits[0][0], limits[1][0]) <= 0 else limits[1][0]
        leaving = [(i, tv) for dl, i, tv in limits if equal(dl, delta)]
        new = [u1 + delta * du[0], u2 + delta * du[1]]
        for i, tv in leaving:
            new[i] = Rational(tv)
        exit_pt = ContourPoint((j, new[0]), (k, new[1]), pt.c, pt.s)
        seg = Segment(j, k, "line", d, pt, exit_pt, du=du, delta_end=delta)
        slope = self._line_slope(j, du, pt)
        stop = None
        if slope == 0:
            mid = ContourPoint((j, u1 + delta * du[0] / 2), (k, u2 + delta * du[1] / 2), pt.c, pt.s)
            lam = self.vertex_equilibrium(mid)
            if lam is not None:
                stop = ContourStance(StanceKind.DEGENERATE, (("edge", j), ("edge", k)), mid, self.height(mid),
                                     Role.DEGENERATE, tuple(lam), segment_index=idx)
            else:
                # A level stretch that no compressive forces hold: the part leaves the
                # two-finger stratum here (recorded like a minimum that cannot hold).
                stop = ContourStance(StanceKind.DEGENERATE, (("edge", j), ("edge", k)), mid, self.height(mid),
                                     Role.MIN, (), segment_index=idx, feasible=False)
        return seg, stop, exit_pt, slope

    def _stationary_stance(self, a: ArcPolynomials, r: Any, idx: int) -> Optional[ContourStance]:
        sDn = sign(a.Dn)
        s1 = poly_sign_at(a.L1, r) * sDn
        s2 = poly_sign_at(a.L2, r) * sDn
        # A stationary point that no compressive forces hold is not an
        # equilibrium; it is kept (feasible=False) because a minimum of that
        # kind is where the part leaves the two-finger stratum.
        feasible = s1 >= 0 and s2 >= 0
        k, s = vanishing_order(a.Q, r)
        if k % 2 == 0:
            role = Role.DEGENERATE  # an inflection of the height along the contour
        else:
            role = Role.MAX if s * sign(a.D) < 0 else Role.MIN
        pt = self.point_on_arc(a, r)
        den = pmul(M_POLY, pscale(a.Dn, [1]))
        lam = (ratfun_at(a.L1, den, r), ratfun_at(a.L2, den, r))
        h = a.x1_y + ratfun_at(a.H, pscale(a.D, pmul(M_POLY, M_POLY)), r)
        slopes = (1, -1) if role is Role.MAX else ((-1, 1) if role is Role.MIN else (0, 0))
        return ContourStance(StanceKind.EDGE_EDGE, (("edge", a.j), ("edge", a.k)), pt, h, role, lam, r, a.chart,
                             idx, slopes, feasible)

    def _vertex_stance(self, pt: ContourPoint, slope_in: int, slope_out: int, idx: int) -> Optional[ContourStance]:
        lam = self.vertex_equilibrium(pt)
        if lam is None:
            if slope_in * slope_out < 0:
                # A kink extremum of the height that the vertex cone cannot hold:
                # kept so the walk knows the highest point it passed and where
                # the part leaves the two-finger stratum.
                feats = self.features_of(pt)
                return ContourStance(self.kind_of(feats), feats, pt, self.height(pt),
                                     Role.MIN if slope_in < 0 else Role.MAX, (), segment_index=idx,
                                     slopes=(slope_in, slope_out), feasible=False)
            return None
        if slope_in > 0 and slope_out < 0:
            role = Role.MAX
        elif slope_in < 0 and slope_out > 0:
            role = Role.MIN
        else:
            role = Role.DEGENERATE
        feats = self.features_of(pt)
        return ContourStance(self.kind_of(feats), feats, pt, self.height(pt), role, tuple(lam),
                             segment_index=idx, slopes=(slope_in, slope_out))


def _double_exit(rd: "_RectDoubles", d: int, t_in: Any, start: ContourPoint):
    """The exit search of :meth:`ContourTracer.step_arc` in double balls, or ``None`` (undecided).

    The four exit quadratics ``N_i - val D m`` have exact rational coefficients and (when they
    matter here) irrational roots: their double balls (:meth:`_RectDoubles.exits`, computed once
    per rectangle) are compared with the entry's.  The result is the general search's -- the
    same first exit, the same exact root as its ball's shadow -- whenever every comparison is
    certified: the entry root (a root of its polynomial by construction) is the only root whose
    ball meets the entry's, every other root is certainly before or after the entry, and the
    first exit is certainly before every other exit (so it is a single finger's, no corner, and
    no root is a double one: a touch).  Anything else -- a double or rational root, a degree
    drop, an overlap -- returns ``None`` and the exact-tie handling of the general search runs.
    Only the first exit's ball is built.
    """
    exits = rd.exits()
    if exits is None:
        return None
    tb = double_ball(t_in)
    if tb is None:
        return None
    best = None
    others = []
    for i, val, cs, rs in exits:
        if rs is None:
            continue  # no real root
        entry = None
        if _is_value(start.contact(i)[1], val):
            meets = [x for x in (0, 1) if dcmp(rs[x], tb) is None]
            if len(meets) != 1:
                return None
            entry = meets[0]
        for x in (0, 1):
            if x == entry:
                continue
            side = dcmp(rs[x], tb)
            if side is None:
                return None
            if side * d <= 0:
                continue
            cand = (rs[x], x, cs, i, val, rs)
            if best is None:
                best = cand
                continue
            order = dcmp(cand[0], best[0])
            if order is None:
                return None
            if order * d < 0:
                others.append(best)
                best = cand
            else:
                others.append(cand)
    if best is None:
        return None
    for o in others:  # the first exit lies certainly before every other one
        order = dcmp(o[0], best[0])
        if order is None or order * d <= 0:
            return None
    rb, x, cs, i, val, rs = best
    wide = (rb[0], 2 * rb[1])
    other = rs[1 - x]
    iso = dcmp((other[0], 2 * other[1]), wide) is not None
    return quadratic_root_ball(list(cs), x, rb, iso), [(i, val)]


_D0 = (0.0, 0.0)
_BIG = 2.0 ** 1000


def _is_value(u: Any, v: int) -> bool:
    """``u == v`` for ``v`` in (0, 1): a ball's own double ball first, as :meth:`Ball._cmp` decides
    (``dcmp`` against ``dq(v)``, inlined: the walk asks this of every contact)."""
    if type(u) is Ball:
        db = u.d
        if db is not None:
            m, r = db
            dlt = m - v
            e = ((r + (_U2 if v else 0.0)) + abs(dlt) * _U2) * _INFLATE + _TINY
            if dlt > e or dlt < -e:
                active_stats().certified += 1
                return False
    return u == v


class _RectDoubles:
    """The double balls (:mod:`exactgrasp.numbers._dball`) of one rectangle's exact arc
    polynomials, each coefficient converted once for the walk's filters on that rectangle
    (entry tests, exit search, slopes, stationary points, contour points).

    They are the double balls the generic filters (:func:`~exactgrasp.numbers.ball.poly_sign_filter`,
    :func:`~exactgrasp.numbers.ball.real_roots_between_doubles`,
    :func:`~exactgrasp.numbers.ball.quadratic_root_dballs`) compute from the same exact
    coefficients, so every predicate is decided the same way (and counted the same way); an
    undecided one returns ``None`` and the caller takes the general code.  Only exact rational
    arcs have the filters (``ok``).

    ``quads[i][val]``: the exit quadratic ``N_i - val D m`` (finger ``i`` at ``u = val``) as exact
    coefficients ``(c, b, q2)`` and their double balls, or ``quads[i] = None`` (``N_i`` of degree
    below 2: the general code).  ``points``: :meth:`ContourTracer.point_on_arc`'s exact lists
    and their double balls.
    """

    __slots__ = ("a", "ok", "sD", "Qt", "dQ", "quads", "points", "lead", "_exits", "hull")

    def __init__(self, a: ArcPolynomials) -> None:
        self.a = a
        D = a.D
        self.ok = type(D) is _MPQ and _rational(a.N1) and _rational(a.N2) and _rational(a.Q)
        self.sD = ((D > 0) - (D < 0)) if self.ok else sign(D)
        self.Qt = trim(a.Q)
        dQ = _dcoeffs(self.Qt) if self.ok and len(self.Qt) > 1 else None
        self.dQ = None if dQ is None else (dQ, None)  # the derivative's: when a root search needs them
        dN1, dN2, dD = (_dcoeffs(a.N1), _dcoeffs(a.N2), dq(D)) if self.ok else (None, None, None)
        den = [D, 0, D]  # D m(t)
        self.points = ((a.N1, a.N2, den, _C_NUM[a.chart], _S_NUM[a.chart]),
                       (dN1, dN2, None if dD is None else [dD, _D0, dD], _D_C_NUM[a.chart], _D_S_NUM[a.chart]))
        quads = []
        for N, dN in ((a.N1, dN1), (a.N2, dN2)):
            if not self.ok or len(N) != 3 or dN is None:
                quads.append(None)
                continue
            c1, q21 = N[0] - D, N[2] - D
            quads.append(((N[0], N[1], N[2], dN[0], dN[1], dN[2]), (c1, N[1], q21, dq(c1), dN[1], dq(q21))))
        self.quads = quads
        self.lead = None  # the last certified leaving_sign: (t, finger, value, sign)
        self._exits = False
        self.hull = None  # the last no_root_on_hull that decided: (lo, hi, sign of Q over their hull)

    def leaving_sign(self, i: int, val: int, t: Ball) -> Optional[int]:
        """The sign of the derivative of the exit quadratic ``N_i - val D m`` at the ball ``t``
        (where the quadratic vanishes: finger ``i`` is at ``u = val``), or ``None``: as
        :func:`~exactgrasp.numbers.kernel.poly_sign_at` on the exact derivative decides it."""
        if t.root is not None:
            return None
        memo = self.lead
        if memo is not None and memo[0] is t and memo[1] == i and memo[2] == val:
            # The same test for the other direction (entries tries both): the same decision.
            active_stats().certified += 1
            return memo[3]
        qs = self.quads[i]
        if qs is None:
            return None
        c, b, q2, dc, db, dq2 = qs[val]
        # dq(2 q2) is (2 m, 2 r): doubling commutes with the conversion's rounding.
        if q2 == 0 or db is None or dq2 is None or not abs(2 * dq2[0]) <= _BIG:
            return None
        tb = double_ball(t)
        if tb is None:
            return None
        m, r = dpoly([db, (2 * dq2[0], 2 * dq2[1])], tb[0], tb[1])
        s = 1 if m > r else (-1 if m < -r else None)
        if s is not None:
            active_stats().certified += 1
            self.lead = (t, i, val, s)
        return s

    def q_sign(self, t: Ball) -> Optional[int]:
        """The sign of ``Q(t)`` for a ball ``t`` when its double ball decides it (as
        :func:`~exactgrasp.numbers.kernel.poly_sign_at`), else ``None``."""
        dQ = self.dQ
        if dQ is None:
            return None
        root = t.root
        if root is not None and len(root[0]) == len(self.Qt):
            return None  # maybe Q at its own root: poly_sign_at's test
        tb = double_ball(t)
        if tb is None:
            return None
        m, r = dpoly(dQ[0], tb[0], tb[1])
        s = 1 if m > r else (-1 if m < -r else None)
        if s is not None:
            active_stats().certified += 1
        return s

    def no_root_on_hull(self, lo: Any, hi: Any) -> bool:
        """Whether ``Q``'s double-ball enclosure over the hull of two ball ends excludes zero:
        the first step of :func:`~exactgrasp.numbers.ball.real_roots_between_doubles` (the same
        hull, the same evaluation, counted the same way), which decides most arcs (no stationary
        point) without its set-up; ``False`` when it does not decide or does not apply."""
        dQ = self.dQ
        if dQ is None or type(lo) is not Ball or type(hi) is not Ball:
            return False
        a, b = double_ball(lo), double_ball(hi)
        if a is None or b is None:
            return False
        hull = dball_hull(a, b)
        if hull is None:
            return False
        left, right = hull
        m = 0.5 * (left + right)
        r = (0.5 * (right - left) + 2 * max(abs(left), abs(right)) * _U2 + _TINY) * 1.0000001
        pm, pr = dpoly(dQ[0], m, r)
        if pm > pr or pm < -pr:
            active_stats().certified += 1
            self.hull = (lo, hi, 1 if pm > 0 else -1)
            return True
        return False

    def exits(self):
        """``[(finger, value, (c, b, q2), root double balls or None), ...]`` for the four exit
        quadratics (``None`` entry: no real root), or ``None`` when one has a degree below 2, a
        zero constant term, a double or rational root, or roots without separated double balls
        (the general search decides those exactly)."""
        if self._exits is False:
            self._exits = self._make_exits()
        return self._exits

    def _make_exits(self):
        out = []
        for i, qs in enumerate(self.quads):
            if qs is None:
                return None
            for val in (0, 1):
                c, b, q2, dc, db, dq2 = qs[val]
                if q2 == 0 or c == 0:
                    return None
                disc = b * b - 4 * q2 * c
                if disc < 0:
                    out.append((i, val, None, None))
                    continue
                if disc == 0 or _square(disc):
                    return None
                rs = quadratic_root_dballs_of(dq2, db, dc, dq(disc))
                if rs is None or dcmp(rs[0], rs[1]) != -1:
                    return None
                out.append((i, val, (c, b, q2), rs))
        return out


def _rational(cs) -> bool:
    for c in cs:
        t = type(c)
        if t is not _MPQ and t is not int:
            return False
    return True


def _square(q: Any) -> bool:
    return q >= 0 and gmpy2.is_square(q.numerator) and gmpy2.is_square(q.denominator)


def _is_entry_root(r: Any, t_in: Any, roots) -> bool:
    """Whether ``r`` is the root at the entry ``t_in`` (known to be a root: the finger starts there).

    Exact numbers compare; on balls, a unique root whose enclosure meets ``t_in``
    is that root (certified: ``t_in`` is one of the roots).
    """
    if type(r) is not Ball and type(t_in) is not Ball:
        return equal(r, t_in)
    i = the_one_meeting([x for x, _ in roots], t_in)
    if i is not None:
        return roots[i][0] is r
    return equal(r, t_in)


def _is_alg(t: Any) -> bool:
    from ..numbers import Algebraic

    # Irrational parameters (and balls) go through one rational function: cheaper and exact.
    return type(t) is Ball or (isinstance(t, Algebraic) and not t.is_rational)


def _dcoeffs(cs):
    out = []
    for c in cs:
        b = dq(c)
        if b is None:
            return None
        out.append(b)
    return out


def _c_num(chart: int):
    cq, sq = QUARTER[chart]
    return trim([cq, -2 * sq, -cq])  # cq (1 - t^2) - sq (2t)


def _s_num(chart: int):
    cq, sq = QUARTER[chart]
    return trim([sq, 2 * cq, -sq])  # sq (1 - t^2) + cq (2t)


_C_NUM = [_c_num(q) for q in range(4)]
_S_NUM = [_s_num(q) for q in range(4)]
_D_C_NUM = [_dcoeffs(x) for x in _C_NUM]
_D_S_NUM = [_dcoeffs(x) for x in _S_NUM]
_D_M_POLY = _dcoeffs(M_POLY)
