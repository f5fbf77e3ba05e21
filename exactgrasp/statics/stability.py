"""Stability of two-finger equilibrium stances (paper Lemma II.2 and section III).

Edge-edge stances: Lemma II.2.  With unit normals ``n_i``, multipliers
``lam_i`` (``lam_1 n_1 + lam_2 n_2 = e``), the signed distances ``rho_i`` of
the contacts from the intersection ``p`` of the normal lines
(``p = c_i + rho_i n_i``), finger radii ``r_i`` and the height ``y_cm`` of the
centre of mass above ``p``, the stance is a local minimum of the potential iff

    L = -lam_1 (rho_1 + r_1) - lam_2 (rho_2 + r_2) + y_cm < 0.

With the engine's non-unit rational normals ``n~_i = |n_i| n_i`` the products
``lam_i rho_i = lam~_i rho~_i |n~_i|^2`` are rational, so ``L`` is exact.
``proofs/proof_lemma_II2.py`` shows ``d^2h/dtheta^2 = -L`` along the contour
(``d^2h/dt^2 = -4 L / m(t0)^2`` in the chart parameter) for point and disc
fingers: the lemma and the second-derivative test are one statement.

Vertex stances are decided from the force cone: at a concave (reflex) vertex
the finger sits in a corner and the free space is locally an intersection of
three half-spaces, so multipliers strictly inside the cone give a strict
first-order minimum (a basket); at a convex vertex the free space is locally a
union, and a minimum would need equilibrium with each adjacent normal alone,
which does not happen generically, so such stances are classified unstable.
"""
from __future__ import annotations

from typing import Any, Tuple

from ..geometry.vector import Vec, cross, norm2, sub


def lemma_II2_value(c1: Vec, n1: Vec, c2: Vec, n2: Vec, lam1: Any, lam2: Any, com: Vec,
                    radius_terms: Tuple[Any, Any] = (0, 0)) -> Any:
    """The expression ``L`` of Lemma II.2 (negative means local minimum).

    Parameters
    ----------
    c1, c2 : vectors
        Contact points.
    n1, n2 : vectors
        Non-unit inward normals at the contacts.
    lam1, lam2 : field elements
        Multipliers on ``n1, n2`` with ``lam1 n1 + lam2 n2 = (0, 1)``.
    com : vector
        Centre of mass.
    radius_terms : pair
        ``lam_i r_i`` with unit-normal multipliers (``lam~_i |n~_i| r_i``);
        zero for point fingers.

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
    return (-lam1 * rho1 * norm2(n1) - lam2 * rho2 * norm2(n2) + y_cm
            - radius_terms[0] - radius_terms[1])


def classify_lemma_value(value: Any) -> str:
    """``"basket"`` if ``value < 0``, ``"unstable"`` if ``> 0``, else ``"degenerate"``."""
    if value < 0:
        return "basket"
    if value > 0:
        return "unstable"
    return "degenerate"
