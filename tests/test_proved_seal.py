"""The lower seal of the proved escape (``basket/proved.py`` ``_Search.seal``) and its tube.

On a large subdivision a seal round searches the tube of the last round's leaks first
(``_Search._seal_tube``) on a graph of the tube's own nodes (``_Search._local_graph``).  These
tests pin what that must not change: the tube's searches are those of the whole graph
restricted to the tube (the same order and predecessors), a seal is proved only by a search of
the whole subdivision (a tube that holds no leak proves nothing), and proofs made with the tube
on every subdivision give the same exact values and verified certificates as without it.
The searches' cut (boxes a round will split, left out of its next searches), which boxes a leak
has split (``_Search._leak_cuts``) and the thin-wall boxes' split coordinate only order the
work: they are pinned on what they promise, and the top grasp's box count on what they save.
"""
from __future__ import annotations

import json
import math
import os

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.sparse.csgraph import breadth_first_order

from exactgrasp import depth, load_scene
from exactgrasp.api import problem_of
from exactgrasp.basket import proved
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Rational
from exactgrasp.verify import verify

EX = os.path.join(os.path.dirname(__file__), "..", "examples")


def _problem(name):
    return problem_of(load_scene(os.path.join(EX, f"{name}.json")))


def _search(name, splits, seed):
    """A search on ``name`` with a uniform start and ``splits`` rounds of random splits."""
    s = proved._Search(_problem(name), deadline=math.inf, max_boxes=10 ** 7)
    s.uniform(2)
    rng = np.random.default_rng(seed)
    for _ in range(splits):
        leaves = s.tree.leaves()
        s.tree.split(rng.choice(leaves, max(1, len(leaves) // 5), replace=False).tolist())
    return s


@settings(max_examples=12, deadline=None)
@given(name=st.sampled_from(["diamond", "hexagon", "cup"]), splits=st.integers(0, 3),
       seed=st.integers(0, 2 ** 32 - 1), share=st.sampled_from([0.05, 0.3, 1.0]))
def test_the_tube_graph_searches_as_the_whole_graph_restricted_to_the_tube(name, splits, seed, share):
    s = _search(name, splits, seed)
    t = s.tree
    n = t.n
    level = Rational(1, 2) + s.U0
    rng = np.random.default_rng(seed + 1)
    leaves = t.leaves()
    pick = rng.choice(leaves, max(1, int(share * len(leaves))), replace=False)
    tube = np.unique(np.concatenate([pick, np.asarray(s.starts(), dtype=np.int64)]))
    eligible = s._lower_eligible(level)
    mask = np.zeros(n, dtype=bool)
    mask[tube] = True
    mask &= eligible
    src = np.unique(np.asarray([i for i in s.starts() if mask[i]], dtype=np.int64))
    order, pred = breadth_first_order(s._graph(mask, extra=src), n, directed=True, return_predecessors=True)
    ids = tube[eligible[tube]]
    G, local = s._local_graph(ids)
    N = len(ids)
    order2, pred2 = breadth_first_order(G, N, directed=True, return_predecessors=True)
    assert order2[0] == N and order[0] == n
    assert ids[order2[1:]].tolist() == order[1:].tolist()
    back = np.where(pred2[order2[1:]] == N, n, ids[np.minimum(pred2[order2[1:]], N - 1)])
    assert back.tolist() == pred[order[1:]].tolist()
    assert (local[ids] == np.arange(N)).all() and (np.delete(local, ids) == -1).all()
    # The leaks of both searches are the same boxes.
    ways = s._ways(order, pred, n, t.lower_target[:n], 4)
    ways2 = [ids[np.asarray(w)].tolist() for w in s._ways(order2, pred2, N, t.lower_target[ids], 4)]
    assert ways == ways2


@pytest.mark.parametrize("name", ["diamond", "hexagon"])
def test_a_tube_without_leaks_proves_no_seal(name, monkeypatch):
    # The tube searched after every round holds only the grasp boxes: it never has a leak, so
    # every seal must come from a search of the whole subdivision.  Above the escape level the
    # seal never holds; below it, it holds and the whole flood is closed.
    monkeypatch.setattr(proved, "BRANCH_FROM", 0)
    monkeypatch.setattr(proved._Search, "_seal_tube", lambda self, ways, before: np.asarray(self.starts()))
    r = depth(load_scene(os.path.join(EX, f"{name}.json")))
    assert r.escape.certified
    lo, hi = r.escape.lower, r.escape.upper
    s = proved._Search(_problem(name), deadline=math.inf, max_boxes=10 ** 6)
    s.uniform(3)
    assert s.seal(hi + 1, rounds=40) is not True
    s = proved._Search(_problem(name), deadline=math.inf, max_boxes=10 ** 6)
    s.uniform(3)
    assert s.seal(lo, rounds=400) is True
    assert s.lower_path(lo) is None


@pytest.mark.parametrize("name", ["diamond", "hexagon", "notched-block"])
def test_the_tube_on_every_subdivision_proves_the_same_depth(name, monkeypatch):
    # The tube normally starts at BRANCH_FROM boxes, beyond these examples: forced on from the
    # first round it changes which boxes are split, never the proved value, and the certificate
    # (its lower region found by a search of everything) verifies.
    base = depth(load_scene(os.path.join(EX, f"{name}.json")))
    monkeypatch.setattr(proved, "BRANCH_FROM", 0)
    s = problem_of(load_scene(os.path.join(EX, f"{name}.json")))
    r = depth(s)
    assert base.escape.certified and r.escape.certified
    assert r.depth == base.depth
    rep = verify(json.loads(json.dumps(depth_certificate(s, r))))
    assert rep.ok and rep.verdict == "verified", rep.failure


def test_a_long_seal_searches_tubes_not_the_whole_subdivision(monkeypatch):
    # The point of the tube: most rounds of a seal that needs many search the tube of the last
    # leaks, not the whole subdivision (on main every round built the whole graph).
    monkeypatch.setattr(proved, "BRANCH_FROM", 0)
    calls = {"whole": 0, "tube": 0}
    graph, local = proved._Search._graph, proved._Search._local_graph

    def whole(self, mask, weight=None, extra=None):
        calls["whole"] += extra is not None
        return graph(self, mask, weight, extra)

    def tube(self, ids):
        calls["tube"] += 1
        return local(self, ids)

    monkeypatch.setattr(proved._Search, "_graph", whole)
    monkeypatch.setattr(proved._Search, "_local_graph", tube)
    s = proved._Search(_problem("hexagon"), deadline=math.inf, max_boxes=10 ** 6)
    s.uniform(3)
    r = depth(load_scene(os.path.join(EX, "hexagon.json")))
    calls["whole"] = calls["tube"] = 0
    assert s.seal(r.escape.lower, rounds=400) is True
    assert calls["tube"] > calls["whole"], calls


@pytest.mark.slow
def test_the_convex_32_top_grasp_of_select_is_proved():
    # select's top grasp of the symmetric convex-32 part (the fingers 0.15 % short of the part's
    # width): a seal of about 200 rounds at one level, 900 before the tube (50 s of CPU, beyond
    # select's share of its time box); 151 327 boxes with the tube (benchmarks/README.md, *The
    # escape seal's tube*), under 110 000 since the seal leaves the far side of the wall alone
    # (*Issue 16: the convex-32 top grasp*).
    path = os.path.join(os.path.dirname(__file__), "..", "benchmarks", "proved-top-convex-32.json")
    s = problem_of(load_scene(path))
    r = depth(s, budget_seconds=120, max_boxes=400_000)
    assert r.escape.certified and not r.caged
    assert (r.escape.lower - r.h0, r.escape.upper - r.h0) == (Rational(5, 64), Rational(737, 2048))
    assert r.escape.boxes < 110_000, r.escape.boxes
    rep = verify(json.loads(json.dumps(depth_certificate(s, r))))
    assert rep.ok and rep.verdict == "verified", rep.failure


@settings(max_examples=12, deadline=None)
@given(name=st.sampled_from(["diamond", "hexagon", "cup"]), splits=st.integers(0, 3),
       seed=st.integers(0, 2 ** 32 - 1), share=st.sampled_from([0.02, 0.1, 0.4]))
def test_a_cut_search_visits_the_rest_as_a_search_without_the_cut_boxes(name, splits, seed, share):
    # _cut sends the arcs out of the cut boxes to the (visited) source: every other box is then
    # reached in the same order, through the same predecessor, as when the cut boxes are left
    # out of the graph; the cut ones are reached at most as dead ends.
    s = _search(name, splits, seed)
    t = s.tree
    n = t.n
    eligible = s._lower_eligible(Rational(1, 2) + s.U0)
    src = np.unique(np.asarray([i for i in s.starts() if eligible[i]], dtype=np.int64))
    rng = np.random.default_rng(seed + 7)
    cand = np.flatnonzero(eligible)
    drop = rng.choice(cand, max(1, int(share * len(cand))), replace=False)
    G = s._graph(eligible, extra=src)
    cut = np.zeros(n + 1, dtype=bool)
    proved._Search._cut(G, drop[: len(drop) // 2], cut, n)
    proved._Search._cut(G, drop, cut, n)
    order, pred = breadth_first_order(G, n, directed=True, return_predecessors=True)
    kept = eligible.copy()
    kept[drop] = False
    order2, pred2 = breadth_first_order(s._graph(kept, extra=src[kept[src]]), n, directed=True,
                                        return_predecessors=True)
    rest = order[~cut[order]]
    assert rest.tolist() == order2.tolist()
    assert pred[rest[1:]].tolist() == pred2[order2[1:]].tolist()
    assert not np.isin(pred[order[1:]], drop).any()


def test_a_branch_splits_a_free_target_only_when_nothing_before_it_is():
    # _leak_cuts: a way from the grasp splits every box that needs it, free lower targets too;
    # a branch of the search tree leaves those out when an unresolved box lies before them (on
    # itself, or on the way it leaves before it leaves), and is judged on its own otherwise.
    s = proved._Search(_problem("diamond"), deadline=math.inf, max_boxes=10 ** 6)
    s.uniform(3)
    t = s.tree
    level = Rational(1, 2) + s.U0
    lv = float(level)
    needs = s._needs_mask(level, True)
    ids = np.flatnonzero(t.alive[:t.n])
    target = ids[needs[ids] & (t.cls[ids] == proved.FREE) & (t.cyhi[ids] <= lv)]
    hard = ids[needs[ids] & (t.cls[ids] == proved.MIXED)]
    plain = ids[~needs[ids]]
    assert len(target) >= 5 and len(hard) >= 3 and len(plain) >= 4
    a, b, c, d, e = target[:5].tolist()
    h, h2, h3 = hard[:3].tolist()
    p1, p2, p3, p4 = plain[:4].tolist()
    assert s._leak_cuts([[p1, p2, a]], [-1], level, needs) == [[a]]
    assert s._leak_cuts([[p1, h, p2, a]], [-1], level, needs) == [[h, a]]
    # Branches: from p2 (beyond h) to b; from p1 (before h) through h2 to c; from p1 to a free
    # target alone; from p4 (beyond h2 on the third way) through h3 to e.
    cuts = s._leak_cuts([[p1, h, p2, a], [p3, b], [h2, p4, c], [d], [h3, e]],
                        [-1, p2, p1, p1, p4], level, needs)
    assert cuts == [[h, a], [], [h2], [d], [h3]]


def _leak_cuts_one_way_at_a_time(s, ways, joins, level, needs):
    """``_Search._leak_cuts`` as a loop over the ways, one mask of the boxes behind an
    unresolved one (the plain statement of the rule)."""
    t = s.tree
    lv = float(level)
    out = []
    behind = np.zeros(t.n + 1, dtype=bool)
    for w, j in zip(ways, joins):
        ids = np.asarray(w, dtype=np.int64)
        prior = j >= 0 and bool(behind[j])
        need = needs[ids]
        hard = need & ~((t.cls[ids] == proved.FREE) & (t.cyhi[ids] <= lv))
        out.append(ids[hard if j >= 0 and (prior or hard.any()) else need].tolist())
        if prior:
            behind[ids] = True
        elif hard.any():
            behind[ids[int(np.argmax(hard)):]] = True
    return out


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), k=st.integers(1, 16))
def test_the_leak_cuts_of_all_ways_at_once_are_those_of_one_way_at_a_time(seed, k):
    s = proved._Search(_problem("diamond"), deadline=math.inf, max_boxes=10 ** 6)
    s.uniform(3)
    t = s.tree
    level = Rational(1, 2) + s.U0
    needs = s._needs_mask(level, True)
    # k disjoint ways; each after the first leaves an earlier way's box (or the grasp).
    rng = np.random.default_rng(seed)
    ids = np.flatnonzero(t.alive[:t.n])
    lv = float(level)
    free_below = (t.cls[ids] == proved.FREE) & (t.cyhi[ids] <= lv)
    # Boxes of the three kinds the rule tells apart, mostly boxes that need nothing (so that
    # branches leave ways before, at and after their unresolved boxes).
    pools = [rng.permutation(ids[~needs[ids]]), rng.permutation(ids[needs[ids] & free_below]),
             rng.permutation(ids[needs[ids] & ~free_below])]
    taken = [0, 0, 0]
    ways = []
    for _ in range(k):
        w = []
        for kind in rng.choice(3, int(rng.integers(1, 6)), p=[0.7, 0.15, 0.15]).tolist():
            if taken[kind] >= len(pools[kind]):
                kind = 2
            w.append(int(pools[kind][taken[kind]]))
            taken[kind] += 1
        ways.append(w)
    joins = [-1]
    for i in range(1, k):
        before = [x for w in ways[:i] for x in w]
        joins.append(-1 if rng.random() < 0.1 else int(rng.choice(before)))
    assert s._leak_cuts(ways, joins, level, needs) == _leak_cuts_one_way_at_a_time(s, ways, joins, level, needs)


@settings(max_examples=12, deadline=None)
@given(name=st.sampled_from(["diamond", "hexagon", "cup"]), splits=st.integers(0, 3),
       seed=st.integers(0, 2 ** 32 - 1))
def test_the_seal_tube_is_the_ways_the_new_boxes_and_their_neighbours(name, splits, seed):
    s = _search(name, splits, seed)
    t = s.tree
    rng = np.random.default_rng(seed)
    ways = [rng.choice(t.leaves(), int(rng.integers(1, 30)), replace=False).tolist() for _ in range(3)]
    before = t.n
    t.split(rng.choice(t.leaves(), 20, replace=False).tolist())
    old = np.unique(np.concatenate([np.asarray(w) for w in ways]))
    new = np.arange(before, t.n)
    new = new[t.alive[new]]
    want = np.unique(np.concatenate([old[t.alive[old]], new, np.asarray(s.starts()),
                                     np.unique(t.neighbours(new))]))
    assert np.array_equal(s._seal_tube(ways, before), want)


def test_the_pair_test_steers_the_split_of_the_wall_boxes_it_leaves_undecided(monkeypatch):
    # On the thin wall of select's convex-32 top grasp (the fingers 0.15 % short of the part's
    # width) a box with both fingers governed and their depths summing positive is decided by
    # the pair test once the right half-width is small: its hint is the largest term of that
    # bound (mostly the rotation's, where the per-finger contributions pick a translation).
    from exactgrasp.basket.boxes import MIXED, T, BoxTree

    path = os.path.join(os.path.dirname(__file__), "..", "benchmarks", "proved-top-convex-32.json")
    search = proved._Search(problem_of(load_scene(path)), deadline=math.inf, max_boxes=10 ** 6)
    search.uniform(3)
    search.seal(Rational(5, 64) + search.U0, rounds=20)
    tree = search.tree
    seen = []
    pair = BoxTree._pair_blocked

    def record(self, *a):
        out = pair(self, *a)
        seen.append(out)
        return out

    monkeypatch.setattr(BoxTree, "_pair_blocked", record)
    ids = tree.leaves()
    k = np.stack([tree.Lx[ids], tree.I[ids], tree.Ly[ids], tree.J[ids], tree.Lt[ids], tree.K[ids]], axis=1)
    seen.clear()
    cls, _, _, _, _, hint, _ = tree._classify(*(k[:, c] for c in range(6)))
    assert (cls == tree.cls[ids]).all() and (hint == tree.hint[ids]).all()
    (_, near, terms), = seen
    und = cls[near] == MIXED
    assert und.sum() >= 10
    assert (hint[near[und]] == np.argmax(terms[und], axis=1)).all()
    assert (hint[near[und]] == T).any()
