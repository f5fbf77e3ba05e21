"""DXF parts: one closed ``LWPOLYLINE`` or 2-D ``POLYLINE`` in the model space (ezdxf, extra ``formats``).

ezdxf hands over binary floats, converted by the stated float policy
(:class:`~exactgrasp.io.formats._exact.FloatPolicy`; shortest repr by default, which is the
file's decimal text for coordinates written with at most 15 significant digits).  A vertex with
a non-zero *bulge* starts a circular arc (``bulge = tan(theta/4)``): it is refused unless a
flattening tolerance is given, and then replaced by exact points of the arc whose chords are
within the tolerance (:func:`~exactgrasp.io.formats._exact.arc_points`).  A polyline whose
extrusion is ``(0, 0, -1)`` (a mirrored OCS, common in CAD output) is mirrored back exactly;
any other extrusion is not in the XY plane and is refused.  The drawing units (``$INSUNITS``)
are noted, not converted.

Examples
--------
>>> import ezdxf, io
>>> doc = ezdxf.new()
>>> _ = doc.modelspace().add_lwpolyline([(0, 0), (4, 0), (0.1, 3)], close=True)
>>> buf = io.StringIO(); doc.write(buf)
>>> pts, notes, floats = read_dxf(buf.getvalue().encode())
>>> pts[2], floats
((mpq(1,10), mpq(3,1)), True)
"""
from __future__ import annotations

import io
from typing import Any, List, Optional, Tuple

from ...errors import InvalidPartFileError
from ...numbers import Rational, rational_to_text
from ._exact import FloatPolicy, arc_points
from ._extras import require

Vec = Tuple[Rational, Rational]

__all__ = ["read_dxf"]

_UNITS = {1: "inches", 2: "feet", 4: "millimetres", 5: "centimetres", 6: "metres", 8: "microinches",
          9: "mils", 10: "yards", 13: "micrometres", 14: "decimetres"}


def _fail(message: str) -> InvalidPartFileError:
    return InvalidPartFileError(f"DXF: {message}", field="", path="", format="dxf")


def _describe(e) -> str:
    layer = getattr(e.dxf, "layer", "?")
    return f"{e.dxftype()} (handle {e.dxf.handle}, layer {layer!r})"


def _loops(msp) -> Tuple[List[Any], List[str]]:
    """The closed polylines of the model space, and an inventory of the rest (for messages)."""
    closed, other = [], {}
    for e in msp:
        t = e.dxftype()
        if t == "LWPOLYLINE":
            pts = list(e.get_points("xyb"))
            if e.closed or (len(pts) > 2 and tuple(pts[0][:2]) == tuple(pts[-1][:2])):
                closed.append(e)
                continue
            other["open LWPOLYLINE"] = other.get("open LWPOLYLINE", 0) + 1
        elif t == "POLYLINE":
            if e.get_mode() in ("AcDb2dPolyline", "AcDb3dPolyline"):
                vs = list(e.vertices)
                if e.is_closed or (len(vs) > 2 and tuple(vs[0].dxf.location) == tuple(vs[-1].dxf.location)):
                    closed.append(e)
                    continue
                other["open POLYLINE"] = other.get("open POLYLINE", 0) + 1
            else:
                other["POLYLINE mesh"] = other.get("POLYLINE mesh", 0) + 1
        else:
            other[t] = other.get(t, 0) + 1
    return closed, [f"{k} x{v}" for k, v in sorted(other.items())]


def _vertices(e) -> Tuple[List[Tuple[float, float, float]], Optional[float]]:
    """``[(x, y, bulge)]`` in the entity's OCS, and its constant z (None if not constant)."""
    if e.dxftype() == "LWPOLYLINE":
        return [(x, y, b) for x, y, b in e.get_points("xyb")], None
    flags = e.dxf.flags
    if flags & 2 or flags & 4:
        raise _fail(f"{_describe(e)} is curve- or spline-fitted; explode it to a plain polyline in the CAD program")
    out, zs = [], set()
    for v in e.vertices:
        if v.dxf.flags & 16:  # a spline frame control point is not on the outline
            continue
        x, y, z = v.dxf.location
        zs.add(z)
        out.append((x, y, v.dxf.get("bulge", 0.0)))
    if e.get_mode() == "AcDb3dPolyline" and len(zs) > 1:
        raise _fail(f"{_describe(e)} is a 3-D polyline whose vertices are not in one plane z = const")
    return out, (zs.pop() if len(zs) == 1 else None)


