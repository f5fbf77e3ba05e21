"""``sigma^2`` on the bounding lines of contact space, and the pieces of each rectangle.

The drop-off's water filling (:mod:`exactgrasp.basket.dropoff`, paper section V) works on
*pieces*: in every rectangle ``R_jk`` the parts of the boundary loop where
``sigma >= sigma0``.  On a bounding line ``sigma^2`` is a convex quadratic ``c0 + c1 u +
c2 u^2`` in the line's own parameter ``u``, so its high set (``f = sigma^2 - sigma0^2 >= 0``)
is at most two intervals whose ends are ``0``, ``1`` or the roots ``r1 < r2`` of ``f``.

Which of the finitely many interval patterns a line has is decided by five signs, all
rational in the input: the discriminant of ``f``, ``f(0)``, ``f(1)``, and where the vertex
``h = -c1 / 2 c2`` lies against 0 and 1 (:func:`intervals_of`).  A rectangle's pieces are then
a function of its four sides' patterns alone (:class:`Template`, built once per pattern
quadruple), so the pieces, which interval belongs to which piece, and which corner lies in
which piece are table look-ups; no root of a line's quadratic is constructed unless a caller
asks for a piece's numeric ends or locates an irrational position.

On a large part the five signs are computed for a whole row of lines at once in double
precision with proven error bounds (:class:`exactgrasp.statics.prefilter._Tracked`); a
line whose signs the doubles cannot certify is decided exactly.  Every decision is the
exact one.
"""
from __future__ import annotations

from typing import Any, Dict, List, Optional, Tuple

from ..geometry.polygon import Polygon
from ..numbers import Rational
from ..numbers.ball import Ball, count_fallback, enclosures_meet
from ..numbers.kernel import compare, quadratic_roots

__all__ = ["ContactSpaceSigma", "intervals_of", "Template"]

_MPQ = type(Rational(0))

# Ends of a line's high intervals, in the line's own parameter u.
_U0, _U1, _R1, _R2 = 0, 1, 2, 3

Interval = Tuple[int, int, bool, bool]  # (start code, end code, starts at a crossing, ends at one)


def intervals_of(disc_pos: bool, sfa: int, sfb: int, sh0: int, sh1: int) -> Tuple[Interval, ...]:
    """The high intervals of a line from the signs that decide them.

    ``disc_pos``: the discriminant of ``f`` is positive; ``sfa``, ``sfb``: signs of ``f(0)``,
    ``f(1)``; ``sh0``, ``sh1``: signs of ``h`` and ``1 - h``.  Each interval is
    ``(start, end, crossing at start, crossing at end)`` with coded ends.

    Examples
    --------
    >>> intervals_of(False, 1, 1, 1, 1)            # f >= 0 on the whole line
    ((0, 1, False, False),)
    >>> intervals_of(True, 1, 1, 1, 1)             # both roots inside (0, 1)
    ((0, 2, False, True), (3, 1, True, False))
    """
    if not disc_pos:
        return ((_U0, _U1, False, False),)  # f >= 0 everywhere (a tangency counts as high)
    r1_gt0, r1_eq0 = sfa > 0 and sh0 > 0, sfa == 0 and sh0 > 0
    r1_lt1 = sfb < 0 or sh1 > 0
    r2_lt1, r2_eq1 = sfb > 0 and sh1 > 0, sfb == 0 and sh1 > 0
    r2_gt0 = not (sfa >= 0 and sh0 < 0)
    out = []
    if r1_gt0:
        out.append((_U0, _R1 if r1_lt1 else _U1, False, r1_lt1))
    elif r1_eq0:
        out.append((_U0, _U0, True, True))
    if r2_lt1:
        out.append((_R2 if r2_gt0 else _U0, _U1, r2_gt0, False))
    elif r2_eq1:
        out.append((_U1, _U1, True, True))
    return tuple(out)


def _sign(x: Any) -> int:
    return (x > 0) - (x < 0)


# Pattern ids: the distinct interval tuples, interned (every line holds an id).
_PATTERNS: List[Tuple[Interval, ...]] = []
_PATTERN_ID: Dict[Tuple[Interval, ...], int] = {}


