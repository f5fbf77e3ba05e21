"""Exact pieces shared by the readers: the float policy, outline clean-up, curve flattening.

**Rounding policy** (the one rule of every reader): a number written as *decimal text* (WKT,
GeoJSON and scene JSON, sidecars, command-line options) is read exactly, ``0.1`` is one tenth.
A number that only exists as a *binary float* (what ezdxf, svgelements, shapely and numpy hand
over) is converted by :class:`FloatPolicy`: by its shortest decimal ``repr`` (the default; for
a file written with at most 15 significant digits that is the file's own decimal text, since a
double round-trips 15 digits) or rounded half-even to ``digits`` decimal places of its exact
binary value (``--round DIGITS``).  Every reader reports which rule it applied.

**Curves** are not polygons.  They are refused unless a flattening tolerance ``tol`` is given;
then they are replaced by chords whose end points lie *exactly* on the curve (rational points:
circular arcs are parametrised by rational rotations, Bezier curves are subdivided at dyadic
parameters) and whose Hausdorff distance to the curve piece they replace is at most ``tol``,
checked exactly for every chord:

* circular arc (a DXF bulge ``b = tan(theta/4)``, an SVG circular arc): the chord of an arc
  piece of radius ``r`` deviates by its sagitta ``r - sqrt(r^2 - l^2/4)``; ``<= tol`` is
  decided by the rational inequality ``4 r^2 tol^2 >= (l^2/4 + tol^2)^2`` (or ``r <= tol``);
* Bezier curve: a piece lies in the convex hull of its control points, so its distance to the
  chord, and the chord's to it, are at most the largest distance of a control point to the
  chord (rational squared distances, compared with ``tol^2``).

Examples
--------
>>> from exactgrasp.numbers import Rational as Q
>>> FloatPolicy().convert(0.1), FloatPolicy(digits=2).convert(2.675)
(mpq(1,10), mpq(267,100))
>>> pts = arc_points((Q(1), Q(0)), (Q(-1), Q(0)), Q(1), Q(1, 10))   # a half circle, bulge 1
>>> all(x * x + y * y == 1 for x, y in pts), len(pts)
(True, 3)
"""
from __future__ import annotations

import decimal
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import List, Optional, Sequence, Tuple

from ...errors import EngineLimitError, InvalidPartFileError
from ...geometry.polygon import point_segment_distance2
from ...numbers import Rational, parse_rational, rational_to_text

Vec = Tuple[Rational, Rational]

__all__ = ["FloatPolicy", "clean_outline", "arc_points", "bezier_points"]

#: At most this many chords per curve piece (a tolerance far below the curve's size would
#: make the polygon, and every exact computation on it, needlessly huge).
MAX_CHORDS = 1 << 16


@dataclass(frozen=True)
class FloatPolicy:
    """How binary floats become exact rationals: shortest ``repr`` (``digits=None``) or rounding.

    Examples
    --------
    >>> FloatPolicy().label, FloatPolicy(digits=6).label
    ('shortest-repr', 'round-6')
    >>> FloatPolicy(digits=3).convert(1 / 3)
    mpq(333,1000)
    """

    digits: Optional[int] = None

    def __post_init__(self):
        if self.digits is not None and (isinstance(self.digits, bool) or not isinstance(self.digits, int)
                                        or not 0 <= self.digits <= 30):
            raise InvalidPartFileError(f"--round takes a number of decimal places in 0..30, got {self.digits!r}",
                                       field="round", path="", format="")

    @property
    def label(self) -> str:
        return "shortest-repr" if self.digits is None else f"round-{self.digits}"

    def describe(self) -> str:
        if self.digits is None:
            return "binary floats converted by their shortest decimal repr"
        return f"binary floats rounded half-even to {self.digits} decimal places"

    def convert(self, x: float) -> Rational:
        x = float(x)
        if not math.isfinite(x):
            raise InvalidPartFileError(f"coordinate {x!r} is not a finite number", field="vertices",
                                       path="", format="")
        if self.digits is None:
            return parse_rational(repr(x))
        q = decimal.Decimal(x).quantize(decimal.Decimal(1).scaleb(-self.digits), rounding=decimal.ROUND_HALF_EVEN,
                                        context=decimal.Context(prec=400))
        return parse_rational(str(q))


def clean_outline(points: Sequence[Vec], notes: List[str]) -> List[Vec]:
    """Drop repeated consecutive vertices and a closing vertex equal to the first (with notes).

    Examples
    --------
    >>> notes = []
    >>> clean_outline([(0, 0), (1, 0), (1, 0), (0, 1), (0, 0)], notes), notes
    ([(0, 0), (1, 0), (0, 1)], ['closing vertex equal to the first dropped', '1 repeated vertex dropped'])
    """
    pts = list(points)
    closed = False
    while len(pts) > 1 and pts[-1] == pts[0]:
        pts.pop()
        closed = True
    out: List[Vec] = []
    for p in pts:
        if not out or out[-1] != p:
            out.append(p)
    if closed:
        notes.append("closing vertex equal to the first dropped")
    if len(out) != len(pts):
        k = len(pts) - len(out)
        notes.append(f"{k} repeated vertex dropped" if k == 1 else f"{k} repeated vertices dropped")
    return out


