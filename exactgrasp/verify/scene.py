"""Claims about the scene: a point-finger problem, its polygons in normal form, fingers on them.

The checker reads the certificate's scene itself (it does not use the engine's scene
loader, which also knows finger shapes): a certificate's scene is always the reduced
point-finger problem -- ``vertices`` (finger 1's polygon ``P1``), ``finger2_vertices``
(format ``/2`` only: finger 2's polygon ``P2``), ``center_of_mass``, and two fingers as
contacts ``{"edge": j, "u": t}`` on their own polygons.  Any other key (a finger radius,
a disc tolerance...) would change what the numbers mean and is refused.
"""
from __future__ import annotations

from typing import Any, List, Mapping, Tuple

from ..errors import InvalidNumberError, InvalidSceneError
from ..geometry.polygon import Polygon
from ..numbers import Algebraic, parse_rational

from ._base import FORMAT, FORMAT2, FORMAT3, SCENE2_KEYS, _ClaimFailed, _get, _malformed, _text

#: Keys of a format-/1 scene.
SCENE_KEYS = ("vertices", "center_of_mass", "fingers", "name", "description")


class SceneClaims:
    def scene(self) -> None:
        m = _get(self.cert, "scene", dict, "")
        fmt = self.cert.get("format")
        if fmt == FORMAT3:
            # Format /3 carries either scene form: finger 2's polygon when it has its own.
            two = "finger2_vertices" in m
            if two:
                self.claim("scene: finger 2's polygon stated ('finger2_vertices')", True)
        else:
            two = fmt == FORMAT2
            self._scene_format(m, two)
        self._scene_body(m, two)

    def _scene_format(self, m, two) -> None:
        if two:
            # Stated as a claim, not a malformed document: without P2 nothing of finger 2 can be read.
            self.claim("scene: states finger 2's polygon ('finger2_vertices', format /2)",
                       "finger2_vertices" in m,
                       f"format {FORMAT2!r} needs scene.finger2_vertices (the polygon finger 2 touches)")
        else:
            self.claim("scene: one polygon for both fingers (format /1 has no 'finger2_vertices')",
                       "finger2_vertices" not in m,
                       f"'finger2_vertices' given but the format is {FORMAT!r}; a certificate with a polygon "
                       f"per finger is {FORMAT2!r}")

    def _scene_body(self, m, two) -> None:
        allowed = SCENE2_KEYS if two else SCENE_KEYS
        for key in m:
            if key not in allowed:
                # A certificate's scene is the point-finger problem the numbers are about: a key that
                # would change their meaning (a finger radius, a tolerance) makes it another document.
                raise _malformed(f"unknown key {key!r} in a certificate scene (the point-finger problem); "
                                 f"allowed: {', '.join(allowed)}", f"scene.{key}")
        for key in ("name", "description"):
            if key in m and not isinstance(m[key], str):
                raise _malformed(f"{key!r} must be a string", f"scene.{key}")
        P1 = self.read_polygon(m, "vertices")
        P2 = self.read_polygon(m, "finger2_vertices") if two else P1
        if two:
            self.claim("scene: the fingers touch different polygons (one polygon is format /1)",
                       P1.vertices != P2.vertices, "'finger2_vertices' repeats 'vertices'")
        self.Ps = (P1, P2)
        com = _get(m, "center_of_mass", list, "scene", optional=True)
        if com is None:
            b = P1.centroid  # the scene format's default: the area centroid of the part
        elif len(com) != 2:
            raise _malformed("'center_of_mass' must be [x, y]", "scene.center_of_mass")
        else:
            b = (self.coordinate(com[0], "scene.center_of_mass[0]"),
                 self.coordinate(com[1], "scene.center_of_mass[1]"))
        self.claim("scene: the centre of mass lies in the convex hull of P1 (a mass distribution of the part)",
                   P1.convex_hull_contains(b), f"({_text(b[0])}, {_text(b[1])}) is outside it")
        self.claim("scene has two fingers", m.get("fingers") is not None, "the scene has no 'fingers'")
        fingers = _get(m, "fingers", list, "scene")
        if len(fingers) != 2:
            raise _malformed("expected exactly two fingers", "scene.fingers")
        x = []
        for i, f in enumerate(fingers):
            where = f"scene.fingers[{i}]"
            if not isinstance(f, dict) or set(f) != {"edge", "u"}:
                raise _malformed("a certificate's finger must be a contact {'edge': j, 'u': t} on its own "
                                 f"polygon, got {f!r}", where)
            e, u = self.contact(f, where, i)
            self.claim(f"{where}: u is rational", not isinstance(u, Algebraic), f"u = {_text(u)}")
            x.append(self.point(e, u, i))
        self.claim("scene: the fingers are at different points", x[0] != x[1],
                   f"both at ({_text(x[0][0])}, {_text(x[0][1])})")
        self.b = b
        self.x = (x[0], x[1])

    def same_scene(self, problem: Any) -> None:
        """The certificate's point-finger problem is ``problem``: the same polygon per finger (the
        same vertex cycle, any starting vertex), the same centre of mass and the same finger points,
        all compared exactly.  Disc fingers: ``problem`` is the user's scene reduced by the front door,
        whose certified polygon is a deterministic function of the scene."""
        polys = tuple(problem.polygons)
        for i, (mine, theirs) in enumerate(zip(self.Ps, polys)):
            whose = "the part" if self.Ps[0] is self.Ps[1] else f"finger {i + 1}'s polygon"
            self.claim(f"scene: {whose} is the given problem's (the same vertex cycle)",
                       _same_cycle(mine.vertices, tuple(theirs.vertices)),
                       f"the certificate's has {mine.n} vertices starting at {_pt(mine.vertices[0])}, the given "
                       f"problem's {len(theirs.vertices)} starting at {_pt(theirs.vertices[0])}")
        b = tuple(problem.center_of_mass)
        self.claim("scene: the centre of mass is the given problem's", tuple(self.b) == b,
                   f"the certificate's is {_pt(self.b)}, the given problem's {_pt(b)}")
        for i, (mine, theirs) in enumerate(zip(self.x, problem.finger_points)):
            self.claim(f"scene: finger {i + 1} is where the given problem puts it", tuple(mine) == tuple(theirs),
                       f"the certificate's finger {i + 1} is at {_pt(mine)}, the given problem's at {_pt(theirs)}")

    def coordinate(self, v: Any, where: str):
        """An exact rational coordinate written as text."""
        if isinstance(v, bool) or not isinstance(v, str):
            raise _malformed(f"a coordinate must be an exact number as a string, got {v!r}", where)
        try:
            return parse_rational(v)
        except InvalidNumberError as exc:
            raise _ClaimFailed(f"{where}: the scene's coordinates are exact rationals: {exc}") from None

    def read_polygon(self, m: Mapping, key: str) -> Polygon:
        """Polygon ``m[key]``: a simple counter-clockwise polygon of exact rationals, in normal form."""
        raw = _get(m, key, list, "scene")
        if not all(isinstance(p, list) and len(p) == 2 for p in raw):
            raise _malformed(f"{key!r} must be a list of [x, y] points", f"scene.{key}")
        given: List = [(self.coordinate(p[0], f"scene.{key}[{i}][0]"), self.coordinate(p[1], f"scene.{key}[{i}][1]"))
                       for i, p in enumerate(raw)]
        try:
            P = Polygon.from_vertices(given, field_name=f"scene.{key}")
        except InvalidSceneError as exc:
            raise _ClaimFailed(f"scene: {key!r} is not a simple polygon: {exc}") from None
        self.claim(f"scene: {key!r} is a simple polygon of exact rationals", True)
        self.claim(f"scene: {key!r} is in normal form (edge indices refer to its vertex list)",
                   tuple(given) == P.vertices and not P.notes,
                   "validation changed the polygon: " + "; ".join(P.notes))
        return P

    # -- geometry helpers -----------------------------------------------------------


def _same_cycle(a: Tuple, b: Tuple) -> bool:
    """Whether two vertex lists are the same cycle (one may start at another vertex)."""
    if len(a) != len(b):
        return False
    if not a:
        return True
    return any(a[k:] + a[:k] == b for k in range(len(a)) if a[k] == b[0])


def _pt(p) -> str:
    return f"({_text(p[0])}, {_text(p[1])})"