def _pattern_id(ivs: Tuple[Interval, ...]) -> int:
    got = _PATTERN_ID.get(ivs)
    if got is None:
        got = _PATTERN_ID[ivs] = len(_PATTERNS)
        _PATTERNS.append(ivs)
    return got


def _signs_pattern(disc_pos: bool, sfa: int, sfb: int, sh0: int, sh1: int) -> int:
    return _pattern_id(intervals_of(disc_pos, sfa, sfb, sh0, sh1))


class _Line:
    """``sigma^2`` on one bounding line, exactly: its quadratic, its pattern, its roots on demand."""

    __slots__ = ("poly", "f", "h", "ivs", "_roots")

    def __init__(self, poly: List[Rational], s0: Rational) -> None:
        self.poly = poly
        c0, c1, c2 = poly
        self.f = (c0 - s0, c1, c2)  # c2 = |edge|^2 > 0
        self.h = -c1 / (2 * c2)
        self._roots = None
        f0, f1, f2 = self.f
        self.ivs = intervals_of(f1 * f1 - 4 * f2 * f0 > 0, _sign(f0), _sign(f0 + f1 + f2), _sign(self.h),
                                _sign(1 - self.h))

    def value(self, code: int) -> Any:
        """The end's value (a root: constructed in the active number field, once)."""
        if code == _U0:
            return Rational(0)
        if code == _U1:
            return Rational(1)
        if self._roots is None:
            self._roots = [r for r, _ in quadratic_roots(list(self.f))]
        return self._roots[code - _R1]

    def cmp(self, code: int, y: Any) -> int:
        """Exact sign of ``end - y`` for a rational ``y``."""
        if code == _U0 or code == _U1:
            return _sign(code - y)
        f0, f1, f2 = self.f
        fy = f0 + y * (f1 + y * f2)
        below = y < self.h  # y on the side of the smaller root
        if fy > 0:
            return 1 if below else -1  # y < r1 < r2, or r1 < r2 < y
        if fy < 0:
            return -1 if code == _R1 else 1  # r1 < y < r2
        if code == _R1:
            return 0 if below else -1
        return 1 if below else 0


# A piece end: (offset, side, rev, code) -- loop coordinate offset + side + (u or 1 - u) of
# the coded end of the side's line (rev: sides 2 and 3 run against their line's u).
EndSpec = Tuple[int, int, bool, int]


def _end_integer(e: EndSpec) -> Optional[int]:
    """The loop coordinate of an end when it is a corner (an integer), else ``None``."""
    offset, side, rev, code = e
    if code == _U0:
        return offset + side + (1 if rev else 0)
    if code == _U1:
        return offset + side + (0 if rev else 1)
    return None


def _end_vs_integer(e: EndSpec, c: int) -> int:
    """Sign of ``end - c`` for an integer loop coordinate ``c`` (a root end lies strictly
    inside its side)."""
    at = _end_integer(e)
    if at is not None:
        return _sign(at - c)
    base = e[0] + e[1]  # the root end is in (base, base + 1)
    return 1 if c <= base else -1


