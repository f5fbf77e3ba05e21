"""Passage claims: the box proof of the drop-off opening ``sigma1``, re-checked exactly.

The ``passage`` entry of a certificate (:func:`exactgrasp.io.certificate.passage_certificate_block`)
states a bracket ``lam_lower < sigma1 / sigma0 <= lam_upper`` of the drop-off opening and the
evidence for both sides, in the *normalised frame* of ``proofs/passage.md`` section 1 (fixed
finger at the origin, the other at ``(lambda, 0)``, basket side ``y > 0``):

``frame``
    ``{"origin", "d", "fixed"}``: the similarity ``z -> M (z - origin)``, ``M = [[dx, dy], [-dy,
    dx]] / |d|^2``; re-derived here from the scene's fingers and centre of mass and compared.
``domain``
    ``{"x0", "size", "width"}``: centre positions ``[x0, x0 + size] x [-size/2, size/2]``,
    openings ``lambda`` in ``[1, 1 + width]``.
``tree``, ``nodes``
    The 4-D k-d tree, 3-bit codes in preorder (``0`` a leaf, ``1``..``4`` halve ``x``, ``y``,
    ``t``, ``lambda``, lower half first) over the four root boxes (chart 0 below and above the
    finger line, then chart 1 likewise), base64 of the bits, most significant first.
``region``
    A bit mask over the leaves in preorder: the lower bound's region at ``lam_lower`` (``null``
    when ``lam_lower`` is 1: ``sigma1 >= sigma0`` holds by definition).
``lift``, ``chain``, ``lam_upper``
    The upper bound: an exact free motion off both fingers at ``lambda = 1`` (original frame,
    as the escape's) and a chain of leaves (ordinals) ending where the part has passed.
``mu``, ``sigma1``, ``critical``
    The claimed ``(sigma1 / sigma0)^2``, ``sigma1`` and the candidate stance(s) at it.

Every box the proof relies on is re-decided here in exact rational arithmetic, with this
module's own predicates written from ``proofs/passage.md`` sections 2--4 (square roots only as
rational bounds on the sound side): the region holds the leaves containing ``(q0, 1)``; none of
its leaves can hold a Passed pose, and none below the line touches the domain's side; every leaf
adjacent to it (across ``y = 0`` only through the gap ``0 < x < lambda``) is in it, blocked, or
starts above ``lam_lower`` -- and, when the region reaches the domain's side above the line (the
outer region), so is every leaf there.  The lift is free (the roots of one cubic per edge, as
the escape's) and keeps to one side of the finger line; the chain's leaves are free with
``lambda_hi <= lam_upper``, consecutive ones adjacent by the same rule, the first holds the
lift's end at ``lambda = 1`` and the last is Passed.  Then the checker's own enumeration of the
candidate openings (:mod:`.passage_values`) must find the claimed ``mu`` the only one in the
bracket.  Nothing here imports the engine (``exactgrasp.basket``).

``method: "passage-convex/1"`` states the convex lemma instead (``proofs/passage.md`` sections
9 and 9.1: no boxes, only ``frame``, ``mu``, ``sigma1``): every hypothesis is re-decided here
(:func:`convex_lemma_hypotheses`) and ``mu`` must be ``max(1, m^2)`` with this module's own
mixed width ``m`` of the two fingers' polygons (over ``sigma0``; the minimum width ``w`` when
they are one polygon).
"""
from __future__ import annotations

import base64
import binascii
from typing import Any, Dict, List, Optional, Sequence, Tuple

from ..geometry.polygon import point_in_polygon
from ..numbers import Rational
from ..numbers.kernel import OrderKey, compare

from ._base import _chain_and_lift, _get, _malformed, _text
from .escape import MAX_NODES, decode_mask, decode_split_codes, inside_strict, sqrt_up
from .passage_values import PASSAGE_KINDS, passage_values

#: Decoding limits (a certificate is untrusted input; the tree's are the escape's).
MAX_CRITICAL = 10_000
#: Trees with at least this many leaves enumerate their adjacent pairs in numpy; smaller ones
#: in Python (a small certificate is checked without importing numpy).
NUMPY_LEAVES = 4096
#: The numpy enumeration's deepest level per coordinate: grid coordinates, with the angle's
#: period added, stay below ``2^62`` (exact in int64); deeper trees take the Python descent.
_NUMPY_MAX_LEVEL = 60

_MPQ = type(Rational(0))

#: The entries of a ``passage-boxes/1`` proof, and of a ``passage-convex/1`` one.
PASSAGE_KEYS = ("method", "frame", "domain", "nodes", "tree", "region", "lam_lower", "lam_upper", "lift", "chain",
                "mu", "sigma1", "critical", "certified", "budget")
CONVEX_KEYS = ("method", "frame", "mu", "sigma1", "certified", "budget")

PKey = Tuple[int, int, int, int, int, int, int, int]
#: Chart 0 below / above the finger line, chart 1 below / above (``y`` halved once).
ROOTS: Tuple[PKey, ...] = ((0, 0, 1, 0, 0, 0, 0, 0), (0, 0, 1, 1, 0, 0, 0, 0),
                           (0, 0, 1, 0, 0, 1, 0, 0), (0, 0, 1, 1, 0, 1, 0, 0))


def children(key: PKey, dim: int) -> Tuple[PKey, PKey]:
    """The two halves of a box split along ``dim`` (0 ``x``, 1 ``y``, 2 ``t``, 3 ``lambda``)."""
    a, b = list(key), list(key)
    a[2 * dim] += 1
    b[2 * dim] += 1
    a[2 * dim + 1] = 2 * key[2 * dim + 1]
    b[2 * dim + 1] = 2 * key[2 * dim + 1] + 1
    return tuple(a), tuple(b)


def decode_tree(data: str, nodes: int, where: str):
    """``(leaves, splits)``: the leaf keys in preorder and ``{key: dim}`` of the split nodes."""
    return decode_tree_structure(data, nodes, where)[:2]


def decode_tree_structure(data: str, nodes: int, where: str):
    """``(leaves, splits, structure)``: :func:`decode_tree`'s answer and, for a large tree
    decoded in numpy, the tree as arrays for :class:`PassageIndex` (else ``None``).

    A large tree is decoded in numpy (:func:`_decode_tree_numpy`) when it is well formed and no
    level exceeds ``_NUMPY_MAX_LEVEL``; anything else -- every malformed tree -- goes to the
    escape's sequential decoder, which decides it and names the first fault."""
    if isinstance(nodes, int) and not isinstance(nodes, bool) and 2 * NUMPY_LEAVES <= nodes <= MAX_NODES:
        fast = _decode_tree_numpy(data, nodes)
        if fast is not None:
            return fast
    leaves, splits = decode_split_codes(data, nodes, where, 3, 4, ROOTS, children)
    return leaves, splits, None


