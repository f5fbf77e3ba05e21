"""Claims about each stance: two-finger equilibria (exact statics) and single-finger saddles."""
from __future__ import annotations

from typing import Any, Dict, Mapping

from ..geometry.polygon import point_in_polygon
from ..geometry.vector import cross, dot, sub

from ._base import (EXITS, ROLES, SINGLE_FINGER_KINDS,
                    TWO_FINGER_KINDS, _QUARTER, _get, _malformed, _text, cone_feasible)


class StanceClaims:
    def stances(self) -> None:
        raw = _get(self.cert, "stances", list, "")
        self.by_id: Dict[str, Dict[str, Any]] = {}
        for i, st in enumerate(raw):
            if not isinstance(st, dict):
                raise _malformed("a stance must be an object", f"stances[{i}]")
            sid = _get(st, "id", str, f"stances[{i}]")
            self.claim(f"stance id {sid!r} is unique", sid not in self.by_id, "duplicate id")
            kind = _get(st, "kind", str, f"stance {sid!r}")
            exit_of = st.get("exit_of", "missing")
            if exit_of not in (None,) + EXITS:
                raise _malformed(f"'exit_of' must be 'basket', 'path' or null, got {exit_of!r}", f"stance {sid!r}")
            where = f"stance {sid!r}"
            if kind in TWO_FINGER_KINDS:
                info = self.two_finger(st, where, kind)
            elif kind in SINGLE_FINGER_KINDS:
                info = self.single_finger(st, where, kind)
            else:
                raise _malformed(f"unknown stance kind {kind!r}", where)
            info.update(kind=kind, exit_of=exit_of, single=kind in SINGLE_FINGER_KINDS)
            self.by_id[sid] = info

    def two_finger(self, st: Mapping, where: str, kind: str) -> Dict[str, Any]:
        role = _get(st, "role", str, where)
        if role not in ROLES:
            raise _malformed(f"unknown role {role!r}", where)
        (e1, u1) = self.contact(_get(st, "finger1", dict, where), f"{where}.finger1", 0)
        (e2, u2) = self.contact(_get(st, "finger2", dict, where), f"{where}.finger2", 1)
        feats = self.features(st, where, 2)
        actual = [self.feature(e1, u1, 0), self.feature(e2, u2, 1)]
        self.claim(f"{where}: features agree with the contacts' u", feats == actual,
                   f"stated {feats}, but the contacts are {actual}")
        expect = f"{actual[0][0]}-{actual[1][0]}"
        self.claim(f"{where}: kind agrees with the features",
                   kind == expect or (kind == "degenerate" and expect == "edge-edge"),
                   f"kind {kind!r} for features {expect!r}")
        c, s = self.rotation(st, where)
        p1, p2 = self.point(e1, u1, 0), self.point(e2, u2, 1)
        x1, x2 = self.x
        d = sub(p1, p2)
        rd = (c * d[0] - s * d[1], s * d[0] + c * d[1])
        w = sub(x1, x2)
        self.claim(f"{where}: the rotation maps the contacts onto the fingers, R (p1 - p2) == x1 - x2",
                   rd[0] == w[0] and rd[1] == w[1],
                   f"R (p1 - p2) = ({_text(rd[0])}, {_text(rd[1])}), x1 - x2 = ({_text(w[0])}, {_text(w[1])})")
        h = self.num(_get(st, "height", str, where), f"{where}.height")
        g = (s, c)
        expect_h = x1[1] + dot(g, sub(self.b, p1))
        self.claim(f"{where}: height == x1_y + (R (b - p1))_y", h == expect_h,
                   f"stated {_text(h)}, computed {_text(expect_h)}")
        if st.get("t") is not None:
            t = self.num(st["t"], f"{where}.t")
            chart = _get(st, "chart", int, where)
            m = 1 + t * t
            cp, sp = (1 - t * t) / m, (2 * t) / m
            cq, sq = _QUARTER[chart % 4]
            rc, rs = cq * cp - sq * sp, sq * cp + cq * sp
            self.claim(f"{where}: t and chart reproduce the rotation (R = rot(chart 90deg) rot(2 atan t))",
                       rc == c and rs == s, f"t gives ({_text(rc)}, {_text(rs)})")
        # Statics.
        cols = []
        for f, e, u, p in ((0, e1, u1, p1), (1, e2, u2, p2)):
            for nv in self.normals(e, u, f):
                cols.append((nv[0], nv[1], cross(sub(p, self.b), nv)))
        raw = _get(st, "multipliers", list, where)
        lam = [self.num(v, f"{where}.multipliers[{i}]") for i, v in enumerate(raw)]
        target = (s, c, 0)
        feasible = st.get("feasible")
        if feasible is not None and not isinstance(feasible, bool):
            raise _malformed(f"'feasible' must be true or false, got {feasible!r}", where)
        if not lam:
            self.claim(f"{where}: no multipliers stated, and no compressive multipliers exist "
                       "(a stationary point of the height that is not an equilibrium)",
                       not cone_feasible(cols, target),
                       "non-negative multipliers balancing gravity exist")
            compressive = False
        else:
            self.claim(f"{where}: one multiplier per contact normal ({len(cols)})", len(lam) == len(cols),
                       f"{len(lam)} multipliers for {len(cols)} contact normals")
            force = [sum((l * col[r] for l, col in zip(lam, cols)), 0) for r in range(2)]
            moment = sum((l * col[2] for l, col in zip(lam, cols)), 0)
            self.claim(f"{where}: force balance sum lam_i n_i == R^T e",
                       force[0] == target[0] and force[1] == target[1],
                       f"sum lam_i n_i = ({_text(force[0])}, {_text(force[1])}), "
                       f"R^T e = ({_text(target[0])}, {_text(target[1])})")
            self.claim(f"{where}: moment balance sum lam_i (p_i - b) x n_i == 0", moment == 0,
                       f"net moment {_text(moment)}")
            compressive = all(l >= 0 for l in lam)
            self.claim(f"{where}: multipliers >= 0 (compressive equilibrium)" if compressive else
                       f"{where}: a negative multiplier (a stationary point that no compressive forces hold)",
                       True)
        if feasible is not None:
            self.claim(f"{where}: 'feasible' agrees with the multipliers", feasible == compressive,
                       f"stated feasible={feasible}, but the multipliers are "
                       f"{'compressive' if compressive else 'not compressive'}")
        return {"height": h, "role": role, "compressive": compressive, "point": (p1, p2, c, s)}

    def single_finger(self, st: Mapping, where: str, kind: str) -> Dict[str, Any]:
        finger = _get(st, "finger", int, where)
        if finger not in (1, 2):
            raise _malformed(f"'finger' must be 1 or 2, got {finger}", where)
        fk = kind[len("single-finger-"):]
        # Finger i alone on its own polygon; the other finger must be clear of the other polygon.
        P, Po = self.Ps[finger - 1], self.Ps[2 - finger]
        (e, u) = self.contact(_get(st, "contact", dict, where), f"{where}.contact", finger - 1)
        feats = self.features(st, where, 1)
        self.claim(f"{where}: features agree with the contact",
                   feats == [(fk, e)] and (fk == "edge" or u == 0),
                   f"features {feats} for a {fk} contact {(e, _text(u))}")
        c, s = self.rotation(st, where)
        g = (s, c)  # R^T e, the up direction in the body frame
        p = self.point(e, u, finger - 1)
        if fk == "edge":
            nv = P.inward_normal(e)
            self.claim(f"{where}: the rotation turns the edge's inward normal to +y",
                       cross(nv, g) == 0 and dot(nv, g) > 0, "R n is not a positive multiple of +y")
        else:
            self.claim(f"{where}: the up direction lies in the vertex's cone of inward normals",
                       self.in_cone(g, [P.inward_normal(e - 1), P.inward_normal(e)]),
                       "the finger cannot push the part up at this pose")
        w = sub(self.b, p)
        horiz = c * w[0] - s * w[1]  # (R (b - p))_x
        self.claim(f"{where}: the centre of mass is straight above/below the contact", horiz == 0,
                   f"(R (b - p))_x = {_text(horiz)}")
        xi, xo = (self.x[0], self.x[1]) if finger == 1 else (self.x[1], self.x[0])
        vert = dot(g, w)  # (R (b - p))_y
        h = self.num(_get(st, "height", str, where), f"{where}.height")
        self.claim(f"{where}: height == x{finger}_y + (R (b - p))_y", h == xi[1] + vert,
                   f"stated {_text(h)}, computed {_text(xi[1] + vert)}")
        if fk == "edge":
            self.claim(f"{where}: the centre of mass is off the contact's level (a saddle)", vert != 0,
                       "vertical distance 0")
        else:
            concave = P.turn(e) < 0
            above = vert > 0
            self.claim(f"{where}: a saddle (concave vertex with the centre of mass above, or convex below)",
                       concave == above and vert != 0,
                       f"{'concave' if concave else 'convex'} vertex with the centre of mass "
                       f"{'above' if above else 'below'} (a local {'minimum' if concave else 'maximum'})")
        rel = sub(xo, xi)
        po = (c * rel[0] + s * rel[1] + p[0], -s * rel[0] + c * rel[1] + p[1])
        self.claim(f"{where}: the other finger is not strictly inside the part",
                   not point_in_polygon(Po.vertices, po, strict=True),
                   f"finger {3 - finger} is inside the part at body point ({_text(po[0])}, {_text(po[1])})")
        return {"height": h, "role": None, "compressive": True}

    # -- order, path, depth ---------------------------------------------------------
