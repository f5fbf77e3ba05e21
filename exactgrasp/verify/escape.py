"""Escape claims (format ``/3``): the box proof of the true depth, re-checked exactly.

The ``escape`` entry of a certificate states an escape level bracket ``lower < c* <= upper``
and the evidence for both sides (``proofs/escape_critical_values.md`` section 5; the box
predicates are those of ``proofs/box_filter.md``):

``method``
    ``"boxes/1"`` (anything else is refused: it would be a proof this checker cannot read).
``domain``
    ``{"x0", "y0", "size"}``: the square of centre-of-mass positions the boxes tile; it must
    hold the grasp pose (a leaf of the region contains it).
``tree``
    The k-d tree of boxes, as 2-bit codes in preorder (``0`` a leaf, ``1``/``2``/``3`` halve
    ``cx``/``cy``/``t``, lower half first) over the two root boxes (chart 0, chart 1: the whole
    domain times ``t`` in ``[-1, 1]``), base64 of the bits (most significant first), with their
    number in ``nodes``.  Subtrees that hold no box the proof uses are single leaves.
``region``
    base64 bit mask over the leaves in preorder: the lower bound's region ``Reg``.
``lower``, ``upper``
    Exact rational levels (absolute heights).
``lift``, ``chain``
    The upper bound's exact free motion off the fingers (``dc``, ``dt``, ``length``) and its
    chain of leaves (ordinals in preorder), ending in an upper target.
``caged``
    ``true``: ``Reg`` is sealed by blocked leaves alone (no level); then there is no ``upper``.

Every box the proof relies on is re-decided here in exact rational arithmetic (square roots
only as rational upper bounds, which keep every test sound), without the engine's search or
its float filter.  The claims are checked in the order: the tree decodes exactly; the region
holds every leaf containing the grasp pose (there is one: the domain holds it), none touches
the domain's boundary or can hold an escaped pose, and every leaf touching it is in it, wholly
above ``lower`` or blocked; the lift is free and ends in the chain's first leaf below
``upper``; the chain's leaves are free, below ``upper``, consecutive ones touch, and the last
is an upper target.

The headline ``depth`` (:class:`ProvedDepthClaims`) is then checked to be the *only* critical
value of the height in ``(lower, upper]``, by the checker's own enumeration of the candidates
(:mod:`exactgrasp.verify.critical`, written from ``proofs/escape_critical_values.md`` section 3
and not from the engine's): only then is the verdict ``verified``.
"""
from __future__ import annotations

import base64
import binascii
import math
from typing import Any, Dict, List, Mapping, Sequence, Tuple

from ..geometry.polygon import point_in_polygon
from ..numbers import Rational
from ..numbers.algebraic import real_roots
from ..numbers.kernel import OrderKey, bounds as _num_bounds, compare

from ._base import _chain_and_lift, _get, _malformed, _text
from .critical import LevelKind, critical_levels, distinct_levels

#: Decoding limits (a certificate is untrusted input).
MAX_NODES = 20_000_000
MAX_LEVEL = 64
#: The most critical points a depth may be stated with (each costs exact algebraic work).
MAX_CRITICAL = 10_000

Key = Tuple[int, int, int, int, int, int]
ROOTS: Tuple[Key, Key] = ((0, 0, 0, 0, 0, 0), (0, 0, 0, 0, 0, 1))