def read_dxf(content: bytes, policy: FloatPolicy = FloatPolicy(), flatten: Optional[Rational] = None,
             ) -> Tuple[List[Vec], List[str], bool]:
    """The outline of the one closed polyline of a DXF document (bytes of an ASCII or binary DXF).

    Returns ``(points, notes, floats_converted)``.

    Examples
    --------
    >>> import ezdxf, io
    >>> doc = ezdxf.new()
    >>> _ = doc.modelspace().add_lwpolyline([(0, 0, 0, 0, 1), (2, 0)], format="xyseb", close=True)
    >>> buf = io.StringIO(); doc.write(buf)
    >>> read_dxf(buf.getvalue().encode())
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidPartFileError: DXF: LWPOLYLINE (handle ..., layer '0') vertex 0 starts an arc (bulge 1.0); exactgrasp certifies polygons: pass --flatten TOL to replace arcs by chords within TOL
    """
    ezdxf = require("ezdxf", "formats", "reading DXF")
    from ezdxf import recover

    try:
        doc, auditor = recover.read(io.BytesIO(content))
    except Exception as exc:  # noqa: BLE001 - ezdxf raises DXFStructureError, IOError, UnicodeError...
        raise _fail(f"not a readable DXF file ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})"
                    ) from None
    del ezdxf
    notes: List[str] = []
    closed, inventory = _loops(doc.modelspace())
    if not closed:
        found = ", ".join(inventory) if inventory else "nothing"
        raise _fail(f"no closed LWPOLYLINE or POLYLINE in the model space (found: {found}); "
                    "join the outline into one closed polyline")
    if len(closed) > 1:
        raise _fail(f"{len(closed)} closed polylines ({', '.join(_describe(e) for e in closed[:5])}"
                    f"{', ...' if len(closed) > 5 else ''}); a part file holds one outline")
    e = closed[0]
    ex = tuple(e.dxf.get("extrusion", (0.0, 0.0, 1.0)))
    if ex == (0.0, 0.0, 1.0):
        mirror = False
    elif ex == (0.0, 0.0, -1.0):
        mirror = True
        notes.append("extrusion (0, 0, -1): x mirrored back to the world frame")
    else:
        raise _fail(f"{_describe(e)} has extrusion {ex}: not in the XY plane")
    raw, _z = _vertices(e)
    pts: List[Vec] = []
    arcs = 0
    n = len(raw)
    conv = [(policy.convert(x), policy.convert(y)) for x, y, _b in raw]
    if mirror:
        conv = [(-x, y) for x, y in conv]
    closed_flag = e.closed if e.dxftype() == "LWPOLYLINE" else e.is_closed
    for i, (x, y, b) in enumerate(raw):
        pts.append(conv[i])
        if b:
            if i == n - 1 and (not closed_flag or conv[0] == conv[i]):
                continue  # no segment follows the last vertex (or it is a repeat of the first)
            if flatten is None:
                raise _fail(f"{_describe(e)} vertex {i} starts an arc (bulge {float(b)!r}); exactgrasp certifies polygons: "
                            "pass --flatten TOL to replace arcs by chords within TOL")
            bulge = policy.convert(b)
            pts.extend(arc_points(conv[i], conv[(i + 1) % n], -bulge if mirror else bulge, flatten))
            arcs += 1
    if arcs:
        notes.append(f"{arcs} arc(s) flattened: vertices exactly on each arc, every chord within "
                     f"{rational_to_text(flatten)} of its arc (exact check)")
    units = doc.header.get("$INSUNITS", 0)
    if units:
        notes.append(f"drawing units: {_UNITS.get(units, f'$INSUNITS {units}')} (not converted)")
    notes.append(f"{_describe(e)}; {policy.describe()}")
    return pts, notes, True
