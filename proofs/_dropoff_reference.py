"""Reference implementation of the critical points of sigma in contact space (paper section V).

Not a test module and not engine code: small exact functions, generic over
the number field (sympy numbers, ``gmpy2.mpq``; only ``+ - * /`` and
comparisons), that a future ``exactgrasp`` drop-off module can be compared
against.  The derivations are in ``proofs/proof_sigma_critical.py``.

Conventions (as in the engine): the polygon is counter-clockwise, edge ``j``
is ``P_j + u V_j`` (``u`` in ``[0, 1]``), inward normal ``n_j = rot90(V_j)``.  A
finger at vertex ``V = P_j`` has the incoming edge vector ``a_prev = V_{j-1}``
and the outgoing edge vector ``a_next = V_j``; moving the finger off ``V`` onto
edge ``j`` goes along ``+a_next``, onto edge ``j-1`` along ``-a_prev``.

``sigma(s1, s2) = |p(s1) - p(s2)|``.  Contact-space rectangles are scaled
copies of ``[0, 1]^2`` (``s = S_j + |V_j| u``), so critical points and their
types are the same in ``u`` as in arclength.

Results (see the proof file for the derivations):

* interior of a rectangle of non-parallel edges: ``sigma^2`` is a positive
  definite quadratic; its only critical point is its minimiser, the
  intersection of the two edge lines, where ``sigma = 0``; for distinct edges of
  a simple polygon it is never in the open rectangle, so ``sigma`` has no
  critical point there;
* parallel distinct edges: ``sigma^2`` depends on ``u1 - mu u2`` only; the
  critical set is the (degenerate) segment ``u1 - mu u2 = s*`` (the two edges
  facing each other), at ``sigma`` = distance between the edge lines;
* bounding line "finger 1 at vertex ``V``, finger 2 on edge ``k``": the only
  critical point of ``sigma`` restricted to the line is the foot of the
  perpendicular ``u* = (V - P_k).V_k/|V_k|^2``; it is a critical point of ``sigma``
  on ``U`` iff the two transverse slopes ``(V - p).a_next`` and ``-(V - p).a_prev``
  (``p = P_k + u* V_k``) have the same sign: a **saddle** if both are negative
  (moving finger 1 off ``V`` either way decreases ``sigma``), a local **minimum**
  if both are positive;
* rectangle corner (both fingers at vertices): the four one-sided slopes,
  taken in the cyclic order around the corner, decide: 4 sign changes =
  saddle, 0 = extremum, 2 = regular point;
* a saddle on a bounding line is a frictionless two-finger equilibrium
  (both contact forces along the inter-finger line, compressive) iff moreover
  ``(V - p).n_k > 0`` (``V`` on the inner side of edge ``k``'s line): see
  :func:`vertex_edge_is_frictionless_equilibrium`.
"""
from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

Vec = Tuple[Any, Any]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _rot90(a):
    return (-a[1], a[0])


def _sgn(x) -> int:
    return 1 if x > 0 else (-1 if x < 0 else 0)


def _strictly_between_0_1(x) -> Optional[bool]:
    """``0 < x < 1``, or ``None`` when undecidable (symbolic input)."""
    try:
        return bool(0 < x) and bool(x < 1)
    except TypeError:
        return None


def sigma2(Pj: Vec, Vj: Vec, Pk: Vec, Vk: Vec, u1: Any, u2: Any) -> Any:
    """``sigma^2 = |P_j + u1 V_j - P_k - u2 V_k|^2`` in rectangle ``R_jk``."""
    d = (Pj[0] + u1 * Vj[0] - Pk[0] - u2 * Vk[0], Pj[1] + u1 * Vj[1] - Pk[1] - u2 * Vk[1])
    return _dot(d, d)


def sigma2_hessian(Vj: Vec, Vk: Vec):
    """The (constant) Hessian of ``sigma^2`` in ``(u1, u2)``; determinant ``4 cross(V_j, V_k)^2``."""
    g = _dot(Vj, Vk)
    return ((2 * _dot(Vj, Vj), -2 * g), (-2 * g, 2 * _dot(Vk, Vk)))


