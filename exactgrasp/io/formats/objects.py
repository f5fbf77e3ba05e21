"""Python objects as parts: numpy arrays of vertices and shapely geometries.

Their coordinates are binary floats (unless an array holds integers, fractions or text), so
they go through the stated :class:`~exactgrasp.io.formats._exact.FloatPolicy`; integer arrays
and object arrays of exact numbers are read exactly.

Examples
--------
>>> import numpy as np
>>> pts, notes, floats = read_array(np.array([[0, 0], [4, 0], [0, 3]]))
>>> pts[1], floats
((mpq(4,1), mpq(0,1)), False)
>>> read_array(np.array([[0.0, 0.0], [0.5, 0.0], [0.1, 0.3]]))[0][2]
(mpq(1,10), mpq(3,10))
"""
from __future__ import annotations

from typing import Any, List, Tuple

from ...errors import InvalidNumberError, InvalidPartFileError
from ...numbers import Rational, parse_rational
from ._exact import FloatPolicy

Vec = Tuple[Rational, Rational]

__all__ = ["read_array", "read_shapely", "is_shapely"]


def _value(v: Any, policy: FloatPolicy, where: str, fmt: str) -> Tuple[Rational, bool]:
    import numbers

    if isinstance(v, bool):
        raise InvalidPartFileError(f"{where} is a boolean, not a coordinate", field=where, path="", format=fmt)
    if isinstance(v, float) or (isinstance(v, numbers.Real) and not isinstance(v, numbers.Rational)
                                and type(v).__module__ == "numpy"):
        return policy.convert(float(v)), True
    try:
        return parse_rational(v if not isinstance(v, bytes) else v.decode()), False
    except InvalidNumberError as exc:
        raise InvalidPartFileError(f"{where}: {exc}", field=where, path="", format=fmt) from None


def read_array(arr: Any, policy: FloatPolicy = FloatPolicy()) -> Tuple[List[Vec], List[str], bool]:
    """The vertices of an ``(n, 2)`` array: ``(points, notes, floats_converted)``.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import numpy as np
    >>> read_array(np.array([[Fraction(1, 3), 0], ["0.25", 1]], dtype=object))[0][0]
    (mpq(1,3), mpq(0,1))
    """
    import numpy as np

    try:
        a = np.asarray(arr)
    except ValueError:
        raise InvalidPartFileError("expected an (n, 2) array of vertices, got a ragged sequence", field="vertices",
                                   path="<array>", format="array") from None
    if a.ndim != 2 or a.shape[1] != 2:
        raise InvalidPartFileError(f"expected an (n, 2) array of vertices, got shape {a.shape}", field="vertices",
                                   path="<array>", format="array")
    if a.dtype.kind == "b":
        raise InvalidPartFileError("a boolean array is not a list of vertices", field="vertices",
                                   path="<array>", format="array")
    floats = False
    pts: List[Vec] = []
    for i, row in enumerate(a.tolist()):
        (x, fx), (y, fy) = (_value(v, policy, f"vertices[{i}][{j}]", "array") for j, v in enumerate(row))
        floats = floats or fx or fy
        pts.append((x, y))
    notes = [policy.describe()] if floats else []
    return pts, notes, floats


def is_shapely(obj: Any) -> bool:
    """Whether ``obj`` is a shapely geometry (checked without importing shapely)."""
    return type(obj).__module__.startswith("shapely")


def read_shapely(geom: Any, policy: FloatPolicy = FloatPolicy()) -> Tuple[List[Vec], List[str], bool]:
    """The outline of a shapely ``Polygon``, one-member ``MultiPolygon`` or closed ``LinearRing``.

    Examples
    --------
    >>> from shapely.geometry import Polygon
    >>> pts, notes, floats = read_shapely(Polygon([(0, 0), (0.5, 0), (0.1, 0.3)]))
    >>> pts[:3], floats
    ([(mpq(0,1), mpq(0,1)), (mpq(1,2), mpq(0,1)), (mpq(1,10), mpq(3,10))], True)
    """
    kind = getattr(geom, "geom_type", type(geom).__name__)
    notes: List[str] = []
    if kind == "MultiPolygon":
        parts = list(geom.geoms)
        if len(parts) != 1:
            raise InvalidPartFileError(f"the MultiPolygon has {len(parts)} polygons; a part is one polygon",
                                       field="", path="<shapely>", format="shapely")
        geom, kind = parts[0], "Polygon"
    if kind == "Polygon":
        if geom.is_empty:
            raise InvalidPartFileError("the polygon is empty", field="", path="<shapely>", format="shapely")
        if len(geom.interiors):
            raise InvalidPartFileError(f"the polygon has {len(geom.interiors)} hole(s); exactgrasp certifies simple "
                                       "polygons without holes", field="", path="<shapely>", format="shapely")
        coords = list(geom.exterior.coords)
    elif kind in ("LinearRing", "LineString"):
        coords = list(geom.coords)
        if not coords or coords[0] != coords[-1]:
            raise InvalidPartFileError(f"the {kind} is open; a part outline is closed", field="",
                                       path="<shapely>", format="shapely")
    else:
        raise InvalidPartFileError(f"a part is a shapely Polygon (or a one-member MultiPolygon, a LinearRing), "
                                   f"not {kind}", field="", path="<shapely>", format="shapely")
    if any(len(c) > 2 for c in coords):
        notes.append("Z ordinates dropped")
    pts = [(policy.convert(c[0]), policy.convert(c[1])) for c in coords]
    notes.append(policy.describe())
    return pts, notes, True
