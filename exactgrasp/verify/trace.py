"""Claims about the traced sigma0-contour: continuity, rectangles, no barrier inside an arc."""
from __future__ import annotations

from typing import Any, Mapping

from ..geometry.vector import cross, sub
from ..numbers import Algebraic, Rational

from ._base import (_QUARTER, _get, _malformed, on_edge)
from .escape import _padd, _pmul, _trim


class TraceClaims:
    def trace_point(self, pt: Any, where: str):
        """Contacts and rotation of a trace point, checked to lie on the sigma0-contour."""
        if not isinstance(pt, dict):
            raise _malformed("a trace point must be an object", where)
        e1, u1 = self.contact(_get(pt, "finger1", dict, where), f"{where}.finger1", 0)
        e2, u2 = self.contact(_get(pt, "finger2", dict, where), f"{where}.finger2", 1)
        c, s = self.rotation(pt, where)
        p1, p2 = self.point(e1, u1, 0), self.point(e2, u2, 1)
        d = sub(p1, p2)
        w = sub(*self.x)
        self.claim(f"{where}: on the sigma0-contour, R (p1 - p2) == x1 - x2",
                   (c * d[0] - s * d[1], s * d[0] + c * d[1]) == w, "the contacts do not reach the fingers")
        return (p1, p2, c, s)

    def trace(self) -> None:
        """Re-check each traced contour piece: continuity from the grasp to its exit, and no
        compressive equilibrium other than a strict minimum strictly inside any arc."""
        traces = self.cert.get("trace")
        if traces is None:
            return
        if not isinstance(traces, list):
            raise _malformed("'trace' must be a list", "trace")
        x1, x2 = self.x
        seen: set = set()
        for ti, tr in enumerate(traces):
            where = f"trace[{ti}]"
            segs = _get(tr, "segments", list, where)
            prev = (x1, x2, 1, 0)
            for si, seg in enumerate(segs):
                sw = f"{where}.segments[{si}]"
                a = self.trace_point(_get(seg, "start", dict, sw), f"{sw}.start")
                b = self.trace_point(_get(seg, "end", dict, sw), f"{sw}.end")
                self.claim(f"{sw}: starts where the previous piece ended (the grasp for the first)",
                           a == prev, "the contour pieces do not connect")
                self.rect(seg, sw, a, b)
                kind = _get(seg, "kind", str, sw)
                j, k = seg["rect"]
                parallel = cross(self.Ps[0].edge_vector(j), self.Ps[1].edge_vector(k)) == 0
                # An arc is the sigma0-ellipse of two non-parallel edges; parallel edges give a
                # straight piece (paper section II).
                self.claim(f"{sw}: kind {kind!r} fits its rectangle's edges",
                           kind in ("arc", "line") and (kind == "line") == parallel,
                           f"kind {kind!r} on {'parallel' if parallel else 'non-parallel'} edges")
                if kind == "arc":
                    self.arc_interior(seg, sw, a, b)
                prev = b
            closed = _get(tr, "closed", bool, where)
            grasp = (x1, x2, 1, 0)
            self.claim(f"{where}: 'closed' says whether the contour returns to the grasp",
                       closed == (bool(segs) and prev == grasp),
                       f"'closed' is {closed} but the last piece {'ends' if prev == grasp else 'does not end'} "
                       "at the grasp")
            label = _get(tr, "direction", str, where)
            self.claim(f"{where}: direction is '+' or '-', one trace each", label in ("+", "-") and
                       label not in seen, f"direction {label!r} (seen {sorted(seen)})")
            seen.add(label)
            exit_id = _get(tr, "exit", str, where, optional=True)
            if exit_id is not None and segs:
                info = self.by_id.get(exit_id)
                self.claim(f"{where}: ends at its exit stance {exit_id!r}", info is not None and
                           "point" in info and info["point"] == prev, "the last piece does not end there")

    def rect(self, seg: Mapping, where: str, a, b) -> None:
        """The piece's rectangle ``[j, k]`` (finger 1 on edge ``j`` of P1, finger 2 on edge ``k``
        of P2) holds both its end contacts: the arc equations are written on those edges."""
        r = _get(seg, "rect", list, where)
        if len(r) != 2 or not all(isinstance(i, int) and not isinstance(i, bool) for i in r):
            raise _malformed(f"'rect' must be [j, k], got {r!r}", where)
        j, k = r
        P1, P2 = self.Ps
        self.claim(f"{where}: rectangle edges in range", 0 <= j < P1.n and 0 <= k < P2.n,
                   f"rect [{j}, {k}] for edge counts ({P1.n}, {P2.n})")
        on = [on_edge(P1, j, a[0]) and on_edge(P1, j, b[0]), on_edge(P2, k, a[1]) and on_edge(P2, k, b[1])]
        self.claim(f"{where}: the piece's end contacts lie on its rectangle's edges", all(on),
                   f"finger 1 on edge {j}{self.on_whose(0)}: {on[0]}, finger 2 on edge {k}{self.on_whose(1)}: {on[1]}")

    def arc_interior(self, seg: Mapping, where: str, a, b) -> None:
        j, k = _get(seg, "rect", list, where)
        q = _get(seg, "chart", int, where)
        ts = _get(seg, "t", list, where)
        if len(ts) != 2:
            raise _malformed(f"'t' must be [t_start, t_end], got {len(ts)} value(s)", f"{where}.t")
        t0, t1 = (self.num(v, f"{where}.t") for v in ts)
        P1, P2 = self.Ps
        C, S, m, Q, det = arc_height_slope(P1, P2, self.b, self.x, j, k, q)
        for tv, (_, _, cc, ss) in ((t0, a), (t1, b)):
            val = (_rat_at(C, m, tv), _rat_at(S, m, tv))
            self.claim(f"{where}: the chart parameter t reproduces the rotation at the arc's ends",
                       val[0] == cc and val[1] == ss, "it does not")
        self.claim(f"{where}: the height is not constant along the arc", bool(Q),
                   "it is: every interior point is an equilibrium, none a strict minimum")
        lo, hi = (t0, t1) if t0 <= t1 else (t1, t0)
        from ..numbers import real_roots_in

        nj, nk = P1.inward_normal(j), P2.inward_normal(k)
        dn = cross(nj, nk)
        dQ = _deriv(Q)
        for r in real_roots_in(Q, lo, hi, closed=False):
            # Multipliers on the normals balancing the body-frame up direction (s, c) at r.
            g = [_rat_at(S, m, r), _rat_at(C, m, r)]
            lam1 = (g[0] * nk[1] - g[1] * nk[0]) / dn
            lam2 = (nj[0] * g[1] - nj[1] * g[0]) / dn
            if lam1 < 0 or lam2 < 0:
                continue
            # At a root of Q, h'' = Q'(r) / (det m^3) and m > 0: its sign is that of Q'(r) det.
            curv = _rat_at(dQ, [Rational(1)], r) * det
            self.claim(f"{where}: every compressive equilibrium strictly inside the arc is a strict "
                       "minimum of the height (the exit is the first barrier)", curv > 0,
                       f"an equilibrium that is not a minimum lies at t ~ {float(r):.6g}")


