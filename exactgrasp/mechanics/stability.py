"""Stability of two-finger equilibrium stances (paper Lemma II.2 and section III): the one classifier.

Edge-type contacts: Lemma II.2.  With unit normals ``n_i``, multipliers ``lam_i``
(``lam_1 n_1 + lam_2 n_2 = e``), the signed distances ``rho_i`` of the contacts from the
intersection ``p`` of the normal lines (``p = c_i + rho_i n_i``), finger radii ``r_i`` and the
height ``y_cm`` of the centre of mass above ``p``, the stance is a local minimum of the
potential iff

    L = -lam_1 (rho_1 + r_1) - lam_2 (rho_2 + r_2) + y_cm < 0.

With the engine's non-unit rational normals ``n~_i = |n~_i| n_i`` the products
``lam_i rho_i = lam~_i rho~_i |n~_i|^2`` are rational, so ``L`` is exact for point fingers.
A contact against a *curved* obstacle -- a disc of radius ``r`` at a convex vertex of the
part, where the finger's centre moves on an arc of radius ``r`` about the vertex -- adds the
curvature term ``lam (rho + r)^2 / r`` (``proofs/proof_disc_vertex.py``), which turns that
contact's ``-lam (rho + r)`` into ``+lam rho (rho + r) / r``.  ``proofs/proof_lemma_II2.py``
shows ``d^2h/dtheta^2 = -L`` along the contour for point and disc fingers: the lemma and the
second-derivative test are one statement.

Vertex stances are decided from the force cone (:func:`corner_stability`): at a concave
(reflex) vertex the finger sits in a corner and the free space is locally an intersection
of three half-spaces, so multipliers strictly inside the cone give a strict first-order
minimum (a basket); at a convex vertex the free space is locally a union, and a minimum
would need equilibrium with each adjacent normal alone, which does not happen generically,
so such stances are classified unstable.

Every classification of a stance in exactgrasp goes through :func:`edge_stability` or
:func:`corner_stability`; callers word the reasons for their own reports.
"""
from __future__ import annotations

from enum import StrEnum
from typing import Any, Optional, Sequence, Tuple

from ..geometry.vector import Vec, cross, norm2, sub
from .wrench import det3

__all__ = ["Stability", "Why", "lemma_II2_value", "classify_lemma_value", "edge_stability",
           "corner_cone_position", "corner_stability"]


class Stability(StrEnum):
    """How a stance (or a piece of stances) behaves under gravity."""

    BASKET = "basket"
    UNSTABLE = "unstable"
    DEGENERATE = "degenerate"
    NOT_EQUILIBRIUM = "not-equilibrium"


class Why(StrEnum):
    """Which rule decided a stability (callers turn it into their own sentence)."""

    PARALLEL = "parallel"            # parallel contact normals: level sliding
    ONE_LOADED = "one-loaded"        # a zero multiplier on an edge contact: a saddle
    LEMMA_NEGATIVE = "lemma-negative"
    LEMMA_POSITIVE = "lemma-positive"
    LEMMA_ZERO = "lemma-zero"
    CONVEX_VERTEX = "convex-vertex"  # a point finger at a convex vertex
    CURVED_VS_CORNER = "curved-vs-corner"
    CONE_STRICT = "cone-strict"
    CONE_BOTH = "cone-both"
    CONE_BOUNDARY = "cone-boundary"


