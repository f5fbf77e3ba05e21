"""The passage checker's adjacency enumeration and tree decoding against brute force.

``PassageIndex.adjacent_pairs`` / ``boundary`` (verify/passage.py) must list exactly the pairs
of leaves, one in the region and one not, that :meth:`PassageBoxes.adjacent` calls adjacent
(the closed boxes meet, the angle periodic over both charts, and across ``y = 0`` only through
the gap ``0 < x < lambda``).  Both descents -- numpy (large trees) and Python (small or deep
ones) -- are compared with every pair of leaves tested by that rule on seeded random trees,
with domains whose grid lines fall on ``x = 0`` and on ``x = lambda`` (the gap's ends decided
exactly) and trees shallow in the angle (pairs meeting only across the chart seam).  The numpy
decoder of the tree must give the escape's sequential decoder's answer, and refuse (leave to
it) every malformed tree.
"""
from __future__ import annotations

import base64
import random
from fractions import Fraction as F

import pytest

import exactgrasp.verify.passage as vp
from exactgrasp.errors import InvalidCertificateError
from exactgrasp.verify.escape import decode_split_codes
from exactgrasp.verify.passage import ROOTS, PassageBoxes, PassageIndex, children, upper_side

#: ``(x0, size, width)``: the first two put grid lines on ``x = 0`` and on ``x = lambda``'s grid
#: values (the gap's open ends); the last is generic.
DOMAINS = [(F(-1), F(4), F(1)), (F(-1), F(4), F(2)), (F(-1, 2), F(2), F(1, 2)), (F(-1, 3), F(7, 3), F(5, 7))]
_TRI = [(F(0), F(0)), (F(1), F(0)), (F(0), F(1))]


def random_tree(rng, leaves_max, p_split=0.8, dims=(0, 1, 2, 3), weights=(3, 3, 1, 2), depth_max=12):
    """``(leaves, splits)`` in the decoder's preorder: a random k-d tree over the four roots."""
    leaves, splits = [], {}
    count = 4
    stack = list(ROOTS[::-1])
    while stack:
        key = stack.pop()
        depth = key[0] + key[2] + key[4] + key[6]
        if count < leaves_max and depth < depth_max and rng.random() < p_split:
            d = rng.choices(dims, weights)[0]
            splits[key] = d
            lo, hi = children(key, d)
            stack += [hi, lo]
            count += 1
        else:
            leaves.append(key)
    return leaves, splits


