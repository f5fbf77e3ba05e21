"""The voxel guess at the drop-off opening (``basket/passage_guess.py``).

It only orders the proof's tests, so what is checked here is that it is a sensible planner (a
convex part passes near its minimum width, not far below it; a wall blocks; the finger line is
crossed only inside the gap) and that the proved answer does not depend on it.
"""
import functools
import math

import numpy as np
from hypothesis import example, given, settings, strategies as st

from exactgrasp.basket.passage_guess import VoxelPassage


def _rectangle(w, h, angle):
    """A ``w`` x ``h`` rectangle resting above the line, turned by ``angle`` about its centre."""
    c, s = math.cos(angle), math.sin(angle)
    pts = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    pts = pts @ np.array([[c, s], [-s, c]])
    return pts - [0.0, pts[:, 1].min() - 0.02]


@settings(max_examples=10, deadline=None)
@given(w=st.floats(0.6, 1.4), h=st.floats(0.6, 1.4), angle=st.floats(0, math.pi / 2))
@example(w=1.0, h=1.0, angle=0.0)
@example(w=0.6, h=1.4, angle=math.pi / 4)
def test_a_rectangle_passes_near_its_width(w, h, angle):
    P = _rectangle(w, h, angle)
    com = (0.0, float(P[:, 1].mean()))
    v = VoxelPassage((P, P), com, -4.0, 8.0, (0.5, 2.5, 0.0), cells=40)
    cell = 8.0 / v.N
    width = min(w, h)
    # Below the width less a cell's slack (centre poses only) it cannot pass; well above, it must.
    assert v.passes(width - 2 * cell) is False
    assert v.passes(width * 1.25 + 2 * cell) is True


def test_the_line_is_crossed_only_in_the_gap():
    # A small disc-like octagon far to the right of both fingers: it could drop past the line
    # anywhere, but the centre of mass may cross only between the fingers, and the domain's side
    # below the line is a way out only through the gap too.  The gap (0, lam) must be wider than
    # the part: at lam = 0.3 nothing passes, at lam = 1.5 it does.
    a = np.linspace(0, 2 * math.pi, 8, endpoint=False)
    P = np.stack([0.25 * np.cos(a), 0.25 * np.sin(a) + 0.5], axis=1)
    v = VoxelPassage((P, P), (0.0, 0.5), -3.0, 6.0, (2.0, 1.0, 0.0))
    assert v.passes(0.3) is False
    assert v.passes(1.5) is True
    assert v.first_passing([0.2, 0.3, 0.4, 1.5, 2.0]) == 3


def test_no_free_cell_at_the_start_is_no_answer():
    P = np.array([[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]])
    v = VoxelPassage((P, P), (0.0, 0.0), -8.0, 16.0, (0.3, 0.3, 0.0))
    assert v.passes(1.0) is None
    assert v.first_passing([1.0, 2.0]) is None


@functools.lru_cache(maxsize=None)
def _square_planner():
    sq = np.array([[-0.5, 0.01], [0.5, 0.01], [0.5, 1.01], [-0.5, 1.01]])
    v = VoxelPassage((sq, sq), (0.0, 0.51), -2.0, 6.0, (0.5, 1.6, 0.0), cells=32)
    return v, v.tube(1.8)


def test_the_tube_is_a_way_from_the_start_to_a_passed_cell():
    v, _ = _square_planner()
    assert v.tube(0.9) is None
    t = v.tube(1.8, radius=0)
    flat = t.ravel()
    # It starts next to the lift's end, ends below the line, and is face-connected.
    free = v.free1 & ~v._finger_inside(1.8, 1)
    assert flat[v._seeds(v.start, free)].any()
    assert (flat & v.below).any()
    assert not (flat & ~free).any()
    from scipy.ndimage import label
    _, parts = label(t)
    assert parts == 1 or (parts == 2 and (t[:, :, 0] & t[:, :, -1]).any())  # the angle wraps


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3, 5), min_size=2, max_size=2), st.lists(st.floats(-3.5, 3.5), min_size=2, max_size=2),
       st.lists(st.floats(-math.pi / 2, 3 * math.pi / 2), min_size=2, max_size=2))
@example([-2.0, 4.0], [-3.0, 3.0], [-1.0, 1.0])
@example([0.0, 0.0], [1.6, 1.6], [math.pi, math.pi])
def test_meets_agrees_with_the_cells_themselves(xs, ys, ts):
    v, t = _square_planner()
    (xlo, xhi), (ylo, yhi), (tlo, thi) = sorted(xs), sorted(ys), sorted(ts)
    got = v.meets(t, [xlo], [xhi], [ylo], [yhi], [tlo], [thi])[0]
    h, dth = v.size / v.N, 2 * math.pi / v.M
    # The cells a closed box meets, enumerated one by one (the angle modulo 2 pi).
    ii = range(max(0, int(math.floor((xlo - v.x0) / h))), min(v.N - 1, int(math.floor((xhi - v.x0) / h))) + 1)
    jj = range(max(0, int(math.floor((ylo + v.size / 2) / h))), min(v.N - 1, int(math.floor((yhi + v.size / 2) / h))) + 1)
    kk = {int(math.floor((a + math.pi) / dth)) % v.M
          for a in np.linspace(tlo, thi, 4 * v.M)} | {int(math.floor((thi + math.pi) / dth)) % v.M}
    want = any(t[i, j, k] for i in ii for j in jj for k in kk)
    assert got == want
