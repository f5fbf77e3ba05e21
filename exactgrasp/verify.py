"""Independent checker of depth certificates (``exactgrasp-certificate/1`` and ``/2``).

:func:`verify` re-checks, with exact arithmetic only, every claim of a
certificate written by :func:`exactgrasp.io.certificate.depth_certificate`.
It deliberately does *not* import the engine that produced the certificate
(``exactgrasp.contact``, ``exactgrasp.basket``, ``exactgrasp.statics``): it
uses the scene loader, the geometry helpers and the exact number kernel, and
re-derives everything else from the paper's definitions (sections II, III
and V of ``Geometric Characterization of Two-Finger Basket Grasps of 2-D
Objects: Contact Space Formulation``).

Conventions (body frame = world frame at the grasp pose, gravity ``-y``):

* a contact ``(edge, u)`` is ``p = P[edge] + u (P[edge+1] - P[edge])``;
  ``u == 0`` (or ``u == 1``) is a vertex contact;
* ``P`` is the polygon of the contact's finger: format ``/1`` has one polygon
  (``scene.vertices``) for both; format ``/2`` (disc fingers of unequal radii)
  has ``P1 = scene.vertices`` for finger 1 and ``P2 = scene.finger2_vertices``
  for finger 2, and every finger-2 contact, finger-2 single-finger stance,
  trace rectangle ``k`` and second saddle feature is read on ``P2``;
* the rotation ``(c, s)`` is ``R = [[c, -s], [s, c]]``; the part at a stance
  has the body point ``q`` at ``R q + d`` in the world, so the up direction
  in the body frame is ``g = R^T e = (s, c)``;
* inward normals are ``n_j = rot90(P[j+1] - P[j])`` (not unit);
* a two-finger stance's multipliers are the coefficients of the contact
  wrenches ``(n, (p - b) x n)``: one column per edge contact, two per vertex
  contact (previous edge's normal, then next edge's), finger 1 first.

Claims checked (in this order; the report's ``failure`` is the first that
does not hold):

``scene``
    It loads (:func:`exactgrasp.scene.load_scene`), has two fingers, and is
    in normal form (validation kept the vertex list, so edge indices mean
    what they say).  Format ``/2``: ``P1`` and ``P2`` each load as a simple
    polygon of exact rationals in normal form, the centre of mass lies in
    ``P1``'s convex hull, both fingers are ``{"edge", "u"}`` contacts on their
    own polygon (edge in range, rational ``0 <= u <= 1``) at distinct points,
    and the polygons differ (one polygon is format ``/1``).
``sigma0_squared``, ``h0``
    ``|x1 - x2|^2`` of the fingers and the centre-of-mass height.
numbers
    Every exact number parses; a ``root(...)`` interval isolates exactly one
    root of its squarefree polynomial (:meth:`Algebraic.from_text`).
two-finger stances
    ``0 <= u <= 1``; features agree with ``u``; ``c^2 + s^2 == 1``;
    ``R (p1 - p2) == x1 - x2``; ``height == x1_y + (R (b - p1))_y``; ``t`` and
    ``chart`` (when given) reproduce the rotation
    (``R = rot(chart * 90 deg) rot(2 atan t)``); the multipliers solve force
    (``sum lam_i n_i == g``) and moment (``sum lam_i (p_i - b) x n_i == 0``)
    balance exactly.  Multipliers ``>= 0`` make a compressive equilibrium;
    the engine also records stationary points of the height that no
    compressive forces hold (a negative multiplier, or no multipliers at a
    vertex kink: then it is checked that no non-negative multipliers exist);
    ``feasible``, when given, must agree.
single-finger stances
    The rotation turns the stated up direction (the edge's inward normal, or
    ``+-(b - V)`` inside the vertex's normal cone) to ``+y``; the centre of
    mass is straight above or below the contact; ``height == x_y + (R (b -
    p))_y``; the stance is a saddle (an edge with the centre of mass off the
    contact's level, a concave vertex with the centre of mass above or a
    convex one with it below); the other finger is not strictly inside the
    rotated part (format ``/2``: the other finger's own polygon).
``order``
    Lists every stance exactly once, tied heights exactly equal inside a
    group, groups strictly increasing.
``first_puncture``
    The exits of the basket (``exit_of == "basket"``) lie above it and are not
    baskets; ``first_puncture == min(height - h0)`` over them.
``path``, ``limiting``, ``depth``
    The path is an escape route: it starts with an exit of the basket; every
    basket on it (a compressive minimum) is entered over the compressive
    maximum just before it, which is higher, and is not the route's end; a
    single-finger exit on it lies above the basket it leaves; it ends where
    the part escapes (a single-finger exit, a stance no compressive forces
    hold, or a neutral barrier); ``limiting[0]``
    is on it and is its highest stance; the limiting stances tie;
    ``depth == height(limiting) - h0``; ``first_puncture <= depth <=`` every
    single-finger exit of the basket (those let the part fall).
``drop_off``
    ``sigma1_squared == |p1 - p2|^2`` for every saddle; ``sigma1 >= sigma0``;
    ``margin == sqrt(sigma1^2) - sqrt(sigma0^2)``; each saddle is a
    frictionless antipodal equilibrium that squeezes the part (the fingers
    open and the part slips between them): ``p2 - p1`` lies in the cone of
    the inward normals at ``p1`` and ``p1 - p2`` in the cone at ``p2``; for an
    ``edge-edge`` (parallel edges) saddle the chord is perpendicular to both
    edges and points inward from both.

Not checkable from the certificate (listed in ``VerifyReport.unchecked``):
that the contour barriers are the *first* equilibria met along the contour,
that no other single-finger saddle was swept, that consecutive stances of the
path are joined by the contour, that no other route escapes lower, the
stances' roles (``min``/``max``), and that the drop-off saddle is the lowest
one reachable by water filling.

Examples
--------
>>> from exactgrasp.verify import verify
>>> verify({"format": "exactgrasp-certificate/1", "basket": False, "reason": "no",
...         "scene": {"vertices": [["0", "0"], ["1", "0"], ["0", "1"]]}}).ok
False
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from .errors import InvalidCertificateError, InvalidNumberError, InvalidSceneError
from .geometry.polygon import point_in_polygon
from .geometry.vector import cross, dot, norm2, sub
from .numbers import Algebraic, parse_rational, rational_to_text
from .scene import load_scene

FORMAT = "exactgrasp-certificate/1"
#: Each finger on its own polygon (disc fingers of unequal radii): ``scene.finger2_vertices``.
FORMAT2 = "exactgrasp-certificate/2"
FORMATS = (FORMAT, FORMAT2)
#: Keys of a format-/2 scene: the reduced point-finger problem has no radius to state.
SCENE2_KEYS = ("vertices", "finger2_vertices", "center_of_mass", "fingers", "name", "description")
TWO_FINGER_KINDS = ("edge-edge", "vertex-edge", "edge-vertex", "vertex-vertex", "degenerate")
SINGLE_FINGER_KINDS = ("single-finger-edge", "single-finger-vertex")
ROLES = ("max", "min", "degenerate")
EXITS = ("basket", "path")
SADDLE_KINDS = ("vertex-edge", "edge-vertex", "vertex-vertex", "edge-edge")
_QUARTER = ((1, 0), (0, 1), (-1, 0), (0, -1))

#: Claims a certificate in this format cannot substantiate (reported on success).
UNCHECKABLE = [
    "no vertex contact met at a junction of the traced contour pieces is an equilibrium barrier "
    "before the exit (the trace is checked for continuity and for equilibria inside its arcs only)",
    "the single-finger exits are all the free single-finger saddles swept by the fingers (needs the trace)",
    "consecutive stances of the path are joined by the sigma0-contour (needs the trace)",
    "no other route escapes lower (the exits of the baskets off the route are not recorded)",
    "the drop-off saddle is the lowest saddle of sigma reachable from the basket (water filling)",
    "the stances' roles (min / max / degenerate; Lemma II.2 second-order data is not recorded)",
]


@dataclass
class VerifyReport:
    """Outcome of :func:`verify`.

    Attributes
    ----------
    ok : bool
        Whether every checked claim holds.
    checked : list of str
        The claims verified, in order.
    failure : str or None
        The first claim that fails (with the stance id and what is wrong).
    unchecked : list of str
        Claims of the result that the certificate does not allow checking.
    """

    ok: bool
    checked: List[str] = field(default_factory=list)
    failure: Optional[str] = None
    unchecked: List[str] = field(default_factory=list)

    def to_json(self) -> Dict[str, Any]:
        return {"ok": self.ok, "failure": self.failure, "checked": list(self.checked),
                "unchecked": list(self.unchecked)}


class _ClaimFailed(Exception):
    pass


def _text(x: Any) -> str:
    if isinstance(x, Algebraic):
        return f"{x.to_text()} ~ {x.to_decimal(12)}"
    return rational_to_text(x)


def _malformed(message: str, where: str) -> InvalidCertificateError:
    return InvalidCertificateError(f"{where}: {message}" if where else message, field=where)


def _get(m: Mapping, key: str, types, where: str, optional: bool = False):
    if key not in m:
        if optional:
            return None
        raise _malformed(f"missing key {key!r}", where)
    v = m[key]
    if optional and v is None:
        return None
    if isinstance(v, bool) and bool not in (types if isinstance(types, tuple) else (types,)):
        raise _malformed(f"{key!r} must be {_tname(types)}, got {v!r}", where)
    if not isinstance(v, types):
        raise _malformed(f"{key!r} must be {_tname(types)}, got {type(v).__name__}", where)
    return v


def _tname(types) -> str:
    types = types if isinstance(types, tuple) else (types,)
    return " or ".join(t.__name__ for t in types)


class _Checker:
    def __init__(self, cert: Mapping) -> None:
        self.cert = cert
        self.checked: List[str] = []

    # -- claims and numbers ---------------------------------------------------------
    def claim(self, name: str, holds: bool, why: str = "") -> None:
        if not holds:
            raise _ClaimFailed(f"{name}: {why}" if why else name)
        self.checked.append(name)

    def num(self, value: Any, where: str):
        """An exact number (text); rationals come back as ``mpq``."""
        if isinstance(value, bool) or not isinstance(value, str):
            raise _malformed(f"an exact number must be a string, got {value!r}", where)
        try:
            a = Algebraic.from_text(value)
        except InvalidNumberError as exc:
            raise _ClaimFailed(f"{where}: not a valid exact number: {exc}") from None
        return a.as_rational() if a.is_rational else a

    # -- scene ------------------------------------------------------------------------
    def scene(self) -> None:
        m = _get(self.cert, "scene", dict, "")
        if self.cert.get("format") == FORMAT2:
            self.scene2(m)
            return
        self.claim("scene: one polygon for both fingers (format /1 has no 'finger2_vertices')",
                   "finger2_vertices" not in m,
                   f"'finger2_vertices' given but the format is {FORMAT!r}; a certificate with a polygon "
                   f"per finger is {FORMAT2!r}")
        try:
            s = load_scene(m)
        except InvalidSceneError as exc:
            raise _ClaimFailed(f"scene: does not load: {exc}") from None
        self.claim("scene loads", True)
        self.claim("scene has two fingers", s.fingers is not None, "the scene has no 'fingers'")
        given = [(parse_rational(x), parse_rational(y)) for x, y in m["vertices"]]
        self.claim("scene is in normal form (edge indices refer to its vertex list)",
                   tuple(given) == s.polygon.vertices and not s.notes,
                   "validation changed the polygon: " + "; ".join(s.notes))
        self.s = s
        self.Ps = (s.polygon, s.polygon)
        self.b = s.center_of_mass
        self.x = s.finger_points

    def polygon_of(self, m: Mapping, key: str, com) -> Any:
        """Polygon ``m[key]`` validated by the scene loader, unchanged by validation."""
        raw = m[key]
        data = {"vertices": raw} if com is None else {"vertices": raw, "center_of_mass": com}
        try:
            s = load_scene(data)
        except InvalidSceneError as exc:
            raise _ClaimFailed(f"scene: {key!r} does not load: {exc}") from None
        self.claim(f"scene: {key!r} loads (a simple polygon of exact rationals)", True)
        given = [(parse_rational(x), parse_rational(y)) for x, y in raw]
        self.claim(f"scene: {key!r} is in normal form (edge indices refer to its vertex list)",
                   tuple(given) == s.polygon.vertices and not s.notes,
                   "validation changed the polygon: " + "; ".join(s.notes))
        return s

    def scene2(self, m: Mapping) -> None:
        """Format /2: finger 1 on ``P1 = vertices``, finger 2 on ``P2 = finger2_vertices``."""
        # Stated as a claim, not a malformed document: without P2 nothing of finger 2 can be read.
        self.claim("scene: states finger 2's polygon ('finger2_vertices', format /2)",
                   "finger2_vertices" in m,
                   f"format {FORMAT2!r} needs scene.finger2_vertices (the polygon finger 2 touches)")
        for key in m:
            if key not in SCENE2_KEYS:
                raise _malformed(f"unknown key {key!r} in a format /2 scene; allowed: {', '.join(SCENE2_KEYS)}",
                                 f"scene.{key}")
        for key in ("vertices", "finger2_vertices"):
            v = _get(m, key, list, "scene")
            if not all(isinstance(p, list) and len(p) == 2 for p in v):
                raise _malformed(f"{key!r} must be a list of [x, y] points", f"scene.{key}")
        # The loader checks the centre of mass against P1's hull; P2 is loaded on its own, since a
        # centroid of finger 2's c-obstacle means nothing here.
        s1 = self.polygon_of(m, "vertices", m.get("center_of_mass"))
        s2 = self.polygon_of(m, "finger2_vertices", None)
        P1, P2 = s1.polygon, s2.polygon
        self.claim("scene: the fingers touch different polygons (one polygon is format /1)",
                   P1.vertices != P2.vertices, "'finger2_vertices' repeats 'vertices'")
        fingers = _get(m, "fingers", list, "scene")
        if len(fingers) != 2:
            raise _malformed("expected exactly two fingers", "scene.fingers")
        self.Ps = (P1, P2)
        x = []
        for i, f in enumerate(fingers):
            where = f"scene.fingers[{i}]"
            if not isinstance(f, dict) or set(f) != {"edge", "u"}:
                raise _malformed("a format /2 finger must be a contact {'edge': j, 'u': t} on its own polygon, "
                                 f"got {f!r}", where)
            e, u = self.contact(f, where, i)
            self.claim(f"{where}: u is rational", not isinstance(u, Algebraic), f"u = {_text(u)}")
            x.append(self.point(e, u, i))
        self.claim("scene: the fingers are at different points", x[0] != x[1],
                   f"both at ({_text(x[0][0])}, {_text(x[0][1])})")
        self.s = s1
        self.b = s1.center_of_mass
        self.x = (x[0], x[1])

    # -- geometry helpers -----------------------------------------------------------
    def contact(self, c: Any, where: str, finger: int) -> Tuple[int, Any]:
        """``(edge, u)`` of a contact mapping of ``finger`` (0 or 1), checked to lie on a closed
        edge of that finger's polygon."""
        if not isinstance(c, dict):
            raise _malformed(f"a contact must be an object {{'edge': j, 'u': t}}, got {c!r}", where)
        e = _get(c, "edge", int, where)
        u = self.num(_get(c, "u", str, where), f"{where}.u")
        n = self.Ps[finger].n
        self.claim(f"{where}: edge index in range", 0 <= e < n,
                   f"edge {e} not in 0..{n - 1}{self.on_whose(finger)}")
        self.claim(f"{where}: 0 <= u <= 1", 0 <= u <= 1, f"u = {_text(u)}")
        return e, u

    def on_whose(self, finger: int) -> str:
        """Which polygon an index refers to, for failure messages (format /2 only)."""
        if self.Ps[0] is self.Ps[1]:
            return ""
        return f" (finger {finger + 1}'s polygon {'P1' if finger == 0 else 'P2'})"

    def feature(self, e: int, u: Any, finger: int) -> Tuple[str, int]:
        if u == 0:
            return ("vertex", e)
        if u == 1:
            return ("vertex", (e + 1) % self.Ps[finger].n)
        return ("edge", e)

    def point(self, e: int, u: Any, finger: int):
        P = self.Ps[finger]
        a, b = P.vertex(e), P.vertex(e + 1)
        return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))

    def normals(self, e: int, u: Any, finger: int) -> List[Tuple[Any, Any]]:
        P = self.Ps[finger]
        kind, i = self.feature(e, u, finger)
        if kind == "vertex":
            return [P.inward_normal(i - 1), P.inward_normal(i)]
        return [P.inward_normal(e)]

    def in_cone(self, d, normals) -> bool:
        """Whether ``d`` is a non-negative combination of the contact's normal(s)."""
        if len(normals) == 1:
            n = normals[0]
            return cross(n, d) == 0 and dot(n, d) > 0
        a, c = normals
        det = cross(a, c)
        alpha = cross(d, c) / det
        beta = cross(a, d) / det
        return alpha >= 0 and beta >= 0 and (alpha > 0 or beta > 0)

    def rotation(self, st: Mapping, where: str):
        rot = _get(st, "rotation", list, where)
        if len(rot) != 2:
            raise _malformed("'rotation' must be [cos, sin]", where)
        c = self.num(rot[0], f"{where}.rotation[0]")
        s = self.num(rot[1], f"{where}.rotation[1]")
        self.claim(f"{where}: rotation has cos^2 + sin^2 == 1", c * c + s * s == 1,
                   f"cos^2 + sin^2 = {_text(c * c + s * s)}")
        return c, s

    def features(self, st: Mapping, where: str, count: int) -> List[Tuple[str, int]]:
        feats = _get(st, "features", list, where)
        out = []
        for f in feats:
            if (not isinstance(f, list) or len(f) != 2 or f[0] not in ("edge", "vertex")
                    or isinstance(f[1], bool) or not isinstance(f[1], int)):
                raise _malformed(f"a feature must be ['edge'|'vertex', index], got {f!r}", where)
            out.append((f[0], f[1]))
        if len(out) != count:
            raise _malformed(f"expected {count} feature(s), got {len(out)}", where)
        return out

    # -- stances --------------------------------------------------------------------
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
                       not _cone_feasible(cols, target),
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
    def ids(self, key: str) -> List[str]:
        v = _get(self.cert, key, list, "")
        for sid in v:
            if not isinstance(sid, str):
                raise _malformed(f"ids must be strings, got {sid!r}", key)
        return v

    def known(self, key: str, ids: Sequence[str]) -> None:
        missing = [i for i in ids if i not in self.by_id]
        self.claim(f"{key}: references only stances of the certificate", not missing,
                   f"unknown stance id(s) {missing} (no such entry in 'stances')")

    def order(self) -> None:
        groups = _get(self.cert, "order", list, "")
        flat = []
        for g in groups:
            if not isinstance(g, list) or not g or not all(isinstance(i, str) for i in g):
                raise _malformed("each group must be a non-empty list of ids", "order")
            flat.extend(g)
        self.known("order", flat)
        dup = sorted({i for i in flat if flat.count(i) > 1})
        self.claim("order: lists each stance once", not dup, f"repeated {dup}")
        every = set(self.by_id)
        self.claim("order: lists every stance", set(flat) == every,
                   f"missing {sorted(every - set(flat))}")
        prev = None
        for gi, g in enumerate(groups):
            h = self.by_id[g[0]]["height"]
            for sid in g[1:]:
                self.claim(f"order: group {gi} is an exact tie", self.by_id[sid]["height"] == h,
                           f"height({sid!r}) = {_text(self.by_id[sid]['height'])} != height({g[0]!r}) = {_text(h)}")
            if prev is not None:
                self.claim(f"order: group {gi} is higher than group {gi - 1}", h > prev[1],
                           f"height({g[0]!r}) = {_text(h)} is not above height({prev[0]!r}) = {_text(prev[1])}")
            prev = (g[0], h)
        self.claim("order: heights sorted, ties exactly equal", True)

    def is_basket(self, sid: str) -> bool:
        d = self.by_id[sid]
        return not d["single"] and d["role"] == "min" and d["compressive"]

    def depth(self) -> None:
        h0 = self.h0
        path = self.ids("path")
        limiting = self.ids("limiting")
        self.known("path", path)
        self.known("limiting", limiting)
        depth_t = self.cert.get("depth", "missing")
        fp_t = self.cert.get("first_puncture", "missing")
        if depth_t == "missing" or fp_t == "missing":
            raise _malformed("missing key 'depth' or 'first_puncture'", "")
        depth = None if depth_t is None else self.num(depth_t, "depth")
        fp = None if fp_t is None else self.num(fp_t, "first_puncture")
        H = {sid: d["height"] for sid, d in self.by_id.items()}
        basket_exits = [sid for sid, d in self.by_id.items() if d["exit_of"] == "basket"]
        for sid in basket_exits:
            self.claim(f"stance {sid!r}: an exit of the basket lies above it (height > h0)", H[sid] > h0,
                       f"height {_text(H[sid])} <= h0 = {_text(h0)}")
            self.claim(f"stance {sid!r}: an exit of the basket is not itself a basket",
                       not self.is_basket(sid), "a compressive minimum")
        if basket_exits:
            low = min((H[sid] for sid in basket_exits), key=_Key)
            self.claim("first_puncture == min(height - h0) over the exits of the basket",
                       fp is not None and fp == low - h0,
                       f"stated {fp_t}, computed {_text(low - h0)}")
        else:
            self.claim("first_puncture is null (the basket has no exits)", fp is None, f"stated {fp_t}")
        if depth is None:
            self.claim("depth is null only without a limiting stance", not limiting,
                       f"limiting {limiting} but no depth")
            return
        self.claim("limiting is not empty (a depth needs a limiting stance)", bool(limiting))
        hl = H[limiting[0]]
        for sid in limiting[1:]:
            self.claim(f"limiting: {sid!r} ties with {limiting[0]!r}", H[sid] == hl,
                       f"height {_text(H[sid])} != {_text(hl)}")
        self.claim("depth == height(limiting) - h0", depth == hl - h0,
                   f"stated {_text(depth)}, computed {_text(hl - h0)}")
        # The escape route.
        self.claim("path: starts with an exit of the basket", bool(path) and path[0] in basket_exits,
                   f"path {path}")
        self.claim("path: passes the limiting stance", limiting[0] in path, f"{limiting[0]!r} not in {path}")
        basin, basin_h = "the grasp", h0
        for i, sid in enumerate(path):
            if self.is_basket(sid):
                prev = path[i - 1] if i else None
                ok = prev is not None and not self.by_id[prev]["single"] and \
                    self.by_id[prev]["role"] == "max" and self.by_id[prev]["compressive"] and H[sid] < H[prev]
                self.claim(f"path: basket {sid!r} is entered over a barrier (a compressive maximum above it)", ok,
                           f"preceded by {prev!r}")
                self.claim(f"path: basket {sid!r} is not the end of the route", i + 1 < len(path),
                           "the route ends in a basket, not an escape")
                basin, basin_h = sid, H[sid]
            elif self.by_id[sid]["single"]:
                self.claim(f"path: single-finger exit {sid!r} lies above the basket it leaves ({basin})",
                           H[sid] > basin_h, f"height {_text(H[sid])} <= {_text(basin_h)}")
        last = self.by_id[path[-1]]
        self.claim("path: ends where the part escapes (a single-finger exit, a stance that no compressive "
                   "forces hold, or a neutral (degenerate) barrier)",
                   last["single"] or not last["compressive"] or last["role"] == "degenerate",
                   f"the route ends at {path[-1]!r}, a compressive {last['role']} of the contour")
        top = max((H[sid] for sid in path), key=_Key)
        self.claim("path: limiting is the highest stance on the route", top == hl,
                   f"the route reaches {_text(top)} above height(limiting) = {_text(hl)}")
        self.claim("depth >= first_puncture", fp is not None and depth >= fp,
                   f"depth {_text(depth)} < first_puncture {fp_t}")
        for sid in basket_exits:
            if self.by_id[sid]["single"]:
                self.claim(f"depth <= height({sid!r}) - h0 (a single-finger exit lets the part fall)",
                           depth <= H[sid] - h0, f"depth {_text(depth)} > {_text(H[sid] - h0)}")

    # -- drop-off -------------------------------------------------------------------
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
                on = [_on_edge(P1, j, p1), _on_edge(P2, k, p2)]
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
            self.claim(f"{where}: frictionless antipodal equilibrium squeezing the part "
                       "(p2 - p1 in the normal cone at p1, p1 - p2 in the cone at p2)",
                       self.in_cone(sub(p2, p1), n1) and self.in_cone(chord, n2),
                       "the contact normals do not point along the chord towards the other finger")
        expect = Algebraic.sqrt(s1) - Algebraic.sqrt(s0)
        self.claim("drop_off: margin == sqrt(sigma1^2) - sqrt(sigma0^2)", margin == expect,
                   f"stated {_text(margin)}, computed {_text(expect)}")

    # -- driver ---------------------------------------------------------------------
    def run(self) -> None:
        fmt = self.cert.get("format")
        if fmt not in FORMATS:
            raise _malformed(f"unknown certificate format {fmt!r} (expected {FORMAT!r} or {FORMAT2!r})", "format")
        self.scene()
        basket = _get(self.cert, "basket", bool, "")
        if not basket:
            _get(self.cert, "reason", str, "")
            return
        self.sigma0_sq = self.num(_get(self.cert, "sigma0_squared", str, ""), "sigma0_squared")
        x1, x2 = self.x
        s0 = norm2(sub(x1, x2))
        self.claim("sigma0_squared == |x1 - x2|^2", self.sigma0_sq == s0,
                   f"stated {_text(self.sigma0_sq)}, computed {_text(s0)}")
        self.h0 = self.num(_get(self.cert, "h0", str, ""), "h0")
        self.claim("h0 is the centre-of-mass height", self.h0 == self.b[1],
                   f"stated {_text(self.h0)}, centre of mass y = {_text(self.b[1])}")
        self.stances()
        self.order()
        self.depth()
        self.trace()
        self.drop_off()

    # -- the traced contour ------------------------------------------------------------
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
                if _get(seg, "kind", str, sw) == "arc":
                    self.arc_interior(seg, sw, a, b)
                prev = b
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
        on = [_on_edge(P1, j, a[0]) and _on_edge(P1, j, b[0]), _on_edge(P2, k, a[1]) and _on_edge(P2, k, b[1])]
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
        from .numbers import real_roots_in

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