def _rotate(w: Rational, v: Vec) -> Vec:
    """``v`` rotated by ``4 atan(w)``: the square of the rational rotation by ``2 atan(w)``."""
    q = 1 + w * w
    ch, sh = (1 - w * w) / q, 2 * w / q
    c, s = ch * ch - sh * sh, 2 * ch * sh
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def _sagitta_ok(r2: Rational, a: Vec, b: Vec, tol: Rational) -> bool:
    """Whether the chord ``ab`` of a minor arc of squared radius ``r2`` deviates by at most ``tol``."""
    t2 = tol * tol
    if r2 <= t2:
        return True
    l2 = (b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2
    lhs = l2 / 4 + t2
    return 4 * r2 * t2 >= lhs * lhs


def arc_points(p0: Vec, p1: Vec, bulge: Rational, tol: Rational) -> List[Vec]:
    """Interior vertices replacing the circular arc from ``p0`` to ``p1`` with ``bulge``.

    ``bulge = tan(theta / 4)`` with ``theta`` the included angle, positive counter-clockwise
    (the DXF convention).  The centre ``c = m + (1 - b^2) / (4 b) * perp(p1 - p0)`` is rational;
    the vertices ``c + R(4 atan w) (p0 - c)`` for rational ``w`` between 0 and ``b`` are exact
    points of the arc, and every chord is within ``tol`` of the arc (module docstring).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> arc_points((Q(0), Q(0)), (Q(2), Q(0)), Q(1, 10), Q(1))     # shallow: one chord suffices
    []
    """
    b = Rational(bulge)
    tol = Rational(tol)
    if b == 0:
        return []
    if tol <= 0:
        raise InvalidPartFileError("the flattening tolerance must be > 0", field="flatten", path="", format="")
    d = (p1[0] - p0[0], p1[1] - p0[1])
    k = (1 - b * b) / (4 * b)
    c = ((p0[0] + p1[0]) / 2 - k * d[1], (p0[1] + p1[1]) / 2 + k * d[0])
    v0 = (p0[0] - c[0], p0[1] - c[1])
    r2 = v0[0] ** 2 + v0[1] ** 2
    end = _rotate(b, v0)
    if (end[0] + c[0], end[1] + c[1]) != (p1[0], p1[1]):  # pragma: no cover - an identity of the construction
        raise EngineLimitError("internal: the rational arc does not end at its end point", limit="arc")
    quarter = math.atan(float(b))  # theta / 4; floats only choose where the exact vertices go
    n = 2 if abs(b) >= 1 else 1    # a chord must span a minor arc
    while n <= MAX_CHORDS:
        ws: List[Rational] = [Rational(0)]
        den = 16 * n * max(1, math.ceil(1 / abs(float(b))))
        for i in range(1, n):
            w = Fraction(math.tan(quarter * i / n)).limit_denominator(den)
            w = Rational(w.numerator, w.denominator)
            if not (abs(ws[-1]) < abs(w) < abs(b)) or (w > 0) != (b > 0):
                # Short parameters did not come out strictly monotone: equal steps in w always do.
                ws = [b * Rational(j, n) for j in range(n)]
                break
            ws.append(w)
        ws.append(b)
        pts = [p0] + [(c[0] + q[0], c[1] + q[1]) for q in (_rotate(w, v0) for w in ws[1:-1])] + [p1]
        if all(_sagitta_ok(r2, pts[i], pts[i + 1], tol) for i in range(len(pts) - 1)):
            return pts[1:-1]
        n *= 2
    raise InvalidPartFileError(f"flattening this arc within {rational_to_text(tol)} needs more than {MAX_CHORDS} "
                               "chords: use a larger --flatten tolerance", field="flatten", path="", format="")


def _split(cp: Sequence[Vec]) -> Tuple[List[Vec], List[Vec]]:
    """de Casteljau at t = 1/2 (exact)."""
    left, right = [cp[0]], [cp[-1]]
    pts = list(cp)
    half = Rational(1, 2)
    while len(pts) > 1:
        pts = [((a[0] + b[0]) * half, (a[1] + b[1]) * half) for a, b in zip(pts, pts[1:])]
        left.append(pts[0])
        right.append(pts[-1])
    return left, right[::-1]


def bezier_points(control: Sequence[Vec], tol: Rational) -> List[Vec]:
    """Interior vertices replacing the Bezier curve with these control points (within ``tol``).

    The curve is bisected (exact de Casteljau) until every piece's control points are within
    ``tol`` of its chord; the vertices are the pieces' end points, exact points of the curve.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> bezier_points([(Q(0), Q(0)), (Q(1), Q(2)), (Q(2), Q(0))], Q(1, 2))
    [(mpq(1,1), mpq(1,1))]
    """
    tol = Rational(tol)
    if tol <= 0:
        raise InvalidPartFileError("the flattening tolerance must be > 0", field="flatten", path="", format="")
    t2 = tol * tol
    out: List[Vec] = []
    stack = [list(control)]
    count = 0
    while stack:
        cp = stack.pop()
        a, z = cp[0], cp[-1]
        if all(point_segment_distance2(q, a, z) <= t2 for q in cp[1:-1]):
            out.append(z)
            count += 1
            if count > MAX_CHORDS:
                raise InvalidPartFileError(f"flattening this curve within {rational_to_text(tol)} needs more than "
                                           f"{MAX_CHORDS} chords: use a larger --flatten tolerance",
                                           field="flatten", path="", format="")
            continue
        left, right = _split(cp)
        stack.append(right)
        stack.append(left)
    return out[:-1]