class Template:
    """The pieces of a rectangle whose four sides have given patterns.

    ``arcs``: each piece as ``(start, end)`` end specs, counter-clockwise; ``where``:
    ``(side, interval index) -> piece``; ``corner``: ``c -> piece`` for the corners
    ``c = 0..3`` that lie in a piece (the first piece that contains them, in order).
    """

    __slots__ = ("arcs", "where", "corner", "whole")

    def __init__(self, patterns: Tuple[int, int, int, int]) -> None:
        arcs: List[List[Any]] = []  # [start, end, constituents]
        for side in range(4):
            rev = side in (2, 3)
            loc = []
            for idx, (a, b, _, _) in enumerate(_PATTERNS[patterns[side]]):
                if rev:
                    loc.append(((0, side, True, b), (0, side, True, a), idx))
                else:
                    loc.append(((0, side, False, a), (0, side, False, b), idx))
            if rev:
                loc.reverse()  # the line's intervals run against the loop here
            for start, end, idx in loc:
                # An arc ending at this side's first corner continues with an interval starting there.
                if arcs and _end_integer(start) == side and _end_integer(arcs[-1][1]) == side:
                    arcs[-1][1] = end
                    arcs[-1][2].append((side, idx))
                else:
                    arcs.append([start, end, [(side, idx)]])
        if len(arcs) > 1 and _end_integer(arcs[0][0]) == 0 and _end_integer(arcs[-1][1]) == 4:
            first = arcs.pop(0)
            o, s, r, c = first[1]
            arcs[-1][1] = (o + 4, s, r, c)
            arcs[-1][2].extend(first[2])
        self.arcs = [(a, b) for a, b, _ in arcs]
        self.where = {part: i for i, (_, _, parts) in enumerate(arcs) for part in parts}
        self.whole = len(arcs) == 1 and _end_integer(arcs[0][0]) == 0 and _end_integer(arcs[0][1]) == 4
        self.corner: Dict[int, int] = {}
        for c in range(4):
            for i, (a, b) in enumerate(self.arcs):
                if any(_end_vs_integer(a, q) <= 0 <= _end_vs_integer(b, q) for q in (c, c + 4)):
                    self.corner[c] = i
                    break


_TEMPLATES: Dict[Tuple[int, int, int, int], Template] = {}


def _template(patterns: Tuple[int, int, int, int]) -> Template:
    got = _TEMPLATES.get(patterns)
    if got is None:
        got = _TEMPLATES[patterns] = Template(patterns)
    return got


#: Lines per numpy pass of the row screens (:meth:`ContactSpaceSigma._row`).
_ROW_BLOCK = 1 << 16

#: Above this many bounding lines per family the patterns are computed a row at a time with
#: numpy (certified doubles, exact where undecided); below, each line exactly.
_VECTOR_LINES = 4096


