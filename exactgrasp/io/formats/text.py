"""Exact readers of the text formats: WKT (and EWKT) polygons and GeoJSON geometries.

Both are decimal text, so every coordinate is read exactly (``0.1`` is one tenth): no binary
float is involved and no extra package is needed (shapely is for shapely *objects*,
:mod:`exactgrasp.io.formats.objects`).  A part is one simple polygon: a polygon with holes, or
several polygons, is refused with a one-line error.  Z (and M) ordinates are dropped with a note.

Examples
--------
>>> pts, notes, props = read_wkt("POLYGON ((0 0, 4 0, 0.1 3, 0 0))")
>>> pts[2], notes
((mpq(1,10), mpq(3,1)), [])
>>> read_geojson('{"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [0.1, 3]]]}')[0][2]
(mpq(1,10), mpq(3,1))
"""
from __future__ import annotations

import decimal
import json
import re
from typing import Any, Dict, List, Tuple

from ...errors import InvalidNumberError, InvalidPartFileError
from ...numbers import Rational, parse_rational

Vec = Tuple[Rational, Rational]

__all__ = ["read_wkt", "read_geojson", "SCENE_PROPERTY_KEYS"]

#: GeoJSON Feature properties taken into the scene (as in a sidecar).
SCENE_PROPERTY_KEYS = ("center_of_mass", "fingers", "finger_radius", "disc_tolerance", "name", "description")

_TOKEN = re.compile(r"\s*(?:(?P<num>[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)"
                    r"|(?P<word>[A-Za-z]+)|(?P<punct>[(),]))")


def _fail(message: str, fmt: str) -> InvalidPartFileError:
    return InvalidPartFileError(message, field="", path="", format=fmt)


def _tokens(text: str) -> List[Tuple[str, str, int]]:
    out = []
    pos = 0
    text = text.rstrip().rstrip(";")
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise _fail(f"WKT: unexpected text {text[pos:pos + 20].strip()!r} at character {pos}", "wkt")
        kind = m.lastgroup
        out.append((kind, m.group(kind), m.start(kind)))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, text: str):
        self.toks = _tokens(text)
        self.i = 0

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else ("end", "", -1)

    def take(self, kind: str, value: str = None):
        tok = self.peek()
        if tok[0] != kind or (value is not None and tok[1].upper() != value):
            want = repr(value) if value else kind
            got = repr(tok[1]) if tok[0] != "end" else "the end of the text"
            raise _fail(f"WKT: expected {want}, got {got}" + (f" at character {tok[2]}" if tok[2] >= 0 else ""), "wkt")
        self.i += 1
        return tok[1]

    def coord(self, dims: int, notes: List[str]) -> Vec:
        nums = []
        while self.peek()[0] == "num":
            nums.append(self.take("num"))
        if len(nums) < 2 or len(nums) > 4:
            raise _fail(f"WKT: a coordinate has {len(nums)} numbers, expected 2 (x y) to 4", "wkt")
        if len(nums) > 2 and "Z/M ordinates dropped" not in notes:
            notes.append("Z/M ordinates dropped")
        return (parse_rational(nums[0]), parse_rational(nums[1]))

    def ring(self, dims: int, notes: List[str]) -> List[Vec]:
        self.take("punct", "(")
        pts = [self.coord(dims, notes)]
        while self.peek()[1] == ",":
            self.take("punct", ",")
            pts.append(self.coord(dims, notes))
        self.take("punct", ")")
        return pts

    def polygon(self, dims: int, notes: List[str]) -> List[List[Vec]]:
        self.take("punct", "(")
        rings = [self.ring(dims, notes)]
        while self.peek()[1] == ",":
            self.take("punct", ",")
            rings.append(self.ring(dims, notes))
        self.take("punct", ")")
        return rings


def _one_polygon(polys: List[List[List[Vec]]], fmt: str, what: str) -> List[Vec]:
    if not polys:
        raise _fail(f"{what} is empty", fmt)
    if len(polys) > 1:
        raise _fail(f"{what} has {len(polys)} polygons; a part is one polygon (one part per file; "
                    "a catalog lists several files or a JSONL of scenes)", fmt)
    rings = polys[0]
    if len(rings) > 1:
        raise _fail(f"{what} has {len(rings) - 1} hole(s); exactgrasp certifies simple polygons without holes", fmt)
    return rings[0]


