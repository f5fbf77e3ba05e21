"""SVG parts: one closed outline made of a path, polygon or rectangle (svgelements, extra ``formats``).

Coordinates are SVG *user units* (the ``viewBox`` coordinates: the root's width, height and
viewBox mapping to physical units is not applied), with the element and group transforms
applied exactly to the converted coordinates.  **The y axis is negated** (SVG's y points down
the page; exactgrasp's gravity is -y), so the part hangs as drawn; sidecar and option
coordinates are in this y-up frame.  svgelements hands over binary floats: converted by the
stated float policy (shortest repr by default, which is the file's text for up to 15
significant digits).  Straight segments are read as they are; Bezier curves and circular arcs
are refused unless a flattening tolerance is given (then replaced by exact points of the curve,
chords within the tolerance: :mod:`exactgrasp.io.formats._exact`); elliptical arcs, and arcs
under a transform that is not a similarity, are refused.  A circular arc is taken as the arc
through its two (converted) end points whose bulge ``tan(sweep/4)`` is the converted float.

Examples
--------
>>> pts, notes, floats = read_svg(b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L4 0 L0.1 3 Z"/></svg>')
>>> pts[:3]
[(mpq(0,1), mpq(0,1)), (mpq(4,1), mpq(0,1)), (mpq(1,10), mpq(-3,1))]
"""
from __future__ import annotations

import io
import math
import re
from typing import List, Optional, Tuple

from ...errors import InvalidPartFileError
from ...numbers import Rational, rational_to_text
from ._exact import FloatPolicy, arc_points, bezier_points
from ._extras import require

Vec = Tuple[Rational, Rational]

__all__ = ["read_svg"]

_VIEWPORT = re.compile(r"\s(?:width|height|viewBox|preserveAspectRatio)\s*=\s*(?:\"[^\"]*\"|'[^']*')")


def _fail(message: str) -> InvalidPartFileError:
    return InvalidPartFileError(f"SVG: {message}", field="", path="", format="svg")


def _user_units(text: str) -> str:
    """The document with the root's viewport attributes removed, so coordinates stay user units."""
    m = re.search(r"<svg\b[^>]*>", text)
    if not m:
        raise _fail("no <svg> element")
    root = _VIEWPORT.sub("", m.group(0))
    return text[:m.start()] + root + text[m.end():]


def _describe(el) -> str:
    ident = el.values.get("id") if hasattr(el, "values") else None
    return f"<{type(el).__name__.lower()}{f' id={ident!r}' if ident else ''}>"


def read_svg(content: bytes, policy: FloatPolicy = FloatPolicy(), flatten: Optional[Rational] = None,
             ) -> Tuple[List[Vec], List[str], bool]:
    """The outline of the one closed shape of an SVG document: ``(points, notes, floats_converted)``.

    Examples
    --------
    >>> read_svg(b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 Q1 2 2 0 Z"/></svg>')
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidPartFileError: SVG: <path> has a QuadraticBezier curve; exactgrasp certifies polygons: pass --flatten TOL to replace curves by chords within TOL
    """
    svgelements = require("svgelements", "formats", "reading SVG")
    try:
        text = content.decode("utf-8")
    except UnicodeDecodeError:
        raise _fail("the file is not UTF-8 text") from None
    try:
        doc = svgelements.SVG.parse(io.StringIO(_user_units(text)), reify=False)
    except InvalidPartFileError:
        raise
    except Exception as exc:  # noqa: BLE001 - svgelements raises ParseError, ValueError, ...
        raise _fail(f"not a readable SVG document ({type(exc).__name__}: {exc})") from None
    loops = []
    for el in doc.elements():
        if not isinstance(el, svgelements.Shape) or isinstance(el, svgelements.SimpleLine):
            continue
        if isinstance(el, svgelements.Polyline) and not isinstance(el, svgelements.Polygon):
            continue  # an open polyline is not an outline
        path = svgelements.Path(el)
        sub: List = []
        for seg in path.segments(transformed=False):
            if isinstance(seg, svgelements.Move):
                if sub:
                    loops.append((el, sub))
                sub = [seg]
            else:
                sub.append(seg)
        if sub:
            loops.append((el, sub))
    loops = [(el, segs) for el, segs in loops if _closed(svgelements, segs)]
    if not loops:
        raise _fail("no closed path, polygon or rectangle")
    if len(loops) > 1:
        raise _fail(f"{len(loops)} closed outlines ({', '.join(_describe(el) for el, _ in loops[:5])}"
                    f"{', ...' if len(loops) > 5 else ''}); a part file holds one outline")
    el, segs = loops[0]
    m = el.transform
    a, b, c, d, e, f = (policy.convert(v) for v in (m.a, m.b, m.c, m.d, m.e, m.f))
    det = a * d - b * c
    if det == 0:
        raise _fail(f"{_describe(el)} has a singular transform")
    similarity = (a == d and b == -c) or (a == -d and b == c)

    def pt(p) -> Vec:
        x, y = policy.convert(p.x), policy.convert(p.y)
        return (a * x + c * y + e, -(b * x + d * y + f))  # transform, then y up

    pts: List[Vec] = []
    curves = 0
    for seg in segs:
        if isinstance(seg, svgelements.Move):
            pts.append(pt(seg.end))
            continue
        if isinstance(seg, (svgelements.Line, svgelements.Close)):
            pts.append(pt(seg.end))
            continue
        kind = type(seg).__name__
        if flatten is None:
            raise _fail(f"{_describe(el)} has a {kind} curve; exactgrasp certifies polygons: "
                        "pass --flatten TOL to replace curves by chords within TOL")
        start = pts[-1]
        end = pt(seg.end)
        if isinstance(seg, svgelements.QuadraticBezier):
            pts.extend(bezier_points([start, pt(seg.control), end], flatten))
        elif isinstance(seg, svgelements.CubicBezier):
            pts.extend(bezier_points([start, pt(seg.control1), pt(seg.control2), end], flatten))
        elif isinstance(seg, svgelements.Arc):
            rx, ry = abs(seg.rx), abs(seg.ry)
            if abs(rx - ry) > 1e-9 * max(rx, ry):
                raise _fail(f"{_describe(el)} has an elliptical arc (rx {rx!r}, ry {ry!r}); only circular arcs "
                            "can be flattened exactly: convert it to a path of Bezier curves")
            if not similarity:
                raise _fail(f"{_describe(el)} has a circular arc under a transform that is not a similarity "
                            "(it becomes elliptical): apply the transform in the drawing program")
            bulge = policy.convert(math.tan(seg.sweep / 4))
            # The y flip and a reflecting transform each reverse the arc's orientation.
            pts.extend(arc_points(start, end, bulge if det < 0 else -bulge, flatten))
        else:
            raise _fail(f"{_describe(el)} has an unsupported segment {kind}")
        pts.append(end)
        curves += 1
    notes = ["SVG user units, y axis negated (y up)"]
    if curves:
        notes.append(f"{curves} curve(s) flattened: vertices exactly on each curve, every chord within "
                     f"{rational_to_text(flatten)} of its curve (exact check)")
    notes.append(f"{_describe(el)}; {policy.describe()}")
    return pts, notes, True


def _closed(svgelements, segs) -> bool:
    if len(segs) < 3:
        return False
    if isinstance(segs[-1], svgelements.Close):
        return True
    first, last = segs[0].end, segs[-1].end
    return first is not None and last is not None and first.x == last.x and first.y == last.y
