"""Claims about the traced sigma0-contour: continuity, rectangles, no barrier inside an arc."""
from __future__ import annotations

from typing import Any, Mapping

from ..geometry.vector import cross, sub
from ..numbers import Algebraic, parse_rational

from ._base import (_QUARTER, _get, _malformed, on_edge)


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
            exit_id = tr.get("exit")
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
        import sympy as sp

        j, k = _get(seg, "rect", list, where)
        q = _get(seg, "chart", int, where)
        t0, t1 = (self.num(v, f"{where}.t") for v in _get(seg, "t", list, where))
        P1, P2 = self.Ps
        Pj, Vj, Pk, Vk = P1.vertex(j), P1.edge_vector(j), P2.vertex(k), P2.edge_vector(k)
        t = sp.Symbol("t")
        R = lambda v: sp.Rational(int(v.numerator), int(v.denominator))  # noqa: E731
        cq, sq = _QUARTER[q % 4]
        cphi, sphi = (1 - t ** 2) / (1 + t ** 2), 2 * t / (1 + t ** 2)
        c, s = cq * cphi - sq * sphi, sq * cphi + cq * sphi
        for tv, (_, _, cc, ss) in ((t0, a), (t1, b)):
            cnum, snum, mden = [cq, -2 * sq, -cq], [sq, 2 * cq, -sq], [1, 0, 1]
            val = (_rat_at(cnum, mden, tv), _rat_at(snum, mden, tv))
            self.claim(f"{where}: the chart parameter t reproduces the rotation at the arc's ends",
                       val[0] == cc and val[1] == ss, "it does not")
        w = sub(*self.x)
        rx = c * R(w[0]) + s * R(w[1]) - R(Pj[0] - Pk[0])
        ry = -s * R(w[0]) + c * R(w[1]) - R(Pj[1] - Pk[1])
        det = R(Vk[0] * Vj[1] - Vk[1] * Vj[0])
        u1 = (rx * (-R(Vk[1])) - ry * (-R(Vk[0]))) / det
        p1 = (R(Pj[0]) + u1 * R(Vj[0]), R(Pj[1]) + u1 * R(Vj[1]))
        h = s * (R(self.b[0]) - p1[0]) + c * (R(self.b[1]) - p1[1])
        num, den = sp.fraction(sp.together(sp.diff(h, t)))
        num = sp.Poly(sp.expand(num), t)
        coeffs = [int(x) if x.is_Integer else parse_rational(str(x)) for x in reversed(num.all_coeffs())]
        lo, hi = (t0, t1) if t0 <= t1 else (t1, t0)
        from ..numbers import real_roots_in

        nj, nk = P1.inward_normal(j), P2.inward_normal(k)
        dn = cross(nj, nk)
        for r in real_roots_in(coeffs, lo, hi, closed=False):
            # Multipliers on the normals balancing the body-frame up direction (s, c) at r.
            sv = sp.together(s)
            cv = sp.together(c)
            g = [_ratfun_at(sv, t, r), _ratfun_at(cv, t, r)]
            lam1 = (g[0] * nk[1] - g[1] * nk[0]) / dn
            lam2 = (nj[0] * g[1] - nj[1] * g[0]) / dn
            if lam1 < 0 or lam2 < 0:
                continue
            dd = sp.Poly(sp.expand(sp.diff(num.as_expr(), t) * den), t)
            curv = _poly_at(dd, r)
            self.claim(f"{where}: every compressive equilibrium strictly inside the arc is a strict "
                       "minimum of the height (the exit is the first barrier)", curv > 0,
                       f"an equilibrium that is not a minimum lies at t ~ {float(r):.6g}")


def _rat_at(num, den, x):
    """``num(x) / den(x)`` exactly, for a rational or algebraic ``x``."""
    if isinstance(x, Algebraic) and not x.is_rational:
        return x.apply_rational_function(num, den)
    v = x.as_rational() if isinstance(x, Algebraic) else x
    ev = lambda cs: sum(cf * v ** i for i, cf in enumerate(cs))  # noqa: E731
    return ev(num) / ev(den)


def _poly_at(poly, r):
    coeffs = [parse_rational(str(c)) for c in reversed(poly.all_coeffs())]
    if isinstance(r, Algebraic) and not r.is_rational:
        return r.apply_rational_function(coeffs, [1])
    v = r.as_rational() if isinstance(r, Algebraic) else r
    acc = 0
    for cf in reversed(coeffs):
        acc = acc * v + cf
    return acc


def _ratfun_at(expr, t, r):
    import sympy as sp

    num, den = sp.fraction(expr)
    return _poly_at(sp.Poly(sp.expand(num), t), r) / _poly_at(sp.Poly(sp.expand(den), t), r)