def sqrt_up(q) -> Rational:
    """A rational upper bound of ``sqrt(q)`` within about ``2^-64`` relative (``q >= 0`` rational)."""
    q = Rational(q)
    if q <= 0:
        return Rational(0)
    num, den = int(q.numerator), int(q.denominator)
    k = max(0, 64 - (num * den).bit_length() // 2)
    r = math.isqrt((num * den) << (2 * k))
    if r * r != (num * den) << (2 * k):
        r += 1
    return Rational(r, den << k)


def children(key: Key, dim: int) -> Tuple[Key, Key]:
    Lx, I, Ly, J, Lt, K = key
    if dim == 0:
        return (Lx + 1, 2 * I, Ly, J, Lt, K), (Lx + 1, 2 * I + 1, Ly, J, Lt, K)
    if dim == 1:
        return (Lx, I, Ly + 1, 2 * J, Lt, K), (Lx, I, Ly + 1, 2 * J + 1, Lt, K)
    return (Lx, I, Ly, J, Lt + 1, 2 * K), (Lx, I, Ly, J, Lt + 1, 2 * K + 1)


def decode_tree(data: str, nodes: int, where: str):
    """``(leaves, structure)``: the leaf keys in preorder and ``{key: dim}`` of the split nodes."""
    return decode_split_codes(data, nodes, where, 2, 3, ROOTS, children)


def decode_split_codes(data: str, nodes: int, where: str, width: int, dims: int, roots, halves):
    """A k-d tree from ``width``-bit codes in preorder over ``roots`` (``0`` a leaf, ``d + 1``
    halves coordinate ``d < dims``, lower half first; ``halves(key, d)`` gives the children),
    base64 of the bits, most significant first: ``(leaves, {key: dim})``.  Keys hold
    ``(level, index)`` per coordinate; every count, code, level and padding bit is checked (a
    certificate is untrusted input)."""
    if not isinstance(nodes, int) or isinstance(nodes, bool) or not 0 < nodes <= MAX_NODES:
        raise _malformed(f"'nodes' must be an integer in 1..{MAX_NODES}", where)
    try:
        raw = base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError):
        raise _malformed("'tree' is not valid base64", where) from None
    need = (width * nodes + 7) // 8
    if len(raw) != need:
        raise _malformed(f"'tree' holds {len(raw)} bytes, {nodes} nodes need {need}", where)
    bits = int.from_bytes(raw, "big")
    total = 8 * len(raw)
    mask = (1 << width) - 1
    pos = 0
    leaves: List[Any] = []
    splits: Dict[Any, int] = {}
    stack: List[Any] = list(roots[::-1])
    while stack:
        key = stack.pop()
        if pos >= nodes:
            raise _malformed("'tree' ends before every node is decoded", where)
        code = (bits >> (total - width * pos - width)) & mask
        pos += 1
        if code == 0:
            leaves.append(key)
            continue
        if code > dims:
            raise _malformed(f"'tree' holds code {code} (0 a leaf, 1..{dims} a split)", where)
        dim = code - 1
        if key[2 * dim] >= MAX_LEVEL:
            raise _malformed(f"'tree' splits a coordinate more than {MAX_LEVEL} times", where)
        splits[key] = dim
        lo, hi = halves(key, dim)
        stack.append(hi)
        stack.append(lo)
    if pos != nodes:
        raise _malformed(f"'tree' states {nodes} nodes but its codes describe {pos}", where)
    if total > width * nodes and bits & ((1 << (total - width * nodes)) - 1):
        raise _malformed("'tree' has non-zero padding bits", where)
    return leaves, splits


def decode_mask(data: str, count: int, where: str) -> List[bool]:
    try:
        raw = base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError):
        raise _malformed("not valid base64", where) from None
    if len(raw) != (count + 7) // 8:
        raise _malformed(f"holds {len(raw)} bytes, {count} leaves need {(count + 7) // 8}", where)
    bits = int.from_bytes(raw, "big")
    total = 8 * len(raw)
    if total > count and bits & ((1 << (total - count)) - 1):
        raise _malformed("non-zero padding bits", where)
    return [bool((bits >> (total - 1 - i)) & 1) for i in range(count)]


def inside_strict(vertices: Sequence, p) -> bool:
    """Whether the rational point ``p`` is strictly inside the polygon (exact).

    The crossing-number rule of :func:`exactgrasp.geometry.polygon.point_in_polygon` with
    ``strict=True`` (the same answer for every input, ``tests/test_verify_filter.py``), ordered
    for the box tests' many calls: an edge wholly above or below ``p``'s horizontal line can
    neither hold ``p`` nor cross the ray, and is passed on two rational comparisons, before any
    cross product (box tests of ``proofs/box_filter.md`` Lemma 3).

    Examples
    --------
    >>> sq = [(0, 0), (2, 0), (2, 2), (0, 2)]
    >>> inside_strict(sq, (1, 1)), inside_strict(sq, (2, 1)), inside_strict(sq, (3, 1))
    (True, False, False)
    """
    px, py = p
    inside = False
    a = vertices[-1]
    for b in vertices:
        ax, ay = a
        bx, by = b
        above_a, above_b = ay > py, by > py
        if above_a != above_b:
            # The edge meets p's horizontal line (not horizontal itself): p is on it iff the
            # cross product vanishes; otherwise its side says whether the ray crosses.
            c = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
            if c == 0:
                return False
            if (c > 0) == (by > ay):
                inside = not inside
        elif ay == py or by == py:
            # An endpoint on p's line, the edge on one side of it: only the boundary test.
            if (bx - ax) * (py - ay) - (by - ay) * (px - ax) == 0 and \
                    min(ax, bx) <= px <= max(ax, bx):
                return False
        a = b
    return inside


def touch(a: Key, b: Key) -> bool:
    """Whether the closed boxes share a point (the angle is periodic over both charts)."""
    for la, ia, lb, ib in ((a[0], a[1], b[0], b[1]), (a[2], a[3], b[2], b[3])):
        lc = max(la, lb)
        sa, sb = 1 << (lc - la), 1 << (lc - lb)
        if max(ia * sa, ib * sb) > min((ia + 1) * sa, (ib + 1) * sb):
            return False
    la, lb = a[4], b[4]
    lc = max(la, lb)
    sa, sb = 1 << (lc - la), 1 << (lc - lb)
    period = 1 << (lc + 1)
    a0, a1 = a[5] * sa, (a[5] + 1) * sa
    b0, b1 = b[5] * sb, (b[5] + 1) * sb
    return any(max(a0, b0 + s * period) <= min(a1, b1 + s * period) for s in (0, 1, -1))


