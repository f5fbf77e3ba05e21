"""JSON reports of exactgrasp results in the tool-wide number convention.

Every number is ``{"exact": ..., "decimal": ..., "float": ...}``
(:func:`exactgrasp.numbers.number_to_json`): ``exact`` is ``p/q`` for a
rational and ``root([c0, ..., cn], [lo, hi])`` for an irrational algebraic
number (integer coefficients low to high degree, rational isolating interval).
``decimal`` has 30 significant digits.  A number that is not written exactly has
``"exact": null`` and says why in ``"reason"``: an angle in degrees (transcendental;
the rotation itself is exact as ``cos``, ``sin``), an arclength ``s`` or the perimeter
(sums of square roots; a contact is exact as ``edge``, ``u``), a float-mode enclosure.

Every command's report starts with :func:`report_header`: ``"format":
"exactgrasp-report/1"`` and the tool's ``"version"``.
"""
from __future__ import annotations

import itertools
import math
from typing import Any, Dict, Iterator, List, Optional

from ..numbers.kernel import to_algebraic
from ..contact.space import arclength_decimal, perimeter_decimal
import gmpy2

from ..numbers import Algebraic, Rational, number_to_json
from ..numbers.rational import format_decimal
from ..numbers._json import JSON_DIGITS
from ..numbers.doubles import double_above, double_below, to_double
from json.encoder import encode_basestring_ascii as _enc_str

from .jsonout import REPORT_FORMAT, Encoder, RawJSON, Streamed, StreamedText

_MPQ = type(Rational(0))
_ZERO = Rational(0)

#: Why a sum of edge lengths has no exact text (the exact degree of such a sum is 2^edges).
ARCLENGTH_REASON = "a sum of square roots (the contact is exact as edge and u)"
ANGLE_REASON = "transcendental (the rotation is exact as cos and sin)"
_ARCLENGTH_REASON_TEXT = _enc_str(ARCLENGTH_REASON)


def report_header() -> Dict[str, Any]:
    """The keys every ``--json`` report starts with: its format and the tool's version.

    Examples
    --------
    >>> report_header()["format"]
    'exactgrasp-report/1'
    """
    from .. import __version__

    return {"format": REPORT_FORMAT, "version": __version__}


def inexact(decimal: str, reason: str, value: Optional[float] = None) -> Dict[str, Any]:
    """A number that has no exact text, in the convention: ``exact`` null, 30 digits, ``reason``.

    Examples
    --------
    >>> inexact("12.0000000000000000000000000000", "a sum of square roots")["float"]
    12.0
    """
    if value is None:
        try:
            value = float(decimal)
        except (OverflowError, ValueError):
            value = None
    return {"exact": None, "decimal": decimal, "float": _finite(value) if value is not None else None,
            "reason": reason}


def num(x: Any) -> Dict[str, Any]:
    """A number in the tool-wide convention.

    A ball from ``auto`` mode is written by its exact value; a ``float``-mode
    ball has ``"exact": null`` and its certified enclosure ``"interval"``: the
    ball's exact rational ends rounded *outward* to doubles (the lower end down,
    the upper end up, :func:`~exactgrasp.numbers.doubles.double_below` /
    :func:`~exactgrasp.numbers.doubles.double_above`), so the written interval
    contains the exact value; an end beyond the range of doubles is ``null``
    (unbounded on that side), as is ``"float"`` there.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> from exactgrasp.numbers.ball import Ball
    >>> out = num(Ball.float(Rational(1, 10)))
    >>> lo, hi = out["interval"]
    >>> Rational(lo) <= Rational(1, 10) <= Rational(hi), out["exact"]
    (True, None)
    """
    from ..numbers.ball import Ball

    if isinstance(x, Ball):
        if not x.has_exact:
            lo, hi = x.bounds()
            return {"exact": None, "decimal": x.to_decimal(16), "float": _finite(to_double((lo + hi) / 2)),
                    "interval": [_finite(double_below(lo)), _finite(double_above(hi))]}
        x = x.exact()
    # A quadratic is written by its own text, decimal and double: the same as its Algebraic's
    # (the same canonical root text, both correctly rounded), without the conversion.
    return number_to_json(x)


def _finite(f: float):
    """A double for JSON, which has no infinities: ``None`` beyond the range of doubles."""
    return f if math.isfinite(f) else None


def features_json(feats) -> List[List[Any]]:
    return [[kind, int(idx)] for kind, idx in feats]