class ContactSpaceSigma:
    """sigma^2 on the bounding lines of contact space, and the pieces of each rectangle.

    Sides of rectangle ``(j, k)``: 0 bottom ``H(j, k)`` (``u1 = s``), 1 right ``V(j+1, k)``
    (``u2 = s``), 2 top ``H(j, k+1)`` (``u1 = 1 - s``), 3 left ``V(j, k)`` (``u2 = 1 - s``),
    ``s`` the loop coordinate's fraction on the side.  ``H(j, v)``: finger 1 on edge ``j``,
    finger 2 at vertex ``v``; ``V(v, k)``: finger 1 at vertex ``v``, finger 2 on edge ``k``.
    """

    def __init__(self, polygon: Polygon, sigma0_sq: Rational, polygon2: Optional[Polygon] = None) -> None:
        self.P = polygon
        self.P2 = polygon if polygon2 is None else polygon2  # finger 2's boundary (index k)
        self.s0 = sigma0_sq
        self._lines: Dict[Tuple[str, int, int], _Line] = {}
        self._polys: Dict[Tuple[str, int, int], List[Rational]] = {}
        self._rows: Dict[Tuple[str, int], Any] = {}
        self._rects: Dict[Tuple[int, int], Tuple[Template, Tuple[int, int, int, int]]] = {}
        self._numeric: Dict[Tuple[int, int], List[Tuple[Any, Any]]] = {}
        self._vector = polygon.n * self.P2.n > _VECTOR_LINES
        self._vectors = None  # finger 2's polygon as tracked doubles (the row screens')

    # -- lines ---------------------------------------------------------------------------
    @staticmethod
    def _key(j: int, k: int, side: int) -> Tuple[str, int, int]:
        if side in (0, 2):
            return ("H", j, k if side == 0 else k + 1)
        return ("V", j + 1 if side == 1 else j, k)

    def _norm(self, key: Tuple[str, int, int]) -> Tuple[str, int, int]:
        return (key[0], key[1] % self.P.n, key[2] % self.P2.n)

    def line_poly(self, key: Tuple[str, int, int]) -> List[Rational]:
        """``[c0, c1, c2]`` of ``sigma^2`` on a line (``key = ("H", j, v)`` or ``("V", v, k)``), exact."""
        kind, a, b = key
        key = (kind, a % self.P.n, b % self.P2.n)
        got = self._polys.get(key)
        if got is None:
            (px, py), (qx, qy) = self.P.vertex(key[1]), self.P2.vertex(key[2])
            ax, ay = px - qx, py - qy
            if kind == "H":
                bx, by = self.P.edge_vector(key[1])
            else:
                bx, by = self.P2.edge_vector(key[2])
                bx, by = -bx, -by
            got = self._polys[key] = [ax * ax + ay * ay, 2 * (ax * bx + ay * by), bx * bx + by * by]
        return got

    def side_poly(self, j: int, k: int, side: int) -> Tuple[List[Rational], bool]:
        """``sigma^2`` on a side as a quadratic in the side's own ``u``, and whether ``s = 1 - u``."""
        if side == 0:
            key = ("H", j, k)
        elif side == 1:
            key = ("V", j + 1, k)
        elif side == 2:
            key = ("H", j, k + 1)
        else:
            key = ("V", j, k)
        return self.line_poly(key), side >= 2

    def exact_line(self, key: Tuple[str, int, int]) -> _Line:
        key = self._norm(key)
        got = self._lines.get(key)
        if got is None:
            got = self._lines[key] = _Line(self.line_poly(key), self.s0)
        return got

    def line(self, j: int, k: int, side: int) -> Tuple[_Line, bool]:
        """The exact line of a side and whether the side runs against the line's ``u``."""
        return self.exact_line(self._key(j, k, side)), side in (2, 3)

    def pattern(self, key: Tuple[str, int, int]) -> int:
        """The line's pattern id (its high intervals: :data:`_PATTERNS`)."""
        kind, a, b = key
        a, b = a % self.P.n, b % self.P2.n
        if not self._vector:
            return _pattern_id(self.exact_line((kind, a, b)).ivs)
        row = self._rows.get((kind, a))
        if row is None:
            row = self._rows[(kind, a)] = self._row(kind, a).tolist()
        p = row[b]
        if p < 0:  # the doubles could not certify a sign: decided exactly
            p = row[b] = _pattern_id(self.exact_line((kind, a, b)).ivs)
        return p

    def _row(self, kind: str, i: int):
        """Pattern ids of the lines ``H(i, .)`` or ``V(i, .)`` (-1: not certified, decide exactly).

        Computed a block of rows at a time (about ``_ROW_BLOCK`` lines: one numpy pass, the
        memory of a few blocks); the flood reaches neighbouring rows together."""
        from .dropoff_filter import line_signs_rows

        n, n2 = self.P.n, self.P2.n
        per = max(1, _ROW_BLOCK // max(n2, 1))
        start = (i // per) * per
        block = line_signs_rows(self, kind, range(start, min(n, start + per)))
        for r in range(start, min(n, start + per)):
            if (kind, r) not in self._rows:
                self._rows[(kind, r)] = block[r - start].tolist()
        return block[i - start]

    def side(self, j: int, k: int, side: int) -> Tuple[List[Rational], bool, List[Tuple[Any, Any, bool, bool]]]:
        """``(poly, reversed, high intervals)`` of a side, with numeric interval ends."""
        line, rev = self.line(j, k, side)
        return line.poly, rev, [(line.value(a), line.value(b), ca, cb) for a, b, ca, cb in line.ivs]

    def high_intervals(self, poly: List[Rational]) -> List[Tuple[Any, Any, bool, bool]]:
        """Sub-intervals of ``[0, 1]`` where ``poly(u) >= sigma0^2``, with flags "ends at a crossing"."""
        line = _Line(list(poly), self.s0)
        return [(line.value(a), line.value(b), ca, cb) for a, b, ca, cb in line.ivs]

    # -- rectangles ----------------------------------------------------------------------
    def rect(self, j: int, k: int) -> Tuple[Template, Tuple[int, int, int, int]]:
        """Rectangle ``(j, k)``'s template and its sides' pattern ids (cached)."""
        key = (j, k)
        got = self._rects.get(key)
        if got is None:
            n, n2 = self.P.n, self.P2.n
            if self._vector:
                pats = (self._row_pattern("H", j, k), self._row_pattern("V", (j + 1) % n, k),
                        self._row_pattern("H", j, (k + 1) % n2), self._row_pattern("V", j, k))
            else:
                pat = self.pattern
                pats = (pat(("H", j, k)), pat(("V", j + 1, k)), pat(("H", j, k + 1)), pat(("V", j, k)))
            got = self._rects[key] = (_template(pats), pats)
        return got

    def _row_pattern(self, kind: str, a: int, b: int) -> int:
        row = self._rows.get((kind, a))
        if row is None:
            row = self._rows[(kind, a)] = self._row(kind, a).tolist()
        p = row[b]
        if p < 0:  # the doubles could not certify a sign: decided exactly
            p = row[b] = _pattern_id(self.exact_line((kind, a, b)).ivs)
        return p

    def intervals(self, j: int, k: int, side: int) -> Tuple[Interval, ...]:
        """The coded high intervals of a side, in its line's own order."""
        return _PATTERNS[self.rect(j, k)[1][side]]

    def count(self, j: int, k: int) -> int:
        """The number of pieces of rectangle ``(j, k)``."""
        return len(self.rect(j, k)[0].arcs)

    def interval_piece(self, j: int, k: int, side: int, idx: int) -> Optional[int]:
        """The piece of rectangle ``(j, k)`` holding high interval ``idx`` of side ``side``."""
        return self.rect(j, k)[0].where.get((side, idx))

    def corner_piece(self, j: int, k: int, c: int) -> Optional[int]:
        """The piece of rectangle ``(j, k)`` holding its corner ``c`` (loop coordinate ``c = 0..3``)."""
        return self.rect(j, k)[0].corner.get(c)

    def _end_value(self, j: int, k: int, e: EndSpec) -> Any:
        offset, side, rev, code = e
        u = self.line(j, k, side)[0].value(code)
        return offset + side + (1 - u if rev else u)

    def _end_cmp(self, j: int, k: int, e: EndSpec, q: Any) -> int:
        offset, side, rev, code = e
        x = q - offset - side
        line = self.line(j, k, side)[0]
        return -line.cmp(code, 1 - x) if rev else line.cmp(code, x)

    def pieces(self, j: int, k: int) -> List[Tuple[Any, Any]]:
        """Pieces of rectangle ``(j, k)``'s boundary loop (loop coordinate in ``[0, 4)``).

        A piece ``(a, b)`` runs counter-clockwise from ``a`` to ``b``; ``(0, 4)`` is the whole loop.
        """
        got = self._numeric.get((j, k))
        if got is None:
            t = self.rect(j, k)[0]
            if t.whole:
                got = [(Rational(0), Rational(4))]
            else:
                got = [(self._end_value(j, k, a), self._end_value(j, k, b)) for a, b in t.arcs]
            self._numeric[(j, k)] = got
        return got

    def piece_at(self, j: int, k: int, pos: Any, at_end: bool = False) -> Optional[int]:
        """Index of the piece of rectangle ``(j, k)`` containing loop coordinate ``pos``.

        A rational ``pos`` is located by exact tests on the coded ends (a corner by the
        template).  ``at_end=True`` states that ``pos`` is a point of the sigma0-contour,
        so one of the pieces' ends (they are all the boundary points at sigma0): on balls
        that equality cannot be decided by intervals, and the unique end whose enclosure
        meets ``pos`` is that end, certified by the construction.
        """
        if type(pos) is _MPQ or type(pos) is int:
            t = self.rect(j, k)[0]
            if pos == int(pos) and 0 <= pos < 4:
                return t.corner.get(int(pos))
            for i, (a, b) in enumerate(t.arcs):
                for p in (pos, pos + 4):
                    if self._end_cmp(j, k, a, p) <= 0 and self._end_cmp(j, k, b, p) >= 0:
                        return i
            return None
        pieces = self.pieces(j, k)
        if at_end and isinstance(pos, Ball):
            hits = {i for i, ends in enumerate(pieces) for e in ends for p in (pos, pos + 4)
                    if enclosures_meet(e, p)}
            if len(hits) == 1:
                count_fallback("structure")
                return hits.pop()
        for i, (a, b) in enumerate(pieces):
            for p in (pos, pos + 4):
                if compare(a, p) <= 0 and compare(p, b) <= 0:
                    return i
        return None
