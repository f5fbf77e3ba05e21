"""The leaves' adjacency of the box trees (exactgrasp.basket.boxes.Adjacency) against brute force.

The searches of the proved escape and drop-off read the adjacency incrementally (rows per
box, stale arcs filtered, rows relaid and the pool repacked as it fills).  After many random
splits the live edges must be exactly the pairs of leaves whose closed boxes share a point,
decided here independently on the exact rational bounds of every pair (with the chart seam
and, for the passage tree, the gap rule of ``proofs/passage.md``).  A tiny pool forces
relayouts and repacks on every few splits.
"""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from exactgrasp import load_scene, problem_of
from exactgrasp.basket import boxes
from exactgrasp.basket.boxes import Adjacency, BoxTree, PassageDomain, PassageTree
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.numbers import Rational

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}


def _meet(a0, a1, b0, b1):
    return max(a0, b0) <= min(a1, b1)


def _box_touch(ba, bb) -> bool:
    """Closed boxes ``(x0, x1, y0, y1, chart, t0, t1)`` share a point (charts glued at t = +-1)."""
    if not (_meet(ba[0], ba[1], bb[0], bb[1]) and _meet(ba[2], ba[3], bb[2], bb[3])):
        return False
    if ba[4] == bb[4]:
        return _meet(ba[5], ba[6], bb[5], bb[6])
    # Chart c at t = 1 is chart 1 - c at t = -1.
    return (ba[6] == 1 and bb[5] == -1) or (bb[6] == 1 and ba[5] == -1)


def _passage_touch(ba, bb) -> bool:
    """Passage boxes ``(x0, x1, y0, y1, chart, t0, t1, l0, l1)``: closed boxes sharing a point;
    on opposite sides of y = 0 only through a shared face point with 0 < x < lambda."""
    if not (_box_touch(ba[:7], bb[:7]) and _meet(ba[7], ba[8], bb[7], bb[8])):
        return False
    if (ba[2] >= 0) != (bb[2] >= 0):
        x0, x1 = max(ba[0], bb[0]), min(ba[1], bb[1])
        return x1 > 0 and x0 < min(ba[8], bb[8])
    return True


def _check(tree, touch):
    leaves = tree.leaves().tolist()
    bounds = {i: tree.bounds(tree.key(i)) for i in leaves}
    want = {(a, b) for a, b in itertools.combinations(leaves, 2) if touch(bounds[a], bounds[b])}
    u, v = tree.edges()
    got = [(min(a, b), max(a, b)) for a, b in zip(u.tolist(), v.tolist())]
    assert len(got) == len(set(got)), "an edge listed twice"
    assert set(got) == want
    # The neighbour rows and the searches' compressed rows agree with the edge list.
    ids = np.asarray(leaves[::7], dtype=np.int64)
    nb = tree.neighbours(ids)
    expect = sorted(b for a in ids.tolist() for e in want for b in e if a in e and b != a)
    assert sorted(nb.tolist()) == expect
    mask = np.zeros(tree.n, dtype=bool)
    mask[leaves[::2]] = True
    indptr, cols = tree.graph(mask)
    arcs = {(r, int(c)) for r in range(tree.n) for c in cols[indptr[r]:indptr[r + 1]]}
    assert arcs == {p for a, b in want if mask[a] and mask[b] for p in ((a, b), (b, a))}


def _check_points(tree, rng):
    """``leaves_containing`` (a descent through the split rows) against a scan of every leaf's
    exact closed box, at the centres and corners of random leaves (points on shared faces)."""
    leaves = tree.leaves().tolist()
    bounds = {i: tree.bounds(tree.key(i)) for i in leaves}
    for i in rng.choice(leaves, size=min(12, len(leaves)), replace=False).tolist():
        b = bounds[i]
        pairs = [(b[0], b[1]), (b[2], b[3]), (b[5], b[6])] + ([(b[7], b[8])] if len(b) == 9 else [])
        for pick in ((0.5, 0.5, 0.5, 0.5), (0, 1, 0, 1), (1, 0, 1, 0)):
            pt = [lo_ + (hi_ - lo_) * Rational(f) for (lo_, hi_), f in zip(pairs, pick)]
            x, y, t = pt[0], pt[1], pt[2]
            if len(b) == 9:
                got = tree.leaves_containing(x, y, b[4], t, pt[3])
                want = [j for j, c in bounds.items() if c[0] <= x <= c[1] and c[2] <= y <= c[3] and c[4] == b[4]
                        and c[5] <= t <= c[6] and c[7] <= pt[3] <= c[8]]
            else:
                got = tree.leaves_containing(x, y, b[4], t)
                want = [j for j, c in bounds.items() if c[0] <= x <= c[1] and c[2] <= y <= c[3] and c[4] == b[4]
                        and c[5] <= t <= c[6]]
            assert sorted(got) == sorted(want)


def _tiny_pool(tree):
    """Swap in an adjacency with a tiny pool (every few splits relays rows and repacks)."""
    u, v = tree.edges()
    tree.adj = Adjacency(pool=16)
    tree.adj.add(u, v, tree.alive)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_box_tree_adjacency_is_the_closed_boxes_sharing_a_point(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    if seed == 2:
        # Batches larger than a chunk are halved chunk after chunk: the same leaves and edges.
        monkeypatch.setattr(boxes, "HALVE_CHUNK", 3)
    if seed == 1:
        # Rows read a few arcs' slice at a time (relayouts, repacks, the searches' graphs).
        monkeypatch.setattr(boxes, "CSR_CHUNK", 7)
    tree = BoxTree(problem_of(load_scene(DIAMOND)))
    _tiny_pool(tree)
    tree.uniform(1)
    for _ in range(20):
        leaves = tree.leaves()
        # Splits concentrated near one leaf's neighbourhood too: high-degree rows.
        pick = rng.choice(leaves, size=max(1, len(leaves) // 12), replace=False)
        near = tree.neighbours(pick[:1])
        ids = np.unique(np.concatenate([pick, near[:8]]))
        tree.split(ids, rng.integers(0, 3, len(ids)))
    _check(tree, _box_touch)
    _check_points(tree, rng)


@pytest.mark.parametrize("seed", [0, 1])
def test_passage_tree_adjacency_keeps_the_gap_rule(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    if seed == 1:
        monkeypatch.setattr(boxes, "HALVE_CHUNK", 5)
        monkeypatch.setattr(boxes, "CSR_CHUNK", 11)
    P = Polygon.from_vertices([(-1, 1), (1, 1), (1, 3), (-1, 3)])
    tree = PassageTree((P, P), (Rational(0), Rational(2)), PassageDomain.of(Rational(2), Rational(3)))
    _tiny_pool(tree)
    for _ in range(22):
        leaves = tree.leaves()
        pick = rng.choice(leaves, size=max(1, len(leaves) // 8), replace=False)
        tree.split(pick, rng.integers(0, 4, len(pick)))
    _check(tree, _passage_touch)
    _check_points(tree, rng)