def contact_json(polygon, edge: int, u: Any) -> Dict[str, Any]:
    n = polygon.n
    e = edge % n
    if _is_one(u):
        e, u = (e + 1) % n, 0
    out = {"edge": e, "u": num(u), "s": inexact(arclength_decimal(polygon, e, u, JSON_DIGITS), ARCLENGTH_REASON)}
    if _is_zero(u):
        out["vertex"] = e
    return out


def _is_zero(u):
    try:
        return u == 0
    except Exception:  # noqa: BLE001 - exotic types compare via algebraic
        return to_algebraic(u).sign() == 0


def _is_one(u):
    try:
        return u == 1
    except Exception:  # noqa: BLE001
        return to_algebraic(u) == 1


def scene_summary(scene) -> Dict[str, Any]:
    """What ``exactgrasp check`` prints."""
    P = scene.polygon
    out: Dict[str, Any] = {
        "vertices": P.n,
        "orientation": "counter-clockwise",
        "convex": P.is_convex,
        "area": num(P.area),
        "centroid": [num(v) for v in P.centroid],
        "center_of_mass": [num(v) for v in scene.center_of_mass],
        "perimeter": inexact(perimeter_decimal(P, JSON_DIGITS), ARCLENGTH_REASON),
        "notes": list(scene.notes),
    }
    if scene.fingers is not None:
        out["fingers"] = [dict(contact_json(P, c.edge, c.u), point=[num(v) for v in p])
                          for c, p in zip(scene.fingers, scene.finger_points)]
        out["sigma0"] = num(Algebraic.sqrt(scene.sigma0_squared))
        out["sigma0_squared"] = num(scene.sigma0_squared)
    r1, r2 = scene.finger_radius
    if r1 != 0 or r2 != 0:
        from ..api import problem_of
        from ..fingers import report_for

        red = problem_of(scene)
        out["finger_radius"] = num(r1) if r1 == r2 else [num(r1), num(r2)]
        out["disc_centers"] = [[num(v) for v in p] for p in red.finger_points]
        out["sigma0"] = num(Algebraic.sqrt(red.sigma0_squared))
        out["sigma0_squared"] = num(red.sigma0_squared)
        out.update(reduction_json(report_for(red, None, None)))
        out["notes"].append("disc fingers: sigma0 is the distance of the disc centres used (within eta of exact)")
    return out


def grasp_json(g) -> Dict[str, Any]:
    out = {"equilibrium": g.equilibrium, "basket": g.basket, "stability": g.stability, "kind": g.kind,
           "features": features_json(g.features), "reason": g.reason}
    if g.multipliers is not None:
        out["multipliers"] = [num(x) for x in g.multipliers]
    if g.net_wrench is not None:
        out["net_wrench"] = [num(x) for x in g.net_wrench]
    if g.lemma_value is not None:
        out["lemma_II2"] = num(g.lemma_value)
    return out


#: The most entries each cache of the layout writer holds (``_Memo`` starts a full cache afresh,
#: ``_Memo.table_batches`` forgets its older half).
TABLE_CACHE = 1 << 16