class Boxes:
    """Exact box geometry and predicates for one problem (the certificate's scene)."""

    def __init__(self, Ps, b, x, domain) -> None:
        self.Ps = Ps
        self.b = b
        self.x = x
        self.x0, self.y0, self.size = domain
        self.edges = []
        for P in Ps:
            rows = []
            for j in range(P.n):
                a, c = P.vertex(j), P.vertex(j + 1)
                e = (c[0] - a[0], c[1] - a[1])
                e2 = e[0] * e[0] + e[1] * e[1]
                rows.append((a, e, (-e[1], e[0]), e2, sqrt_up(e2)))
            self.edges.append(rows)
        self.verts = [[((v[0] - b[0]), (v[1] - b[1]), sqrt_up((v[0] - b[0]) ** 2 + (v[1] - b[1]) ** 2))
                       for v in P.vertices] for P in Ps]

    def box(self, key: Key) -> Tuple:
        """``(cx_lo, cx_hi, cy_lo, cy_hi, chart, t_lo, t_hi)``."""
        Lx, I, Ly, J, Lt, K = key
        hx, hy = self.size / (1 << Lx), self.size / (1 << Ly)
        chart = K >> Lt
        kk = K - (chart << Lt)
        ht = Rational(2, 1 << Lt)
        return (self.x0 + I * hx, self.x0 + (I + 1) * hx, self.y0 + J * hy, self.y0 + (J + 1) * hy, chart,
                -1 + kk * ht, -1 + (kk + 1) * ht)

    def _centre(self, key: Key):
        x0, x1, y0, y1, chart, t0, t1 = self.box(key)
        cx, cy, tm = (x0 + x1) / 2, (y0 + y1) / 2, (t0 + t1) / 2
        m = 1 + tm * tm
        co, si = (1 - tm * tm) / m, 2 * tm / m
        if chart == 1:
            co, si = -co, -si
        # |theta - theta_m| <= 2 |t - t_m| <= t1 - t0 (theta = 2 atan t has slope <= 2).
        return cx, cy, (x1 - x0) / 2, (y1 - y0) / 2, co, si, t1 - t0, (y0, y1)

    def _image(self, f: int, cx, cy, ax, ay, co, si):
        """``(lever, px, py)``: a bound of ``|x_f - c|`` over the box and the finger's body-frame
        image ``m = b + R^T (x_f - c)`` at the box centre."""
        b = self.b
        vx, vy = self.x[f][0] - cx, self.x[f][1] - cy
        lever = sqrt_up(vx * vx + vy * vy) + sqrt_up(ax * ax + ay * ay)
        return lever, b[0] + co * vx + si * vy, b[1] - si * vx + co * vy

    def _finger(self, f: int, cx, cy, ax, ay, co, si, dth) -> Tuple[bool, bool]:
        """``(missed, inside)``: the finger's image of the box crosses no edge / its centre is inside."""
        lever, px, py = self._image(f, cx, cy, ax, ay, co, si)
        # Each component of a rotated normal is at most its length (co^2 + si^2 = 1 exactly), so
        # rg <= nlen * reach: an edge the box is far from is passed with one product.
        reach = ax + ay + dth * lever
        for a, e, n, e2, nlen in self.edges[f]:
            dx, dy = px - a[0], py - a[1]
            g = n[0] * dx + n[1] * dy
            if abs(g) > nlen * reach:
                continue
            s = e[0] * dx + e[1] * dy
            rot = dth * nlen * lever
            rg = abs(co * n[0] - si * n[1]) * ax + abs(si * n[0] + co * n[1]) * ay + rot
            if abs(g) > rg:
                continue
            rs = abs(co * e[0] - si * e[1]) * ax + abs(si * e[0] + co * e[1]) * ay + rot
            if s + rs < 0 or s - rs > e2:
                continue
            return False, False
        return True, inside_strict(self.Ps[f].vertices, (px, py))

    def free(self, key: Key) -> bool:
        cx, cy, ax, ay, co, si, dth, _ = self._centre(key)
        for f in (0, 1):
            missed, inside = self._finger(f, cx, cy, ax, ay, co, si, dth)
            if not missed or inside:
                return False
        return True

    def blocked(self, key: Key) -> bool:
        """Every pose of the box has a finger inside its polygon: one finger alone
        (``proofs/box_filter.md`` Lemma 3), or the two together (Lemma 5)."""
        cx, cy, ax, ay, co, si, dth, _ = self._centre(key)
        for f in (0, 1):
            missed, inside = self._finger(f, cx, cy, ax, ay, co, si, dth)
            if missed and inside:
                return True
        return self._pair_blocked(cx, cy, ax, ay, co, si, dth)

    def _governing(self, f: int, cx, cy, ax, ay, co, si, dth):
        """``(edges, lever)``: the edges ``j`` that govern finger ``f`` on the box (Lemma 4: every
        other edge is missed, the tangential coordinate stays strictly inside ``j``, and the
        centre is not on the inner side of ``j``'s line while outside the polygon), each with
        its normal coordinate at the centre; ``lever`` bounds ``|x_f - c|`` over the box."""
        lever, px, py = self._image(f, cx, cy, ax, ay, co, si)
        rows = []
        met = []
        for j, (a, e, n, e2, nlen) in enumerate(self.edges[f]):
            dx, dy = px - a[0], py - a[1]
            g = n[0] * dx + n[1] * dy
            s = e[0] * dx + e[1] * dy
            rot = dth * nlen * lever
            rg = abs(co * n[0] - si * n[1]) * ax + abs(si * n[0] + co * n[1]) * ay + rot
            rs = abs(co * e[0] - si * e[1]) * ax + abs(si * e[0] + co * e[1]) * ay + rot
            if not (abs(g) > rg or s + rs < 0 or s - rs > e2):
                met.append(j)
                if len(met) > 1:
                    return [], lever
            rows.append((j, g, s - rs > 0 and s + rs < e2))
        if met:
            rows = [rows[met[0]]]
        inside = None
        out = []
        for j, g, strict in rows:
            if not strict:
                continue
            if g > 0:
                if inside is None:
                    inside = inside_strict(self.Ps[f].vertices, (px, py))
                if not inside:
                    continue
            out.append((j, g))
        return out, lever

    def _pair_blocked(self, cx, cy, ax, ay, co, si, dth) -> bool:
        """Lemma 5: fingers governed by edges ``j``, ``k`` and ``g_j/|n_j| + g_k/|n_k| > 0``
        over the box (the lengths replaced by rational upper bounds: any positive weights do)."""
        gov0, _ = self._governing(0, cx, cy, ax, ay, co, si, dth)
        if not gov0:
            return False
        gov1, lever1 = self._governing(1, cx, cy, ax, ay, co, si, dth)
        if not gov1:
            return False
        (x0, y0), (x1, y1) = self.x
        sep = sqrt_up((x0 - x1) ** 2 + (y0 - y1) ** 2)
        for j, g0 in gov0:
            n0, l0 = self.edges[0][j][2], self.edges[0][j][4]
            for k, g1 in gov1:
                n1, l1 = self.edges[1][k][2], self.edges[1][k][4]
                u = (n0[0] / l0 + n1[0] / l1, n0[1] / l0 + n1[1] / l1)
                wx, wy = co * u[0] - si * u[1], si * u[0] + co * u[1]
                bound = dth * (sep + sqrt_up(u[0] * u[0] + u[1] * u[1]) * lever1) + abs(wx) * ax + abs(wy) * ay
                if g0 / l0 + g1 / l1 > bound:
                    return True
        return False

    def _vertex_ranges(self, key: Key, f: int):
        cx, cy, ax, ay, co, si, dth, _ = self._centre(key)
        for vx, vy, vlen in self.verts[f]:
            wx = cx + co * vx - si * vy
            wy = cy + si * vx + co * vy
            r = dth * vlen
            yield wx - ax - r, wx + ax + r, wy - ay - r, wy + ay + r

    def cannot_hold_escaped(self, key: Key) -> bool:
        """No pose in the box has every vertex of ``P_f`` strictly below ``x_f`` for both ``f``."""
        for f in (0, 1):
            yf = self.x[f][1]
            if any(ylo >= yf for _, _, ylo, _ in self._vertex_ranges(key, f)):
                return True
        return False

    def upper_target(self, key: Key) -> bool:
        """Free, and every pose in it has each ``P_f`` wholly below or wholly beside ``x_f``."""
        if not self.free(key):
            return False
        for f in (0, 1):
            xf, yf = self.x[f]
            rs = list(self._vertex_ranges(key, f))
            below = all(yhi < yf for _, _, _, yhi in rs)
            left = all(xhi < xf for _, xhi, _, _ in rs)
            right = all(xlo > xf for xlo, _, _, _ in rs)
            if not (below or left or right):
                return False
        return True

    def touches_boundary(self, key: Key) -> bool:
        Lx, I, Ly, J, _, _ = key
        return I == 0 or J == 0 or I == (1 << Lx) - 1 or J == (1 << Ly) - 1

    def contains(self, key: Key, cx, cy, chart: int, t) -> bool:
        x0, x1, y0, y1, ch, t0, t1 = self.box(key)
        return ch == chart and x0 <= cx <= x1 and y0 <= cy <= y1 and t0 <= t <= t1