def _decode_tree_numpy(data: str, nodes: int):
    """:func:`decode_tree_structure` in numpy, or ``None`` when the tree is not well formed or is
    deeper than ``_NUMPY_MAX_LEVEL`` (the caller then runs the sequential decoder).

    With ``w = +1`` for a split and ``-1`` for a leaf and ``P`` its prefix sums, the
    sequential decoder's stack holds ``4 + P[k]`` nodes before code ``k``: it decodes exactly
    ``nodes`` codes when ``4 + P[k] > 0`` for ``k < nodes`` and ``4 + P[nodes] = 0``.  A
    subtree starting at ``m`` is the preorder run up to the first ``k > m`` with ``P[k] = P[m]
    - 1``; so a split at ``n`` has its lower half at ``n + 1`` and its upper half where the
    lower one ends.  Keys are then assigned top-down, one depth at a time, by the rule of
    :func:`children`."""
    import numpy as np

    try:
        raw = base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError, TypeError):
        return None
    if len(raw) != (3 * nodes + 7) // 8:
        return None
    bits = np.unpackbits(np.frombuffer(raw, dtype=np.uint8))
    if bits[3 * nodes:].any():
        return None
    b3 = bits[:3 * nodes].reshape(nodes, 3).astype(np.int64)
    code = 4 * b3[:, 0] + 2 * b3[:, 1] + b3[:, 2]
    if (code > 4).any():
        return None
    P = np.zeros(nodes + 1, dtype=np.int64)
    np.cumsum(np.where(code > 0, 1, -1), out=P[1:])
    if P[nodes] != -4 or (P[:nodes] <= -4).any():
        return None
    # end(m): the first k > m with P[k] = P[m] - 1, by one sort of (P[k], k).
    span = nodes + 1
    flat = np.sort((P + 4) * span + np.arange(span, dtype=np.int64))

    def end(m):
        want = (P[m] + 3) * span
        at = np.searchsorted(flat, want + m + 1)
        if (at >= flat.size).any():
            return None
        got = flat[at]
        if (got // span != P[m] + 3).any():
            return None
        return got % span

    K = np.zeros((nodes, 8), dtype=np.int64)
    pos, r = [], 0
    for root in ROOTS:
        if r >= nodes:
            return None
        pos.append(r)
        K[r] = root
        e = end(np.array([r]))
        if e is None:
            return None
        r = int(e[0])
    F = np.array(pos, dtype=np.int64)
    while F.size:
        F = F[code[F] > 0]
        d = code[F] - 1
        if (K[F, 2 * d] >= _NUMPY_MAX_LEVEL).any():
            return None
        lo = F + 1
        hi = end(lo)
        if hi is None:
            return None
        for c, bit in ((lo, 0), (hi, 1)):
            K[c] = K[F]
            K[c, 2 * d] += 1
            K[c, 2 * d + 1] = 2 * K[F, 2 * d + 1] + bit
        F = np.concatenate([lo, hi])
    leaf_pos = np.flatnonzero(code == 0)
    split_pos = np.flatnonzero(code > 0)
    leaves = list(map(tuple, K[leaf_pos].tolist()))
    splits = dict(zip(map(tuple, K[split_pos].tolist()), (code[split_pos] - 1).tolist()))
    # The nodes as PassageIndex numbers them: the leaves (ordinals), then the split nodes.
    nid = np.empty(nodes, dtype=np.int64)
    nid[leaf_pos] = np.arange(leaf_pos.size)
    nid[split_pos] = leaf_pos.size + np.arange(split_pos.size)
    structure = {"K": K[np.concatenate([leaf_pos, split_pos])],
                 "dim": np.concatenate([np.full(leaf_pos.size, -1, dtype=np.int64), code[split_pos] - 1]),
                 "lo": np.concatenate([np.full(leaf_pos.size, -1, dtype=np.int64), nid[split_pos + 1]]),
                 "hi": np.concatenate([np.full(leaf_pos.size, -1, dtype=np.int64),
                                       nid[end(split_pos + 1)] if split_pos.size else split_pos])}
    return leaves, splits, structure


def decode_region(data: str, count: int, where: str) -> List[bool]:
    """The region's bit mask: :func:`~exactgrasp.verify.escape.decode_mask`'s answer, in numpy
    for a large tree when the mask is well formed (else that decoder decides and names the
    fault)."""
    if count >= NUMPY_LEAVES:
        try:
            raw = base64.b64decode(data, validate=True)
        except (binascii.Error, ValueError, TypeError):
            raw = None
        if raw is not None and len(raw) == (count + 7) // 8:
            import numpy as np

            bits = np.unpackbits(np.frombuffer(raw, dtype=np.uint8))
            if not bits[count:].any():
                return bits[:count].astype(bool).tolist()
    return decode_mask(data, count, where)


def upper_side(key: PKey) -> bool:
    """The box lies in ``y >= 0`` (``y = 0`` is the middle grid plane: ``J >= 2^(Ly - 1)``)."""
    return key[3] >= 1 << (key[2] - 1)


def _overlap(la: int, ia: int, lb: int, ib: int) -> Optional[Tuple[int, int, int]]:
    """The common closed interval of two dyadic cells, as ``(lo, hi, level)`` in units of
    ``2^-level`` of the root, or ``None`` when they are disjoint."""
    lc = max(la, lb)
    sa, sb = 1 << (lc - la), 1 << (lc - lb)
    lo, hi = max(ia * sa, ib * sb), min((ia + 1) * sa, (ib + 1) * sb)
    return (lo, hi, lc) if lo <= hi else None


class PassageBoxes:
    """Exact box geometry and predicates in the normalised frame (``proofs/passage.md`` section 2)."""

    def __init__(self, polys, b, domain) -> None:
        #: ``polys[0]``: the fixed finger's polygon (finger at the origin), ``polys[1]`` the other's.
        self.polys = polys
        self.b = b
        self.x0, self.size, self.width = domain
        self.edges = []
        for P in polys:
            rows = []
            n = len(P)
            for j in range(n):
                a, c = P[j], P[(j + 1) % n]
                e = (c[0] - a[0], c[1] - a[1])
                e2 = e[0] * e[0] + e[1] * e[1]
                rows.append((a, e, (-e[1], e[0]), e2, sqrt_up(e2)))
            self.edges.append(rows)
        self.verts = [[(v[0] - b[0], v[1] - b[1], sqrt_up((v[0] - b[0]) ** 2 + (v[1] - b[1]) ** 2)) for v in P]
                      for P in polys]
        #: Per polygon, a rational upper bound of its reach ``max |v - b|``.
        self.reach = [max(r for _, _, r in V) for V in self.verts]
        #: Where :meth:`blocked` and :meth:`cannot_hold_passed` look first (an order, not an answer).
        self._block_hint = 0
        self._hold_hint = (0, 0)
        self._steps: Dict[int, Tuple] = {}
        self._y_lo = -self.size / 2
        #: ``sqrt_up`` of a box's squared half-diagonal, per value (a few per tree level).
        self._diag: Dict[Any, Any] = {}

    def _step(self, level: int) -> Tuple:
        """``(size, width, 2) / 2^level``: a cell's sides at ``level`` (exact, cached per level)."""
        st = self._steps.get(level)
        if st is None:
            st = self._steps[level] = (self.size / (1 << level), self.width / (1 << level), Rational(2, 1 << level))
        return st

    def box(self, key: PKey) -> Tuple:
        """``(x_lo, x_hi, y_lo, y_hi, chart, t_lo, t_hi, lam_lo, lam_hi)``, exact."""
        Lx, i, Ly, j, Lt, K, Ll, q = key
        step = self._step
        hx, hy, hl, ht = step(Lx)[0], step(Ly)[0], step(Ll)[1], step(Lt)[2]
        chart = K >> Lt
        kk = K - (chart << Lt)
        y0 = self._y_lo
        return (self.x0 + i * hx, self.x0 + (i + 1) * hx, y0 + j * hy, y0 + (j + 1) * hy, chart,
                -1 + kk * ht, -1 + (kk + 1) * ht, 1 + q * hl, 1 + (q + 1) * hl)

    def contains(self, key: PKey, x, y, chart: int, t, lam) -> bool:
        b = self.box(key)
        return (b[4] == chart and b[0] <= x <= b[1] and b[2] <= y <= b[3] and b[5] <= t <= b[6]
                and b[7] <= lam <= b[8])

    def touches_side(self, key: PKey) -> bool:
        """The box touches the domain's side (an extreme ``x`` or ``y`` cell)."""
        Lx, i, Ly, j = key[:4]
        return i == 0 or j == 0 or i == (1 << Lx) - 1 or j == (1 << Ly) - 1

    def _centre(self, key: PKey, box=None):
        x0, x1, y0, y1, chart, t0, t1, l0, l1 = self.box(key) if box is None else box
        tm = (t0 + t1) / 2
        m = 1 + tm * tm
        co, si = (1 - tm * tm) / m, 2 * tm / m
        if chart == 1:
            co, si = -co, -si
        # |theta - theta_m| <= 2 |t - t_m| <= t1 - t0 (theta = 2 atan t has slope at most 2).
        return ((x0 + x1) / 2, (y0 + y1) / 2, (l0 + l1) / 2, (x1 - x0) / 2, (y1 - y0) / 2, (l1 - l0) / 2,
                co, si, t1 - t0)

    def _finger(self, f: int, c) -> Tuple[bool, bool]:
        """``(missed, inside)`` for finger ``f`` (0 the fixed one, 1 the opening one): its image of
        the box crosses no edge of its polygon / its position at the box centre is inside."""
        cx, cy, lm, ax, ay, al, co, si, dth = c
        b = self.b
        # The finger's offset from the centre of mass: (0 - c) or (lambda - c_x, -c_y).
        vx = (lm if f else 0) - cx
        vy = -cy
        hx = ax + (al if f else 0)
        v2 = vx * vx + vy * vy
        h2 = hx * hx + ay * ay
        hd = self._diag.get(h2)
        if hd is None:
            hd = self._diag[h2] = sqrt_up(h2)
        # |p - b| = |offset| >= |v_m| - |h| > reach: the finger misses the polygon in the box.
        far = self.reach[f] + hd
        if v2 > far * far:
            return True, False
        lever = sqrt_up(v2) + hd
        px, py = b[0] + co * vx + si * vy, b[1] - si * vx + co * vy
        for a, e, n, e2, nlen in self.edges[f]:
            dx, dy = px - a[0], py - a[1]
            g = n[0] * dx + n[1] * dy
            rot = dth * nlen * lever
            rg = abs(co * n[0] - si * n[1]) * hx + abs(si * n[0] + co * n[1]) * ay + rot
            if abs(g) > rg:
                continue
            s = e[0] * dx + e[1] * dy
            rs = abs(co * e[0] - si * e[1]) * hx + abs(si * e[0] + co * e[1]) * ay + rot
            if s + rs < 0 or s - rs > e2:
                continue
            return False, False
        return True, inside_strict(self.polys[f], (px, py))

    def free(self, key: PKey) -> bool:
        """No pose of the closed box has a finger in the interior of its polygon."""
        c = self._centre(key)
        for f in (0, 1):
            missed, inside = self._finger(f, c)
            if not missed or inside:
                return False
        return True

    def blocked(self, key: PKey) -> bool:
        """Every pose of the closed box has a finger in the interior of its polygon.

        The finger that blocked the previous box is tried first (neighbouring walls are mostly
        blocked by the same finger): an order of exact tests, the answer is the same."""
        c = self._centre(key)
        first = self._block_hint
        for f in (first, 1 - first):
            missed, inside = self._finger(f, c)
            if missed and inside:
                self._block_hint = f
                return True
        return False

    def _heights(self, key: PKey, f: int):
        """Per vertex of polygon ``f``: a lower and an upper bound of its height over the box."""
        cx, cy, lm, ax, ay, al, co, si, dth = self._centre(key)
        for vx, vy, vlen in self.verts[f]:
            wy = cy + si * vx + co * vy
            r = dth * vlen
            yield wy - ay - r, wy + ay + r

    def cannot_hold_passed(self, key: PKey) -> bool:
        """Some vertex is at ``y >= 0`` in every pose of the box (so none is Passed).

        The vertex that settled the previous box is tried first (neighbouring boxes are mostly
        settled by the same vertex): an order of exact tests, the answer is the same."""
        bx = self.box(key)
        _, _, y0, _, _, _, _, _, _ = bx
        # Every vertex is within the reach of the centre of mass: at y >= y_lo - reach.
        if y0 - self.reach[0] >= 0 or y0 - self.reach[1] >= 0:
            return True
        _, cy, _, _, ay, _, co, si, dth = self._centre(key, bx)
        f, k = self._hold_hint
        vx, vy, vlen = self.verts[f][k]
        if cy + si * vx + co * vy - ay - dth * vlen >= 0:
            return True
        for f in (0, 1):
            for k, (vx, vy, vlen) in enumerate(self.verts[f]):
                # The lower bound of the vertex's height over the box (as _heights).
                if cy + si * vx + co * vy - ay - dth * vlen >= 0:
                    self._hold_hint = (f, k)
                    return True
        return False

    def passed(self, key: PKey) -> bool:
        """Free, and every vertex of both polygons strictly below the line in every pose."""
        if not self.free(key):
            return False
        _, _, _, y1, _, _, _, _, _ = self.box(key)
        for f in (0, 1):
            if y1 + self.reach[f] < 0:
                continue
            if not all(hi < 0 for _, hi in self._heights(key, f)):
                return False
        return True

    def adjacent(self, a: PKey, b: PKey) -> bool:
        """The closed boxes share a point (the angle periodic over both charts) and, on opposite
        sides of ``y = 0``, their shared face holds a point with ``0 < x < lambda`` (the gap)."""
        ox = _overlap(a[0], a[1], b[0], b[1])
        if ox is None or _overlap(a[2], a[3], b[2], b[3]) is None:
            return False
        ol = _overlap(a[6], a[7], b[6], b[7])
        if ol is None:
            return False
        la, lb = a[4], b[4]
        lc = max(la, lb)
        sa, sb = 1 << (lc - la), 1 << (lc - lb)
        period = 1 << (lc + 1)
        a0, a1 = a[5] * sa, (a[5] + 1) * sa
        b0, b1 = b[5] * sb, (b[5] + 1) * sb
        if not any(max(a0, b0 + s * period) <= min(a1, b1 + s * period) for s in (0, 1, -1)):
            return False
        if upper_side(a) == upper_side(b):
            return True
        # The common x-interval [A0, A1] and the common lambda-interval's top L1, exact.
        A0 = self.x0 + self.size * Rational(ox[0], 1 << ox[2])
        A1 = self.x0 + self.size * Rational(ox[1], 1 << ox[2])
        L1 = 1 + self.width * Rational(ol[1], 1 << ol[2])
        return A1 > 0 and A0 < L1


class PassageIndex:
    """The decoded tree, queried for the leaves adjacent to a leaf or holding a configuration.

    Adjacency queries descend the tree with every node's box as integer intervals on the finest
    grid of the leaves (per coordinate ``2^-M`` of the root, ``M`` the deepest level), so that
    the pruning test is a few integer comparisons; the gap rule across ``y = 0`` is decided on
    the exact rational bounds (in numpy: on integer thresholds derived from them exactly).
    ``structure`` is the tree as arrays from :func:`decode_tree_structure` (built here from
    ``leaves`` and ``splits`` when the numpy descent first needs it).
    """

    def __init__(self, leaves: Sequence[PKey], splits, boxes: "PassageBoxes", structure=None) -> None:
        self.splits = splits
        self.leaves = leaves
        self.boxes = boxes
        self.ordinal = {k: i for i, k in enumerate(leaves)}
        #: The tree as arrays (:func:`decode_tree_structure`), built on first use when not given.
        self._structure = structure
        if structure is not None:
            self.M = [int(v) for v in structure["K"][:len(leaves), 0:8:2].max(axis=0)]
        else:
            self.M = [max(k[2 * d] for k in leaves) for d in range(4)]

    def _ints(self, key: PKey) -> Tuple[int, ...]:
        out = []
        for d in range(4):
            s = 1 << (self.M[d] - key[2 * d])
            out += [key[2 * d + 1] * s, (key[2 * d + 1] + 1) * s]
        return tuple(out)

    def adjacent(self, key: PKey) -> List[int]:
        """Ordinals of the leaves adjacent to leaf ``key`` (:meth:`PassageBoxes.adjacent`'s rule)."""
        q = self._ints(key)
        period = 1 << (self.M[2] + 1)
        up = upper_side(key)
        out = []
        stack = [(r, self._ints(r)) for r in ROOTS]
        while stack:
            node, c = stack.pop()
            if c[0] > q[1] or q[0] > c[1] or c[2] > q[3] or q[2] > c[3] or c[6] > q[7] or q[6] > c[7]:
                continue
            if not (max(c[4], q[4]) <= min(c[5], q[5]) or max(c[4], q[4] + period) <= min(c[5], q[5] + period)
                    or max(c[4], q[4] - period) <= min(c[5], q[5] - period)):
                continue
            i = self.ordinal.get(node)
            if i is not None:
                if node != key and (upper_side(node) == up or self._gap(c, q)):
                    out.append(i)
                continue
            dim = self.splits[node]
            lo_k, hi_k = children(node, dim)
            m = (c[2 * dim] + c[2 * dim + 1]) // 2
            lo_c, hi_c = list(c), list(c)
            lo_c[2 * dim + 1] = m
            hi_c[2 * dim] = m
            stack.append((lo_k, tuple(lo_c)))
            stack.append((hi_k, tuple(hi_c)))
        return out

    def adjacent_pairs(self, marked_leaves: Sequence[int]) -> List[Tuple[int, int]]:
        """Every adjacent pair ``(i, j)``, ``i < j``, of leaves (ordinals) with exactly one of
        ``i``, ``j`` in ``marked_leaves``, each once, in increasing order.

        One simultaneous descent of the tree against itself, pruned to the subtrees holding a
        marked leaf and skipping pairs of subtrees that hold only marked leaves (every query
        shares its ancestors' work).  Large trees descend breadth-first in numpy
        (:meth:`_adjacent_arrays`: the same pairs of nodes visited, a level of them at once),
        small ones depth-first in Python (a small certificate is checked without numpy).

        Parameters
        ----------
        marked_leaves : sequence of int
            Leaf ordinals (the region's leaves).

        Returns
        -------
        list of (int, int)
            The pairs, :meth:`PassageBoxes.adjacent`'s rule.
        """
        if self._numpy():
            I, J = self._adjacent_arrays(marked_leaves)
            return list(zip(I.tolist(), J.tolist()))
        return self._adjacent_pairs_python(marked_leaves)

    def boundary(self, marked_leaves: Sequence[int]) -> List[Tuple[int, int]]:
        """The leaves adjacent to a marked leaf and not marked themselves.

        Parameters
        ----------
        marked_leaves : sequence of int
            Leaf ordinals (the region's leaves).

        Returns
        -------
        list of (int, int)
            ``(j, i)`` per such leaf ``j``, in increasing ``j``; ``i`` is the least marked leaf
            adjacent to it (:meth:`adjacent_pairs`' pairs, one per unmarked leaf).
        """
        if self._numpy():
            import numpy as np

            I, J = self._adjacent_arrays(marked_leaves)
            mk = np.zeros(len(self.leaves), dtype=bool)
            mk[np.asarray(marked_leaves, dtype=np.int64)] = True
            inside = mk[I]
            out, ins = np.where(inside, J, I), np.where(inside, I, J)
            o = np.lexsort((ins, out))
            out, ins = out[o], ins[o]
            first = np.ones(out.size, dtype=bool)
            first[1:] = out[1:] != out[:-1]
            return list(zip(out[first].tolist(), ins[first].tolist()))
        marked = set(marked_leaves)
        best: Dict[int, int] = {}
        for i, j in self._adjacent_pairs_python(marked_leaves):
            o, m = (j, i) if i in marked else (i, j)
            if o not in best or m < best[o]:
                best[o] = m
        return sorted(best.items())

    def _numpy(self) -> bool:
        """Whether the numpy descent applies: a large tree, every level within int64's exact range."""
        return (len(self.leaves) >= NUMPY_LEAVES and max(self.M) <= _NUMPY_MAX_LEVEL
                and self.boxes.size > 0)

    def _adjacent_pairs_python(self, marked_leaves: Sequence[int]) -> List[Tuple[int, int]]:
        """:meth:`adjacent_pairs` by a depth-first descent in Python."""
        parent: Dict[PKey, PKey] = {}
        for key, dim in self.splits.items():
            for ch in children(key, dim):
                parent[ch] = key
        marked = set()
        for i in marked_leaves:
            k = self.leaves[i]
            while k is not None and k not in marked:
                marked.add(k)
                k = parent.get(k)
        # Subtrees wholly of marked leaves: a pair of them holds no pair the caller needs.
        full = set(self.leaves[i] for i in marked_leaves)
        for key in sorted(self.splits, key=lambda k: -(k[0] + k[2] + k[4] + k[6])):
            lo, hi = children(key, self.splits[key])
            if lo in full and hi in full:
                full.add(key)
        period = 1 << (self.M[2] + 1)
        ordinal = self.ordinal
        splits = self.splits
        out: List[Tuple[int, int]] = []
        roots = [(r, self._ints(r)) for r in ROOTS]
        stack = [(roots[a], roots[b]) for a in range(4) for b in range(a, 4)]

        def halves(node, c):
            dim = splits[node]
            lo_k, hi_k = children(node, dim)
            m = (c[2 * dim] + c[2 * dim + 1]) // 2
            lo_c, hi_c = list(c), list(c)
            lo_c[2 * dim + 1] = m
            hi_c[2 * dim] = m
            return (lo_k, tuple(lo_c)), (hi_k, tuple(hi_c))

        while stack:
            A, B = stack.pop()
            ka, ca = A
            kb, cb = B
            if (ka not in marked and kb not in marked) or (ka in full and kb in full):
                continue
            if ka == kb:
                if ka in ordinal:
                    continue
                lo, hi = halves(ka, ca)
                stack += [(lo, lo), (lo, hi), (hi, hi)]
                continue
            if ca[0] > cb[1] or cb[0] > ca[1] or ca[2] > cb[3] or cb[2] > ca[3] or ca[6] > cb[7] or cb[6] > ca[7]:
                continue
            if not (max(ca[4], cb[4]) <= min(ca[5], cb[5]) or max(ca[4], cb[4] + period) <= min(ca[5], cb[5] + period)
                    or max(ca[4], cb[4] - period) <= min(ca[5], cb[5] - period)):
                continue
            ia, ib = ordinal.get(ka), ordinal.get(kb)
            if ia is not None and ib is not None:
                if upper_side(ka) == upper_side(kb) or self._gap(ca, cb):
                    out.append((ia, ib))
                continue
            if ia is None and (ib is not None or ka[0] + ka[2] + ka[4] + ka[6] <= kb[0] + kb[2] + kb[4] + kb[6]):
                lo, hi = halves(ka, ca)
                stack += [(lo, B), (hi, B)]
            else:
                lo, hi = halves(kb, cb)
                stack += [(A, lo), (A, hi)]
        mk = set(marked_leaves)
        return sorted((i, j) if i < j else (j, i) for i, j in out if (i in mk) != (j in mk))

    def _arrays(self):
        """The tree as arrays, node ``n < len(leaves)`` the leaf of ordinal ``n`` and the split
        nodes after them: ``dim`` (``-1`` a leaf), children ``lo``/``hi``, ``C`` (per node the
        box as integer intervals ``[C[:, 2d], C[:, 2d + 1]]`` on the finest grid), ``lsum`` (the
        sum of levels) and ``upper`` (:func:`upper_side`)."""
        import numpy as np

        st = self._structure
        if st is None:
            leaves, splits = self.leaves, self.splits
            n_leaf = len(leaves)
            keys = list(leaves) + list(splits)
            node = dict(zip(keys, range(len(keys))))
            n = len(keys)
            K = np.array(keys, dtype=np.int64).reshape(n, 8)
            dim = np.full(n, -1, dtype=np.int64)
            lo = np.full(n, -1, dtype=np.int64)
            hi = np.full(n, -1, dtype=np.int64)
            if splits:
                sd = np.fromiter(splits.values(), dtype=np.int64, count=len(splits))
                dim[n_leaf:] = sd
                r = np.arange(len(splits))
                ck = K[n_leaf:].copy()
                ck[r, 2 * sd] += 1
                ck[r, 2 * sd + 1] *= 2
                lo[n_leaf:] = [node[k] for k in map(tuple, ck.tolist())]
                ck[r, 2 * sd + 1] += 1
                hi[n_leaf:] = [node[k] for k in map(tuple, ck.tolist())]
            st = self._structure = {"K": K, "dim": dim, "lo": lo, "hi": hi}
        if "C" not in st:
            K = st["K"]
            C = np.empty((K.shape[0], 8), dtype=np.int64)
            for d in range(4):
                sh = np.left_shift(np.int64(1), np.int64(self.M[d]) - K[:, 2 * d])
                C[:, 2 * d] = K[:, 2 * d + 1] * sh
                C[:, 2 * d + 1] = (K[:, 2 * d + 1] + 1) * sh
            st["C"] = C
            st["lsum"] = K[:, 0] + K[:, 2] + K[:, 4] + K[:, 6]
            st["upper"] = K[:, 3] >= np.left_shift(np.int64(1), K[:, 2] - 1)
            st["roots"] = [int(np.flatnonzero((K == np.array(r)).all(axis=1))[0]) for r in ROOTS]
        return st

    def _adjacent_arrays(self, marked_leaves: Sequence[int]):
        """:meth:`adjacent_pairs` as two int64 arrays ``(I, J)``, breadth-first in numpy: the same
        descent as :meth:`_adjacent_pairs_python`, one level of node pairs at a time.

        Every test is on int64 integers of the finest grid (exact while every level is at most
        ``_NUMPY_MAX_LEVEL``: coordinates below ``2^62`` with the angle's period added); the gap
        rule across ``y = 0`` becomes integer thresholds derived exactly from the rational
        domain (:meth:`_gap_thresholds`)."""
        import numpy as np

        st = self._arrays()
        dim, lo, hi, C, lsum, upper = st["dim"], st["lo"], st["hi"], st["C"], st["lsum"], st["upper"]
        n_leaf = len(self.leaves)
        n = dim.size
        # marked: the node holds a marked leaf; full: it holds only marked leaves (bottom-up,
        # deepest split nodes first: a node's children are one level deeper).
        marked = np.zeros(n, dtype=bool)
        marked[np.asarray(marked_leaves, dtype=np.int64)] = True
        full = marked.copy()
        if n > n_leaf:
            order = n_leaf + np.argsort(-lsum[n_leaf:], kind="stable")
            cuts = np.flatnonzero(np.diff(lsum[order])) + 1
            for grp in np.split(order, cuts):
                marked[grp] = marked[lo[grp]] | marked[hi[grp]]
                full[grp] = full[lo[grp]] & full[hi[grp]]
        period = np.int64(1) << np.int64(self.M[2] + 1)
        t_above, a0_max = self._gap_thresholds()
        roots = st["roots"]
        A = np.array([roots[a] for a in range(4) for b in range(a, 4)], dtype=np.int64)
        B = np.array([roots[b] for a in range(4) for b in range(a, 4)], dtype=np.int64)
        C0, C1, C2, C3, C4, C5, C6, C7 = (np.ascontiguousarray(C[:, k]) for k in range(8))
        found_a, found_b = [], []
        while A.size:
            keep = (marked[A] | marked[B]) & ~(full[A] & full[B])
            A, B = A[keep], B[keep]
            same = A == B
            S = A[same]
            S = S[dim[S] >= 0]
            nxt_a = [lo[S], lo[S], hi[S]]
            nxt_b = [lo[S], hi[S], hi[S]]
            A, B = A[~same], B[~same]
            ok = (C0[A] <= C1[B]) & (C0[B] <= C1[A])
            A, B = A[ok], B[ok]
            ok = (C2[A] <= C3[B]) & (C2[B] <= C3[A]) & (C6[A] <= C7[B]) & (C6[B] <= C7[A])
            A, B = A[ok], B[ok]
            a4, a5, b4, b5 = C4[A], C5[A], C4[B], C5[B]
            # The angle is periodic: the intervals may also meet one period apart.
            ok = ((np.maximum(a4, b4) <= np.minimum(a5, b5))
                  | (np.maximum(a4, b4 + period) <= np.minimum(a5, b5 + period))
                  | (np.maximum(a4, b4 - period) <= np.minimum(a5, b5 - period)))
            A, B = A[ok], B[ok]
            la, lb = dim[A] < 0, dim[B] < 0
            both = la & lb
            PA, PB = A[both], B[both]
            take = (marked[PA] != marked[PB])
            PA, PB = PA[take], PB[take]
            take = upper[PA] == upper[PB]
            cross = np.flatnonzero(~take)
            if cross.size:
                XA, XB = PA[cross], PB[cross]
                a0 = np.maximum(C0[XA], C0[XB])
                a1 = np.minimum(C1[XA], C1[XB])
                l1 = np.minimum(C7[XA], C7[XB])
                take[cross] = (a1 > t_above) & (a0 <= a0_max(l1))
            found_a.append(PA[take])
            found_b.append(PB[take])
            split_a = ~la & (lb | (lsum[A] <= lsum[B]))
            split_b = ~both & ~split_a
            SA, SB = A[split_a], B[split_a]
            nxt_a += [lo[SA], hi[SA]]
            nxt_b += [SB, SB]
            SA, SB = A[split_b], B[split_b]
            nxt_a += [SA, SA]
            nxt_b += [lo[SB], hi[SB]]
            A, B = np.concatenate(nxt_a), np.concatenate(nxt_b)
        I = np.concatenate(found_a) if found_a else np.zeros(0, dtype=np.int64)
        J = np.concatenate(found_b) if found_b else np.zeros(0, dtype=np.int64)
        I, J = np.minimum(I, J), np.maximum(I, J)
        o = np.lexsort((J, I))
        return I[o], J[o]

    def _gap_thresholds(self):
        """The gap rule of :meth:`_gap` as integer thresholds on the finest grid, exact:
        ``(t_above, a0_max)`` with ``A1 > 0`` iff ``min(c1, q1) > t_above`` and ``A0 < L1`` iff
        ``max(c0, q0) <= a0_max(l1)`` for the common ``lambda``-top ``l1`` (an int64 array; one
        rational threshold per distinct value, cached).  Thresholds are clamped to
        ``[-1, 2^M_x + 1]``, which decides the same for every grid value ``0 .. 2^M_x``."""
        import numpy as np

        bx = self.boxes
        mx, ml = self.M[0], self.M[3]
        top = (1 << mx) + 1

        def clamp(v: int) -> int:
            return max(-1, min(top, v))

        # x0 + size n / 2^mx > 0  iff  n > -x0 2^mx / size  iff  n > floor(-x0 2^mx / size).
        r = -bx.x0 * (1 << mx) / bx.size
        t_above = clamp(int(r.numerator // r.denominator))
        # x0 + size a / 2^mx < 1 + width l / 2^ml  iff  a < R(l)  iff  a <= ceil(R(l)) - 1.
        base = (1 - bx.x0) * (1 << mx) / bx.size
        step = bx.width * (1 << mx) / (bx.size * (1 << ml))
        cache: Dict[int, int] = {}

        def a0_max(l1):
            u, inv = np.unique(l1, return_inverse=True)
            out = np.empty(u.size, dtype=np.int64)
            for k, lv in enumerate(u.tolist()):
                if lv not in cache:
                    v = base + step * lv
                    cache[lv] = clamp(int(-((-v.numerator) // v.denominator)) - 1)
                out[k] = cache[lv]
            return out[inv.reshape(-1)]

        return t_above, a0_max

    def _gap(self, c, q) -> bool:
        """The shared face of two closed boxes on opposite sides of ``y = 0`` holds a point with
        ``0 < x < lambda``: with ``[A0, A1]`` the common ``x``-interval and ``L1`` the common
        ``lambda``-interval's top, ``A1 > 0`` and ``A0 < L1`` (exact)."""
        bx = self.boxes
        ux, ul = Rational(1, 1 << self.M[0]), Rational(1, 1 << self.M[3])
        A0 = bx.x0 + bx.size * max(c[0], q[0]) * ux
        A1 = bx.x0 + bx.size * min(c[1], q[1]) * ux
        L1 = 1 + bx.width * min(c[7], q[7]) * ul
        return A1 > 0 and A0 < L1

    def containing(self, x, y, chart: int, t, lam) -> List[int]:
        out = []
        stack = [r for r in ROOTS if (r[5] >> r[4]) == chart]
        while stack:
            node = stack.pop()
            if not self.boxes.contains(node, x, y, chart, t, lam):
                continue
            if node in self.ordinal:
                out.append(self.ordinal[node])
            else:
                stack.extend(children(node, self.splits[node]))
        return out


def convex_lemma_hypotheses(polys, b) -> Tuple[Optional[Any], str]:
    """``(m2, "")`` when the convex lemma of ``proofs/passage.md`` sections 9 and 9.1 applies to
    the normalised-frame polygons ``polys`` (the fixed finger's first; fingers at ``(0, 0)`` and
    ``(1, 0)``) and centre of mass ``b``, ``m2`` the squared mixed width
    ``min over unit u of (h_Pa(-u) + h_Pb(u))^2`` (the squared minimum width when the two
    polygons are one); else ``(None, why)``.

    Exact rational tests: each polygon counter-clockwise and convex (every turn positive); the
    two nested (every vertex of one in the closed other); ``b`` strictly inside the inner one;
    each finger on a closed edge of its own polygon (that edge's outward normal is a normal of
    the polygon there); and either no vertex of the inner polygon below the finger line, or
    vertices of it on both sides, the fixed finger's normal pointing left, the other's right,
    and the two support lines meeting at ``X`` with ``X_y < 0``.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> sq = [(F(0), F(0)), (F(1), F(-1)), (F(2), F(0)), (F(1), F(1))]   # fingers at (0,0), (1,0)
    >>> sq = [(x - F(1, 2), y + F(1, 2)) for x, y in sq]
    >>> convex_lemma_hypotheses([sq, sq], (F(1, 2), F(1, 2)))
    (Fraction(2, 1), '')
    """
    P, Q = (list(V) for V in polys)
    if len(P) < 3 or len(Q) < 3:
        return None, "fewer than three vertices"

    def edges_of(V):
        n = len(V)
        return [(V[(j + 1) % n][0] - V[j][0], V[(j + 1) % n][1] - V[j][1]) for j in range(n)]

    def convex(V, E) -> bool:
        n = len(V)
        area2 = sum(V[j][0] * V[(j + 1) % n][1] - V[(j + 1) % n][0] * V[j][1] for j in range(n))
        return area2 > 0 and all(E[j - 1][0] * E[j][1] - E[j - 1][1] * E[j][0] > 0 for j in range(n))

    def side(V, E, p):
        # The least cross product over the edges: >= 0 for p in the closed convex polygon, > 0 inside.
        return min(E[j][0] * (p[1] - V[j][1]) - E[j][1] * (p[0] - V[j][0]) for j in range(len(V)))

    EP, EQ = edges_of(P), edges_of(Q)
    if not convex(P, EP) or not convex(Q, EQ):
        return None, "a finger's polygon is not convex (counter-clockwise, every turn positive)"
    if all(side(Q, EQ, v) >= 0 for v in P):
        inner = (P, EP)
    elif all(side(P, EP, v) >= 0 for v in Q):
        inner = (Q, EQ)
    else:
        return None, "the two fingers' polygons are not nested (neither lies in the other)"
    if not side(inner[0], inner[1], b) > 0:
        return None, "the centre of mass is not strictly inside the inner polygon"

    def normal_at(V, E, f):
        for j in range(len(V)):
            a, e = V[j], E[j]
            d = (f[0] - a[0], f[1] - a[1])
            if e[0] * d[1] - e[1] * d[0] == 0 and 0 <= e[0] * d[0] + e[1] * d[1] <= e[0] * e[0] + e[1] * e[1]:
                return (e[1], -e[0])
        return None

    na, nb = normal_at(P, EP, (0, 0)), normal_at(Q, EQ, (1, 0))
    if na is None or nb is None:
        return None, "a finger is not on its own polygon's boundary at the grasp"
    if any(v[1] < 0 for v in inner[0]):
        if not any(v[1] > 0 for v in inner[0]):
            return None, "the inner polygon lies below the finger line at the grasp"
        if not (na[0] < 0 and nb[0] > 0):
            return None, "a contact is not the outer end of its polygon's chord on the finger line"
        det = na[0] * nb[1] - na[1] * nb[0]
        if det == 0:
            return None, "the support lines at the contacts are parallel"
        if na[0] * nb[0] / det >= 0:
            return None, "the support lines at the contacts meet on or above the finger line"
    # Candidates for the minimising direction: the outward edge normals of Q (its support line
    # there is the edge's own line) and the reversed ones of P (likewise for P).  For one polygon
    # a normal and its reverse give the same width: the first family is all of them.
    m2 = None
    for V, E, O, s in ((Q, EQ, P, 1), (P, EP, Q, -1))[:1 if P == Q else 2]:
        for j in range(len(V)):
            u = (s * E[j][1], -s * E[j][0])
            own = s * (u[0] * V[j][0] + u[1] * V[j][1])
            other = max(-s * (u[0] * v[0] + u[1] * v[1]) for v in O)
            q = (own + other) ** 2 / (u[0] * u[0] + u[1] * u[1])
            m2 = q if m2 is None or q < m2 else m2
    return m2, ""


def expected_frame(x1, x2, b):
    """``(origin, d, fixed)`` of ``proofs/passage.md`` section 1, or ``None`` (a vertical finger
    line through the centre of mass: no basket side)."""
    d = (x2[0] - x1[0], x2[1] - x1[1])
    if d[0] > 0:
        return x1, d, 0
    if d[0] < 0:
        return x2, (-d[0], -d[1]), 1
    y = d[0] * (b[1] - x1[1]) - d[1] * (b[0] - x1[0])  # |d|^2 times b's y in the frame of x1
    if y > 0:
        return x1, d, 0
    if y < 0:
        return x2, (-d[0], -d[1]), 1
    return None


def _map(origin, d, z):
    n = d[0] * d[0] + d[1] * d[1]
    x, y = z[0] - origin[0], z[1] - origin[1]
    return ((d[0] * x + d[1] * y) / n, (-d[1] * x + d[0] * y) / n)


def _in_hull(points, p) -> bool:
    """Whether ``p`` lies in the closed convex hull of ``points`` (exact, monotone chain)."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return p in pts

    def cr(o, a, c):
        return (a[0] - o[0]) * (c[1] - o[1]) - (a[1] - o[1]) * (c[0] - o[0])

    lower: List[Any] = []
    for q in pts:
        while len(lower) >= 2 and cr(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    upper: List[Any] = []
    for q in reversed(pts):
        while len(upper) >= 2 and cr(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    hull = lower[:-1] + upper[:-1]
    return all(cr(hull[i], hull[(i + 1) % len(hull)], p) >= 0 for i in range(len(hull)))


class PassageClaims:
    """The ``passage`` family; see the module docstring.  Sets ``passage_result``."""

    #: ``None`` (no passage entry), else a dict: ``lam_lower``, ``lam_upper`` (or ``None``),
    #: ``closed`` (the lower bound is ``sigma1 >= sigma0``), ``mu``/``sigma1`` (claimed, or
    #: ``None``), ``unique`` (the checker's enumeration confirmed the claimed value).
    passage_result = None

    def passage(self) -> None:
        if "passage" not in self.cert:
            return
        psg = self.cert["passage"]
        if psg is None:
            # The proof ran and holds nothing (no basket side): no claim about the opening.
            self.passage_result = {"empty": True}
            return
        where = "passage"
        if not isinstance(psg, dict):
            raise _malformed("'passage' must be an object or null", where)
        method = _get(psg, "method", str, where)
        if method not in ("passage-boxes/1", "passage-convex/1"):
            raise _malformed(f"unknown method {method!r} (expected 'passage-boxes/1' or 'passage-convex/1')",
                             f"{where}.method")
        polys, b = self._passage_frame(psg, where)
        self.unknown_keys(psg, PASSAGE_KEYS if method == "passage-boxes/1" else CONVEX_KEYS, "passage.",
                          f"a {method} proof")
        if method == "passage-convex/1":
            self._passage_convex(psg, polys, b, where)
            return
        dom = _get(psg, "domain", dict, where)
        x0, size, width = (self._prat(_get(dom, k, str, f"{where}.domain"), f"{where}.domain.{k}")
                           for k in ("x0", "size", "width"))
        lam_lower = self._prat(_get(psg, "lam_lower", str, where), f"{where}.lam_lower")
        certified = _get(psg, "certified", bool, where)
        upper_t = psg.get("lam_upper", "missing")
        if upper_t == "missing":
            raise _malformed("missing key 'lam_upper'", where)
        lam_upper = None if upper_t is None else self._prat(upper_t, f"{where}.lam_upper")
        self.claim("passage.domain: positive size and width, the gap's line inside it",
                   size > 0 and width > 0 and x0 < 0 and x0 + size > 1 + width,
                   f"x0 {_text(x0)}, size {_text(size)}, width {_text(width)}")
        self.claim("passage: 1 <= lam_lower <= 1 + width", 1 <= lam_lower <= 1 + width,
                   f"lam_lower = {_text(lam_lower)}")
        if lam_upper is not None:
            self.claim("passage: lam_lower < lam_upper <= 1 + width", lam_lower < lam_upper <= 1 + width,
                       f"({_text(lam_lower)}, {_text(lam_upper)}]")
        self.claim("passage: certified only with an upper bound", not certified or lam_upper is not None,
                   "'certified' is true but 'lam_upper' is null")
        leaves, splits, structure = decode_tree_structure(_get(psg, "tree", str, where),
                                                          _get(psg, "nodes", int, where), f"{where}.tree")
        self.claim(f"passage: the box tree decodes exactly ({len(leaves)} leaves)", True)
        boxes = PassageBoxes(polys, b, (x0, size, width))
        index = PassageIndex(leaves, splits, boxes, structure)
        closed = lam_lower == 1
        region_t = psg.get("region", "missing")
        if region_t == "missing":
            raise _malformed("missing key 'region'", where)
        if closed:
            self.claim("passage.region: null at lam_lower = 1 (sigma1 >= sigma0 by definition)", region_t is None,
                       "a region is stated for the closed bound")
            region = None
        else:
            if not isinstance(region_t, str):
                raise _malformed("'region' must be a base64 string when lam_lower > 1", f"{where}.region")
            region = decode_region(region_t, len(leaves), f"{where}.region")
        res = {"lam_lower": lam_lower, "lam_upper": lam_upper, "closed": closed, "mu": None, "sigma1": None,
               "unique": False, "certified": certified,
               "budget": _get(psg, "budget", str, where, optional=True)}
        if lam_upper is None:
            for key in ("mu", "sigma1"):
                self.claim(f"passage: no {key} without an upper bound", psg.get(key) is None,
                           f"'{key}' is stated but 'lam_upper' is null")
            self.not_checked(psg, ("lift", "chain", "critical"), "passage.", "no upper bound is stated")
        else:
            # The upper bound first: a few boxes, where most forgeries are caught at once.
            self._passage_upper(boxes, index, leaves, psg, lam_upper, b, where)
        if region is not None:
            self._passage_lower(boxes, index, leaves, region, lam_lower, b)
        self.passage_result = res
        if lam_upper is not None and not certified:
            self.not_checked(psg, ("mu", "sigma1", "critical"), "passage.",
                             "'certified' is false: only the bracket is claimed")
        if lam_upper is None or not certified:
            return
        self._passage_headline(psg, res, where)

    # -- the convex lemma ---------------------------------------------------------------
    def _passage_convex(self, psg, polys, b, where) -> None:
        """``proofs/passage.md`` sections 9 and 9.1: every hypothesis of the convex lemma decided
        here, exactly, in the normalised frame; then ``mu = max(1, m^2)`` with the checker's own
        mixed width ``m`` of the fingers' polygons (over ``sigma0``; their minimum width ``w``
        when they are one)."""
        certified = _get(psg, "certified", bool, where)
        self.claim("passage.convex: the lemma states a certified value", certified, "'certified' is false")
        w2, why = convex_lemma_hypotheses(polys, b)
        self.claim("passage.convex: the fingers' polygons convex and nested, the centre of mass inside the "
                   "inner one, each finger on its own polygon's boundary, and the grasp either on the basket "
                   "side or in the support lines' wedge", w2 is not None, why)
        mu = self.num(_get(psg, "mu", str, where), f"{where}.mu")
        sigma1 = self.num(_get(psg, "sigma1", str, where), f"{where}.sigma1")
        want = w2 if w2 > 1 else Rational(1)
        self.claim("passage.convex: mu = max(1, (m/sigma0)^2), m the fingers' polygons' mixed width (the "
                   "part's minimum width for one polygon; computed here)",
                   compare(mu, want) == 0, f"stated mu = {_text(mu)}, the checker's max(1, m^2/sigma0^2) = "
                   f"{_text(want)}")
        s0 = self.sigma0_sq
        self.claim("passage: sigma1 > 0 and sigma1^2 = mu sigma0^2",
                   compare(sigma1, 0) > 0 and compare(sigma1 * sigma1, mu * s0) == 0,
                   f"sigma1 = {_text(sigma1)}, mu sigma0^2 = {_text(mu * s0)}")
        self.passage_result = {"lam_lower": None, "lam_upper": None, "closed": True, "mu": mu, "sigma1": sigma1,
                               "unique": True, "certified": True, "budget": None, "lemma": "convex"}

    # -- parsing -----------------------------------------------------------------------
    def _prat(self, text, where):
        v = self.num(text, where)
        if not isinstance(v, _MPQ):
            raise _malformed("must be rational", where)
        return v

    def _passage_frame(self, psg, where):
        """Check the stated frame against the scene; the polygons and ``b`` in the frame."""
        fr = _get(psg, "frame", dict, where)
        w = f"{where}.frame"
        org = _get(fr, "origin", list, w)
        dd = _get(fr, "d", list, w)
        if len(org) != 2 or len(dd) != 2:
            raise _malformed("'origin' and 'd' must be [x, y]", w)
        origin = (self._prat(org[0], f"{w}.origin[0]"), self._prat(org[1], f"{w}.origin[1]"))
        d = (self._prat(dd[0], f"{w}.d[0]"), self._prat(dd[1], f"{w}.d[1]"))
        fixed = _get(fr, "fixed", int, w)
        x1, x2 = self.x
        exp = expected_frame(x1, x2, self.b)
        self.claim("passage.frame: the finger line has a basket side", exp is not None,
                   "a vertical finger line through the centre of mass")
        self.claim("passage.frame: the fixed finger at the origin, the other at (1, 0), basket side up",
                   (origin, d, fixed) == exp,
                   f"stated origin {[_text(v) for v in origin]}, d {[_text(v) for v in d]}, fixed {fixed}; "
                   f"the scene gives origin {[_text(v) for v in exp[0]]}, d {[_text(v) for v in exp[1]]}, "
                   f"fixed {exp[2]}")
        self._pframe = (origin, d)
        Pa, Pb = (self.Ps[0], self.Ps[1]) if fixed == 0 else (self.Ps[1], self.Ps[0])
        polys = [[_map(origin, d, v) for v in P.vertices] for P in (Pa, Pb)]
        b = _map(origin, d, self.b)
        self.claim("passage: the centre of mass lies in the convex hull of the part (no basket-side pose is "
                   "Passed)", _in_hull(list(self.Ps[0].vertices), self.b), "it does not")
        self.claim("passage: the grasp pose is off the wall (the centre of mass is not on the finger line "
                   "outside the gap)", b[1] != 0 or 0 < b[0] < 1, f"it is at {[_text(v) for v in b]}")
        return polys, b

    # -- the lower bound ---------------------------------------------------------------
    def _passage_lower(self, boxes: PassageBoxes, index: PassageIndex, leaves, region, lam_lower, b) -> None:
        reg = [i for i, r in enumerate(region) if r]
        self.claim(f"passage.region: not empty ({len(reg)} leaves)", bool(reg), "the region is empty")
        start = index.containing(b[0], b[1], 0, Rational(0), Rational(1))
        missing = [i for i in start if not region[i]]
        self.claim("passage.region: holds every leaf containing the grasp pose at lambda = 1", bool(start) and
                   not missing, f"leaf {missing[0] if missing else '(none)'} holds it but is not in the region")
        outer = False
        for i in reg:
            key = leaves[i]
            up = upper_side(key)
            side = boxes.touches_side(key)
            self.claim_quiet(f"passage.region: leaf {i} cannot hold a Passed pose", boxes.cannot_hold_passed(key),
                             "some pose in it may have every vertex beyond the finger line")
            self.claim_quiet(f"passage.region: leaf {i} below the line does not touch the domain's side",
                             up or not side, "it does: the part could pass outside the domain there")
            outer = outer or (up and side)
        self.claim("passage.region: no leaf can hold a Passed pose, none below the line touches the domain's side",
                   True)
        walls = 0
        seen = set()
        todo: List[Tuple[int, Optional[int]]] = list(index.boundary(reg))
        if outer:
            # The region reaches the outer region (the basket side outside the domain): every
            # leaf on the domain's side above the line touches it too.
            todo += [(j, None) for j, key in enumerate(leaves) if upper_side(key) and boxes.touches_side(key)]
        for j, i in todo:
            if region[j] or j in seen:
                continue
            seen.add(j)
            key = leaves[j]
            if boxes.box(key)[7] > lam_lower:
                continue
            walls += 1
            what = f"leaf {i}" if i is not None else "the outer region"
            self.claim_quiet(f"passage.region: leaf {j} adjacent to {what} is blocked or starts above lam_lower",
                             boxes.blocked(key), "it is neither and not in the region: the region is not sealed")
        self.claim(f"passage.lower: no passage at any opening up to {_text(lam_lower)} sigma0 (the region is "
                   f"sealed; {walls} blocked walls re-decided exactly"
                   + ("; the outer region's side included)" if outer else ")"), True)

    # -- the upper bound ---------------------------------------------------------------
    def _passage_upper(self, boxes: PassageBoxes, index: PassageIndex, leaves, psg, lam_upper, b, where) -> None:
        chain, dc, dt, length = _chain_and_lift(psg, len(leaves), where, self._prat)
        self.claim("passage.lift: positive length inside chart 0", length > 0 and abs(length * dt) <= 1,
                   f"length {_text(length)}, |length dt| = {_text(abs(length * dt))}")
        # The lift is at the grasp opening, in the scene's frame: the escape's exact test.
        self._lift_free(dc, dt, length, name="passage.lift", at="at the grasp opening ")
        origin, d = self._pframe
        end_w = (self.b[0] + length * dc[0], self.b[1] + length * dc[1])
        end = _map(origin, d, end_w)
        # The frame's y is linear along the lift: same strict sign at both ends, or a start in the
        # open gap, and the lift never meets the wall.
        self.claim("passage.lift: keeps to one side of the finger line (never on the wall)",
                   (b[1] > 0 and end[1] > 0) or (b[1] < 0 and end[1] < 0) or (b[1] == 0 and 0 < b[0] < 1
                                                                              and end[1] != 0),
                   f"the centre of mass goes from y = {_text(b[1])} to y = {_text(end[1])}")
        self.claim("passage.chain: its first leaf holds the end of the lift at lambda = 1",
                   boxes.contains(leaves[chain[0]], end[0], end[1], 0, length * dt, Rational(1)),
                   f"leaf {chain[0]} does not")
        prev = None
        for i in chain:
            key = leaves[i]
            bx = boxes.box(key)
            self.claim_quiet(f"passage.chain: leaf {i} has lambda <= lam_upper", bx[8] <= lam_upper,
                             f"it reaches {_text(bx[8])} > {_text(lam_upper)}")
            self.claim_quiet(f"passage.chain: leaf {i} is free", boxes.free(key),
                             "a finger may be inside its polygon somewhere in it")
            if prev is not None:
                self.claim_quiet(f"passage.chain: leaves {prev} and {i} are adjacent",
                                 prev != i and boxes.adjacent(leaves[prev], key),
                                 "they share no point (or, across the finger line, none in the gap): "
                                 "the chain has a gap")
            prev = i
        self.claim_quiet(f"passage.chain: its last leaf {prev} is Passed", boxes.passed(leaves[prev]),
                         "not every pose in it has every vertex beyond the finger line")
        self.claim(f"passage.upper: a passage at opening {_text(lam_upper)} sigma0 (lift + {len(chain)} free "
                   "leaves to a Passed one)", True)

    # -- the exact value ---------------------------------------------------------------
    def _passage_headline(self, psg, res, where) -> None:
        lam_lower, lam_upper, closed = res["lam_lower"], res["lam_upper"], res["closed"]
        mu = self.num(_get(psg, "mu", str, where), f"{where}.mu")
        sigma1 = self.num(_get(psg, "sigma1", str, where), f"{where}.sigma1")
        s0 = self.sigma0_sq
        lo2, hi2 = lam_lower * lam_lower, lam_upper * lam_upper
        inside = (compare(mu, lo2) >= 0 if closed else compare(mu, lo2) > 0) and compare(mu, hi2) <= 0
        self.claim("passage: mu = (sigma1/sigma0)^2 lies in the proved bracket", inside,
                   f"mu = {_text(mu)} outside {'[' if closed else '('}{_text(lo2)}, {_text(hi2)}]")
        self.claim("passage: sigma1 > 0 and sigma1^2 = mu sigma0^2",
                   compare(sigma1, 0) > 0 and compare(sigma1 * sigma1, mu * s0) == 0,
                   f"sigma1 = {_text(sigma1)}, mu sigma0^2 = {_text(mu * s0)}")
        crits = _get(psg, "critical", list, where)
        if len(crits) > MAX_CRITICAL:
            raise _malformed(f"more than {MAX_CRITICAL} critical stances", f"{where}.critical")
        stated = []
        for k, cr in enumerate(crits):
            w = f"{where}.critical[{k}]"
            if not isinstance(cr, dict):
                raise _malformed("a critical stance must be an object", w)
            kind = _get(cr, "kind", str, w)
            if kind not in PASSAGE_KINDS:
                raise _malformed(f"unknown kind {kind!r} (expected one of {', '.join(PASSAGE_KINDS)})", w)
            feats = _get(cr, "features", list, w)
            if len(feats) != 2 or not all(f is None or (isinstance(f, list) and len(f) == 2 and f[0] in
                                                        ("edge", "vertex") and isinstance(f[1], int)
                                                        and not isinstance(f[1], bool)) for f in feats):
                raise _malformed("'features' must be two ['edge'|'vertex', index] or null", w)
            stated.append((kind, tuple(tuple(f) if f is not None else None for f in feats)))
        self.claim("passage: the opening is stated with its critical stance(s) (none for sigma1 = sigma0)",
                   bool(stated) == (compare(mu, 1) != 0), "'critical' is empty" if not stated else
                   "stances are stated for sigma1 = sigma0")
        # The checker's own enumeration (proofs/escape_critical_values.md section 4): the
        # bracket holds exactly one candidate value, the claimed one.
        found = passage_values(self.Ps, self.b, s0, lo2, hi2, closed)
        values: List[Any] = []
        for v in sorted((c.mu for c in found), key=OrderKey):
            if not values or compare(v, values[-1]) != 0:
                values.append(v)
        listed = "; ".join(c.describe() for c in found[:12]) or "none"
        self.claim("passage: the bracket holds exactly one candidate opening and it is the claimed one",
                   len(values) == 1 and compare(values[0], mu) == 0,
                   f"the checker's enumeration finds {len(values)} value(s) in "
                   f"{'[' if closed else '('}{_text(lo2)}, {_text(hi2)}]: {listed}")
        for kind, feats in stated:
            ok = any(c.kind == kind and c.features == feats and compare(c.mu, mu) == 0 for c in found)
            self.claim(f"passage: the critical stance {kind} {list(feats)} is a candidate at mu", ok,
                       "the checker's enumeration has no such candidate at that value")
        res["mu"], res["sigma1"], res["unique"] = mu, sigma1, True