class _Memo:
    """The JSON of repeated rationals and contacts, built once and marked frozen in an encoder.

    A layout writes the same numbers many times (a vertex contact in every stance that uses
    that vertex, a piece's multipliers again in its mirror image); each distinct value is
    converted once and its text encoded once per nesting level (:mod:`exactgrasp.io.jsonout`).
    Irrational values are converted every time (they are rare in layouts).
    """

    def __init__(self, encoder: Encoder) -> None:
        self.enc = encoder
        # Each cache starts afresh past this many entries: a piece shares its numbers and
        # contacts with its neighbours, so a small cache keeps the hits, and a 2048-edge layout
        # (3.6 million stances) is written with tens, not hundreds, of MiB of caches.
        self.limit = min(encoder.limit, TABLE_CACHE)
        self.nums: Dict[Any, Dict[str, Any]] = {}
        self.contacts: Dict[Any, Dict[str, Any]] = {}
        self.texts: Dict[Any, str] = {}

    def num(self, x: Any) -> Dict[str, Any]:
        if type(x) is not _MPQ:
            return num(x)
        d = self.nums.get(x)
        if d is None:
            if len(self.nums) >= self.limit:
                self.nums.clear()
            d = self.nums[x] = self.enc.frozen(num(x))
        return d

    def contact(self, polygon, edge: int, u: Any) -> Dict[str, Any]:
        if type(u) is not _MPQ:
            return contact_json(polygon, edge, u)
        key = (id(polygon), edge, u)
        d = self.contacts.get(key)
        if d is None:
            if len(self.contacts) >= self.limit:
                self.contacts.clear()
            d = self.contacts[key] = self.enc.frozen(contact_json(polygon, edge, u))
        return d

    def contact_memo_text(self, polygon, edge: int, u: Any, level: int) -> str:
        """:meth:`contact_text`, converted once per polygon, contact and level."""
        key = (id(polygon), edge, u, level)
        t = self.texts.get(key)
        if t is None:
            if len(self.texts) >= self.limit:
                self.texts.clear()
            t = self.texts[key] = self.contact_text(polygon, edge, u, level)
        return t

    def num_text(self, x: Any, level: int) -> str:
        """The text of ``num(x)`` at nesting ``level`` (a rational's is formatted directly, once)."""
        if type(x) is not _MPQ:
            return self.enc.text(num(x), level)
        key = (x, level)
        t = self.texts.get(key)
        if t is None:
            if len(self.texts) >= self.limit:
                self.texts.clear()
            t = self.texts[key] = _rational_text(x, self.enc._ind(level + 1), self.enc._ind(level))
        return t

    def contact_text(self, polygon, edge: int, u: Any, level: int) -> str:
        """The text of ``contact_json(polygon, edge, u)`` at nesting ``level`` (a rational ``u``'s
        formatted directly: the contact, its ``u`` and its arclength, without a dict)."""
        if type(u) is not _MPQ:
            return self.enc.text(contact_json(polygon, edge, u), level)
        n = polygon.n
        e = edge % n
        if u == 1:
            e, u = (e + 1) % n, _ZERO
        ind = self.enc._ind
        i0, i1, i2 = ind(level), ind(level + 1), ind(level + 2)
        d = arclength_decimal(polygon, e, u, JSON_DIGITS)
        f = float(d)
        ft = float.__repr__(f) if math.isfinite(f) else "null"
        text = (f'{{{i1}"edge": {e},{i1}"u": {self.num_text(u, level + 1)},{i1}"s": {{{i2}"exact": null,'
                f'{i2}"decimal": "{d}",{i2}"float": {ft},{i2}"reason": {_ARCLENGTH_REASON_TEXT}{i1}}}')
        if not u:
            text += f',{i1}"vertex": {e}'
        return text + i0 + "}"

    def table_batches(self, table, P, level: int, batch: int = 64) -> Iterator[List[str]]:
        """The JSON texts of a :class:`~exactgrasp.statics.pieces.PieceTable`'s stances at nesting
        ``level``, in order, in lists of about ``batch`` (what :class:`~exactgrasp.io.jsonout.StreamedText`
        writes joined).

        Each distinct number reference and each distinct contact is formatted once (a piece shares
        its ends' contacts with its neighbours and its multipliers with its mirror image), equal
        numbers under different references once too; a stance is one string made of those texts
        and its own fixed keys.  Each cache holds at most ``self.limit`` entries.
        """
        ind = self.enc._ind
        i0, i1, i2, i3 = ind(level), ind(level + 1), ind(level + 2), ind(level + 3)
        lv2 = level + 2
        number, raw = table.number, getattr(table, "raw", None)
        from_binary = gmpy2.from_binary
        # The caches below forget their older half when they reach ``self.limit`` entries (the
        # neighbours' numbers and contacts, the ones used again, are the newer ones).
        contact_text, limit = self.contact_text, self.limit
        # A stance's fixed text between the parts that vary.
        h1 = "{" + i1 + '"kind": '
        h2 = "," + i1 + '"features": [' + i2 + "[" + i3
        h3 = "," + i3
        h4 = i2 + "]," + i2 + "[" + i3
        h5 = i2 + "]" + i1 + "]," + i1 + '"from": {' + i2 + '"finger1": '
        h6 = "," + i2 + '"finger2": '
        h7 = i1 + "}," + i1 + '"to": {' + i2 + '"finger1": '
        h8 = i1 + "}," + i1 + '"stability": '
        m1 = "," + i1 + '"multipliers": [' + i2
        m2 = i1 + "]"
        sep2 = "," + i2
        close = i0 + "}"
        # The fixed text around a kind, a feature of either finger and a stability, joined once
        # per value (the few kinds, stabilities and feature names there are).
        kinds = _Joined(lambda k: h1 + _enc_str(k) + h2)
        feats1 = _Joined(lambda k: _enc_str(k) + h3)
        feats2 = _Joined(lambda k: h4 + _enc_str(k) + h3)
        stabs = _Joined(lambda k: h8 + _enc_str(k))
        nums: Dict[int, str] = {}        # reference -> text at level + 2
        values: Dict[bytes, str] = {}    # stored bytes -> the same text (equal numbers, other references)
        # Per finger: (r << 32) + edge -> contact text at level + 2 (the table's edges are 32-bit:
        # one key per edge and reference); one table when both fingers touch the same polygon
        # (point fingers), as a piece's mirror image has its contacts swapped.
        contacts = ({}, {}) if P[0] is not P[1] else (({},) * 2)

        def nt(r: int) -> str:
            t = nums.get(r)
            if t is None:
                if len(nums) >= limit:
                    _forget_older_half(nums)
                if len(values) >= limit:
                    _forget_older_half(values)
                b = raw(r) if raw is not None else None
                if b is not None:  # a rational in the table's buffer: decoded only when new
                    t = values.get(b)
                    if t is None:
                        t = values[b] = _rational_text(from_binary(b), i3, i2)
                else:
                    t = self.num_text(number(r), lv2)
                nums[r] = t
            return t

        def ct(finger: int, x: int, r: int) -> str:
            cache = contacts[finger]
            if len(cache) >= limit:
                _forget_older_half(cache)
            t = cache[(r << 32) + x] = contact_text(P[finger], x, number(r), lv2)
            return t

        c1, c2, nget = contacts[0].get, contacts[1].get, nums.get
        out: List[str] = []
        append = out.append
        for item in table.encoded():
            if type(item) is not tuple:
                t = self.stance_text(item, P, level)
                append(t if type(t) is RawJSON else self.enc.text(t, level))
            else:
                kind, stab, ((k1, x1), (k2, x2)), (s1, s2, e1, e2), mult = item
                a = c1((s1 << 32) + x1) or ct(0, x1, s1)
                b = c2((s2 << 32) + x2) or ct(1, x2, s2)
                c = a if e1 == s1 else (c1((e1 << 32) + x1) or ct(0, x1, e1))
                d = b if e2 == s2 else (c2((e2 << 32) + x2) or ct(1, x2, e2))
                if mult:
                    texts = [*map(nget, mult)]
                    if None in texts:
                        texts = [nget(r) or nt(r) for r in mult]
                    mt = m1 + sep2.join(texts) + m2
                else:
                    mt = ""
                append(f"{kinds[kind]}{feats1[k1]}{x1}{feats2[k2]}{x2}{h5}{a}{h6}{b}{h7}{c}{h6}{d}"
                       f"{stabs[stab]}{mt}{close}")
            if len(out) >= batch:
                yield out
                out = []
                append = out.append
        if out:
            yield out

    def stance_text(self, p, P, level: int):
        """A layout stance as JSON text at nesting ``level`` (what ``_stance_json`` encodes to).

        The stance's own structure is formatted here; its contacts and numbers come from
        the memo's encoded text.
        """
        if p.region or not _rational_piece(p):
            return _stance_json(p, P, self)
        enc = self.enc
        i1, i2, i3 = (enc._ind(level + k) for k in (1, 2, 3))
        (k1, x1), (k2, x2) = p.features
        feats = (f'[{i2}[{i3}{_enc_str(k1)},{i3}{int(x1)}{i2}],{i2}[{i3}{_enc_str(k2)},{i3}{int(x2)}{i2}]{i1}]')
        pairs = []
        for (e1, u1), (e2, u2) in (p.start, p.end):
            c1 = self.contact_memo_text(P[0], e1, u1, level + 2)
            c2 = self.contact_memo_text(P[1], e2, u2, level + 2)
            pairs.append(f'{{{i2}"finger1": {c1},{i2}"finger2": {c2}{i1}}}')
        text = (f'{{{i1}"kind": {_enc_str(p.kind)},{i1}"features": {feats},{i1}"from": {pairs[0]},'
                f'{i1}"to": {pairs[1]},{i1}"stability": {_enc_str(p.stability)}')
        if p.multipliers:
            nums = ("," + i2).join([self.num_text(x, level + 2) for x in p.multipliers])
            text += f',{i1}"multipliers": [{i2}{nums}{i1}]'
        return RawJSON(text + enc._ind(level) + "}", level)


