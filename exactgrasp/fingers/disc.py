"""Disc fingers: the part expanded by the finger radius, as an exact rational polygon.

A disc finger of radius ``r`` centred at ``w`` is clear of the part ``B`` iff
``dist(w, B) >= r``, i.e. iff the *point* ``w`` is not in the interior of
``C = B + D_r`` (Minkowski sum with the closed disc).  So the disc-finger
problem is the point-finger problem for the c-space object ``C`` with the
point fingers at the disc centres (paper section III, "Extension to disc
fingers").  ``C`` is bounded by the edges of ``B`` moved out by ``r`` and by
circular arcs of radius ``r`` at the convex vertices.

:func:`reduce` builds a **rational** polygon ``P`` with

    B + D_(r - delta)  ⊂  P  ⊂  B + D_(r + delta),      delta = tolerance / 2,

and rational disc centres ``x_i`` on ``P``'s boundary with ``|x_i - w_i| <= eps
= tolerance / 4`` (``w_i`` the exact, generally irrational, centres):

* every edge ``j`` of ``B`` becomes the rational line ``o_j . x = kappa_j``
  (``o_j`` the outward non-unit normal, ``|o_j| = |edge|`` irrational in general):
  ``kappa_j = o_j . a_j + r Q_j`` with ``Q_j`` a rational approximation of
  ``|o_j|`` (exact when ``|o_j|`` is rational or a disc centre is given on it);
  an edge-form finger at ``p`` gets the rational centre ``x = p + s o_j`` on
  that line (``s = r Q_j / |o_j|^2``), so ``|x - w| = r |Q_j / |o_j| - 1|``;
* every arc (convex vertex ``v``, between the outward normals of its edges) is
  replaced by its circumscribed polygonal arc: tangent lines
  ``u . x = u . v + r`` at *Pythagorean* rational unit directions
  ``u = ((1 - t^2)/(1 + t^2), 2 t/(1 + t^2))``, angular steps chosen from the
  tolerance (``k`` segments per arc), plus the exact direction of a disc
  centre given at that vertex (``u = (c - v) / r``, rational), so that centre
  lies exactly on ``P``;
* at concave vertices the two offset lines meet.

``P``'s vertices are exact rational intersections.  The sandwich is
*certified* exactly after construction, with no further hypothesis: the inner
inclusion by the checks of :func:`_certify` (every edge of ``P`` at distance
``>= r - delta`` from every edge of ``B``, ``B`` inside ``P``, ``P`` simple),
the outer one by a **chain cover** (:func:`chain_cover`,
:func:`verify_chain_cover`): triangles, each with its vertices within
``r + delta`` of one edge or vertex of ``B``, whose oriented boundaries add up
exactly to ``dP - dB``; a winding-number argument then puts every point of
``P`` outside ``B`` in one of them.  ``proofs/disc_bound.md`` (Lemma 1) proves
that these checks imply the sandwich.  The engine then runs unchanged on the
point-finger scene ``(P, x)``.

What the approximation implies for the reported numbers is proved in
``proofs/disc_bound.md``: with ``eta = delta + eps`` the free configuration
space of the computed problem is sandwiched between those of the exact
problem with the disc radii ``r + eta`` and ``r - eta`` (rigorous); the exact
disc depth is never below the point-finger depth at the same contacts
(rigorous, reported as ``lower_bound``); and, under a non-degeneracy
hypothesis stated there, the reported depth and ``sigma1`` differ from the
exact ones by ``Lambda eta + O(eta^2)`` and ``2 eta + O(eta^2)`` respectively.
No unconditional two-sided bound is claimed: the exact depth is not a
continuous function of the radius in general.

Fingers of **unequal radii** ``r_1 != r_2`` see different c-space objects: finger ``i``
is a point finger against ``C_i = B + D_(r_i)``.  Each ``C_i`` with ``r_i > 0`` is
approximated and certified as above (with its own ``tau_i``, ``delta_i``, ``epsilon_i``,
``eta_i``; the centre-form contacts of finger ``i`` alone fix lines of ``P_i``), ``P_i = B``
exactly when ``r_i = 0``, and the engine runs on contact space ``dP_1 x dP_2`` (the reduced
problem's :attr:`~exactgrasp.geometry.problem.Problem.polygons`).  With equal radii ``P_2 is P_1`` and
nothing changes.

The *stability* of the grasp itself is decided exactly on ``B`` (no
approximation): Lemma II.2 with its radius term for edge contacts, and for a
disc at a convex vertex the curved-obstacle term
``lam (rho (rho + r) / r)`` (``proofs/proof_disc_vertex.py``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Dict, List, Optional, Tuple

import gmpy2

from ..errors import DiscCertificateError, EngineLimitError, InternalError, InvalidSceneError
from ..geometry.polygon import Polygon, point_segment_distance2, segment_distance2
from ..geometry.problem import Problem
from ..geometry.problem import Contact
from ..geometry.vector import Vec, cross, dot, norm2, rot90, sub
from ..mechanics.stability import Stability, Why, corner_stability, edge_stability, lemma_II2_value
from ..mechanics.wrench import UP_WRENCH, contact_wrench, solve_multipliers
from ..mechanics.kinds import StanceKind
from ..numbers import Algebraic, Rational, rational_to_text
from ..numbers.doubles import scale_exponent, scaled, to_double
from ..statics.grasp import GraspStatus, grasp_status

__all__ = ["DiscFinger", "DiscReduction", "DiscReport", "reduce", "has_discs", "disc_grasp_status",
           "default_tolerance", "exact_disc_center", "chain_cover", "verify_chain_cover",
           "lower_bound_problem", "first_order_error", "DiscCertificateError"]

DEFAULT_RELATIVE_TOLERANCE = Rational(1, 100)

#: Most vertices of a certified polygon ``P`` for ``B + D_r``: the arcs need about
#: ``2 pi / sqrt(3 tau / r)`` vertices per turn (about 4,000 at ``tau = 1e-6 r``), so a
#: tolerance far below that is refused (:class:`~exactgrasp.errors.EngineLimitError`,
#: ``limit="disc_polygon_vertices"``) instead of building a polygon no computation could use.
MAX_POLYGON_VERTICES = 50_000


def default_tolerance(r: Rational) -> Rational:
    """The tolerance used when the scene gives none: ``r / 100``."""
    return r * DEFAULT_RELATIVE_TOLERANCE


def has_discs(scene) -> bool:
    """Whether the scene has a disc finger (``r > 0``)."""
    r1, r2 = scene.finger_radius
    return r1 != 0 or r2 != 0


def _exv(v):
    return (Rational(v[0]), Rational(v[1]))


@dataclass(frozen=True)
class DiscFinger:
    """One finger's c-obstacle: the certified polygon standing for ``B + D_r``.

    Attributes
    ----------
    radius, tolerance : Rational
        ``r`` and the tolerance ``tau`` (0 and 0 for a point finger).
    delta, epsilon, eta : Rational
        Certified sandwich half-width ``B + D_(r-delta) ⊂ P ⊂ B + D_(r+delta)`` (``tau / 2``),
        bound on ``|x - w|`` between the rational centre used and the exact one (``tau / 4``),
        and ``delta + epsilon``.
    polygon : Polygon
        ``P`` (the part ``B`` itself for ``r = 0``).
    features : tuple
        Per edge of ``P``: ``("offset", j)`` (edge ``j`` of ``B`` moved out) or ``("arc", v)``
        (``("edge", j)`` for ``B`` itself).
    arc_segments : dict
        Convex vertex -> number ``k`` of segments of its polygonal arc.
    chain_cover : tuple
        The verified certificate of ``P ⊂ B + D_(r+delta)`` (:func:`chain_cover`; empty for ``B``).
    center : vector
        The rational disc centre used (on ``P``'s boundary).
    exact_center : bool
        Whether ``center`` is the exact disc centre.
    """

    radius: Rational
    tolerance: Rational
    delta: Rational
    epsilon: Rational
    eta: Rational
    polygon: Polygon
    features: Tuple[Tuple[str, int], ...]
    arc_segments: Dict[int, int]
    chain_cover: Tuple[Any, ...]
    center: Vec
    exact_center: bool


@dataclass(frozen=True)
class DiscReduction:
    """How a disc-finger scene was turned into a point-finger problem.

    Attributes
    ----------
    source : Scene
        The disc scene (part ``B``, contacts on ``B``, radii).
    fingers : (DiscFinger, DiscFinger)
        Each finger's c-obstacle (finger 2's ``polygon is`` finger 1's when the radii are equal).
    exact_status : GraspStatus
        The grasp status decided exactly on ``B`` (Lemma II.2 with the radius terms).
    approx_status : GraspStatus
        The grasp status of the point-finger problem on the polygons.

    The scalar views ``radius``, ``tolerance``, ``polygon``, ``features``, ``arc_segments`` and
    ``chain_cover`` describe finger 1's ``P1`` (both fingers' when the radii are equal);
    ``delta``, ``epsilon`` and ``eta`` are the larger of the two fingers' values, so a bound
    stated with them holds for both; ``radii``, ``etas``, ``polygons``... list both fingers.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
    ...                 "fingers": [["1", "0"], ["3", "0"]], "finger_radius": ["0", "1/2"]})
    >>> info = reduce(s).reduction
    >>> info.radii, info.etas, info.polygons[0].vertices == s.polygon.vertices, info.polygons[1].n > 4
    ((mpq(0,1), mpq(1,2)), (mpq(0,1), mpq(3,800)), True, True)
    """

    source: Any
    fingers: Tuple[DiscFinger, DiscFinger]
    exact_status: Any
    approx_status: Any

    # -- per-finger views ------------------------------------------------------------
    @property
    def radii(self) -> Tuple[Rational, Rational]:
        return tuple(f.radius for f in self.fingers)

    @property
    def tolerances(self) -> Tuple[Rational, Rational]:
        return tuple(f.tolerance for f in self.fingers)

    @property
    def deltas(self) -> Tuple[Rational, Rational]:
        return tuple(f.delta for f in self.fingers)

    @property
    def epsilons(self) -> Tuple[Rational, Rational]:
        return tuple(f.epsilon for f in self.fingers)

    @property
    def etas(self) -> Tuple[Rational, Rational]:
        return tuple(f.eta for f in self.fingers)

    @property
    def polygons(self) -> Tuple[Polygon, Polygon]:
        return tuple(f.polygon for f in self.fingers)

    @property
    def features_by_finger(self):
        return tuple(f.features for f in self.fingers)

    @property
    def arc_segments_by_finger(self):
        return tuple(f.arc_segments for f in self.fingers)

    @property
    def chain_covers(self):
        return tuple(f.chain_cover for f in self.fingers)

    @property
    def centers(self) -> Tuple[Vec, Vec]:
        return tuple(f.center for f in self.fingers)

    @property
    def exact_centers(self) -> Tuple[bool, bool]:
        return tuple(f.exact_center for f in self.fingers)

    # -- scalar views (finger 1, or the larger bound) ---------------------------------
    @property
    def radius(self) -> Rational:
        return self.fingers[0].radius

    @property
    def tolerance(self) -> Rational:
        return self.fingers[0].tolerance

    @property
    def delta(self) -> Rational:
        return max(self.deltas)

    @property
    def epsilon(self) -> Rational:
        return max(self.epsilons)

    @property
    def eta(self) -> Rational:
        return max(self.etas)

    @property
    def polygon(self) -> Polygon:
        return self.fingers[0].polygon

    @property
    def features(self):
        return self.fingers[0].features

    @property
    def arc_segments(self):
        return self.fingers[0].arc_segments

    @property
    def chain_cover(self):
        return self.fingers[0].chain_cover

    @property
    def equal_radii(self) -> bool:
        """Whether both fingers share one c-obstacle (``P2 is P1``)."""
        return self.radii[0] == self.radii[1]

    def report(self, result, depth_of) -> "DiscReport":
        """What ``result`` (computed on this reduction's problem) says about the reduction.

        Depth results get a certified lower bound of the point-finger escape height at the same
        contacts (``depth_of`` on :func:`lower_bound_problem`, a proved depth result; ``None``:
        not computed) and the first-order error term; drop-off results the first-order error of
        ``sigma1``.
        """
        from ..basket.depth import DepthResult
        from ..basket.dropoff import DropOffResult

        if isinstance(result, DepthResult):
            lower, error = None, None
            if result.basket:
                plain = lower_bound_problem(self) if depth_of is not None else None
                if plain is not None:
                    lower = _certified_lower(depth_of(plain))
                error = first_order_error(result.limiting, self)
            return DiscReport(self, lower_bound=lower, depth_error=error)
        if isinstance(result, DropOffResult):
            return DiscReport(self, sigma1_error=sigma1_error(self))
        return DiscReport(self)

    def summary(self) -> Dict[str, Any]:
        """JSON-ready description (exact rationals as text, plus decimals).

        Equal radii: the scalar keys (``radius``, ``tolerance``, ``polygon_vertices``, ...).
        Unequal radii: the same keys hold ``[finger 1, finger 2]`` lists (``delta``, ``epsilon``
        and ``eta`` stay scalars, the larger value; ``etas`` lists both).
        """
        def t(q):
            return rational_to_text(q)

        out = {
            "method": "polygonal approximation of the c-space object B + D_r (offset edges, circumscribed "
                      "polygonal arcs at convex vertices, rational tangent directions)",
            "radius": t(self.radius), "tolerance": t(self.tolerance),
            "delta": t(self.delta), "epsilon": t(self.epsilon), "eta": t(self.eta),
            "polygon_vertices": self.polygon.n,
            "arc_segments": {str(v): k for v, k in sorted(self.arc_segments.items())},
            "centers_used": [[t(c[0]), t(c[1])] for c in self.centers],
            "centers_exact": list(self.exact_centers),
            "sandwich_certified": bool(self.chain_cover),
            "chain_cover_triangles": len(self.chain_cover),
            "sandwich_certificate": ("B+D_(r-delta) ⊂ P: every edge of P at distance >= r-delta from B, P simple "
                                     "and containing B; P ⊂ B+D_(r+delta): a chain cover of P minus B by "
                                     "triangles each within r+delta of one edge or vertex of B, boundaries "
                                     "summing exactly to dP - dB (all checked in rational arithmetic)"),
            "bound": ("certified: B+D_(r-delta) ⊂ P ⊂ B+D_(r+delta) and |x_i - w_i| <= epsilon, so the free "
                      "configuration space computed lies between the exact ones for radii r+eta and r-eta; the "
                      "exact disc depth is >= the point-finger depth at the same contacts; under the "
                      "non-degeneracy hypothesis of proofs/disc_bound.md |depth - exact| <= Lambda*eta + O(eta^2) "
                      "(Lambda = sum of unit contact multipliers at the limiting stance, 1 for a single-finger "
                      "exit) and |sigma1 - exact| <= 2*eta + O(eta^2)"),
            "stability": "decided exactly on B (Lemma II.2 with radius terms; curved term at convex vertices)",
        }
        if not self.equal_radii:
            out.update({
                "method": "per finger i: polygonal approximation P_i of the c-space object B + D_(r_i) (as for "
                          "equal radii), P_i = B for a point finger (r_i = 0); finger i touches P_i",
                "radius": [t(r) for r in self.radii], "tolerance": [t(x) for x in self.tolerances],
                "etas": [t(x) for x in self.etas],
                "polygon_vertices": [P.n for P in self.polygons],
                "arc_segments": [{str(v): k for v, k in sorted(a.items())} for a in self.arc_segments_by_finger],
                "sandwich_certified": all(bool(c) or r == 0 for c, r in zip(self.chain_covers, self.radii)),
                "chain_cover_triangles": [len(c) for c in self.chain_covers],
                "sandwich_certificate": "for each finger with r_i > 0, as for equal radii with r_i and delta_i",
                "bound": ("certified per finger: B+D_(r_i-delta_i) ⊂ P_i ⊂ B+D_(r_i+delta_i) and |x_i - w_i| <= "
                          "epsilon_i, so the free configuration space computed lies between the exact ones for "
                          "radii (r_1+eta_1, r_2+eta_2) and (r_1-eta_1, r_2-eta_2); the exact disc depth is >= the "
                          "point-finger depth at the same contacts; under the non-degeneracy hypothesis of "
                          "proofs/disc_bound.md |depth - exact| <= lam_1*eta_1 + lam_2*eta_2 + O(eta^2) (unit "
                          "multipliers at the limiting stance; eta_i for a single-finger exit of finger i) and "
                          "|sigma1 - exact| <= eta_1 + eta_2 + O(eta^2)"),
            })
        return out


def _certified_lower(lb) -> Any:
    """A certified lower bound of a proved point-finger depth result ``lb``: the proved depth, else
    the proof's sealed level above the grasp (0 when it sealed nothing); ``None`` when caged (the
    bound is infinite) or when no proof ran."""
    if not lb.basket:
        return Rational(0)
    esc = lb.escape
    if esc is None or lb.caged:
        return None
    if lb.depth is not None:
        return lb.depth
    lo = esc.relative_bracket[0]
    return Rational(0) if lo is None else lo


@dataclass(frozen=True)
class DiscReport:
    """What a result says about its disc reduction (the ``reduction`` of a result).

    Attributes
    ----------
    info : DiscReduction
    lower_bound : exact number or None
        Depth results: a certified lower bound of the point-finger escape height at the same
        contacts (its proved value, or its proof's sealed level), hence of the exact disc depth
        (``proofs/disc_bound.md``, Lemma 3); ``None`` where that lemma does not apply (a disc
        wedged in a corner), without a proof (``fast``; the contour search's value is not a
        lower bound), when the point fingers are caged, and for other results.
    depth_error : float or None
        Depth results: ``Lambda * eta``, the first-order error term (:func:`first_order_error`).
    sigma1_error : float or None
        Drop-off results: the first-order error of ``sigma1`` (``2 eta``, or ``eta_1 + eta_2``).
    """

    info: DiscReduction
    lower_bound: Any = None
    depth_error: Optional[float] = None
    sigma1_error: Optional[float] = None

    #: The key of this report's block in JSON output.
    json_key = "disc"

    def to_json(self, num) -> Dict[str, Any]:
        """The ``disc`` block of a JSON report; ``num`` writes an exact number in the report's convention."""
        info = self.info
        out = info.summary()
        if info.equal_radii:
            out["note"] = ("contacts, edges and vertices in this report refer to the expanded polygon P (B + D_r "
                           "approximated); part_features maps them to the part's features")
            out["part_features"] = [[k, int(i)] for k, i in info.features]
        else:
            out["note"] = ("finger i's contacts, edges and vertices in this report refer to its own polygon P_i "
                           "(B + D_(r_i) approximated, B itself for r_i = 0); part_features[i] maps them to the "
                           "part's features")
            out["part_features"] = [[[k, int(i)] for k, i in f] for f in info.features_by_finger]
        if self.lower_bound is not None:
            out["depth_lower_bound"] = num(self.lower_bound)
            out["depth_lower_bound_note"] = ("point-finger escape height at the same contacts, proved or the proof's "
                                             "sealed level (rigorous lower bound)")
        if self.depth_error is not None:
            out["depth_first_order_error"] = self.depth_error
        if self.sigma1_error is not None:
            out["sigma1_first_order_error"] = self.sigma1_error
        return out


# ----------------------------------------------------------------------------- exact helpers
def _outward(P: Polygon, j: int) -> Vec:
    V = P.edge_vector(j)
    return (V[1], -V[0])


def _sqrt_exact(q: Rational) -> Optional[Rational]:
    q = Rational(q)
    n, d = gmpy2.mpz(q.numerator), gmpy2.mpz(q.denominator)
    if gmpy2.is_square(n) and gmpy2.is_square(d):
        return Rational(gmpy2.isqrt(n), gmpy2.isqrt(d))
    return None


def _floor(q: Rational):
    """``floor(q)`` exactly (``gmpy2.floor`` of an ``mpq`` rounds through a double)."""
    q = Rational(q)
    return gmpy2.mpz(q.numerator) // gmpy2.mpz(q.denominator)


def _sqrt_approx(q: Rational, abs_err: Rational) -> Rational:
    """A rational within ``abs_err`` of ``sqrt(q)`` (exact when ``q`` is a rational square)."""
    e = _sqrt_exact(q)
    if e is not None:
        return e
    D = gmpy2.mpz(1)
    while Rational(1, D) > abs_err:
        D *= 2
    D *= 2
    return Rational(gmpy2.isqrt(_floor(Rational(q) * D * D)), D)


def _sqrt_lower(q: Rational) -> Rational:
    """A rational in ``[sqrt(q) / 2, sqrt(q)]`` for ``q > 0``, at any scale of ``q``."""
    q = Rational(q)
    # 4^k q >= 4, so isqrt(4^k q) >= sqrt(4^k q) / 2 > 0.
    bits = int(gmpy2.mpz(q.numerator).bit_length()) - int(gmpy2.mpz(q.denominator).bit_length())
    k = max(0, (4 - bits) // 2 + 1)
    D = gmpy2.mpz(1) << k
    return Rational(gmpy2.isqrt(_floor(q * D * D)), D)


def _one_minus_cos_lower(a: Vec, b: Vec) -> Rational:
    """A rational ``s`` with ``0 < s <= 1 - cos(angle(a, b))`` for non-parallel or opposite
    vectors: ``sin^2 / 2`` (as ``1 - cos = sin^2 / (1 + cos)``), or ``1`` past a right angle."""
    d = dot(a, b)
    if d <= 0:
        return Rational(1)
    c = cross(a, b)
    return Rational(c * c) / (2 * norm2(a) * norm2(b))


def _angle(w: Vec) -> float:
    """``atan2`` of an exact vector of any length (scaled exactly into doubles' range first)."""
    y, x = scaled((w[1], w[0]), scale_exponent(w))
    return math.atan2(y, x)


def _span(a: Vec, c: Vec) -> float:
    """The counter-clockwise angle from ``a`` to ``c`` in ``[0, 2 pi)`` (doubles; for step counts)."""
    return (_angle(c) - _angle(a)) % (2 * math.pi)


def _meet(l1, l2) -> Vec:
    (a1, b1), c1 = l1
    (a2, b2), c2 = l2
    det = a1 * b2 - a2 * b1
    if det == 0:
        raise InvalidSceneError("disc offset: two consecutive boundary lines are parallel", field="finger_radius")
    return ((c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det)


def _pythagorean(beta: float, den: int) -> Vec:
    """A rational unit vector at angle close to ``beta``."""
    flip = math.cos(beta) < 0
    if flip:
        beta -= math.pi
    t = Fraction(math.tan(beta / 2)).limit_denominator(den)
    t = Rational(t.numerator, t.denominator)
    m = 1 + t * t
    u = ((1 - t * t) / m, 2 * t / m)
    return (-u[0], -u[1]) if flip else u


def exact_disc_center(scene, i: int):
    """Finger ``i``'s exact disc centre: ``("rational", c)`` or ``("offset", p, o, r)`` with
    ``w = p + r o / |o|`` (``o`` the rational outward normal)."""
    cen = scene.finger_centers
    if cen is not None and cen[i] is not None:
        return ("rational", _exv(cen[i]))
    c = scene.fingers[i]
    P = scene.polygon
    p = _exv(scene.finger_points[i])
    o = _exv(_outward(P, c.edge))
    return ("offset", p, o, Rational(scene.finger_radius[i]))


# ----------------------------------------------------------------------------- reduction
def reduce(scene, tolerance=None) -> Problem:
    """The point-finger problem ``(P1, P2, x)`` of a disc scene.

    Parameters
    ----------
    scene : Scene
        With at least one disc finger (``finger_radius`` > 0).
    tolerance : rational, optional
        ``tau``; default the scene's ``disc_tolerance`` or ``r_i / 100`` per finger.  It must lie
        in ``(0, r_i)`` for every finger with ``r_i > 0``.

    Returns
    -------
    Problem
        Point fingers at the rational disc centres on the certified polygons; ``grasp`` is the
        status decided exactly on the part (:func:`disc_grasp_status`), ``reduction`` the
        :class:`DiscReduction`.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
    ...                 "fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2"})
    >>> red = reduce(s)
    >>> red.finger_points[0], red.reduction.eta
    ((mpq(1,1), mpq(-1,2)), mpq(3,800))
    """
    radii = tuple(Rational(x) for x in scene.finger_radius)
    tau_in = tolerance if tolerance is not None else scene.disc_tolerance
    taus = []
    for i, r in enumerate(radii):
        if r == 0:
            taus.append(Rational(0))  # a point finger: its c-obstacle is B itself, exactly
            continue
        tau = default_tolerance(r) if tau_in is None else Rational(tau_in)
        if not 0 < tau < r:
            raise InvalidSceneError(f"disc tolerance must lie in (0, r) = (0, {rational_to_text(r)}) for finger "
                                    f"{i + 1}, got {rational_to_text(tau)}", field="disc_tolerance",
                                    tolerance=tau, radius=r, finger=i + 1)
        taus.append(tau)
    B = Polygon(tuple(_exv(v) for v in scene.polygon.vertices), scene.polygon.notes)
    b = _exv(scene.center_of_mass)
    fingers = scene.require_fingers()
    kinds = [exact_disc_center(scene, i) for i in range(2)]
    # One expansion per distinct radius: equal radii share one P (built with both fingers'
    # centres), unequal ones get their own, each from its finger alone.
    shared = radii[0] == radii[1]
    expansions = []
    for i in range(2):
        if i == 1 and shared:
            expansions.append(expansions[0])
        elif radii[i] == 0:
            expansions.append(None)
        else:
            owners = (0, 1) if shared else (i,)
            expansions.append(_expand(B, fingers, kinds, owners, radii[i], taus[i]))
    polys = tuple(B if e is None else e[0] for e in expansions)
    centers = []
    exact = []
    contacts = []
    for i in range(2):
        r, P = radii[i], polys[i]
        if r == 0:
            x = _exv(scene.finger_points[i])
            contacts.append(Contact(fingers[i].edge, Rational(fingers[i].u)))
            centers.append(x)
            exact.append(True)
            continue
        lines, eps = expansions[i][1], taus[i] / 4
        kind = kinds[i]
        if kind[0] == "rational":
            x = kind[1]
            exact.append(True)
        else:
            _, p, o, _r = kind
            line = lines[fingers[i].edge % B.n]
            s_ = (line[1] - dot(o, p)) / norm2(o)
            x = (p[0] + s_ * o[0], p[1] + s_ * o[1])
            # |x - w| = |s |o| - r| <= eps, checked exactly.
            if not (s_ >= 0 and (r - eps) ** 2 <= s_ * s_ * norm2(o) <= (r + eps) ** 2):
                raise InternalError("disc centre rounding not certified", finger=i + 1)
            exact.append(s_ * s_ * norm2(o) == r * r)
        hits = P.locate_on_boundary(x)
        if not hits:
            raise InvalidSceneError(
                f"finger {i + 1}'s disc (radius {rational_to_text(r)}) overlaps the part: its centre is not on the "
                "boundary of the part expanded by r (it is closer than r to another edge)", field=f"fingers[{i}]",
                radius=r)
        j, u = hits[0]
        contacts.append(Contact(j, u))
        centers.append(x)
    if centers[0] == centers[1]:
        raise InvalidSceneError("both discs have the same centre", field="fingers[1]")
    P1, P2 = polys
    if shared:
        P2 = P1
        note = (f"disc fingers r = {rational_to_text(radii[0])} reduced to point fingers on "
                f"a {P1.n}-gon within eta = {rational_to_text(taus[0] * 3 / 4)}")
    else:
        note = (f"disc fingers r1 = {rational_to_text(radii[0])}, r2 = {rational_to_text(radii[1])} reduced to "
                f"point fingers on a {P1.n}-gon (finger 1) and a {P2.n}-gon (finger 2) within eta = "
                f"{rational_to_text(taus[0] * 3 / 4)}, {rational_to_text(taus[1] * 3 / 4)}")
    per_finger = []
    for i in range(2):
        e = expansions[i]
        tau = taus[i]
        if e is None:
            feats, arcs, cover = tuple(("edge", j) for j in range(B.n)), {}, ()
        else:
            feats, arcs, cover = e[2], e[4], e[5]
        per_finger.append(DiscFinger(radii[i], tau, tau / 2, tau / 4, tau / 2 + tau / 4, polys[i] if not (shared and i)
                                     else P1, feats, arcs, cover, tuple(centers[i]), exact[i]))
    notes = tuple(scene.notes) + (note,)
    plain = Problem((P1, P2), b, tuple(contacts), tuple(centers), scene.name, notes)
    info = DiscReduction(scene, tuple(per_finger), _exact_status(scene), grasp_status(plain))
    return Problem((P1, P2), b, tuple(contacts), tuple(centers), scene.name, notes,
                   grasp=disc_grasp_status(info), reduction=info)


def _expand(B: Polygon, fingers, kinds, owners, r: Rational, tau: Rational):
    """The certified expansion ``P`` of ``B`` by radius ``r`` at tolerance ``tau``.

    ``owners`` are the fingers of this radius: their centre-form contacts fix lines and arc
    directions of ``P`` so that those centres lie exactly on it.  Returns
    ``(P, lines, features, verts, arc_segments, chain_cover)``; raises
    :class:`InvalidSceneError` when the offset is not simple, :class:`DiscCertificateError`
    when a certificate check fails.
    """
    delta, eps = tau / 2, tau / 4
    n = B.n
    # Offset lines of the edges.
    lines: Dict[int, Tuple[Vec, Rational]] = {}
    fixed: Dict[int, Rational] = {}
    vertex_dirs: Dict[int, List[Vec]] = {}
    for i in owners:
        kind = kinds[i]
        if kind[0] == "rational":
            c = kind[1]
            ct = fingers[i]
            if ct.is_vertex:
                v = ct.edge
                foot = _concave_feet(B, v, c, r)
                if foot:
                    for j in (v - 1, v):
                        fixed[j % n] = dot(_outward(B, j), c)
                else:
                    u = ((c[0] - B.vertex(v)[0]) / r, (c[1] - B.vertex(v)[1]) / r)
                    vertex_dirs.setdefault(v % n, []).append(u)
            else:
                fixed[ct.edge % n] = dot(_outward(B, ct.edge), c)
    # Angular step of the arcs: (r + eps/2) sec(phi/2) <= r + delta, with a margin for the
    # offset lines' rounding (below).  cos(phi/2) = 1 - x with x computed exactly, so phi
    # does not collapse to 0 in doubles for tiny tolerances.
    x = (delta - eps / 2) / (r + delta)
    phi = 4 * math.asin(math.sqrt(to_double(x) / 2)) * 0.9
    spans = [_span(_outward(B, v - 1), _outward(B, v)) for v in range(n) if B.turn(v) > 0]
    expected = n + sum(math.ceil(sp / phi) for sp in spans)
    if expected > MAX_POLYGON_VERTICES:
        raise EngineLimitError(
            f"disc_tolerance {rational_to_text(tau)} for finger_radius {rational_to_text(r)} needs a polygon of "
            f"about {expected} vertices for B + D_r, beyond the limit of {MAX_POLYGON_VERTICES} "
            "(exactgrasp.fingers.disc.MAX_POLYGON_VERTICES); use a larger disc_tolerance",
            limit="disc_polygon_vertices", vertices=expected, tolerance=tau, radius=r)
    # The boundary cycle of P: per convex vertex its arc's tangent lines (exact: rational unit
    # directions, offset exactly r), per edge its offset line (rounded, filled in below).
    cycle: List[Tuple[Any, Tuple[str, int]]] = []
    normals: List[Vec] = []
    arc_k: Dict[int, int] = {}
    for v in range(n):
        if B.turn(v) > 0:
            a, c_ = _outward(B, v - 1), _outward(B, v)
            dirs = _arc_directions(a, c_, vertex_dirs.get(v, []), phi)
            arc_k[v] = len(dirs) + 1
            V = B.vertex(v)
            for u in dirs:
                cycle.append(((u, dot(u, V) + r), ("arc", v)))
                normals.append(u)
        elif v in vertex_dirs:
            raise InvalidSceneError(f"a disc centre at concave vertex {v} must touch both of its edges",
                                    field="fingers")
        cycle.append((None, ("offset", v)))
        normals.append(_outward(B, v))
    # Offset line j at distance r + e_j from edge j, e_j the rounding of |o_j|.  Where two lines
    # of the cycle meet at an angle alpha, their meeting point moves by about
    # |e_A - e_B| / sin(alpha) along them: with |e| <= r s / 8 for s <= 1 - cos(alpha)
    # (s = sin^2(alpha) / 2 exactly, or 1 past a right angle) it stays between the feet of the
    # exact meeting point on both edges at a concave vertex (so each piece of P stays within
    # r + delta of its own edge), and within r + delta of the vertex at an arc
    # (proofs/disc_bound.md, "Rounding of the offset lines").  eps / 2 alone let the meeting
    # point at a nearly straight concave vertex slide far along the two lines.
    M = len(cycle)
    for k in range(M):
        kind, j = cycle[k][1]
        if kind != "offset":
            continue
        o = normals[k]
        if j in fixed:
            lines[j] = (o, fixed[j])
        else:
            N = norm2(o)
            s_min = min(_one_minus_cos_lower(o, normals[k - 1]), _one_minus_cos_lower(o, normals[(k + 1) % M]))
            e_max = min(eps / 2, r * s_min / 8)
            # r |Q - |o|| / |o| <= e_max  <=  |Q - |o|| <= e_max lo / r with 0 < lo <= |o|.
            Q = _sqrt_approx(N, e_max * _sqrt_lower(N) / r)
            lines[j] = (o, dot(o, B.vertex(j)) + r * Q)
        cycle[k] = (lines[j], cycle[k][1])
    verts = [_meet(cycle[k - 1][0], cycle[k][0]) for k in range(M)]
    for k in range(M):
        e = sub(verts[(k + 1) % M], verts[k])
        if dot(e, rot90(cycle[k][0][0])) <= 0:
            f = cycle[k][1]
            raise InvalidSceneError(
                f"the part expanded by the finger radius is not a simple local offset: the boundary piece "
                f"from {f[0]} {f[1]} vanishes (an edge too short or a notch narrower than 2 r); "
                "not supported", field="finger_radius", feature=f)
    try:
        P = Polygon.from_vertices(verts, field_name="finger_radius")
    except InvalidSceneError as exc:
        raise InvalidSceneError(f"the part expanded by the finger radius is not simple ({exc.message}); "
                                "not supported", field="finger_radius") from None
    if len(P.vertices) != M or P.vertices[0] != verts[0]:
        raise InvalidSceneError("disc offset: unexpected normalisation of the expanded polygon",
                                field="finger_radius")
    _certify(B, P, verts, cycle, r, delta)
    # The outer inclusion P ⊂ B + D_(r+delta) is certified by a chain cover built from the
    # generating features and then *verified* independently of how it was built.
    feats = tuple(f for _, f in cycle)
    cover = chain_cover(B, verts, feats)
    verify_chain_cover(B, P, cover, r + delta)
    return P, lines, feats, verts, arc_k, cover


def _concave_feet(B: Polygon, v: int, c: Vec, r: Rational) -> bool:
    """Whether the disc centre ``c`` sits in the concave corner at ``v`` touching both edges."""
    if B.turn(v) >= 0:
        return False
    return all(point_segment_distance2(c, *B.edge(j)) == r * r for j in (v - 1, v))


def _arc_directions(a: Vec, c: Vec, fixed: List[Vec], phi: float) -> List[Vec]:
    """Rational unit tangent directions strictly between outward normals ``a`` and ``c`` (CCW)."""
    ang = _angle
    a0 = ang(a)
    span = (ang(c) - a0) % (2 * math.pi)
    marks = []
    for u in fixed:
        if cross(a, u) < 0 or cross(u, c) < 0:
            raise InvalidSceneError("a disc centre at a vertex must lie in the vertex's outward normal cone "
                                    "(between the outward normals of its two edges)", field="fingers")
        if cross(a, u) == 0 or cross(u, c) == 0:
            continue  # on an edge's offset line: already on P
        marks.append(((ang(u) - a0) % (2 * math.pi), u))
    marks.sort(key=lambda m: m[0])
    stops = [(0.0, None)] + marks + [(span, None)]
    out: List[Vec] = []
    # tan(beta / 2) to within 1 / den moves a direction by at most 2 / den: far below phi.
    den = max(10 ** 6, math.ceil(1000 / phi))
    for (s0, u0), (s1, u1) in zip(stops, stops[1:]):
        m = max(1, math.ceil((s1 - s0) / phi))
        prev = u0 if u0 is not None else a
        nxt = u1 if u1 is not None else c
        for i in range(1, m):
            u = _pythagorean(a0 + s0 + (s1 - s0) * i / m, den)
            if cross(prev, u) > 0 and cross(u, nxt) > 0:
                out.append(u)
                prev = u
        if u1 is not None and (not out or out[-1] != u1):
            out.append(u1)
    return out


def _near_edges(verts, B: Polygon, dist: Rational) -> List[List[int]]:
    """For each edge ``k`` of ``P`` (``verts[k] -> verts[k+1]``), the edges of ``B`` that may come
    closer than ``dist`` to it; the others certainly do not.

    A double filter over bounding boxes (every coordinate scaled exactly by one power of two
    into ``[-1, 1]``): two segments are at least as far apart as their boxes' gap along either
    axis, so a pair is dropped only when a box gap exceeds ``dist`` by a margin far above the
    doubles' rounding.  Makes check (b) about ``O(M + n)`` exact distances instead of ``M n``.
    """
    import numpy as np

    M, n = len(verts), B.n
    pts = [c for p in verts for c in p] + [c for p in B.vertices for c in p]
    k = scale_exponent(pts + [dist])
    X = np.array(scaled(pts, k), dtype=float).reshape(M + n, 2)
    d = scaled([dist], k)[0]
    margin = 2.0 ** -30
    Pa, Pb = X[:M], np.roll(X[:M], -1, axis=0)
    Ba, Bb = X[M:], np.roll(X[M:], -1, axis=0)
    plo, phi_ = np.minimum(Pa, Pb), np.maximum(Pa, Pb)
    blo, bhi = np.minimum(Ba, Bb), np.maximum(Ba, Bb)
    out: List[List[int]] = []
    rows = max(1, (1 << 18) // max(n, 1))  # row blocks: memory O(2^18), not O(M n)
    for s0 in range(0, M, rows):
        lo_, hi_ = plo[s0:s0 + rows, None, :], phi_[s0:s0 + rows, None, :]
        gap = np.maximum(blo[None, :, :] - hi_, lo_ - bhi[None, :, :]).max(axis=2)
        keep = ~(gap > d + margin)
        out.extend([int(j) for j in np.flatnonzero(row)] for row in keep)
    return out


def _certify(B: Polygon, P: Polygon, verts, cycle, r: Rational, delta: Rational) -> None:
    """Exact checks (a)-(c) behind ``B + D_(r-delta) ⊂ P`` (proofs/disc_bound.md, Lemma 1)."""
    hi2 = (r + delta) ** 2
    lo2 = (r - delta) ** 2
    M = len(verts)
    near = _near_edges(verts, B, r - delta)
    for k in range(M):
        kind, idx = cycle[k][1]
        a, c = verts[k], verts[(k + 1) % M]
        for y in (a, c):
            d2 = point_segment_distance2(y, *B.edge(idx)) if kind == "offset" else norm2(sub(y, B.vertex(idx)))
            if d2 > hi2:
                raise DiscCertificateError(
                    f"disc offset: a vertex of P is farther than r + delta from {kind} {idx}", check="reach",
                    feature=(kind, idx), vertex=y, distance2=d2, bound2=hi2)
        for j in near[k]:
            if segment_distance2(a, c, *B.edge(j)) < lo2:
                raise InvalidSceneError(
                    f"the part expanded by the finger radius is not a simple local offset: the piece from "
                    f"{kind} {idx} comes closer than r to edge {j} (a notch or gap narrower than 2 r); not "
                    "supported", field="finger_radius", feature=(kind, idx), edge=j)
    if not P.contains(B.vertex(0)):
        raise DiscCertificateError("disc offset: the part is not inside its expansion", check="containment",
                                   vertex=B.vertex(0))


# ----------------------------------------------------------------------------- chain cover
def chain_cover(B: Polygon, vertices, features) -> Tuple[Tuple[Tuple[Vec, Vec, Vec], Tuple[str, int]], ...]:
    """Triangles between ``B`` and its expansion ``P``, each tagged with the feature of ``B`` it hugs.

    Edge ``k`` of ``P`` runs from ``vertices[k]`` to ``vertices[k + 1]`` and was generated by
    ``features[k]``: ``("offset", j)`` (edge ``j`` of ``B`` moved out) gives the quadrilateral
    ``(a_j, p_k, p_(k+1), b_j)`` split into two triangles tagged ``("edge", j)``;
    ``("arc", v)`` gives the fan triangle ``(v, p_k, p_(k+1))`` tagged ``("vertex", v)``.
    Consecutive pieces share their spokes (``p_k -> B-point``) with opposite orientations, so
    the oriented boundaries add up to ``dP - dB``; at a concave vertex the two quadrilaterals
    meet along the spoke from the meeting point of the offset lines to the corner.  The
    triangles keep the orientation given by this vertex order (counter-clockwise for a
    regular offset); :func:`verify_chain_cover` checks the result without trusting this.

    Parameters
    ----------
    B : Polygon
        The part (counter-clockwise).
    vertices : sequence of Vec
        ``P``'s vertices in counter-clockwise order.
    features : sequence of (str, int)
        The generating feature of each edge of ``P`` (as in ``DiscReduction.features``).

    Returns
    -------
    tuple of ((Vec, Vec, Vec), (str, int))
        ``(triangle, tag)`` pairs; ``tag`` is ``("edge", j)`` or ``("vertex", v)``.

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> B = Polygon.from_vertices([(0, 0), (1, 0), (0, 1)])
    >>> P = [(0, -1), (1, -1), (2, 0), (1, 1), (-1, 1), (-1, 0)]  # a (crude) expansion of B
    >>> cover = chain_cover(B, P, [("offset", 0), ("arc", 1), ("offset", 1), ("arc", 2), ("offset", 2), ("arc", 0)])
    >>> len(cover), cover[0]
    (9, (((mpq(0,1), mpq(0,1)), (0, -1), (1, -1)), ('edge', 0)))
    >>> verify_chain_cover(B, Polygon.from_vertices(P), cover, 2)  # P ⊂ B + D_2: no error
    """
    M = len(vertices)
    if len(features) != M:
        raise DiscCertificateError("chain cover: one generating feature per edge of P is needed", check="tag",
                                   vertices=M, features=len(features))
    out = []
    for k in range(M):
        p0, p1 = vertices[k], vertices[(k + 1) % M]
        kind, idx = features[k]
        if kind == "offset":
            a, b = B.edge(idx)
            tag = ("edge", idx % B.n)
            out.append(((a, p0, p1), tag))
            out.append(((a, p1, b), tag))
        elif kind == "arc":
            out.append(((B.vertex(idx), p0, p1), ("vertex", idx % B.n)))
        else:
            raise DiscCertificateError(f"chain cover: unknown generating feature {kind!r}", check="tag",
                                       feature=(kind, idx), edge=k)
    return tuple(out)


def _tag_d2(B: Polygon, tag, y: Vec) -> Rational:
    """Squared distance from ``y`` to the tagged feature (edge segment or vertex) of ``B``."""
    kind, idx = tag
    if kind == "edge":
        return point_segment_distance2(y, *B.edge(idx))
    if kind == "vertex":
        return norm2(sub(y, B.vertex(idx)))
    raise DiscCertificateError(f"chain cover: unknown tag {kind!r}", check="tag", tag=tag)


def _line_key(a: Vec, b: Vec):
    """``(line, parameter of a, parameter of b)``: an exact canonical key of the line through ``a != b``.

    Non-vertical lines are keyed by slope and intercept and parametrised by ``x``; vertical
    ones by ``x`` and parametrised by ``y``.  Equal keys mean the same line, so collinear
    pieces of different edges meet in one ledger (this is what makes subdivided edges cancel).
    """
    dx, dy = b[0] - a[0], b[1] - a[1]
    if dx != 0:
        m = Rational(dy) / dx
        return ("x", m, a[1] - m * a[0]), a[0], b[0]
    return ("y", Rational(a[0])), a[1], b[1]


def _chain_residual(segments) -> List[Tuple[Vec, Vec, int]]:
    """The 1-chain ``sum m [a, b]`` after exact cancellation, as disjoint ``(start, end, m)`` pieces.

    On each line the chain is the step function ``mu(t)`` (multiplicity in the parameter
    direction); it is kept as its jumps at the breakpoints, so subdivision and cancellation
    of collinear, overlapping pieces are exact.  Empty iff the chain is zero.
    """
    jumps: Dict[Any, Dict[Any, int]] = {}
    for a, b, m in segments:
        if a == b or m == 0:
            continue  # a point carries no 1-chain
        key, ta, tb = _line_key(a, b)
        if ta > tb:
            ta, tb, m = tb, ta, -m
        led = jumps.setdefault(key, {})
        led[ta] = led.get(ta, 0) + m
        led[tb] = led.get(tb, 0) - m
    out: List[Tuple[Vec, Vec, int]] = []
    for key, led in jumps.items():
        if not any(led.values()):
            continue
        ts = sorted(led)
        mu = 0
        for t0, t1 in zip(ts, ts[1:]):
            mu += led[t0]
            if mu:
                out.append((_line_point(key, t0), _line_point(key, t1), mu))
    return out


def _line_point(key, t) -> Vec:
    if key[0] == "x":
        return (t, key[1] * t + key[2])
    return (key[1], t)


def verify_chain_cover(B: Polygon, P: Polygon, cover, reach: Rational) -> None:
    """Exactly verify that ``cover`` certifies ``P ⊂ B + D_reach`` (``proofs/disc_bound.md``, Lemma 1).

    Two checks, in rational arithmetic: (1) every vertex of every triangle is within
    ``reach`` of its tagged feature of ``B`` (squared point-segment or point-point distance
    ``<= reach^2``), so the triangle lies in the convex set ``feature + D_reach``; (2) the
    oriented boundaries of the triangles (in their given vertex order) add up to
    ``dP - dB`` as 1-chains, both polygons counter-clockwise, with collinear pieces
    subdivided and cancelled exactly.  Then every point of ``P`` outside ``B`` has nonzero
    winding number about some triangle, hence lies in it.

    Parameters
    ----------
    B, P : Polygon
        The part and its expansion (simple, counter-clockwise).
    cover : sequence of ((Vec, Vec, Vec), (str, int))
        ``(triangle, tag)`` pairs, ``tag`` ``("edge", j)`` or ``("vertex", v)`` of ``B``.
    reach : Rational
        ``r + delta``.

    Raises
    ------
    DiscCertificateError
        ``check="reach"`` with ``triangle``, ``tag``, ``vertex``, ``distance2``, ``bound2``; or
        ``check="chain"`` with ``residual``, the non-cancelling ``(start, end, multiplicity)``
        pieces of ``sum dT_k - (dP - dB)``; or ``check="tag"`` for an unknown tag.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
    ...                 "fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2"})
    >>> info = reduce(s).reduction
    >>> B = s.polygon
    >>> verify_chain_cover(B, info.polygon, info.chain_cover, info.radius + info.delta)
    >>> try:  # without one triangle, the boundaries no longer add up
    ...     verify_chain_cover(B, info.polygon, info.chain_cover[1:], info.radius + info.delta)
    ... except DiscCertificateError as e:
    ...     print(e.check, len(e.residual))
    chain 3
    """
    reach2 = Rational(reach) ** 2
    segs: List[Tuple[Vec, Vec, int]] = []
    for k, (tri, tag) in enumerate(cover):
        if len(tri) != 3:
            raise DiscCertificateError(f"chain cover: entry {k} is not a triangle", check="tag", triangle=k)
        for y in tri:
            d2 = _tag_d2(B, tag, y)
            if d2 > reach2:
                raise DiscCertificateError(
                    f"chain cover: triangle {k} has a vertex farther than r + delta from {tag[0]} {tag[1]} of "
                    "the part", check="reach", triangle=k, tag=tag, vertex=y, distance2=d2, bound2=reach2)
        segs.extend(((tri[0], tri[1], 1), (tri[1], tri[2], 1), (tri[2], tri[0], 1)))
    # sum dT_k - dP + dB must vanish.
    segs.extend((a, b, -1) for a, b in (P.edge(j) for j in range(P.n)))
    segs.extend((a, b, 1) for a, b in (B.edge(j) for j in range(B.n)))
    residual = _chain_residual(segs)
    if residual:
        a, b, m = residual[0]
        raise DiscCertificateError(
            f"chain cover: the triangles' boundaries do not add up to dP - dB ({len(residual)} pieces left, "
            f"e.g. multiplicity {m} on ({to_double(a[0]):.6g}, {to_double(a[1]):.6g})-({to_double(b[0]):.6g}, "
            f"{to_double(b[1]):.6g}))", check="chain", residual=tuple(residual))


def lower_bound_problem(info: DiscReduction) -> Optional[Problem]:
    """The plain point-finger problem on ``B`` at the disc contacts, whose depth bounds the exact
    disc depth from below (``proofs/disc_bound.md``, Lemma 3), or ``None`` where that lemma does
    not apply (a disc wedged in a concave corner)."""
    src = info.source
    B = Polygon(tuple(_exv(v) for v in src.polygon.vertices), src.polygon.notes)
    cs = src.require_fingers()
    for i, c in enumerate(cs):
        r = Rational(src.finger_radius[i])
        if r > 0 and c.is_vertex and _concave_feet(B, c.edge, exact_disc_center(src, i)[1], r):
            return None
    pts = tuple(_exv(p) for p in src.finger_points)
    return Problem((B, B), _exv(src.center_of_mass), tuple(Contact(c.edge, Rational(c.u)) for c in cs), pts)


def first_order_error(limiting, info: DiscReduction) -> Optional[float]:
    """``Lambda * eta`` (float): the first-order error term of proofs/disc_bound.md, Theorem 5.

    ``limiting`` are the depth result's limiting candidates.  With unequal radii each contact's
    unit multiplier is weighted by its own finger's ``eta_i`` (and a single-finger exit of
    finger ``i`` by ``eta_i``).
    """
    if not limiting:
        return None
    etas = [float(e) for e in info.etas]
    polys = info.polygons
    worst = 0.0
    for c in limiting:
        if c.source.is_contour:
            st = c.stance
            mult = list(st.multipliers)
            tot = weighted = 0.0
            k = 0
            for finger, (kind, idx) in enumerate(st.features):
                P = polys[finger]
                normals = [P.inward_normal(idx - 1), P.inward_normal(idx)] if kind == "vertex" else [P.inward_normal(idx)]
                for nrm in normals:
                    if k < len(mult):
                        term = abs(float(mult[k])) * math.hypot(float(nrm[0]), float(nrm[1]))
                        tot += term
                        weighted += term * etas[finger]
                    k += 1
            # Equal radii: Lambda * eta, computed as before (the same float).
            worst = max(worst, tot * float(info.eta) if info.equal_radii else weighted)
        else:
            worst = max(worst, float(info.eta) if info.equal_radii else etas[c.source.finger - 1])
    return worst


def sigma1_error(info: DiscReduction) -> float:
    """First-order error of ``sigma1``: each finger's obstacle piece moves by <= delta_i and its
    centre by <= epsilon_i."""
    return 2 * float(info.eta) if info.equal_radii else float(info.etas[0]) + float(info.etas[1])


# ----------------------------------------------------------------------------- exact stability
def disc_grasp_status(info: DiscReduction):
    """The grasp status of a disc reduction: decided exactly on the part ``B``, reconciled with the
    approximation -- if the exact test says basket but the approximation at this tolerance does
    not hold the grasp, the approximation's status is returned with an explanation."""
    ex, ap = info.exact_status, info.approx_status
    if ex.basket and not ap.basket:
        return GraspStatus(False, False, ap.stability, ex.kind, ex.features, ex.multipliers, None,
                           ex.lemma_value,
                           f"{ex.reason}; but the polygonal approximation at tolerance "
                           f"{rational_to_text(info.tolerance)} does not hold it ({ap.reason}): "
                           "decrease disc_tolerance")
    return ex


#: How the disc-finger status words each rule of the classifier.
REASONS = {
    Why.PARALLEL: "parallel contact normals: the part can slide at constant height",
    Why.ONE_LOADED: "one finger carries the whole load (a saddle)",
    Why.LEMMA_NEGATIVE: "Lemma II.2 with the disc radius terms is negative: a strict local minimum",
    Why.LEMMA_POSITIVE: "Lemma II.2 with the disc radius terms is positive: a local maximum",
    Why.LEMMA_ZERO: "Lemma II.2 with the disc radius terms is zero: second-order degenerate",
    Why.CONVEX_VERTEX: "a point finger (radius 0) at a convex vertex does not hold a local minimum",
    Why.CURVED_VS_CORNER: ("a disc at a convex vertex against a corner-wedged disc: not decided by this "
                           "version, reported as not a basket"),
    Why.CONE_STRICT: "a disc wedged in a concave corner, forces strictly inside its cone: a strict minimum",
    Why.CONE_BOTH: "both discs wedged in concave corners with balancing forces",
    Why.CONE_BOUNDARY: "on the boundary of a corner's force cone (a zero multiplier)",
}


def _exact_status(scene):
    """Equilibrium and stability of the disc-finger contacts, decided exactly on the part ``B``."""
    B = Polygon(tuple(_exv(v) for v in scene.polygon.vertices), scene.polygon.notes)
    b = _exv(scene.center_of_mass)
    radii = tuple(Rational(x) for x in scene.finger_radius)
    cs = scene.require_fingers()
    feats = (cs[0].features(), cs[1].features())
    kind = StanceKind.of(*feats)
    # Per finger: a list of (point on B, inward normal, type) force directions.
    dirs = []
    point_at_convex = False
    for i, c in enumerate(cs):
        k = exact_disc_center(scene, i)
        r = radii[i]
        if r == 0 and c.is_vertex:
            # A point finger (r_i = 0) at a vertex pushes in the cone of the two edge normals.
            v = c.edge
            dirs.append([(B.vertex(v), B.inward_normal(j), "corner") for j in (v - 1, v)])
            point_at_convex = point_at_convex or B.turn(v) > 0
        elif not c.is_vertex:
            dirs.append([(B.point(c.edge, Rational(c.u)), B.inward_normal(c.edge), "edge")])
        elif _concave_feet(B, c.edge, k[1], r):
            v = c.edge
            fe = []
            for j in (v - 1, v):
                a, e = B.edge(j)
                V = sub(e, a)
                u = dot(sub(k[1], a), V) / norm2(V)
                fe.append((B.point(j, u), B.inward_normal(j), "corner"))
            dirs.append(fe)
        else:
            V = B.vertex(c.edge)
            dirs.append([(V, ((V[0] - k[1][0]) / r, (V[1] - k[1][1]) / r), "arc")])
    cols = [contact_wrench(p, nrm, b) for d in dirs for p, nrm, _ in d]
    lam = solve_multipliers(cols, UP_WRENCH)
    if lam is None:
        return GraspStatus(False, False, Stability.NOT_EQUILIBRIUM, kind, feats, None, None, None,
                           "not an equilibrium: no compressive disc-contact forces along the contact normals "
                           "balance gravity")
    lam = tuple(lam)
    lemma = None
    if len(cols) == 2:
        (p1, n1, t1), (p2, n2, t2) = dirs[0][0], dirs[1][0]
        parallel = cross(n1, n2) == 0
        if not parallel and lam[0] != 0 and lam[1] != 0:
            lemma = disc_lemma_value(p1, n1, t1, p2, n2, t2, lam[0], lam[1], b, radii)
        stab, why_code = edge_stability(parallel, lam, lemma)
        why = REASONS[why_code]
        if why_code is Why.LEMMA_POSITIVE and "arc" in (t1, t2):
            why += " (a disc at a convex vertex: the paper's footnote, typically not a minimum)"
    else:
        single = [d[0][2] for d in dirs if len(d) == 1]
        stab, why_code = corner_stability(lam, cols, convex_point=point_at_convex, curved_vs_corner="arc" in single)
        why = REASONS[why_code]
    return GraspStatus(True, stab is Stability.BASKET, stab, kind, feats, lam, None, lemma,
                       ("a basket grasp: " if stab is Stability.BASKET else "an equilibrium but not a basket: ") + why)


def disc_lemma_value(c1, n1, t1, c2, n2, t2, lam1, lam2, com, r):
    """Lemma II.2 for disc fingers, exactly: :func:`~exactgrasp.mechanics.stability.lemma_II2_value`
    with each contact's radius term (negative: local minimum).

    ``r`` is one radius or a pair ``(r1, r2)``; ``c_i`` the contact points on ``B``, ``n_i`` inward
    normals (non-unit for edges, unit for arcs), ``lam_i`` their multipliers, ``t_i`` ``"edge"``
    or ``"arc"``.  An edge contributes ``-lam^_i (rho_i + r)`` (the paper's term), a disc at a
    convex vertex ``+lam^_i rho_i (rho_i + r) / r`` (the c-obstacle is an arc of radius ``r``
    there, the classifier's curvature term; ``proofs/proof_disc_vertex.py``).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> disc_lemma_value((Q(0), Q(0)), (Q(1), Q(1)), "edge", (Q(2), Q(0)), (Q(-1), Q(1)), "edge",
    ...                  Q(1, 2), Q(1, 2), (Q(1), Q(-5)), Q(0))
    mpq(-8,1)
    """
    rs = tuple(r) if isinstance(r, (tuple, list)) else (r, r)
    terms, curved = [], []
    for lam, nn, t, ri in ((lam1, n1, t1, rs[0]), (lam2, n2, t2, rs[1])):
        if t == "arc":  # |n| = 1: lam^ = lam
            terms.append(lam * ri)
            curved.append(ri)
            continue
        curved.append(None)
        if ri == 0:
            terms.append(0)
            continue
        N = norm2(nn)
        root = _sqrt_exact(N)
        terms.append((lam * root if root is not None else lam * Algebraic.sqrt(N)) * ri)
    return lemma_II2_value(c1, n1, c2, n2, lam1, lam2, com, radius_terms=tuple(terms), curved=tuple(curved))