class _Key:
    """Sort key for exact numbers of mixed types."""

    __slots__ = ("v",)

    def __init__(self, v: Any) -> None:
        self.v = v

    def __lt__(self, other: "_Key") -> bool:
        return self.v < other.v


def _on_edge(P, j: int, p) -> bool:
    a, b = P.vertex(j), P.vertex(j + 1)
    v, w = sub(b, a), sub(p, a)
    return cross(v, w) == 0 and 0 <= dot(v, w) <= norm2(v)


def _cone_feasible(cols: Sequence[Tuple[Any, Any, Any]], target: Tuple[Any, Any, Any]) -> bool:
    """Whether ``sum lam_i cols[i] == target`` has a solution ``lam >= 0`` (exact).

    By Caratheodory a feasible system has a basic solution on linearly
    independent columns: try every subset of at most three columns.
    """
    for size in range(1, min(3, len(cols)) + 1):
        for subset in combinations(cols, size):
            for rows in combinations(range(3), size):
                sol = _solve(subset, rows, target)
                if sol is None:
                    continue
                if all(sum((x * col[r] for x, col in zip(sol, subset)), 0) == target[r] for r in range(3)) \
                        and all(x >= 0 for x in sol):
                    return True
    return False


def _solve(cols, rows, target) -> Optional[List[Any]]:
    m = len(cols)
    a = [[cols[c][r] for c in range(m)] + [target[r]] for r in rows]
    for col in range(m):
        piv = next((r for r in range(col, m) if a[r][col] != 0), None)
        if piv is None:
            return None
        a[col], a[piv] = a[piv], a[col]
        for r in range(m):
            if r != col and a[r][col] != 0:
                f = a[r][col] / a[col][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return [a[i][m] / a[i][i] for i in range(m)]


def verify(cert: Mapping) -> VerifyReport:
    """Check every claim of a depth certificate exactly.

    Parameters
    ----------
    cert : mapping
        A parsed ``exactgrasp-certificate/1`` (one polygon) or ``/2`` (a polygon
        per finger, see :mod:`exactgrasp.io.certificate`) document.

    Returns
    -------
    VerifyReport
        ``ok`` with the list of claims checked, or the first failing claim.

    Raises
    ------
    InvalidCertificateError
        When the certificate is malformed (not an object, unknown format,
        missing keys, wrong types, unknown kinds); ``field`` names the entry.

    Examples
    --------
    A format-/2 scene: finger 1 on edge 0 of the outer square, finger 2 on
    edge 2 of the inner one (each finger's own polygon).

    >>> cert = {"format": "exactgrasp-certificate/2", "basket": False, "reason": "no",
    ...         "scene": {"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
    ...                   "finger2_vertices": [["1", "1"], ["3", "1"], ["3", "3"], ["1", "3"]],
    ...                   "fingers": [{"edge": 0, "u": "1/4"}, {"edge": 2, "u": "1/2"}]}}
    >>> verify(cert).ok
    True
    >>> del cert["scene"]["finger2_vertices"]
    >>> verify(cert).failure.startswith("scene: states finger 2's polygon")
    True
    """
    if not isinstance(cert, Mapping):
        raise InvalidCertificateError("a certificate must be a JSON object", field="")
    ch = _Checker(cert)
    try:
        ch.run()
    except _ClaimFailed as exc:
        return VerifyReport(False, ch.checked, str(exc))
    if cert.get("basket") is False:
        unchecked = ["the fingers do not form a basket grasp (a negative claim; the certificate "
                     "carries no evidence for it)"]
    else:
        unchecked = list(UNCHECKABLE)
        if cert.get("drop_off") is None:
            unchecked = [u for u in unchecked if "drop-off" not in u]
    return VerifyReport(True, ch.checked, None, unchecked)