def read_wkt(text: str) -> Tuple[List[Vec], List[str], Dict[str, Any]]:
    """The outline of a WKT ``POLYGON``, one-member ``MULTIPOLYGON`` or closed ``LINEARRING``.

    Returns ``(points, notes, properties)``; an EWKT ``SRID=...;`` prefix is accepted (and noted).

    Examples
    --------
    >>> read_wkt("SRID=4326;MULTIPOLYGON Z (((0 0 1, 1 0 1, 0 1 1, 0 0 1)))")[1]
    ['SRID 4326 ignored', 'Z/M ordinates dropped']
    """
    notes: List[str] = []
    text = text.strip()
    m = re.match(r"SRID\s*=\s*([0-9]+)\s*;", text, re.IGNORECASE)
    if m:
        notes.append(f"SRID {m.group(1)} ignored")
        text = text[m.end():]
    try:
        p = _Parser(text)
        kind = p.take("word").upper()
        dims = 2
        if p.peek()[0] == "word" and p.peek()[1].upper() in ("Z", "M", "ZM"):
            dims += len(p.take("word"))
        if p.peek()[0] == "word" and p.peek()[1].upper() == "EMPTY":
            raise _fail(f"WKT: {kind} EMPTY has no outline", "wkt")
        if kind == "POLYGON":
            pts = _one_polygon([p.polygon(dims, notes)], "wkt", "the WKT polygon")
        elif kind == "MULTIPOLYGON":
            p.take("punct", "(")
            polys = [p.polygon(dims, notes)]
            while p.peek()[1] == ",":
                p.take("punct", ",")
                polys.append(p.polygon(dims, notes))
            p.take("punct", ")")
            pts = _one_polygon(polys, "wkt", "the WKT multipolygon")
        elif kind in ("LINEARRING", "LINESTRING"):
            pts = p.ring(dims, notes)
            if pts[0] != pts[-1]:
                raise _fail(f"WKT: the {kind} is open (its last point is not its first); a part outline is closed",
                            "wkt")
        else:
            raise _fail(f"WKT: a part is a POLYGON (or a one-member MULTIPOLYGON, a closed LINEARRING), not {kind}",
                        "wkt")
        if p.peek()[0] != "end":
            raise _fail(f"WKT: unexpected {p.peek()[1]!r} after the geometry", "wkt")
    except InvalidNumberError as exc:
        raise _fail(f"WKT: {exc}", "wkt") from None
    return pts, notes, {}


def _position(value: Any, where: str, notes: List[str]) -> Vec:
    if not isinstance(value, list) or not 2 <= len(value) <= 4:
        raise _fail(f"GeoJSON: {where} is not a position [x, y]", "geojson")
    if len(value) > 2 and "Z ordinates dropped" not in notes:
        notes.append("Z ordinates dropped")
    out = []
    for i, v in enumerate(value[:2]):
        if isinstance(v, bool) or not isinstance(v, (int, decimal.Decimal)):
            raise _fail(f"GeoJSON: {where}[{i}] is not a number", "geojson")
        try:
            out.append(parse_rational(str(v)))
        except InvalidNumberError as exc:
            raise _fail(f"GeoJSON: {where}[{i}]: {exc}", "geojson") from None
    return (out[0], out[1])


def _rings(coords: Any, where: str, notes: List[str]) -> List[List[Vec]]:
    if not isinstance(coords, list) or not all(isinstance(r, list) for r in coords):
        raise _fail(f"GeoJSON: {where} is not a list of rings", "geojson")
    return [[_position(p, f"{where}[{i}][{j}]", notes) for j, p in enumerate(r)] for i, r in enumerate(coords)]


def _geometry(g: Any, where: str, notes: List[str]) -> List[Vec]:
    if not isinstance(g, dict) or "type" not in g:
        raise _fail(f"GeoJSON: {where} is not a geometry object", "geojson")
    kind = g["type"]
    if kind == "Polygon":
        return _one_polygon([_rings(g.get("coordinates"), f"{where}.coordinates", notes)], "geojson",
                            "the GeoJSON polygon")
    if kind == "MultiPolygon":
        cs = g.get("coordinates")
        if not isinstance(cs, list):
            raise _fail(f"GeoJSON: {where}.coordinates is not a list of polygons", "geojson")
        return _one_polygon([_rings(c, f"{where}.coordinates[{i}]", notes) for i, c in enumerate(cs)], "geojson",
                            "the GeoJSON multipolygon")
    raise _fail(f"GeoJSON: a part is a Polygon or a one-member MultiPolygon, not {kind}", "geojson")


def read_geojson(text: str) -> Tuple[List[Vec], List[str], Dict[str, Any]]:
    """The outline of a GeoJSON Polygon / MultiPolygon / Feature / one-feature FeatureCollection.

    Numbers are read from their JSON text (exact).  A Feature's properties named in
    :data:`SCENE_PROPERTY_KEYS` (``fingers``, ``center_of_mass``...) are returned as scene
    entries, like a sidecar's.

    Examples
    --------
    >>> doc = ('{"type": "Feature", "properties": {"name": "tri", "fingers": [[1, 0], [0, 1]]},'
    ...        ' "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [0, 3], [0, 0]]]}}')
    >>> pts, notes, props = read_geojson(doc)
    >>> len(pts), sorted(props)
    (4, ['fingers', 'name'])
    """
    try:
        doc = json.loads(text, parse_float=decimal.Decimal, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise _fail(f"GeoJSON: not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}", "geojson") from None
    notes: List[str] = []
    props: Dict[str, Any] = {}
    if isinstance(doc, dict) and doc.get("type") == "FeatureCollection":
        feats = doc.get("features")
        if not isinstance(feats, list) or len(feats) != 1:
            n = len(feats) if isinstance(feats, list) else "no"
            raise _fail(f"GeoJSON: the FeatureCollection has {n} features; a part file holds one "
                        "(a catalog lists several files or a JSONL of scenes)", "geojson")
        doc = feats[0]
    if isinstance(doc, dict) and doc.get("type") == "Feature":
        raw = doc.get("properties") or {}
        if not isinstance(raw, dict):
            raise _fail("GeoJSON: the Feature's properties are not an object", "geojson")
        props = {k: v for k, v in raw.items() if k in SCENE_PROPERTY_KEYS}
        return _geometry(doc.get("geometry"), "geometry", notes), notes, props
    return _geometry(doc, "geometry", notes), notes, props


def _no_constant(name: str):
    raise _fail(f"GeoJSON: {name} is not a finite number", "geojson")