class Index:
    """The decoded tree, queried for the leaves touching a box (a descent that prunes by touch)."""

    def __init__(self, leaves: Sequence[Key], splits: Mapping[Key, int]) -> None:
        self.splits = splits
        self.ordinal = {k: i for i, k in enumerate(leaves)}

    def touching(self, key: Key) -> List[int]:
        """The leaves whose closed boxes share a point with ``key``'s (the rule of :func:`touch`).

        The descent keeps each node's box as integer intervals in units of ``2^-MAX_LEVEL`` of
        the domain (the angle over both charts, period ``2^(MAX_LEVEL+1)``), halved as it goes
        down: the same test as :func:`touch`, without rebuilding the scales at every node."""
        M = MAX_LEVEL
        Lx, I, Ly, J, Lt, K = key
        qx = (I << (M - Lx), (I + 1) << (M - Lx))
        qy = (J << (M - Ly), (J + 1) << (M - Ly))
        period = 2 << M
        qt0, qt1 = K << (M - Lt), (K + 1) << (M - Lt)
        # The query's angle interval and its images one period up and down.
        a0, b0, a1, b1, a2, b2 = qt0, qt1, qt0 + period, qt1 + period, qt0 - period, qt1 - period
        full = 1 << M
        out = []
        stack = [(ROOTS[0], 0, full, 0, full, 0, full), (ROOTS[1], 0, full, 0, full, full, 2 * full)]
        ordinal, splits = self.ordinal, self.splits
        while stack:
            node, x0, x1, y0, y1, t0, t1 = stack.pop()
            if x0 > qx[1] or qx[0] > x1 or y0 > qy[1] or qy[0] > y1:
                continue
            if (t0 > b0 or a0 > t1) and (t0 > b1 or a1 > t1) and (t0 > b2 or a2 > t1):
                continue
            o = ordinal.get(node)
            if o is not None:
                out.append(o)
                continue
            dim = splits[node]
            lo, hi = children(node, dim)
            if dim == 0:
                xm = (x0 + x1) >> 1
                stack.append((hi, xm, x1, y0, y1, t0, t1))
                stack.append((lo, x0, xm, y0, y1, t0, t1))
            elif dim == 1:
                ym = (y0 + y1) >> 1
                stack.append((hi, x0, x1, ym, y1, t0, t1))
                stack.append((lo, x0, x1, y0, ym, t0, t1))
            else:
                tm = (t0 + t1) >> 1
                stack.append((hi, x0, x1, y0, y1, tm, t1))
                stack.append((lo, x0, x1, y0, y1, t0, tm))
        return out

    def containing(self, boxes: Boxes, cx, cy, chart: int, t) -> List[int]:
        out = []
        stack = [ROOTS[chart]]
        while stack:
            node = stack.pop()
            if not boxes.contains(node, cx, cy, chart, t):
                continue
            if node in self.ordinal:
                out.append(self.ordinal[node])
            else:
                stack.extend(children(node, self.splits[node]))
        return out


