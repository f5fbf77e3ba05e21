"""The compact piece table: every piece read back is the piece stored, exactly."""
from __future__ import annotations

import pickle
from collections import Counter

from hypothesis import given, settings, strategies as st

from exactgrasp import layout, load_scene
from exactgrasp.mechanics.kinds import StanceKind
from exactgrasp.mechanics.stability import Stability
from exactgrasp.numbers import Quadratic, Rational as Q
from exactgrasp.statics.pieces import PieceTable, StancePiece
from exactgrasp.testing import any_polygons, polygons_with_horizontal_edges, scenes


def _fields(p):
    return (p.kind, p.features, p.start, p.end, p.stability, p.multipliers, p.region, p.end_multipliers)


@settings(max_examples=30)
@given(scenes(st.one_of(any_polygons(), polygons_with_horizontal_edges())))
def test_layout_pieces_round_trip(data):
    L = layout(load_scene(data))
    pieces = list(L.pieces)
    t = PieceTable(pieces)
    assert len(t) == len(pieces)
    assert [_fields(p) for p in t] == [_fields(p) for p in pieces]
    assert t == pieces and t[-1:] == pieces[-1:] and (not pieces or t[0] == pieces[0])
    assert t.stability_counts() == dict(Counter(p.stability for p in pieces))
    for s in ("basket", "unstable", "degenerate"):
        assert t.indices_with(stability=s) == [i for i, p in enumerate(pieces) if p.stability == s]
    if pieces:
        f = pieces[len(pieces) // 2].features
        assert t.indices_with(features=f) == [i for i, p in enumerate(pieces) if p.features == f]
    back = pickle.loads(pickle.dumps(t))
    assert [_fields(p) for p in back] == [_fields(p) for p in pieces]


def test_what_the_encoding_does_not_cover_is_kept_as_objects():
    irr = Quadratic(Q(1, 3), Q(1, 7), 2)
    odd = [
        StancePiece(StanceKind.EDGE_EDGE, (("edge", 1), ("edge", 4)), ((1, irr), (4, Q(1, 2))),
                    ((1, Q(1)), (4, Q(0))), Stability.UNSTABLE, (Q(2), irr)),
        # a contact whose edge is not its feature's index
        StancePiece(StanceKind.VERTEX_EDGE, (("vertex", 3), ("edge", 0)), ((2, Q(1)), (0, Q(1, 5))),
                    ((2, Q(1)), (0, Q(2, 5))), Stability.BASKET, (Q(1), Q(1), Q(1))),
        StancePiece(StanceKind.DEGENERATE, (("edge", 0), ("edge", 2)), ((0, Q(0)), (2, Q(0))),
                    ((0, Q(1)), (2, Q(1))), Stability.DEGENERATE,
                    region=((Q(0), Q(0)), (Q(1), Q(0)), (Q(1, 2), Q(1)))),
    ]
    t = PieceTable(odd)
    assert [_fields(p) for p in t] == [_fields(p) for p in odd]
    assert t.stability_counts() == {"unstable": 1, "basket": 1, "degenerate": 1}


def test_far_smaller_than_objects(bench_scene):
    L = layout(load_scene(bench_scene("star-generic-32")))
    assert isinstance(L.pieces, PieceTable)
    assert L.pieces.nbytes() < 200 * len(L.pieces)


@settings(max_examples=20)
@given(scenes(st.one_of(any_polygons(), polygons_with_horizontal_edges())))
def test_raw_bytes_name_the_numbers(data):
    """A reference's stored bytes decode to its number, and equal bytes are equal numbers (a
    writer keys the numbers it has formatted by them); references outside the buffer have none."""
    import gmpy2

    t = PieceTable(layout(load_scene(data)).pieces)
    refs = {r for item in t.encoded() if isinstance(item, tuple) for r in item[3] + item[4]}
    by_bytes = {}
    for r in refs:
        b = t.raw(r)
        if r < 2:  # 0 and 1, or an object
            assert b is None and (r < 0 or t.number(r) == r)
            continue
        assert b is not None and gmpy2.from_binary(b) == t.number(r)
        assert by_bytes.setdefault(b, t.number(r)) == t.number(r)
    assert len({t.number(r) for r in refs if r >= 2}) == len(by_bytes)


def test_raw_bytes_of_objects_and_of_zero_and_one():
    import gmpy2

    t = PieceTable()
    p = StancePiece(StanceKind.EDGE_EDGE, (("edge", 0), ("edge", 1)), ((0, Q(0)), (1, Q(1, 2))),
                    ((0, Quadratic(Q(1, 3), Q(1, 5), 2)), (1, Q(1))), Stability.UNSTABLE, (Q(1), Q(3, 4)))
    t.append(p)
    (_, _, _, (s1, s2, e1, e2), mult), = t.encoded()
    assert (t.raw(s1), t.raw(e2), t.raw(mult[0])) == (None, None, None)  # 0, 1, 1
    assert t.raw(e1) is None and t.number(e1) == Quadratic(Q(1, 3), Q(1, 5), 2)  # an object
    assert gmpy2.from_binary(t.raw(s2)) == Q(1, 2) and gmpy2.from_binary(t.raw(mult[1])) == Q(3, 4)
