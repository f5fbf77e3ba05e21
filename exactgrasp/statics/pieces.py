"""A layout's stance pieces stored compactly: a sequence of :class:`StancePiece` made on access.

The pieces are those of paper section II (Lemmas II.1 and II.2; :mod:`exactgrasp.statics.layout`).

A star-shaped part has of order ``n^2`` equilibrium pieces (3.6 million at 2048 edges); as
Python objects -- a dataclass, nested tuples, an ``mpq`` per coordinate and multiplier --
they take about 1.2 KiB each.  :class:`PieceTable` keeps per piece a few bytes of codes and
indices in flat arrays, and its exact numbers (rationals) as ``gmpy2`` binary strings in one
byte buffer, a number shared by consecutive pieces (a piece and its mirror image, the
multipliers at a piece's two ends) stored once.  Indexing or iterating it rebuilds the
:class:`StancePiece` objects with the same exact values; anything the encoding does not
cover (a number that is not a rational, an unusual contact) is kept as the object itself.

Examples
--------
>>> from exactgrasp.numbers import Rational as Q
>>> from exactgrasp.mechanics.kinds import StanceKind
>>> from exactgrasp.mechanics.stability import Stability
>>> p = StancePiece(StanceKind.VERTEX_EDGE, (("vertex", 2), ("edge", 5)), ((2, Q(0)), (5, Q(1, 3))),
...                 ((2, Q(0)), (5, Q(2, 3))), Stability.BASKET, (Q(1), Q(2), Q(3)))
>>> t = PieceTable(); t.append(p); t.append(p.mirrored())
>>> len(t), t[0] == p, t[1] == p.mirrored(), t[-1].kind
(2, True, True, <StanceKind.EDGE_VERTEX: 'edge-vertex'>)
"""
from __future__ import annotations

from array import array
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Optional, Tuple

import gmpy2

from ..mechanics.kinds import StanceKind
from ..mechanics.stability import Stability

__all__ = ["StancePiece", "PieceTable"]

_MPQ = type(gmpy2.mpq(0))


@dataclass(frozen=True)
class StancePiece:
    """One connected piece of equilibrium stances in contact space.

    Attributes
    ----------
    kind : StanceKind
        ``edge-edge``, ``vertex-edge``, ``edge-vertex``, ``vertex-vertex`` or ``degenerate``.
    features : tuple
        ``(("edge", j) | ("vertex", i), ...)`` for finger 1 and finger 2.
    start, end : tuple
        Exact endpoints ``((edge1, u1), (edge2, u2))``; equal for a point piece.
    stability : Stability
        ``basket``, ``unstable`` or ``degenerate``.
    multipliers : tuple
        Contact multipliers on the non-unit inward normals at ``start`` (vertex
        contacts contribute two, one per adjacent normal).
    region : tuple
        For degenerate 2-D sets, the polygon ``[(u1, u2), ...]`` (rectangle coordinates).
    """

    kind: StanceKind
    features: Tuple[Tuple[str, int], Tuple[str, int]]
    start: Tuple[Tuple[int, Any], Tuple[int, Any]]
    end: Tuple[Tuple[int, Any], Tuple[int, Any]]
    stability: Stability
    multipliers: Tuple[Any, ...] = ()
    region: Tuple[Tuple[Any, Any], ...] = ()
    end_multipliers: Tuple[Any, ...] = ()

    def mirrored(self) -> "StancePiece":
        return StancePiece(self.kind.mirrored(), (self.features[1], self.features[0]),
                           (self.start[1], self.start[0]), (self.end[1], self.end[0]), self.stability,
                           _swap_multipliers(self), tuple((b, a) for a, b in self.region),
                           _swap_multipliers(self, end=True))


def _swap_multipliers(p: StancePiece, end: bool = False) -> Tuple[Any, ...]:
    lam = p.end_multipliers if end else p.multipliers
    if not lam:
        return lam
    n1 = 2 if p.features[0][0] == "vertex" else 1
    return tuple(lam[n1:]) + tuple(lam[:n1])


_KINDS = list(StanceKind)
_KIND_CODE = {k: i for i, k in enumerate(_KINDS)}
_STABS = list(Stability)
_STAB_CODE = {s: i for i, s in enumerate(_STABS)}
_FEATURE = ("edge", "vertex")
_FEATURE_CODE = {"edge": 0, "vertex": 1}
_SAME = 255       # end_multipliers is the multipliers tuple itself (the common case)
_OBJECT = 254     # the piece is kept as an object (the encoding does not cover it)

_ZERO, _ONE = gmpy2.mpq(0), gmpy2.mpq(1)


