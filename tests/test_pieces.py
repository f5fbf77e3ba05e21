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