def rectangle_critical_set(Pj: Vec, Vj: Vec, Pk: Vec, Vk: Vec) -> Dict[str, Any]:
    """The critical points of ``sigma^2`` on the whole ``(u1, u2)`` plane of rectangle ``R_jk``.

    Returns ``{"kind": "point", "u": (u1, u2), "sigma2": 0, "in_open_square": bool}`` (``None`` for symbolic input) for
    non-parallel edges (the minimiser: the edge lines' intersection), or
    ``{"kind": "line", "mu": mu, "s": s*, "sigma2": value}`` for parallel edges (the
    critical set ``u1 - mu u2 = s*``).  A critical point of ``sigma`` (where ``sigma > 0``)
    is a critical point of ``sigma^2``, so ``sigma`` has one in the open rectangle only if
    ``kind == "line"`` and the line meets it.
    """
    delta = _sub(Pj, Pk)
    D = _cross(Vk, Vj)
    if D != 0:
        # P_j + u1 V_j = P_k + u2 V_k  <=>  [V_j, -V_k] u = -delta (Cramer, det = D)
        rhs = (-delta[0], -delta[1])
        u1 = _cross(rhs, (-Vk[0], -Vk[1])) / D
        u2 = _cross(Vj, rhs) / D
        a, b = _strictly_between_0_1(u1), _strictly_between_0_1(u2)
        inside = None if None in (a, b) else (a and b)
        return {"kind": "point", "u": (u1, u2), "sigma2": 0 * D, "in_open_square": inside}
    vv = _dot(Vj, Vj)
    mu = _dot(Vk, Vj) / vv
    s = -_dot(delta, Vj) / vv
    perp = (delta[0] + s * Vj[0], delta[1] + s * Vj[1])
    return {"kind": "line", "mu": mu, "s": s, "sigma2": _dot(perp, perp)}


def vertex_edge_critical(V: Vec, a_prev: Vec, a_next: Vec, Pk: Vec, Vk: Vec) -> Optional[Dict[str, Any]]:
    """The critical point of ``sigma`` on the bounding line "finger 1 at ``V``, finger 2 on edge ``k``".

    Returns ``None`` if the foot of the perpendicular is not strictly inside edge
    ``k`` (then the only candidate is a rectangle corner, see
    :func:`vertex_vertex_type`), else a dict with ``u`` (= ``u*``), ``sigma2``, the
    transverse ``slopes`` ``(d sigma^2/2 onto edge j, onto edge j-1)`` and ``type`` in
    ``saddle`` / ``min`` / ``regular`` / ``degenerate``.
    For finger 2 at the vertex and finger 1 on the edge, swap the fingers (``sigma``
    is symmetric).
    """
    vv = _dot(Vk, Vk)
    u = _dot(_sub(V, Pk), Vk) / vv
    if not (0 < u < 1):
        return None
    p = (Pk[0] + u * Vk[0], Pk[1] + u * Vk[1])
    d = _sub(V, p)
    s_next = _dot(d, a_next)          # finger 1 moves to V + eps a_next
    s_prev = -_dot(d, a_prev)         # finger 1 moves to V - eps a_prev
    if s_next == 0 or s_prev == 0:
        kind = "degenerate"
    elif s_next < 0 and s_prev < 0:
        kind = "saddle"
    elif s_next > 0 and s_prev > 0:
        kind = "min"
    else:
        kind = "regular"
    return {"u": u, "foot": p, "sigma2": _dot(d, d), "slopes": (s_next, s_prev), "type": kind}


def vertex_vertex_type(V: Vec, a_prev: Vec, a_next: Vec, W: Vec, b_prev: Vec, b_next: Vec) -> str:
    """Type of the rectangle corner "finger 1 at vertex ``V``, finger 2 at vertex ``W``".

    One-sided slopes of ``sigma^2 / 2`` in the cyclic order of the four half-axes
    around the corner: ``+u1`` (finger 1 onto its next edge), ``+u2`` (finger 2 onto
    its next edge), ``-u1`` (finger 1 onto its previous edge), ``-u2``.  Within each
    quadrant sigma is, to first order, linear between its two half-axes, so the
    lower half-link has ``changes / 2`` components.
    """
    d = _sub(V, W)
    slopes = (_dot(d, a_next), -_dot(d, b_next), -_dot(d, a_prev), _dot(d, b_prev))
    if any(s == 0 for s in slopes):
        return "degenerate"
    signs = [_sgn(s) for s in slopes]
    changes = sum(1 for i in range(4) if signs[i] != signs[(i + 1) % 4])
    if changes == 4:
        return "saddle"
    if changes == 2:
        return "regular"
    return "min" if signs[0] > 0 else "max"


def vertex_edge_is_frictionless_equilibrium(V: Vec, a_prev: Vec, a_next: Vec, Pk: Vec, Vk: Vec, u: Any) -> bool:
    """Frictionless two-finger equilibrium (no gravity) with finger 1 at ``V``, finger 2 at ``P_k + u V_k``.

    Two contact forces balance iff they are opposite and on one line: finger 2
    pushes along ``n_k`` (``lam > 0``), so the line through both contacts must be
    parallel to ``n_k`` and finger 1's force ``-lam n_k`` must lie in the vertex's
    force cone ``cone(n_{j-1}, n_j)`` (closed).
    """
    p = (Pk[0] + u * Vk[0], Pk[1] + u * Vk[1])
    d = _sub(V, p)
    nk = _rot90(Vk)
    if _cross(d, nk) != 0:
        return False
    f = (-nk[0], -nk[1])
    na, nb = _rot90(a_prev), _rot90(a_next)
    den = _cross(na, nb)
    if den == 0:
        return _cross(na, f) == 0 and _dot(na, f) > 0
    la = _cross(f, nb) / den
    lb = _cross(na, f) / den
    return la >= 0 and lb >= 0