def encode(leaves, splits, extra=()):
    """``(tree, nodes)`` as a certificate states them (3-bit codes in preorder, base64), with
    the codes ``extra`` appended."""
    codes = []
    stack = list(ROOTS[::-1])
    while stack:
        key = stack.pop()
        if key in splits:
            codes.append(splits[key] + 1)
            lo, hi = children(key, splits[key])
            stack += [hi, lo]
        else:
            codes.append(0)
    codes += extra
    n = len(codes)
    total = (3 * n + 7) // 8 * 8
    bits = 0
    for c in codes:
        bits = bits << 3 | c
    bits <<= total - 3 * n
    return base64.b64encode(bits.to_bytes(total // 8, "big")).decode("ascii"), n


def brute_pairs(boxes, leaves, marked):
    """Every pair ``i < j`` with exactly one marked, tested by the exact rule."""
    mk = set(marked)
    return [(i, j) for i in range(len(leaves)) for j in range(i + 1, len(leaves))
            if (i in mk) != (j in mk) and boxes.adjacent(leaves[i], leaves[j])]


def brute_boundary(pairs, marked):
    mk = set(marked)
    best = {}
    for i, j in pairs:
        o, m = (j, i) if i in mk else (i, j)
        best[o] = min(best.get(o, m), m)
    return sorted(best.items())


def _seam(a, b) -> bool:
    """The angle intervals of two leaves meet only one period apart (across the chart seam)."""
    lc = max(a[4], b[4])
    a0, a1 = a[5] << (lc - a[4]), (a[5] + 1) << (lc - a[4])
    b0, b1 = b[5] << (lc - b[4]), (b[5] + 1) << (lc - b[4])
    return not max(a0, b0) <= min(a1, b1)


def _both_paths(monkeypatch, leaves, splits, boxes, marked):
    """(python pairs, numpy pairs, numpy pairs from the numpy decoder's arrays, boundaries)."""
    py = PassageIndex(leaves, splits, boxes)
    assert not py._numpy()
    out_py = py.adjacent_pairs(marked)
    bd_py = py.boundary(marked)
    with monkeypatch.context() as m:
        m.setattr(vp, "NUMPY_LEAVES", 1)
        npx = PassageIndex(leaves, splits, boxes)
        assert npx._numpy()
        out_np = npx.adjacent_pairs(marked)
        bd_np = npx.boundary(marked)
        tree, nodes = encode(leaves, splits)
        l2, s2, st = vp.decode_tree_structure(tree, nodes, "t")
        assert st is not None and l2 == leaves and s2 == splits
        out_st = PassageIndex(l2, s2, boxes, st).adjacent_pairs(marked)
    return out_py, out_np, out_st, bd_py, bd_np


@pytest.mark.parametrize("seed", range(24))
def test_adjacent_pairs_are_the_brute_force_pairs(seed, monkeypatch):
    rng = random.Random(seed)
    leaves, splits = random_tree(rng, rng.choice([12, 40, 90]), depth_max=rng.choice([6, 9, 12]))
    boxes = PassageBoxes([_TRI, _TRI], (F(1, 3), F(1, 3)), DOMAINS[seed % len(DOMAINS)])
    marked = sorted(rng.sample(range(len(leaves)), rng.randint(1, max(1, len(leaves) // 2))))
    want = brute_pairs(boxes, leaves, marked)
    out_py, out_np, out_st, bd_py, bd_np = _both_paths(monkeypatch, leaves, splits, boxes, marked)
    assert out_py == want
    assert out_np == want
    assert out_st == want
    assert bd_py == bd_np == brute_boundary(want, marked)


def test_the_random_trees_reach_the_seam_and_both_sides_of_the_gap():
    """The corpus above holds pairs adjacent only across the chart seam, and pairs across
    ``y = 0`` both inside the gap (adjacent) and outside it (not), on grid lines at its ends."""
    seam = gap_in = gap_out = 0
    for seed in range(24):
        rng = random.Random(seed)
        leaves, splits = random_tree(rng, rng.choice([12, 40, 90]), depth_max=rng.choice([6, 9, 12]))
        boxes = PassageBoxes([_TRI, _TRI], (F(1, 3), F(1, 3)), DOMAINS[seed % len(DOMAINS)])
        for i, a in enumerate(leaves):
            for b in leaves[i + 1:]:
                if not boxes.adjacent(a, b):
                    touching = vp._overlap(a[0], a[1], b[0], b[1]) and vp._overlap(a[2], a[3], b[2], b[3]) \
                        and vp._overlap(a[6], a[7], b[6], b[7]) and not _seam(a, b)
                    gap_out += bool(touching and upper_side(a) != upper_side(b))
                    continue
                seam += _seam(a, b)
                gap_in += upper_side(a) != upper_side(b)
    assert seam > 0 and gap_in > 0 and gap_out > 0, (seam, gap_in, gap_out)


def test_a_dropped_pair_is_seen(monkeypatch):
    """The comparison is sharp: the numpy enumeration with one pair dropped differs from the
    brute force (so does the boundary, when that pair was the leaf's only marked neighbour)."""
    rng = random.Random(7)
    leaves, splits = random_tree(rng, 60)
    boxes = PassageBoxes([_TRI, _TRI], (F(1, 3), F(1, 3)), DOMAINS[0])
    marked = sorted(rng.sample(range(len(leaves)), len(leaves) // 3))
    want = brute_pairs(boxes, leaves, marked)
    real = PassageIndex._adjacent_arrays

    def drop_one(self, mk):
        I, J = real(self, mk)
        return I[1:], J[1:]

    monkeypatch.setattr(vp, "NUMPY_LEAVES", 1)
    idx = PassageIndex(leaves, splits, boxes)
    assert idx.adjacent_pairs(marked) == want
    monkeypatch.setattr(PassageIndex, "_adjacent_arrays", drop_one)
    assert idx.adjacent_pairs(marked) != want


def test_deep_trees_take_the_python_descent(monkeypatch):
    """Levels beyond int64's exact range: the numpy decoder leaves the tree to the sequential
    one and the enumeration runs in Python, with the same pairs."""
    monkeypatch.setattr(vp, "NUMPY_LEAVES", 1)
    leaves, splits = [], {}
    stack = list(ROOTS[::-1])
    while stack:
        key = stack.pop()
        # One path down x to level 62 near the gap's start, the rest left whole.
        if key[0] < 62 and key[2:] == (1, 1, 0, 0, 0, 0) and key[1] == (1 << key[0]) // 4:
            splits[key] = 0
            lo, hi = children(key, 0)
            stack += [hi, lo]
        else:
            leaves.append(key)
    tree, nodes = encode(leaves, splits)
    assert vp._decode_tree_numpy(tree, nodes) is None
    l2, s2, st = vp.decode_tree_structure(tree, nodes, "t")
    assert (l2, s2, st) == (leaves, splits, None)
    boxes = PassageBoxes([_TRI, _TRI], (F(1, 3), F(1, 3)), DOMAINS[0])
    idx = PassageIndex(leaves, splits, boxes)
    assert not idx._numpy()
    marked = [i for i, k in enumerate(leaves) if k[3] == 1][::2]
    assert idx.adjacent_pairs(marked) == brute_pairs(boxes, leaves, marked)


def _decode_outcome(fn, *args):
    try:
        return "ok", fn(*args)
    except InvalidCertificateError as exc:
        return "malformed", str(exc)


def _reference(tree, nodes):
    return decode_split_codes(tree, nodes, "t", 3, 4, ROOTS, children)


@pytest.mark.parametrize("seed", range(6))
def test_the_numpy_decoder_is_the_sequential_one(seed, monkeypatch):
    monkeypatch.setattr(vp, "NUMPY_LEAVES", 1)
    rng = random.Random(100 + seed)
    leaves, splits = random_tree(rng, 300, depth_max=16)
    tree, nodes = encode(leaves, splits)
    fast = vp._decode_tree_numpy(tree, nodes)
    assert fast is not None and fast[0] == leaves and fast[1] == splits
    assert list(fast[1]) == list(splits)  # the split nodes in preorder, as the reference's
    st = fast[2]
    K = [tuple(r) for r in st["K"].tolist()]
    assert K == leaves + list(splits)
    for n, (d, lo, hi) in enumerate(zip(st["dim"].tolist(), st["lo"].tolist(), st["hi"].tolist())):
        if n < len(leaves):
            assert (d, lo, hi) == (-1, -1, -1)
        else:
            assert splits[K[n]] == d and (K[lo], K[hi]) == children(K[n], d)
    # Tampered trees: the same verdict and message as the sequential decoder's.
    raw = base64.b64decode(tree)

    def b64(b):
        return base64.b64encode(bytes(b)).decode("ascii")

    cases = [(tree, nodes + 1), (tree, nodes - 1), (tree[: len(tree) // 2], nodes), ("!!", nodes),
             (b64(b"\xff" * len(raw)), nodes), (b64(raw + b"\x00"), nodes)]
    # Codes after the last root's subtree whose +1/-1 steps cancel: the stack empties early.
    cases += [encode(leaves, splits, (1, 0)), encode(leaves, splits, (2, 0, 0, 0))]
    if (3 * nodes) % 8:
        cases.append((b64(raw[:-1] + bytes([raw[-1] | 1])), nodes))  # a padding bit set
    for k in range(12):
        bit = rng.randrange(3 * nodes)
        flipped = bytearray(raw)
        flipped[bit // 8] ^= 0x80 >> (bit % 8)
        cases.append((b64(flipped), nodes))
    for t, n in cases:
        want = _decode_outcome(_reference, t, n)
        got = _decode_outcome(lambda a, b: vp.decode_tree_structure(a, b, "t")[:2], t, n)
        assert got == want, (t, n)


@pytest.mark.parametrize("count", [4095, 4096, 5003])
def test_the_region_mask_decodes_as_the_escape_mask(count, monkeypatch):
    from exactgrasp.verify.escape import decode_mask

    rng = random.Random(count)
    mask = [rng.random() < 0.3 for _ in range(count)]
    total = (count + 7) // 8 * 8
    bits = int("".join("1" if m else "0" for m in mask), 2) << (total - count)
    raw = bits.to_bytes(total // 8, "big")

    def b64(b):
        return base64.b64encode(bytes(b)).decode("ascii")

    cases = [b64(raw), b64(raw[:-1]), b64(raw + b"\x00"), "!!", b64(raw)[:-4]]
    if count % 8:
        cases.append(b64(raw[:-1] + bytes([raw[-1] | 1])))  # a padding bit set
    for data in cases:
        assert _decode_outcome(vp.decode_region, data, count, "r") == _decode_outcome(decode_mask, data, count, "r")
    assert vp.decode_region(cases[0], count, "r") == mask


def test_the_box_predicates_do_not_depend_on_the_order_of_the_boxes():
    """``blocked`` and ``cannot_hold_passed`` try first where the previous box was settled: the
    answers must be those of the plain exact tests, in any order of the boxes."""
    from exactgrasp import load_scene
    from exactgrasp.api import problem_of
    from exactgrasp.verify.passage import _map, expected_frame

    s = problem_of(load_scene({"vertices": [["3", "-2"], ["14", "-2"], ["14", "8"], ["9", "8"], ["8", "3"],
                                            ["7", "8"], ["3", "8"]], "fingers": [["8", "3"], ["235/28", "-2"]]}))
    x1, x2 = (F(8), F(3)), (F(235, 28), F(-2))
    origin, d, fixed = expected_frame(x1, x2, s.center_of_mass)
    P = [[_map(origin, d, v) for v in poly.vertices] for poly in s.polygons]
    polys = [P[0], P[1]] if fixed == 0 else [P[1], P[0]]
    b = _map(origin, d, s.center_of_mass)
    dom = (F(-3, 2), F(4), F(2))
    rng = random.Random(3)
    # Boxes of a few levels (not a tree: each box is tested on its own), small enough to be blocked.
    leaves = []
    for _ in range(1500):
        Lx, Ly, Lt, Ll = rng.randint(5, 9), rng.randint(5, 9), rng.randint(3, 7), rng.randint(1, 4)
        leaves.append((Lx, rng.randrange(1 << Lx), Ly, rng.randrange(1 << Ly), Lt, rng.randrange(2 << Lt), Ll,
                       rng.randrange(1 << Ll)))

    def plain(bx, key):
        c = bx._centre(key)
        blocked = any(m and i for m, i in (bx._finger(f, c) for f in (0, 1)))
        y = bx.box(key)[2]
        hold = any(y - bx.reach[f] >= 0 or any(lo >= 0 for lo, _ in bx._heights(key, f)) for f in (0, 1))
        return blocked, hold

    ref = PassageBoxes(polys, b, dom)
    want = [plain(ref, k) for k in leaves]
    assert any(w[0] for w in want) and not all(w[0] for w in want)
    assert any(w[1] for w in want) and not all(w[1] for w in want)
    for order in (list(range(len(leaves))), list(range(len(leaves)))[::-1], rng.sample(range(len(leaves)), len(leaves))):
        bx = PassageBoxes(polys, b, dom)
        got = {i: (bx.blocked(leaves[i]), bx.cannot_hold_passed(leaves[i])) for i in order}
        assert [got[i] for i in range(len(leaves))] == want


def test_a_box_that_holds_only_passed_poses_can_hold_one():
    """``cannot_hold_passed`` bounds the vertices' heights from the box's lowest centre of mass
    ``y_lo``: a box far right of the fingers (``x_hi`` beyond the reach) and wholly below the
    line is Passed, so it can hold a Passed pose (an ``x`` bound in place of ``y_lo`` said not)."""
    boxes = PassageBoxes([_TRI, _TRI], (F(1, 3), F(1, 3)), (F(-1), F(8), F(1)))  # x in [-1, 7], y in [-4, 4]
    key = (3, 7, 3, 0, 0, 0, 0, 0)  # x in [6, 7], y in [-4, -3], chart 0, lambda in [1, 2]
    assert boxes.box(key)[1] - boxes.reach[0] >= 0 and boxes.box(key)[3] + boxes.reach[0] < 0
    assert boxes.passed(key)
    assert not boxes.cannot_hold_passed(key)
    above = (3, 7, 3, 7, 0, 0, 0, 0)  # y in [3, 4]: every vertex above the line
    assert boxes.cannot_hold_passed(above) and not boxes.passed(above)