class PieceTable(Sequence):
    """The pieces of a layout, compactly (see the module docstring); append-only.

    Supports ``len``, indexing (``int`` and slices), iteration, ``==`` with any sequence of
    pieces, pickling, and the summaries a report needs without rebuilding pieces:
    :meth:`stability_counts`, :meth:`indices_with`.
    """

    def __init__(self, pieces=()) -> None:
        self._kind = array("B")
        self._stab = array("B")
        self._feat = array("B")      # bit 0: finger 1 at a vertex, bit 1: finger 2 at a vertex
        self._f1 = array("i")
        self._f2 = array("i")
        self._nm = array("B")        # number of multipliers (or _OBJECT)
        self._nem = array("B")       # number of end multipliers (or _SAME)
        self._nreg = array("I")      # region vertices (0 for a segment)
        self._at = array("q")        # first reference of the piece in _refs
        self._refs = array("i")      # number references: >= 0 a pool entry, < 0 an object
        self._pool = bytearray()
        self._pool_at = array("q", [0])
        self._objects: List[Any] = []
        self._recent: Dict[int, Tuple[Any, int]] = {}
        for p in pieces:
            self.append(p)

    # -- numbers -------------------------------------------------------------------------
    def _ref(self, x: Any) -> int:
        got = self._recent.get(id(x))
        if got is not None and got[0] is x:
            return got[1]
        if type(x) is _MPQ:
            if not x:
                return 0
            if x == 1:
                return 1
            else:
                self._pool += gmpy2.to_binary(x)
                self._pool_at.append(len(self._pool))
                r = len(self._pool_at)  # entry len - 2, and pool references start at 2
        else:
            self._objects.append(x)
            r = -len(self._objects)
        if len(self._recent) > 64:
            self._recent.clear()  # a piece shares numbers with its neighbours only
        self._recent[id(x)] = (x, r)
        return r

    def _num(self, r: int) -> Any:
        if r < 0:
            return self._objects[-r - 1]
        if r < 2:
            return _ZERO if r == 0 else _ONE
        i = r - 2
        return gmpy2.from_binary(bytes(self._pool[self._pool_at[i]:self._pool_at[i + 1]]))

    # -- building ------------------------------------------------------------------------
    def append(self, p: StancePiece) -> None:
        """Add a piece (encoded now; the object is not kept unless the encoding does not fit it)."""
        (k1, x1), (k2, x2) = p.features
        start, end, mult, emult = p.start, p.end, p.multipliers, p.end_multipliers
        fits = (start[0][0] == x1 and end[0][0] == x1 and start[1][0] == x2 and end[1][0] == x2
                and k1 in _FEATURE_CODE and k2 in _FEATURE_CODE and p.kind in _KIND_CODE
                and p.stability in _STAB_CODE and len(mult) < _OBJECT and len(emult) < _OBJECT)
        refs = self._refs
        self._at.append(len(refs))
        if not fits:
            self._kind.append(0)
            self._stab.append(0)
            self._feat.append(0)
            self._f1.append(-1)
            self._f2.append(-1)
            self._nm.append(_OBJECT)
            self._nem.append(0)
            self._nreg.append(0)
            self._objects.append(p)
            refs.append(-len(self._objects))
            return
        self._kind.append(_KIND_CODE[p.kind])
        self._stab.append(_STAB_CODE[p.stability])
        self._feat.append(_FEATURE_CODE[k1] | (_FEATURE_CODE[k2] << 1))
        self._f1.append(x1)
        self._f2.append(x2)
        ref = self._ref
        r0, r1 = ref(start[0][1]), ref(start[1][1])
        if end is start:
            refs.extend((r0, r1, r0, r1))
        else:
            refs.extend((r0, r1, ref(end[0][1]), ref(end[1][1])))
        self._nm.append(len(mult))
        refs.extend([ref(x) for x in mult])
        if emult is mult or _equal_rationals(emult, mult):
            self._nem.append(_SAME)
        else:
            self._nem.append(len(emult))
            refs.extend([ref(x) for x in emult])
        self._nreg.append(len(p.region))
        for a, b in p.region:
            refs.append(ref(a))
            refs.append(ref(b))

    def extend(self, pieces) -> None:
        for p in pieces:
            self.append(p)

    # -- reading -------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._at)

    def _piece(self, i: int) -> StancePiece:
        at = self._at[i]
        nm = self._nm[i]
        if nm == _OBJECT:
            return self._objects[-self._refs[at] - 1]
        num = self._num
        refs = self._refs
        feat = self._feat[i]
        x1, x2 = self._f1[i], self._f2[i]
        features = ((_FEATURE[feat & 1], x1), (_FEATURE[feat >> 1], x2))
        r = refs[at:at + 4]
        start = ((x1, num(r[0])), (x2, num(r[1])))
        if r[2] == r[0] and r[3] == r[1]:
            end = start
        else:
            end = ((x1, num(r[2])), (x2, num(r[3])))
        pos = at + 4
        mult = tuple(num(refs[pos + m]) for m in range(nm))
        pos += nm
        nem = self._nem[i]
        if nem == _SAME:
            emult = mult
        else:
            emult = tuple(num(refs[pos + m]) for m in range(nem))
            pos += nem
        nreg = self._nreg[i]
        region = tuple((num(refs[pos + 2 * m]), num(refs[pos + 2 * m + 1])) for m in range(nreg))
        return StancePiece(_KINDS[self._kind[i]], features, start, end, _STABS[self._stab[i]], mult, region, emult)

    def number(self, ref: int) -> Any:
        """The number stored under reference ``ref`` (see :meth:`encoded`)."""
        return self._num(ref)

    def raw(self, ref: int) -> Optional[bytes]:
        """The stored bytes of the rational under reference ``ref`` (``gmpy2.to_binary`` of it:
        equal bytes are equal numbers, so a writer can recognise a number it has formatted
        before without decoding it), or ``None`` for a reference outside the byte buffer (the
        rationals 0 and 1 and numbers kept as objects: :meth:`number` gives those).

        Examples
        --------
        >>> import gmpy2
        >>> from exactgrasp.numbers import Rational as Q
        >>> t = PieceTable([StancePiece(StanceKind.EDGE_EDGE, (("edge", 0), ("edge", 1)), ((0, Q(1, 3)), (1, Q(0))),
        ...                             ((0, Q(1, 3)), (1, Q(0))), Stability.UNSTABLE, (Q(1, 3), Q(1)))])
        >>> (_, _, _, (s1, s2, _, _), (m1, m2)), = t.encoded()
        >>> t.raw(s1) is not None and gmpy2.from_binary(t.raw(s1)) == Q(1, 3), t.raw(s2), t.raw(m2)
        (True, None, None)
        """
        if ref < 2:
            return None
        at = self._pool_at
        return bytes(self._pool[at[ref - 2]:at[ref - 1]])

    def encoded(self) -> Iterator[Any]:
        """The pieces in order without rebuilding them, for writers that convert numbers once.

        Each item is either a :class:`StancePiece` (a piece kept as an object, or one with a
        region) or a tuple ``(kind, stability, features, (s1, s2, e1, e2), multipliers)``
        whose numbers are *references*: equal references are equal numbers, and
        :meth:`number` gives the value (references 0 and 1 are the rationals 0 and 1).
        """
        refs, kinds, stabs, feature = self._refs, _KINDS, _STABS, _FEATURE
        # The columns side by side (a writer walks hundreds of thousands of pieces).
        columns = zip(self._nm, self._nreg, self._at, self._feat, self._kind, self._stab, self._f1, self._f2)
        for i, (nm, nreg, at, feat, kind, stab, x1, x2) in enumerate(columns):
            if nm == _OBJECT or nreg:
                yield self._piece(i)
                continue
            yield (kinds[kind], stabs[stab], ((feature[feat & 1], x1), (feature[feat >> 1], x2)),
                   tuple(refs[at:at + 4]), tuple(refs[at + 4:at + 4 + nm]))

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self._piece(j) for j in range(*i.indices(len(self)))]
        n = len(self)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError("piece index out of range")
        return self._piece(i)

    def __iter__(self) -> Iterator[StancePiece]:
        for i in range(len(self)):
            yield self._piece(i)

    def __eq__(self, other) -> bool:
        if not isinstance(other, Sequence):
            return NotImplemented
        return len(self) == len(other) and all(a == b for a, b in zip(self, other))

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"PieceTable({len(self)} pieces)"

    # -- summaries -----------------------------------------------------------------------
    def stability_counts(self) -> Dict[str, int]:
        """``{stability: number of pieces}`` in order of first appearance (no piece rebuilt)."""
        out: Dict[str, int] = {}
        objects = [i for i in range(len(self)) if self._nm[i] == _OBJECT]
        if not objects:
            for code in self._stab:
                s = _STABS[code]
                out[s] = out.get(s, 0) + 1
            return out
        for p in self:
            out[p.stability] = out.get(p.stability, 0) + 1
        return out

    def indices_with(self, stability=None, features=None) -> List[int]:
        """Indices of the pieces with the given stability and/or features (pieces rebuilt only
        where the compact codes cannot tell)."""
        out = []
        sc = _STAB_CODE.get(stability) if stability is not None else None
        if features is not None:
            (k1, x1), (k2, x2) = features
            fc = _FEATURE_CODE.get(k1, -1) | (_FEATURE_CODE.get(k2, -1) << 1)
        for i in range(len(self)):
            if self._nm[i] == _OBJECT:
                p = self._piece(i)
                if (stability is None or p.stability == stability) and (features is None or p.features == features):
                    out.append(i)
                continue
            if sc is not None and self._stab[i] != sc:
                continue
            if stability is not None and sc is None:
                continue
            if features is not None and (self._feat[i] != fc or self._f1[i] != x1 or self._f2[i] != x2):
                continue
            out.append(i)
        return out

    def nbytes(self) -> int:
        """Bytes held by the compact arrays and the number buffer (objects kept aside not counted)."""
        arrays = (self._kind, self._stab, self._feat, self._f1, self._f2, self._nm, self._nem, self._nreg,
                  self._at, self._refs, self._pool_at)
        return sum(a.itemsize * len(a) for a in arrays) + len(self._pool)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_recent"] = {}
        return state


def _equal_rationals(a, b) -> bool:
    return len(a) == len(b) and all(type(x) is _MPQ and type(y) is _MPQ and x == y for x, y in zip(a, b))