class _Joined(dict):
    """``make(key)`` for each key, made on first use (``d[key]`` is a plain dict hit after that)."""

    def __init__(self, make) -> None:
        super().__init__()
        self._make = make

    def __missing__(self, key):
        text = self[key] = self._make(key)
        return text


def _forget_older_half(cache: Dict[Any, Any]) -> None:
    """Drop the older half of a full cache (a dict keeps insertion order): the layout writer's
    numbers and contacts are used again by nearby pieces, so the newer half keeps the hits."""
    for key in list(itertools.islice(cache, (len(cache) + 1) // 2)):
        del cache[key]


def _rational_text(q, ind: str, ind_close: str) -> str:
    """``num(q)`` of a rational as JSON text (``ind``: the indentation of its keys)."""
    try:
        x = float(q)
        f = float.__repr__(x)
    except OverflowError:
        x, f = None, "null"
    # gmpy2 writes an mpq as "p/q" ("p" for an integer): rational_to_text's form.
    e, d = str(q), _decimal(q, JSON_DIGITS, x)
    return f'{{{ind}"exact": "{e}",{ind}"decimal": "{d}",{ind}"float": {f}{ind_close}}}'


_P10 = [gmpy2.mpz(10) ** i for i in range(64)]


def _pow10(e: int):
    return _P10[e] if 0 <= e < len(_P10) else gmpy2.mpz(10) ** e


def _decimal(q, digits: int, approx: Optional[float] = None) -> str:
    """``to_decimal(q, digits)`` for a rational, in gmpy2 integers (the same rounding, half to even).

    The decimal exponent ``e = floor(log10 |q|)`` is guessed -- from ``approx`` (``float(q)``,
    when the caller has it) or from the digit counts -- and made exact by the one division
    the rounding needs anyway: with ``shift = digits - 1 - e``, ``floor(|q| 10^shift)`` has
    exactly ``digits`` digits if and only if ``10^e <= |q| < 10^(e+1)``; a wrong guess moves
    ``e`` one step towards it.  The double only chooses where that exact search starts; the
    digits are decided by integers.  (Inline: a layout writes hundreds of thousands of these.)

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> _decimal(Rational(2, 3), 5), _decimal(Rational(-1, 8), 2), _decimal(Rational(999995, 10**6), 5)
    ('0.66667', '-0.12', '1.0000')
    """
    a = q.numerator
    if not a:
        return "0"
    den = q.denominator
    if a < 0:
        sign, a = -1, -a
        if approx is not None:
            approx = -approx
    else:
        sign = 1
    if approx is not None and 1e-300 < approx < 1e300:
        e = math.floor(math.log10(approx))
    else:
        e = gmpy2.num_digits(a, 10) - gmpy2.num_digits(den, 10)
    if digits < len(_P10):
        top, low = _P10[digits], _P10[digits - 1]
    else:
        top, low = _pow10(digits), _pow10(digits - 1)
    while True:
        shift = digits - 1 - e
        if shift >= 0:
            d = den
            n, r = gmpy2.f_divmod(a * (_P10[shift] if shift < 64 else _pow10(shift)), d)
        else:
            d = den * _pow10(-shift)
            n, r = gmpy2.f_divmod(a, d)
        if n >= top:
            e += 1
        elif n < low:
            e -= 1
        else:
            break
    t = r + r
    if t > d or (t == d and n & 1):
        n += 1
        if n == top:
            n = low
            e += 1
    text = str(n)
    if 0 <= e < digits - 1:
        # format_decimal's positional case, inline.
        return ("-" if sign < 0 else "") + text[:e + 1] + "." + text[e + 1:]
    return format_decimal(sign, text, e)


def _rational_piece(p) -> bool:
    return all(type(u) is _MPQ for _, u in p.start + p.end) and all(type(x) is _MPQ for x in p.multipliers)


def _stance_json(p, P, memo: Optional[_Memo]) -> Dict[str, Any]:
    if memo is None:
        d = {"kind": p.kind, "features": features_json(p.features), "from": _pair(P, p.start),
             "to": _pair(P, p.end), "stability": p.stability}
        if p.multipliers:
            d["multipliers"] = [num(x) for x in p.multipliers]
    else:
        d = {"kind": p.kind, "features": features_json(p.features),
             "from": {"finger1": memo.contact(P[0], *p.start[0]), "finger2": memo.contact(P[1], *p.start[1])},
             "to": {"finger1": memo.contact(P[0], *p.end[0]), "finger2": memo.contact(P[1], *p.end[1])},
             "stability": p.stability}
        if p.multipliers:
            d["multipliers"] = [memo.num(x) for x in p.multipliers]
    if p.region:
        n = num if memo is None else memo.num
        d["region_u"] = [[n(a), n(b)] for a, b in p.region]
    return d


def layout_json(L, grasp=None, encoder: Optional[Encoder] = None, lazy: bool = False) -> Dict[str, Any]:
    """The layout report.

    With an ``encoder`` (:class:`~exactgrasp.io.jsonout.Encoder`) the stances are a
    :class:`~exactgrasp.io.jsonout.Streamed` array of their JSON text, made one at a time
    while :func:`~exactgrasp.io.jsonout.write_json` writes them with that encoder (a large
    layout's report is never held whole, and repeated numbers and contacts are converted
    once); the text written is that of the plain report.  ``lazy=True`` (no encoder) makes
    the stances a streamed array of dicts.

    Examples
    --------
    >>> import json
    >>> from exactgrasp import layout, load_scene
    >>> from exactgrasp.io.jsonout import Encoder, dumps
    >>> L = layout(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]}))
    >>> enc = Encoder()
    >>> dumps(layout_json(L, encoder=enc), enc) == json.dumps(layout_json(L), indent=2)
    True
    """
    P = L.polygons
    pieces = L.pieces
    if encoder is not None:
        memo = _Memo(encoder)
        # The report's stances sit at nesting level 2 ({"stances": [...]}).
        if hasattr(pieces, "encoded"):  # a compact PieceTable: numbers converted once per reference
            stances: Any = StreamedText(len(pieces), lambda: memo.table_batches(pieces, P, 2), 2)
        else:
            stances = Streamed(len(pieces), lambda: (memo.stance_text(p, P, 2) for p in pieces))
    elif lazy:
        stances = Streamed(len(pieces), lambda: (_stance_json(p, P, None) for p in pieces))
    else:
        stances = [_stance_json(p, P, None) for p in pieces]
    out: Dict[str, Any] = {"stances": stances, "counts": _counts(L)}
    if grasp is not None:
        out["grasp"] = grasp
    out.update(reduction_json(L.reduction))
    return out


def _counts(L) -> Dict[str, int]:
    counts = getattr(L, "counts", None)
    if counts is not None:
        return counts()
    c: Dict[str, int] = {}
    for p in L.pieces:
        c[p.stability] = c.get(p.stability, 0) + 1
    return c


def _pair(polys, pos) -> Dict[str, Any]:
    """Both contacts; finger ``i``'s arclength is on its own polygon ``polys[i]``."""
    return {"finger1": contact_json(polys[0], *pos[0]), "finger2": contact_json(polys[1], *pos[1])}


def stance_json(tracer, st) -> Dict[str, Any]:
    """A contour stance (two-finger) as JSON."""
    pt = st.point
    out = {"kind": st.kind, "features": features_json(st.features), "role": st.role,
           "height": num(st.height),
           "finger1": contact_json(tracer.P, *pt.f1), "finger2": contact_json(tracer.P2, *pt.f2),
           "rotation": {"cos": num(pt.c), "sin": num(pt.s), "degrees": _deg(pt)},
           "multipliers": [num(x) for x in st.multipliers]}
    if st.t is not None:
        out["t"] = num(st.t)
        out["chart"] = st.chart
    return out


def single_json(st, swept: bool, h0) -> Dict[str, Any]:
    return {"kind": f"single-finger-{st.kind}", "finger": st.finger + 1,
            "features": [[st.kind, st.feature]], "u": num(st.u), "height": num(st.height),
            "rotation": {"cos": num(st.rotation[0]), "sin": num(st.rotation[1]),
                         "degrees": _deg_cs(*st.rotation)},
            "cm_above_contact": st.cm_above,
            # Only swept stances are tested for the other finger (the test is O(n)).
            "other_finger_free": st.free if swept else None, "swept": swept,
            "counted": bool(swept and st.free and to_algebraic(st.height) > to_algebraic(h0))}


def _deg(pt) -> float:
    return _deg_cs(pt.c, pt.s)


def _deg_cs(c, s) -> Dict[str, Any]:
    """The angle of the rotation ``(c, s)`` in degrees, 30 digits (``exact`` null: transcendental).

    An auto-mode ball is written by its exact value (as :func:`num` does), so the angle is the
    exact mode's, not one read off the enclosure's midpoint; a float-mode ball's angle is its
    midpoint's, with 16 digits.
    """
    import mpmath

    from ..numbers.ball import Ball

    def exact(x):
        if isinstance(x, Ball):
            return x.exact() if x.has_exact else None
        return x

    ce, se = exact(c), exact(s)
    if ce is None or se is None:
        deg = math.degrees(math.atan2(_display_float(s), _display_float(c)))
        return inexact(repr(deg), ANGLE_REASON + "; float mode: from the enclosures' midpoints", deg)
    with mpmath.workdps(JSON_DIGITS + 15):
        cm = mpmath.mpf(_long_decimal(ce))
        sm = mpmath.mpf(_long_decimal(se))
        deg = mpmath.degrees(mpmath.atan2(sm, cm))
        text = mpmath.nstr(deg, JSON_DIGITS, strip_zeros=False) if deg else "0"
    return inexact(text, ANGLE_REASON, float(deg))


def _long_decimal(x) -> str:
    """``x`` with 45 significant digits (guard digits for a 30-digit angle)."""
    if type(x) is _MPQ or isinstance(x, int):
        return _decimal(Rational(x), JSON_DIGITS + 15)
    return x.to_decimal(JSON_DIGITS + 15)  # a Quadratic's own, correctly rounded like an Algebraic's


def _display_float(x) -> float:
    from ..numbers.ball import Ball

    if isinstance(x, Ball) and x.has_exact:
        x = x.exact()
    return float(x)


def reduction_json(report) -> Dict[str, Any]:
    """How the front door reduced the fingers (a result's ``reduction``), or ``{}`` for point fingers.

    Each finger shape's report writes its own block (``report.json_key``: ``"disc"`` for
    :mod:`exactgrasp.fingers.disc`) with this module's number convention.
    """
    if report is None:
        return {}
    return {report.json_key: report.to_json(num)}


def depth_json(res) -> Dict[str, Any]:
    if not res.basket:
        return dict({"basket": False, "reason": res.reason, "grasp": grasp_json(res.grasp)}, **reduction_json(res.reduction))
    tracer = res.tracer
    out: Dict[str, Any] = {"basket": True, "sigma0": num(res.sigma0), "h0": num(res.h0)}
    out["depth"] = num(res.depth) if res.depth is not None else None
    lim = []
    for c in res.limiting:
        lim.append(_candidate_json(tracer, c, res.h0))
    out["limiting"] = lim[0] if len(lim) == 1 else (lim[0] if lim else None)
    if len(lim) > 1:
        out["ties"] = lim
    out["contour"] = []
    for tr in res.traces:
        d = {"direction": tr.label, "closed": tr.closed, "segments": len(tr.segments),
             "stop": stance_json(tracer, tr.stop) if tr.stop is not None else None,
             "passed": [dict(stance_json(tracer, s), feasible=s.feasible) for s in tr.passed]}
        out["contour"].append(d)
    out["stances"] = [_candidate_json(tracer, c, res.h0) for c in res.candidates]
    out["single_finger"] = [single_json(st, sw, res.h0) for st, sw in res.single]
    out["first_puncture"] = num(res.first_puncture) if res.first_puncture is not None else None
    out["path"] = [stance_json(tracer, st) if hasattr(st, "point") else single_json(st, True, res.h0)
                   for st in res.path]
    # The contour search's own answer (exactgrasp/basket/depth.py): escape_certified true --
    # the part provably slides off level past the limiting exit (an upper bound); false -- not
    # shown, with the lowest certified route as an upper bound when one was found; null -- not
    # checked (a single-finger exit, float mode).  Its value is never a certified lower bound.
    out["fast"] = {"depth": num(res.fast_depth) if res.fast_depth is not None else None,
                   "escape_certified": res.escape_certified,
                   "depth_upper_bound": num(res.depth_upper_bound) if res.depth_upper_bound is not None else None}
    out["caged"] = res.caged
    out["escape"] = escape_json(res.escape, res.h0, (tracer.P, tracer.P2))
    out["grasp"] = grasp_json(res.grasp)
    out["notes"] = list(res.notes)
    out.update(reduction_json(res.reduction))
    return out


def escape_json(proof, h0, polygons) -> Any:
    """The proved escape (:class:`~exactgrasp.basket.proved.EscapeProof`), heights relative to the grasp.

    ``null`` when no proof was run (``fast``).  ``lower``/``upper`` are the certified bracket
    ``lower < depth <= upper`` (rationals; ``upper`` null when no escape route was certified);
    ``critical`` the critical point(s) at the proved depth.
    """
    if proof is None:
        return None

    def rel(x):
        return num(x - h0) if x is not None else None

    return {"certified": proof.certified, "caged": proof.caged,
            "depth": num(proof.depth) if proof.depth is not None else None,
            "lower": rel(proof.lower), "upper": rel(proof.upper),
            "critical": [critical_json(c, h0, polygons) for c in proof.critical],
            "candidates": proof.candidates, "boxes": proof.boxes, "seconds": round(proof.seconds, 3),
            "budget": proof.budget, "notes": list(proof.notes)}


def critical_json(c, h0, polygons) -> Dict[str, Any]:
    """A critical point of the height (:class:`~exactgrasp.basket.critical.Critical`)."""
    co, si = c.rotation
    out: Dict[str, Any] = {"kind": str(c.kind), "relative_height": num(to_algebraic(c.height) - h0),
                           "rotation": {"cos": num(co), "sin": num(si), "degrees": _deg_cs(co, si)}}
    for i, (feat, contact) in enumerate(zip(c.features, c.contacts), start=1):
        if contact is None:
            out[f"finger{i}"] = None
            continue
        d = contact_json(polygons[i - 1], *contact)
        d["feature"] = [feat[0], int(feat[1])]
        out[f"finger{i}"] = d
    return out


def dropoff_json(res) -> Dict[str, Any]:
    """Drop-off result in the tool-wide number convention."""
    if not res.basket:
        return dict({"basket": False, "reason": res.reason, "grasp": grasp_json(res.grasp)}, **reduction_json(res.reduction))
    paper = getattr(res, "paper_sigma1", None)
    out: Dict[str, Any] = {"basket": True, "sigma0": num(res.sigma0),
                           "sigma1": num(res.sigma1) if res.sigma1 is not None else None,
                           "margin": num(res.margin) if res.margin is not None else None,
                           "paper_sigma1": num(paper) if paper is not None else None,
                           "passage": passage_json(getattr(res, "passage", None)),
                           "notes": list(res.notes)}
    sads = []
    for sd in res.saddles:
        d = {"kind": sd.kind, "features": features_json(sd.features), "sigma_squared": num(sd.sigma2),
             "reached_at_squared": num(sd.reached_at) if sd.reached_at is not None else None,
             "finger1": contact_json(res.polygon, *sd.contacts[0]),
             "finger2": contact_json(res.polygon2 or res.polygon, *sd.contacts[1])}
        if sd.segment is not None:
            d["parallel_segment_u"] = [[num(a), num(b)] for a, b in sd.segment]
        sads.append(d)
    out["saddles"] = sads
    out["saddle"] = sads[0] if sads else None
    if res.pose is not None:
        c, s = res.pose["rotation"]
        out["pose"] = {"rotation": {"cos": num(c), "sin": num(s), "degrees": _deg_cs(c, s)},
                       "note": "part orientation relative to the grasp pose when it slips between the fingers, "
                               "which keep their line and are sigma1 apart"}
    out.update(reduction_json(res.reduction))
    return out


def passage_json(proof) -> Any:
    """The proved drop-off opening (:class:`~exactgrasp.basket.proved_dropoff.PassageProof`).

    ``null`` when no proof was run (``fast``).  ``method``: ``"boxes"`` (the box proof) or
    ``"convex-lemma"`` (``proofs/passage.md`` section 9: a convex part, no boxes, the bracket the
    point ``lower = upper = sigma1``).  ``lower``/``upper`` are the certified bracket
    ``lower < sigma1 <= upper`` of the opening (``lower`` equal to ``sigma0`` is the closed bound
    ``sigma1 >= sigma0``; ``upper`` null when no passage was certified); ``critical`` the
    candidate(s) at the proved opening.
    """
    if proof is None:
        return None
    return {"certified": proof.certified, "method": str(proof.method),
            "sigma1": num(proof.sigma1) if proof.sigma1 is not None else None,
            "lower": num(proof.lower) if proof.lower is not None else None,
            "upper": num(proof.upper) if proof.upper is not None else None,
            "lower_over_sigma0": num(proof.lam_lower) if proof.lam_lower is not None else None,
            "upper_over_sigma0": num(proof.lam_upper) if proof.lam_upper is not None else None,
            "critical": [{"kind": str(c.kind), "sigma_over_sigma0_squared": num(c.mu),
                          "features": [list(f) if f is not None else None for f in c.features]}
                         for c in proof.critical],
            "candidates": proof.candidates, "boxes": proof.boxes, "seconds": round(proof.seconds, 3),
            "budget": proof.budget, "notes": list(proof.notes)}


def _candidate_json(tracer, c, h0) -> Dict[str, Any]:
    if c.source.is_contour:
        d = stance_json(tracer, c.stance)
        d["source"] = f"two-finger stance, contour direction {c.source.direction}"
    else:
        d = single_json(c.stance, True, h0)
        d["source"] = f"single-finger stance of finger {c.source.finger}"
    d["relative_height"] = num(to_algebraic(c.height) - h0)
    return d