def _lift_polys(b, x, dc, dt):
    """Per finger, ``m(tau) (p(tau) - b)`` as coefficient lists (``m = 1 + (tau dt)^2``), and ``m``."""
    out = []
    for xf in x:
        v = (xf[0] - b[0], xf[1] - b[1])
        wx, wy = [v[0], -dc[0]], [v[1], -dc[1]]
        one_m_t2 = [Rational(1), Rational(0), -dt * dt]
        two_t = [Rational(0), 2 * dt]
        X = _padd(_pmul(one_m_t2, wx), _pmul(two_t, wy))
        Y = _padd(_pmul(one_m_t2, wy), [-c for c in _pmul(two_t, wx)])
        out.append((X, Y))
    return out, [Rational(1), Rational(0), dt * dt]


def _pmul(p, q):
    r = [Rational(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, c in enumerate(q):
            r[i + j] += a * c
    return r


def _padd(p, q):
    n = max(len(p), len(q))
    return [(p[k] if k < len(p) else 0) + (q[k] if k < len(q) else 0) for k in range(n)]


def _trim(p):
    p = list(p)
    while p and p[-1] == 0:
        p.pop()
    return p


def _between(lo_v, hi_v) -> Rational:
    """A rational strictly between two exact numbers ``lo_v < hi_v``."""
    bits = 16
    while True:
        a = _num_bounds(lo_v, bits)[1]
        c = _num_bounds(hi_v, bits)[0]
        if a < c:
            return (a + c) / 2
        bits *= 2
        if bits > 1 << 14:
            raise ArithmeticError("roots too close to separate")


class EscapeClaims:
    """The escape family (format /3); see the module docstring."""

    def escape(self) -> None:
        if "escape" in self.cert and self.cert["escape"] is None:
            # A proof stopped before any bound: the certificate claims nothing about the escape.
            self.escape_bracket = (None, None, False)
            return
        esc = _get(self.cert, "escape", dict, "")
        where = "escape"
        method = _get(esc, "method", str, where)
        if method != "boxes/1":
            raise _malformed(f"unknown method {method!r} (expected 'boxes/1')", f"{where}.method")
        self.unknown_keys(esc, ESCAPE_KEYS, "escape.", "the escape proof")
        dom = _get(esc, "domain", dict, where)
        x0 = self.num(_get(dom, "x0", str, f"{where}.domain"), f"{where}.domain.x0")
        y0 = self.num(_get(dom, "y0", str, f"{where}.domain"), f"{where}.domain.y0")
        size = self.num(_get(dom, "size", str, f"{where}.domain"), f"{where}.domain.size")
        for name, v in (("x0", x0), ("y0", y0), ("size", size)):
            if not isinstance(v, type(Rational(0))):
                raise _malformed(f"'{name}' must be rational", f"{where}.domain.{name}")
        self.claim("escape: the domain has positive size", size > 0, f"size {_text(size)}")
        leaves, splits = decode_tree(_get(esc, "tree", str, where), _get(esc, "nodes", int, where), f"{where}.tree")
        self.claim(f"escape: the box tree decodes exactly ({len(leaves)} leaves)", True)
        region = decode_mask(_get(esc, "region", str, where), len(leaves), f"{where}.region")
        caged = _get(esc, "caged", bool, where)
        boxes = Boxes(self.Ps, self.b, self.x, (x0, y0, size))
        index = Index(leaves, splits)
        lower = None if caged else self._level(esc, "lower", where)
        self._lower(boxes, index, leaves, region, lower, caged)
        if caged:
            self.claim("escape: a caged certificate states no upper bound", esc.get("upper") is None,
                       "'upper' given with 'caged': true")
            self.not_checked(esc, ("lower", "lift", "chain"), "escape.", "a caged proof has no level and no route")
            self.escape_bracket = (None, None, True)
            return
        if esc.get("upper", "missing") is None:
            # A proof stopped by its budget: the lower bound alone is claimed.
            self.not_checked(esc, ("lift", "chain"), "escape.", "no upper bound is stated")
            self.escape_bracket = (lower, None, False)
            return
        upper = self._level(esc, "upper", where)
        self.claim("escape: lower < upper", lower < upper, f"{_text(lower)} >= {_text(upper)}")
        self._upper(boxes, index, leaves, esc, upper)
        self.escape_bracket = (lower, upper, False)

    def _level(self, esc, name, where):
        v = self.num(_get(esc, name, str, where), f"{where}.{name}")
        if not isinstance(v, type(Rational(0))):
            raise _malformed(f"'{name}' must be a rational level", f"{where}.{name}")
        return v

    # -- the lower bound -------------------------------------------------------------------
    def _lower(self, boxes: Boxes, index: Index, leaves, region, lower, caged) -> None:
        what = "no escape at any height (caged)" if caged else f"no escape at or below {_text(lower)}"
        reg = [i for i, r in enumerate(region) if r]
        self.claim(f"escape.region: not empty ({len(reg)} leaves)", bool(reg), "the region is empty")
        grasp = index.containing(boxes, self.b[0], self.b[1], 0, Rational(0))
        missing = [i for i in grasp if not region[i]]
        # Without a leaf holding it, the grasp pose is outside the domain and a region sealed
        # anywhere else says nothing about the motions that start at the grasp.
        self.claim("escape.region: holds every leaf containing the grasp pose (at least one)",
                   bool(grasp) and not missing,
                   f"leaf {missing[0]} holds the grasp pose but is not in the region" if missing else
                   "no leaf holds the grasp pose: the domain does not contain it")
        for i in reg:
            key = leaves[i]
            self.claim_quiet(f"escape.region: leaf {i} does not touch the domain's boundary",
                             not boxes.touches_boundary(key), "it does: the part could leave the domain there")
            self.claim_quiet(f"escape.region: leaf {i} cannot hold an escaped pose", boxes.cannot_hold_escaped(key),
                             "some pose in it may have the part wholly below both fingers")
        self.claim("escape.region: no leaf touches the domain's boundary or can hold an escaped pose", True)
        walls = 0
        sealed = set()  # walls already re-decided: a wall leaf touches several region leaves
        for i in reg:
            for j in index.touching(leaves[i]):
                if region[j] or j in sealed:
                    continue
                key = leaves[j]
                x0, x1, y0, y1, _, _, _ = boxes.box(key)
                if not caged and y0 > lower:
                    continue
                walls += 1
                self.claim_quiet(f"escape.region: leaf {j} touching leaf {i} is blocked"
                                 + ("" if caged else " or wholly above the level"),
                                 boxes.blocked(key),
                                 "it is in neither and not in the region: the region is not sealed")
                sealed.add(j)
        self.claim(f"escape.lower: {what} (the region is sealed; {walls} blocked walls re-decided exactly)", True)

    # -- the upper bound -------------------------------------------------------------------
    def _upper(self, boxes: Boxes, index: Index, leaves, esc, upper) -> None:
        where = "escape"
        chain, dc, dt, length = _chain_and_lift(esc, len(leaves), where, self.num)
        for v, name in ((dc[0], "dc"), (dc[1], "dc"), (dt, "dt"), (length, "length")):
            if not isinstance(v, type(Rational(0))):
                raise _malformed(f"'{name}' must be rational", f"{where}.lift.{name}")
        self.claim("escape.lift: positive length inside chart 0", length > 0 and abs(length * dt) <= 1,
                   f"length {_text(length)}, |length dt| = {_text(abs(length * dt))}")
        self._lift_free(dc, dt, length)
        top = self.b[1] + max(length * dc[1], 0)
        self.claim("escape.lift: stays at or below the upper level", top <= upper,
                   f"it rises to {_text(top)} > {_text(upper)}")
        end = (self.b[0] + length * dc[0], self.b[1] + length * dc[1], length * dt)
        self.claim("escape.chain: its first leaf holds the end of the lift",
                   boxes.contains(leaves[chain[0]], end[0], end[1], 0, end[2]),
                   f"leaf {chain[0]} does not")
        prev = None
        for i in chain:
            key = leaves[i]
            x0, x1, y0, y1, _, _, _ = boxes.box(key)
            self.claim_quiet(f"escape.chain: leaf {i} is wholly at or below the upper level", y1 <= upper,
                             f"it reaches {_text(y1)} > {_text(upper)}")
            self.claim_quiet(f"escape.chain: leaf {i} is free", boxes.free(key),
                             "a finger may be inside the part somewhere in it")
            if prev is not None:
                self.claim_quiet(f"escape.chain: leaves {prev} and {i} touch", touch(leaves[prev], key),
                                 "they share no point: the chain has a gap")
            prev = i
        self.claim_quiet(f"escape.chain: its last leaf {prev} is an upper target", boxes.upper_target(leaves[prev]),
                         "not every pose in it has each polygon wholly below or beside its finger")
        self.claim(f"escape.upper: an escape route at or below {_text(upper)} (lift + {len(chain)} free leaves, "
                   "then straight down)", True)

    def _lift_free(self, dc, dt, length, name: str = "escape.lift", at: str = "") -> None:
        """Each finger leaves its contact and never enters its polygon for ``0 < tau <= length``
        (the roots of one cubic per edge, then one exact test per piece between them); ``name``
        and ``at`` word the claims (the passage's lift is checked here too)."""
        curves, m = _lift_polys(self.b, self.x, dc, dt)
        roots = []
        for f, (X, Y) in enumerate(curves):
            P = self.Ps[f]
            for j in range(P.n):
                a, c = P.vertex(j), P.vertex(j + 1)
                n = (-(c[1] - a[1]), c[0] - a[0])
                ba = (self.b[0] - a[0], self.b[1] - a[1])
                # m (n . (p - a)) = n . (m (p - b)) + m n . (b - a): a cubic in tau.
                poly = _trim(_padd(_padd([n[0] * q for q in X], [n[1] * q for q in Y]),
                                   [(n[0] * ba[0] + n[1] * ba[1]) * q for q in m]))
                if not poly:
                    continue  # the finger runs along the edge's line: other edges bound it
                roots += [r.as_rational() if r.is_rational else r for r in real_roots(poly)
                          if compare(r, 0) > 0 and compare(r, length) <= 0]
        ordered: List[Any] = []
        for r in sorted(roots, key=OrderKey):
            if not ordered or compare(r, ordered[-1]) != 0:
                ordered.append(r)
        cuts = [Rational(0)] + ordered
        samples = []
        for k in range(len(cuts)):
            lo_v = cuts[k]
            hi_v = cuts[k + 1] if k + 1 < len(cuts) else length
            if compare(lo_v, hi_v) < 0:
                samples.append(_between(lo_v, hi_v))
        samples.append(length)
        for tau in samples:
            t = tau * dt
            mm = 1 + t * t
            co, si = (1 - t * t) / mm, 2 * t / mm
            c = (self.b[0] + tau * dc[0], self.b[1] + tau * dc[1])
            for f in (0, 1):
                vx, vy = self.x[f][0] - c[0], self.x[f][1] - c[1]
                p = (self.b[0] + co * vx + si * vy, self.b[1] - si * vx + co * vy)
                self.claim_quiet(f"{name}: finger {f + 1} is outside its polygon at tau = {_text(tau)}",
                                 not point_in_polygon(self.Ps[f].vertices, p, strict=True),
                                 "it is inside the part")
        self.claim(f"{name}: free {at}(both fingers checked on {len(samples)} pieces between "
                   f"{len(ordered)} edge crossings, exactly)", True)


class ProvedDepthClaims:
    """The headline of format /3: ``depth`` is the true escape height (or null: caged or a bracket)."""

    #: Whether the checker's own enumeration found the depth the only critical value in the bracket.
    depth_unique = None

    def proved_depth(self) -> None:
        lower, upper, caged = self.escape_bracket
        depth_t = self.cert.get("depth", "missing")
        if depth_t == "missing":
            raise _malformed("missing key 'depth'", "")
        caged_t = _get(self.cert, "caged", bool, "")
        self.claim("caged agrees with the escape proof", caged_t == caged,
                   f"'caged' is {caged_t} but the escape entry says {caged}")
        self.depth_unique = None
        if caged:
            self.claim("a caged part has no depth", depth_t is None, "'depth' given for a caged part")
            self.not_checked(self.cert, ("critical",), "", "a caged part has no depth")
            return
        if depth_t is None:
            # A bracket only: the bounds above are the claim.
            self.not_checked(self.cert, ("critical",), "", "no depth is stated")
            self.proved_value = None
            return
        if upper is None:
            raise _malformed("a depth needs the escape's upper bound", "escape.upper")
        depth = self.num(depth_t, "depth")
        level = depth + self.h0
        self.claim("depth + h0 lies in the proved bracket (lower, upper]", lower < level <= upper,
                   f"{_text(level)} is outside ({_text(lower)}, {_text(upper)}]")
        crits = _get(self.cert, "critical", list, "")
        if len(crits) > MAX_CRITICAL:
            raise _malformed(f"more than {MAX_CRITICAL} critical points", "critical")
        self.claim("the depth is stated with the critical point(s) at it", bool(crits), "'critical' is empty")
        for k, cr in enumerate(crits):
            self._critical_point(cr, f"critical[{k}]", level)
        self._only_candidate(lower, upper, level)
        self.proved_value = level

    def _only_candidate(self, lower, upper, level) -> None:
        """The checker's own enumeration (:mod:`.critical`): the bracket holds one critical value.

        ``proofs/escape_critical_values.md`` section 3, theorem: ``c*`` is a merge value, every merge
        value is a candidate, and ``lower < c* <= upper``; so if the bracket holds exactly one distinct
        candidate, it is ``c*``.
        """
        found = distinct_levels(critical_levels(self.Ps, self.b, self.x, lower, upper))
        listed = "; ".join(lv.describe() for lv in found) or "none"
        self.claim("the bracket (lower, upper] holds exactly one critical value and it is the depth's level",
                   len(found) == 1 and compare(found[0].value, level) == 0,
                   f"the checker's enumeration finds {len(found)} in ({_text(lower)}, {_text(upper)}]: {listed}")
        self.depth_unique = True

    def _critical_point(self, cr, where: str, level) -> None:
        if not isinstance(cr, dict):
            raise _malformed("a critical point must be an object", where)
        kind = _get(cr, "kind", str, where)
        c, s = self.rotation(cr, where)
        h = self.num(_get(cr, "height", str, where), f"{where}.height")
        self.claim(f"{where}: its height is the depth's level", compare(h, level) == 0,
                   f"height {_text(h)} != {_text(level)}")
        poses = []
        for f, name in ((0, "finger1"), (1, "finger2")):
            ct = cr.get(name)
            if ct is None:
                continue
            e, u = self.contact(ct, f"{where}.{name}", f)
            p = self.point(e, u, f)
            rx, ry = p[0] - self.b[0], p[1] - self.b[1]
            poses.append((self.x[f][0] - (c * rx - s * ry), self.x[f][1] - (s * rx + c * ry)))
        self.claim(f"{where}: a finger touches the part there", bool(poses), "no contact stated")
        self.claim(f"{where}: the contacts agree on one pose", all(compare(q[0], poses[0][0]) == 0 and
                                                                   compare(q[1], poses[0][1]) == 0 for q in poses),
                   "the stated contacts put the part at different poses")
        self.claim(f"{where}: the pose's centre of mass is at the stated height", compare(poses[0][1], h) == 0,
                   f"{_text(poses[0][1])} != {_text(h)}")
        self.claim(f"{where}: kind {kind!r} is a known stratum", kind in CRITICAL_KINDS,
                   f"expected one of {', '.join(CRITICAL_KINDS)}")


#: The entries of an ``escape`` proof.
ESCAPE_KEYS = ("method", "domain", "nodes", "tree", "region", "caged", "lower", "upper", "lift", "chain")

#: The strata of ``proofs/escape_critical_values.md`` section 3.
CRITICAL_KINDS = tuple(kind.value for kind in LevelKind)