def arc_height_slope(P1, P2, b, x, j: int, k: int, q: int):
    """The height of the centre of mass along the sigma0-arc of rectangle ``(j, k)`` in chart ``q``.

    Returns ``(C, S, m, Q, det)``, exact rational polynomials in the chart parameter ``t``
    (coefficients low to high): the rotation is ``cos = C / m``, ``sin = S / m`` with
    ``m = 1 + t^2`` (the half-angle parametrization turned by the quarter turn ``q``), and the
    height's slope is ``dh/dt = Q / (det m^3)``, ``det = V_k x V_j`` the edges' cross product
    (non-zero on an arc).  Finger 1's contact on edge ``j`` is ``u1 = U / (m det)`` from
    ``R^T (x1 - x2) = p1 - p2``; the height is ``h = N / (det m^2)`` and
    ``Q = N' m - 2 N m'``.  ``tests/test_verify.py`` checks this against a symbolic derivation.
    """
    cq, sq = _QUARTER[q % 4]
    C = [Rational(cq), Rational(-2 * sq), Rational(-cq)]
    S = [Rational(sq), Rational(2 * cq), Rational(-sq)]
    m = [Rational(1), Rational(0), Rational(1)]
    Pj, Vj, Pk, Vk = P1.vertex(j), P1.edge_vector(j), P2.vertex(k), P2.edge_vector(k)
    w = sub(*x)
    dP = (Pj[0] - Pk[0], Pj[1] - Pk[1])
    RX = _padd(_padd(_scale(C, w[0]), _scale(S, w[1])), _scale(m, -dP[0]))
    RY = _padd(_padd(_scale(S, -w[0]), _scale(C, w[1])), _scale(m, -dP[1]))
    det = Vk[0] * Vj[1] - Vk[1] * Vj[0]
    U = _padd(_scale(RX, -Vk[1]), _scale(RY, Vk[0]))
    A = _padd(_scale(m, (b[0] - Pj[0]) * det), _scale(U, -Vj[0]))
    B = _padd(_scale(m, (b[1] - Pj[1]) * det), _scale(U, -Vj[1]))
    N = _padd(_pmul(S, A), _pmul(C, B))
    Q = _trim(_padd(_pmul(_deriv(N), m), _scale(_pmul(N, _deriv(m)), -2)))
    return C, S, m, Q, det


def _scale(p, c):
    return [c * x for x in p]


def _deriv(p):
    return [i * p[i] for i in range(1, len(p))]


def _rat_at(num, den, x):
    """``num(x) / den(x)`` exactly, for a rational or algebraic ``x``."""
    if isinstance(x, Algebraic) and not x.is_rational:
        return x.apply_rational_function(num, den)
    v = x.as_rational() if isinstance(x, Algebraic) else x
    ev = lambda cs: sum(cf * v ** i for i, cf in enumerate(cs))  # noqa: E731
    return ev(num) / ev(den)
