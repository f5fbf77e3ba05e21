"""Scenes: a part (polygon + centre of mass) and two fingers, validated and exact.

The public input format is JSON (see the README, "Scene files").  Every number
is read exactly: strings hold integers, decimals or fractions, and JSON numbers
are read from their decimal text, never through a binary float.

A scene is what the user gave, fingers of any shape included; the front door
(:func:`exactgrasp.fingers.reduce`) turns it into the point-finger
:class:`~exactgrasp.geometry.problem.Problem` the engine computes on.
"""
from __future__ import annotations

import difflib
import json
import os
import re
from dataclasses import dataclass
from typing import Any, List, Mapping, Optional, Sequence, Tuple, Union

from .errors import InvalidNumberError, InvalidSceneError
from .geometry.polygon import Polygon, point_segment_distance2
from .geometry.problem import Contact
from .geometry.vector import Vec, dot, norm2, sub
from .numbers import Rational, parse_rational, rational_to_text
from .numbers.reader import JsonNumber, read_json

TOP_LEVEL_KEYS = ("vertices", "center_of_mass", "fingers", "finger_radius", "disc_tolerance", "name",
                  "description")


#: The decimal text of a JSON number, kept so it can be read exactly (the shared reader's type).
_JsonNumber = JsonNumber


@dataclass(frozen=True)
class Scene:
    """A validated scene: the part at its grasp pose and (optionally) two fingers.

    World coordinates equal body coordinates at the grasp pose; gravity is -y.

    Attributes
    ----------
    polygon : Polygon
        Counter-clockwise simple polygon.
    center_of_mass : tuple of Rational
        ``b_cm`` (body = world frame at the grasp pose).
    fingers : tuple of Contact, or None
        The two contacts ``(finger 1, finger 2)``.
    finger_points : tuple of (Rational, Rational), or None
        The contact points in the world frame.
    finger_radius : tuple of Rational
        ``(r1, r2)``, each ``>= 0`` (disc fingers, see :mod:`exactgrasp.fingers.disc`); they may differ.
    notes : tuple of str
        What validation changed (orientation reversed, vertices merged, ...).
    """

    polygon: Polygon
    center_of_mass: Vec
    fingers: Optional[Tuple[Contact, Contact]]
    finger_points: Optional[Tuple[Vec, Vec]]
    finger_radius: Tuple[Rational, Rational] = (Rational(0), Rational(0))
    notes: Tuple[str, ...] = ()
    name: str = ""
    #: Disc centres of fingers given in the ``{"center": [x, y]}`` form (``None`` entries for the
    #: contact-point form, whose centre is ``r`` out along the edge normal).
    finger_centers: Optional[Tuple[Optional[Vec], Optional[Vec]]] = None
    #: Tolerance of the polygonal approximation of the disc c-obstacle (``None``: ``r / 100``).
    disc_tolerance: Optional[Rational] = None

    @property
    def has_fingers(self) -> bool:
        return self.fingers is not None

    def require_fingers(self) -> Tuple[Contact, Contact]:
        if self.fingers is None:
            raise InvalidSceneError("this operation needs two fingers", field="fingers")
        return self.fingers

    @property
    def sigma0_squared(self) -> Rational:
        """Squared inter-finger distance ``sigma0**2`` (exact rational)."""
        a, b = self.finger_points
        return norm2(sub(a, b))

    def to_mapping(self) -> dict:
        """The scene in the public JSON format (exact strings), as validated."""
        out = {
            "vertices": [[rational_to_text(x), rational_to_text(y)] for x, y in self.polygon.vertices],
            "center_of_mass": [rational_to_text(v) for v in self.center_of_mass],
        }
        if self.fingers is not None:
            out["fingers"] = [{"edge": c.edge, "u": rational_to_text(c.u)} for c in self.fingers]
            for i, cen in enumerate(self.finger_centers or ()):
                if cen is not None:
                    out["fingers"][i] = {"center": [rational_to_text(cen[0]), rational_to_text(cen[1])]}
        r1, r2 = self.finger_radius
        if r1 != 0 or r2 != 0:
            out["finger_radius"] = rational_to_text(r1) if r1 == r2 else [rational_to_text(r1), rational_to_text(r2)]
        if self.disc_tolerance is not None:
            out["disc_tolerance"] = rational_to_text(self.disc_tolerance)
        if self.name:
            out["name"] = self.name
        return out

    def transformed(self, fn) -> "Scene":
        """A new scene with ``fn`` (an exact affine map of points) applied to everything.

        ``fn`` must be a similarity; orientation-reversing maps are fine (the
        polygon is re-oriented by validation).  Used by invariance tests.
        """
        m = self.to_mapping()
        m["vertices"] = [[rational_to_text(c) for c in fn((Rational(x), Rational(y)))]
                         for x, y in self.polygon.vertices]
        m["center_of_mass"] = [rational_to_text(c) for c in fn(self.center_of_mass)]
        if self.finger_points is not None:
            m["fingers"] = [[rational_to_text(c) for c in fn(p)] for p in self.finger_points]
            for i, cen in enumerate(self.finger_centers or ()):
                if cen is not None:
                    m["fingers"][i] = {"center": [rational_to_text(c) for c in fn(cen)]}
        return load_scene(m)


