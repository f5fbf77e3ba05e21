"""Claims about the drop-off saddles: frictionless antipodal squeezes at the stated opening."""
from __future__ import annotations


from ..geometry.vector import cross, dot, norm2, sub
from ..numbers import Algebraic

from ._base import (SADDLE_KINDS, _get, _malformed, _text, on_edge)


class DropOffClaims:
    def drop_off(self) -> None:
        d = self.cert.get("drop_off")
        if d is None:
            return
        if not isinstance(d, dict):
            raise _malformed("'drop_off' must be an object", "drop_off")
        s1 = self.num(_get(d, "sigma1_squared", str, "drop_off"), "drop_off.sigma1_squared")
        margin = self.num(_get(d, "margin", str, "drop_off"), "drop_off.margin")
        saddles = _get(d, "saddles", list, "drop_off")
        if not saddles:
            raise _malformed("'saddles' must not be empty", "drop_off")
        s0 = self.sigma0_sq
        self.claim("drop_off: sigma1 >= sigma0", s1 >= s0,
                   f"sigma1^2 = {_text(s1)} < sigma0^2 = {_text(s0)}")
        for i, sd in enumerate(saddles):
            where = f"drop_off.saddles[{i}]"
            if not isinstance(sd, dict):
                raise _malformed("a saddle must be an object", where)
            kind = _get(sd, "kind", str, where)
            if kind not in SADDLE_KINDS:
                raise _malformed(f"unknown saddle kind {kind!r}", where)
            feats = self.features(sd, where, 2)
            e1, u1 = self.contact(_get(sd, "finger1", dict, where), f"{where}.finger1", 0)
            e2, u2 = self.contact(_get(sd, "finger2", dict, where), f"{where}.finger2", 1)
            p1, p2 = self.point(e1, u1, 0), self.point(e2, u2, 1)
            chord = sub(p1, p2)
            if "sigma_squared" in sd:
                # A saddle the flooded region meets only above its own value (after a merge).
                own = self.num(_get(sd, "sigma_squared", str, where), f"{where}.sigma_squared")
                self.claim(f"{where} ({kind}): sigma_squared == |p1 - p2|^2 <= sigma1_squared",
                           norm2(chord) == own and own <= s1,
                           f"|p1 - p2|^2 = {_text(norm2(chord))}, stated {_text(own)}, sigma1^2 = {_text(s1)}")
            else:
                self.claim(f"{where} ({kind}): sigma1_squared == |p1 - p2|^2", norm2(chord) == s1,
                           f"|p1 - p2|^2 = {_text(norm2(chord))}, stated sigma1^2 = {_text(s1)}")
            if kind == "edge-edge":
                ok = all(f[0] == "edge" for f in feats)
                self.claim(f"{where}: edge-edge features are two edges", ok, f"{feats}")
                (_, j), (_, k) = feats
                P1, P2 = self.Ps
                self.claim(f"{where}: the feature edges are in range", 0 <= j < P1.n and 0 <= k < P2.n,
                           f"edges ({j}, {k}) for {P1.n}- and {P2.n}-gons")
                on = [on_edge(P1, j, p1), on_edge(P2, k, p2)]
                self.claim(f"{where}: the contacts lie on the stated edges", all(on),
                           f"finger1 on edge {j}: {on[0]}, finger2 on edge {k}: {on[1]}")
                vj, vk = P1.edge_vector(j), P2.edge_vector(k)
                self.claim(f"{where}: the chord is perpendicular to both parallel edges",
                           cross(vj, vk) == 0 and dot(chord, vj) == 0 and dot(chord, vk) == 0,
                           "the edges are not parallel or the chord is not perpendicular to them")
                n1, n2 = [P1.inward_normal(j)], [P2.inward_normal(k)]
            else:
                actual = [self.feature(e1, u1, 0), self.feature(e2, u2, 1)]
                self.claim(f"{where}: features agree with the contacts' u", feats == actual,
                           f"stated {feats}, but the contacts are {actual}")
                self.claim(f"{where}: kind agrees with the features",
                           kind == f"{actual[0][0]}-{actual[1][0]}", f"kind {kind!r}")
                n1, n2 = self.normals(e1, u1, 0), self.normals(e2, u2, 1)
            if "segment" in sd:
                self._segment(sd, where, kind, feats, s1 if "sigma_squared" not in sd else own)
            self.claim(f"{where}: frictionless antipodal equilibrium squeezing the part "
                       "(p2 - p1 in the normal cone at p1, p1 - p2 in the cone at p2)",
                       self.in_cone(sub(p2, p1), n1) and self.in_cone(chord, n2),
                       "the contact normals do not point along the chord towards the other finger")
        if "rotation" in d:
            self._pose(d, saddles[0], s1)
        expect = Algebraic.sqrt(s1) - Algebraic.sqrt(s0)
        self.claim("drop_off: margin == sqrt(sigma1^2) - sqrt(sigma0^2)", margin == expect,
                   f"stated {_text(margin)}, computed {_text(expect)}")

    # -- driver ---------------------------------------------------------------------

    def _segment(self, sd, where: str, kind: str, feats, s2) -> None:
        """A parallel-edge saddle's segment of antipodal grasps: both ends on the feature edges,
        each a chord of squared length ``s2``."""
        seg = _get(sd, "segment", list, where)
        self.claim(f"{where}: a segment is stated only for an edge-edge saddle", kind == "edge-edge",
                   f"'segment' given for a {kind} saddle")
        if len(seg) != 2 or not all(isinstance(e, list) and len(e) == 2 for e in seg):
            raise _malformed("'segment' must be two [u1, u2] pairs", f"{where}.segment")
        (_, j), (_, k) = feats
        for m, (a, b) in enumerate(seg):
            u1, u2 = self.num(a, f"{where}.segment[{m}]"), self.num(b, f"{where}.segment[{m}]")
            ok = 0 <= u1 <= 1 and 0 <= u2 <= 1
            self.claim(f"{where}.segment[{m}]: parameters on the edges", ok, f"u = ({_text(u1)}, {_text(u2)})")
            p1, p2 = self.point(j, u1, 0), self.point(k, u2, 1)
            self.claim(f"{where}.segment[{m}]: an antipodal chord at the saddle's opening",
                       norm2(sub(p1, p2)) == s2, f"|p1 - p2|^2 = {_text(norm2(sub(p1, p2)))} != {_text(s2)}")

    def _pose(self, d, sd, s1) -> None:
        """The part's rotation at the first saddle keeps the finger line: ``R (p1 - p2)`` points
        along ``x1 - x2`` (fingers opened to sigma1 along their own line)."""
        c, s = self.rotation(d, "drop_off")
        e1, u1 = self.contact(_get(sd, "finger1", dict, "drop_off.saddles[0]"), "drop_off.saddles[0].finger1", 0)
        e2, u2 = self.contact(_get(sd, "finger2", dict, "drop_off.saddles[0]"), "drop_off.saddles[0].finger2", 1)
        q = sub(self.point(e1, u1, 0), self.point(e2, u2, 1))
        rq = (c * q[0] - s * q[1], s * q[0] + c * q[1])
        w = sub(*self.x)
        self.claim("drop_off.rotation: the saddle's chord turned by it lies along x1 - x2, same sense",
                   cross(rq, w) == 0 and dot(rq, w) > 0, "the rotated chord is not along the finger line")