def lemma_II2_value(c1: Vec, n1: Vec, c2: Vec, n2: Vec, lam1: Any, lam2: Any, com: Vec,
                    radius_terms: Tuple[Any, Any] = (0, 0),
                    curved: Tuple[Optional[Any], Optional[Any]] = (None, None)) -> Any:
    """The expression ``L`` of Lemma II.2 (negative means local minimum).

    Parameters
    ----------
    c1, c2 : vectors
        Contact points on the part.
    n1, n2 : vectors
        Inward normals at the contacts (non-unit for edges; unit for a curved contact).
    lam1, lam2 : field elements
        Multipliers on ``n1, n2`` with ``lam1 n1 + lam2 n2 = (0, 1)``.
    com : vector
        Centre of mass.
    radius_terms : pair
        ``lam_i r_i`` with unit-normal multipliers (``lam~_i |n~_i| r_i``); zero for point
        fingers.
    curved : pair
        ``r_i`` for a contact whose obstacle is an arc of radius ``r_i`` about ``c_i`` (a disc
        finger at a convex vertex; ``n_i`` unit), else ``None``: adds ``lam_i (rho_i + r_i)^2 / r_i``.

    Examples
    --------
    A square hanging in a V of two fingers below its centre is stable:

    >>> from exactgrasp.numbers import Rational as Q
    >>> lemma_II2_value((Q(0), Q(0)), (Q(1), Q(1)), (Q(2), Q(0)), (Q(-1), Q(1)),
    ...                 Q(1, 2), Q(1, 2), (Q(1), Q(-5)))
    mpq(-8,1)
    """
    dn = cross(n1, n2)
    d = sub(c2, c1)
    rho1 = cross(d, n2) / dn
    rho2 = -cross(n1, d) / dn
    p_y = c1[1] + rho1 * n1[1]
    y_cm = com[1] - p_y
    total = (-lam1 * rho1 * norm2(n1) - lam2 * rho2 * norm2(n2) + y_cm
             - radius_terms[0] - radius_terms[1])
    for lam, rho, r in ((lam1, rho1, curved[0]), (lam2, rho2, curved[1])):
        if r is not None:
            total = total + lam * (rho + r) * (rho + r) / r
    return total


def classify_lemma_value(value: Any) -> Stability:
    """``basket`` if ``value < 0``, ``unstable`` if ``> 0``, else ``degenerate``."""
    if value < 0:
        return Stability.BASKET
    if value > 0:
        return Stability.UNSTABLE
    return Stability.DEGENERATE


_LEMMA_WHY = {Stability.BASKET: Why.LEMMA_NEGATIVE, Stability.UNSTABLE: Why.LEMMA_POSITIVE,
              Stability.DEGENERATE: Why.LEMMA_ZERO}


def edge_stability(parallel: bool, lam: Sequence[Any], lemma: Any = None) -> Tuple[Stability, Why]:
    """Stability of two single-normal contacts (edges, or a disc on an arc) in equilibrium.

    ``parallel``: the two contact normals are parallel (the part slides level); ``lam`` the two
    multipliers; ``lemma`` Lemma II.2's value (needed only when neither rule above decides).
    """
    if parallel:
        return Stability.DEGENERATE, Why.PARALLEL
    if lam[0] == 0 or lam[1] == 0:
        return Stability.UNSTABLE, Why.ONE_LOADED
    stab = classify_lemma_value(lemma)
    return stab, _LEMMA_WHY[stab]


def corner_cone_position(lam, cols) -> str:
    """Where gravity's reaction sits in the force cone of contacts in concave corners.

    ``"strict"``: every multiplier positive on independent wrenches (a strict
    minimum); ``"both"``: two corner contacts with at least three positive
    multipliers; ``"boundary"``: a zero multiplier (degenerate).
    """
    if all(x > 0 for x in lam) and (len(cols) != 3 or det3(*cols) != 0):
        return "strict"
    if len(lam) == 4 and sum(1 for x in lam if x > 0) >= 3:
        return "both"
    return "boundary"


def corner_stability(lam, cols, convex_point: bool, curved_vs_corner: bool = False) -> Tuple[Stability, Why]:
    """Stability of an equilibrium with at least one finger in a vertex corner.

    ``convex_point``: a point finger sits at a convex vertex (no minimum); ``curved_vs_corner``:
    a disc at a convex vertex against a corner-wedged disc (not decided, reported unstable).
    """
    if convex_point:
        return Stability.UNSTABLE, Why.CONVEX_VERTEX
    if curved_vs_corner:
        return Stability.UNSTABLE, Why.CURVED_VS_CORNER
    cone = corner_cone_position(lam, cols)
    if cone == "strict":
        return Stability.BASKET, Why.CONE_STRICT
    if cone == "both":
        return Stability.BASKET, Why.CONE_BOTH
    return Stability.DEGENERATE, Why.CONE_BOUNDARY