def _number(value: Any, where: str) -> Rational:
    if isinstance(value, bool) or value is None or isinstance(value, (list, dict)):
        raise InvalidSceneError(f"expected a number, got {_brief(value)}", field=where, value=value)
    if isinstance(value, float):
        raise InvalidSceneError("binary floats are not exact; pass the number as a string or JSON text "
                                "(exactgrasp.read_scene converts floats by a stated rounding policy)",
                                field=where, value=value)
    try:
        return parse_rational(str(value) if isinstance(value, _JsonNumber) else value)
    except InvalidNumberError as exc:
        raise InvalidSceneError(f"not a number: {exc}", field=where, value=value) from None


_INDEX = re.compile(r"-?[0-9]+")


def _brief(value: Any, width: int = 60) -> str:
    """A value as JSON for an error message, cut to one short line."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"an integer of {value.bit_length()} bits"
    try:
        text = json.dumps(value, default=str)
    except (TypeError, ValueError, RecursionError):
        text = type(value).__name__
    return text if len(text) <= width else text[: width - 25] + f"... ({len(text)} characters)"


def _point(value: Any, where: str) -> Vec:
    value = _listed(value)
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise InvalidSceneError(f"expected a point [x, y], got {_brief(value)}",
                                field=where, value=value)
    return (_number(value[0], f"{where}[0]"), _number(value[1], f"{where}[1]"))


def _listed(value: Any) -> Any:
    """A numpy array (anything with ``tolist``, not text) as nested lists; other values unchanged."""
    if not isinstance(value, (list, tuple, str, bytes, Mapping)) and callable(getattr(value, "tolist", None)):
        return value.tolist()
    return value


def _check_keys(mapping: Mapping, allowed: Sequence[str], where: str) -> None:
    for key in mapping:
        if key not in allowed:
            key = str(key)
            shown = key if len(key) <= 60 else key[:40] + f"...({len(key)} characters)"
            close = difflib.get_close_matches(key, allowed, n=1) if len(key) <= 60 else []
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            path = f"{where}.{shown}" if where else shown
            raise InvalidSceneError(f"unknown key {shown!r}{hint}; allowed: {', '.join(allowed)}",
                                    field=path, key=shown)


def _contact(polygon: Polygon, value: Any, where: str, index_map,
             radius: Rational = Rational(0)) -> Tuple[Contact, Vec, Optional[Vec]]:
    if isinstance(value, Mapping):
        if "center" in value:
            _check_keys(value, ("center",), where)
            if radius == 0:
                raise InvalidSceneError("a disc-centre contact {'center': [x, y]} needs finger_radius > 0",
                                        field=where)
            c, p = _disc_center_contact(polygon, _point(value["center"], f"{where}.center"), radius, where)
            return c, p, _point(value["center"], f"{where}.center")
        _check_keys(value, ("edge", "u"), where)
        for key in ("edge", "u"):
            if key not in value:
                raise InvalidSceneError(f"missing key {key!r} in contact form {{'edge': j, 'u': t}}",
                                        field=f"{where}.{key}")
        edge = value["edge"]
        if isinstance(edge, _JsonNumber):
            if not _INDEX.fullmatch(edge):
                raise InvalidSceneError(f"edge index must be an integer, got {_brief(edge)}",
                                        field=f"{where}.edge")
            if len(edge.lstrip("-")) > 18:  # no polygon has that many edges (and no long int is printed)
                raise InvalidSceneError(f"edge index {_brief(str(edge))} out of range 0..{len(index_map) - 1}",
                                        field=f"{where}.edge")
            edge = int(parse_rational(str(edge)))
        if isinstance(edge, bool) or not isinstance(edge, int):
            raise InvalidSceneError(f"edge index must be an integer, got {_brief(edge)}",
                                    field=f"{where}.edge")
        n_in = len(index_map)
        if not 0 <= edge < n_in:
            raise InvalidSceneError(f"edge index {_brief(edge)} out of range 0..{n_in - 1}", field=f"{where}.edge")
        u = _number(value["u"], f"{where}.u")
        if not 0 <= u <= 1:
            raise InvalidSceneError(f"u must lie in [0, 1], got {rational_to_text(u)}", field=f"{where}.u")
        a, b = index_map[edge]
        p = (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))
    else:
        p = _point(value, where)
    hits = polygon.locate_on_boundary(p)
    if not hits:
        from .numbers import Algebraic

        d2 = polygon.distance2_to_boundary(p)
        d = Algebraic.sqrt(d2)
        inside = "inside" if polygon.contains(p) else "outside"
        raise InvalidSceneError(
            f"finger at ({rational_to_text(p[0])}, {rational_to_text(p[1])}) is not on the boundary: "
            f"it is {inside} the part at distance sqrt({rational_to_text(d2)}) = {d.to_decimal(12)}",
            field=where, distance2=d2, point=p)
    j, u = hits[0]
    if radius > 0 and u == 0:
        raise InvalidSceneError(
            f"a disc finger touching vertex {j} has no unique contact normal: give the disc centre instead, "
            "{'center': [x, y]} (at distance finger_radius from the vertex, in its outward normal cone)",
            field=where, vertex=j)
    return Contact(j, u), p, None


def _disc_center_contact(polygon: Polygon, c: Vec, r: Rational, where: str) -> Tuple[Contact, Vec]:
    """The contact of a disc of radius ``r`` centred at ``c`` touching the part (exact)."""
    if polygon.contains(c, strict=False):
        raise InvalidSceneError(f"disc centre ({rational_to_text(c[0])}, {rational_to_text(c[1])}) lies in the part",
                                field=f"{where}.center", point=c)
    d2 = polygon.distance2_to_boundary(c)
    if d2 != r * r:
        raise InvalidSceneError(
            f"disc centre ({rational_to_text(c[0])}, {rational_to_text(c[1])}) is at distance "
            f"sqrt({rational_to_text(d2)}) from the part, not finger_radius = {rational_to_text(r)} "
            f"({'the disc overlaps the part' if d2 < r * r else 'the disc does not touch the part'})",
            field=f"{where}.center", distance2=d2, point=c)
    feet = []
    for j in range(polygon.n):
        a, b = polygon.edge(j)
        if point_segment_distance2(c, a, b) == d2:
            v = sub(b, a)
            u = Rational(dot(sub(c, a), v)) / norm2(v)
            u = min(max(u, Rational(0)), Rational(1))
            foot = (a[0] + u * v[0], a[1] + u * v[1])
            if foot not in [f for f, _ in feet]:
                feet.append((foot, (j, u) if u < 1 else ((j + 1) % polygon.n, Rational(0))))
    if len(feet) == 1:
        foot, (j, u) = feet[0]
        return Contact(j, u), foot
    n = polygon.n
    for v in range(n):
        if polygon.turn(v) < 0 and {f for f, _ in feet} == {_foot(polygon, j, c) for j in (v - 1, v)}:
            return Contact(v, Rational(0)), polygon.vertex(v)
    raise InvalidSceneError(f"the disc centred at ({rational_to_text(c[0])}, {rational_to_text(c[1])}) touches "
                            f"the part at {len(feet)} separate points; a finger must have one contact (or sit "
                            "in a concave corner touching its two edges)", field=f"{where}.center", point=c)


def _foot(polygon: Polygon, j: int, c: Vec) -> Vec:
    a, b = polygon.edge(j)
    v = sub(b, a)
    u = Rational(dot(sub(c, a), v)) / norm2(v)
    u = min(max(u, Rational(0)), Rational(1))
    return (a[0] + u * v[0], a[1] + u * v[1])


def load_scene(source: Union[str, os.PathLike, Mapping]) -> Scene:
    """Load and validate a scene from a JSON file path, JSON text or a mapping.

    Parameters
    ----------
    source : path, str or mapping
        A path to a ``.json`` file, a JSON document (a string starting with
        ``{``), or an already parsed mapping in the same format; from Python
        ``vertices`` (and points) may be numpy arrays, and a closed ring (last vertex
        equal to the first, as shapely's ``coords``) has its closing vertex dropped.
        Other formats (WKT, GeoJSON, DXF, SVG, float arrays): :func:`exactgrasp.read_scene`.

    Returns
    -------
    Scene
        Exact, validated; ``notes`` lists any normalisation.

    Raises
    ------
    InvalidSceneError
        With ``field`` naming the offending entry and a one-line message.

    Examples
    --------
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["0", "3"]],
    ...                 "fingers": [["1", "0"], ["0", "1"]]})
    >>> s.center_of_mass, s.fingers[0], s.sigma0_squared
    ((mpq(4,3), mpq(1,1)), Contact(edge=0, u=mpq(1,4)), mpq(2,1))
    """
    data = _read(source)
    name = ""
    if not isinstance(data, Mapping):
        raise InvalidSceneError("a scene must be a JSON object with a 'vertices' key", field="")
    _check_keys(data, TOP_LEVEL_KEYS, "")
    if "vertices" not in data:
        raise InvalidSceneError("missing required key 'vertices'", field="vertices")
    raw_vertices = _listed(data["vertices"])
    if not isinstance(raw_vertices, (list, tuple)):
        raise InvalidSceneError("expected a list of [x, y] points", field="vertices")
    pts = [_point(v, f"vertices[{i}]") for i, v in enumerate(raw_vertices)]
    closing = []
    if len(pts) > 3 and pts[-1] == pts[0]:
        # A closed ring (shapely's coords, GeoJSON, WKT) repeats its first vertex at the end.
        pts.pop()
        closing.append("closing vertex equal to the first dropped")
    polygon = Polygon.from_vertices(pts)
    notes: List[str] = closing + list(polygon.notes)
    n_in = len(pts)
    index_map = [(pts[i], pts[(i + 1) % n_in]) for i in range(n_in)]

    if data.get("center_of_mass") is not None:
        com = _point(data["center_of_mass"], "center_of_mass")
        if not polygon.convex_hull_contains(com):
            raise InvalidSceneError(
                f"centre of mass ({rational_to_text(com[0])}, {rational_to_text(com[1])}) lies outside "
                "the part's convex hull, which no mass distribution of the part allows",
                field="center_of_mass", point=com)
    else:
        com = polygon.centroid

    radius = (Rational(0), Rational(0))
    if data.get("finger_radius") is not None:
        raw = data["finger_radius"]
        if isinstance(raw, (list, tuple)):
            if len(raw) != 2:
                raise InvalidSceneError("expected one radius or a pair [r1, r2]", field="finger_radius")
            radius = (_number(raw[0], "finger_radius[0]"), _number(raw[1], "finger_radius[1]"))
        else:
            r = _number(raw, "finger_radius")
            radius = (r, r)
        for i, r in enumerate(radius):
            if r < 0:
                where = f"finger_radius[{i}]" if isinstance(raw, (list, tuple)) else "finger_radius"
                raise InvalidSceneError(f"finger radius must be >= 0, got {rational_to_text(r)}",
                                        field=where, radius=r, finger=i + 1)
    tolerance = None
    if data.get("disc_tolerance") is not None:
        tolerance = _number(data["disc_tolerance"], "disc_tolerance")
        positive = [r for r in radius if r > 0]
        # One tolerance serves every disc finger: it must be below each positive radius.
        if not positive or not 0 < tolerance < min(positive):
            bound = rational_to_text(min(positive)) if positive else "0 (no disc finger)"
            raise InvalidSceneError(f"disc_tolerance must lie in (0, smallest positive finger_radius) = "
                                    f"(0, {bound}), got {rational_to_text(tolerance)}",
                                    field="disc_tolerance", tolerance=tolerance, radius=radius)

    fingers = None
    finger_points = None
    centers = None
    if data.get("fingers") is not None:
        raw = _listed(data["fingers"])
        if not isinstance(raw, (list, tuple)) or len(raw) != 2:
            raise InvalidSceneError("expected exactly two fingers", field="fingers")
        c1, p1, k1 = _contact(polygon, raw[0], "fingers[0]", index_map, radius[0])
        c2, p2, k2 = _contact(polygon, raw[1], "fingers[1]", index_map, radius[1])
        if k1 is not None or k2 is not None:
            centers = (k1, k2)
        if p1 == p2:
            raise InvalidSceneError(
                f"both fingers are at the same point ({rational_to_text(p1[0])}, {rational_to_text(p1[1])})",
                field="fingers[1]", point=p1)
        fingers = (c1, c2)
        finger_points = (p1, p2)
        if radius[0] > 0 or radius[1] > 0:
            _check_discs(polygon, fingers, finger_points, centers, radius)
    name = _text_field(data, "name")
    _text_field(data, "description")
    return Scene(polygon, com, fingers, finger_points, radius, tuple(notes), name, centers, tolerance)


def _text_field(data: Mapping, key: str) -> str:
    """An optional free-text entry: a string (or absent / null), nothing else."""
    value = data.get(key)
    if value is None:
        return ""
    if not isinstance(value, str) or isinstance(value, JsonNumber):
        raise InvalidSceneError(f"{key!r} must be a string, got {_json_type(value)}", field=key)
    return value


def _json_type(value: Any) -> str:
    if isinstance(value, JsonNumber):
        return "a number"
    return {dict: "an object", list: "a list", bool: "a boolean", str: "a string"}.get(
        type(value), type(value).__name__)


def _check_discs(polygon: Polygon, fingers, points, centers, radius: Tuple[Rational, Rational]) -> None:
    """Exact: every disc clear of the part's interior, and the two discs not overlapping.

    ``radius = (r1, r2)``; a finger of radius 0 is a point on the boundary (nothing to check
    against the part), and the discs overlap when the centres are closer than ``r1 + r2``.
    """
    from .numbers import Algebraic

    ws = []
    for i in range(2):
        r = radius[i]
        if centers is not None and centers[i] is not None:
            ws.append(centers[i])
            continue
        if r == 0:
            ws.append(points[i])
            continue
        c = fingers[i]
        V = polygon.edge_vector(c.edge)
        o = (V[1], -V[0])
        s = Algebraic.sqrt(norm2(o))
        w = (points[i][0] + r * o[0] / s, points[i][1] + r * o[1] / s)
        for j in range(polygon.n):
            if j != c.edge and point_segment_distance2(w, *polygon.edge(j)) < r * r:
                raise InvalidSceneError(f"finger {i + 1}'s disc (radius {rational_to_text(r)}, centre r out along "
                                        f"edge {c.edge}'s normal) overlaps edge {j} of the part",
                                        field=f"fingers[{i}]", edge=j, radius=r)
        ws.append(w)
    reach = radius[0] + radius[1]
    if norm2(sub(ws[0], ws[1])) < reach * reach:
        raise InvalidSceneError(f"the two finger discs overlap (centres closer than r1 + r2 = {rational_to_text(reach)})",
                                field="fingers[1]", radius=radius)


def _read(source: Union[str, os.PathLike, Mapping]) -> Any:
    if isinstance(source, Mapping):
        return _normalise(source)
    # The one hardened reader (size, nesting, encoding, repeated keys, NaN, digit limits:
    # exactgrasp.numbers.limits); numbers stay decimal text until _number reads them exactly.
    return read_json(source, error=InvalidSceneError, numbers="text", what="scene")


def _normalise(value: Any) -> Any:
    """Mappings given from Python: floats are rejected later, ints kept as ints."""
    return value
