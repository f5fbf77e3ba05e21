"""``plot escape`` / :mod:`exactgrasp.plots.escape`: the certified escape path drawn.

The poses drawn must be poses the proof certifies: each is checked here to be collision free
by an independent float test (the part's polygon at the pose, strict point-in-polygon of each
finger with a margin), and the heights along the chain never exceed the certified upper bound.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from exactgrasp import depth, load_scene  # noqa: E402
from exactgrasp.api import problem_of  # noqa: E402
from exactgrasp.cli import main  # noqa: E402
from exactgrasp.plots import plot_escape  # noqa: E402
from exactgrasp.plots.escape import escape_poses  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"
DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}


def _image(path):
    import matplotlib.image as mpimg

    return mpimg.imread(str(path))[..., :3]


def _pixels(img, hex_colour: str, tol: float = 0.08) -> int:
    rgb = np.array([int(hex_colour[i:i + 2], 16) / 255 for i in (1, 3, 5)])
    return int((np.abs(img - rgb).max(axis=-1) < tol).sum())


def _depth_inside(V: np.ndarray, p) -> float:
    """Signed distance of ``p`` into the polygon ``V`` (positive: strictly inside)."""
    n = len(V)
    inside = False
    best = math.inf
    for i in range(n):
        a, b = V[i], V[(i + 1) % n]
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > p[0]:
                inside = not inside
        ab = b - a
        u = min(max(np.dot(p - a, ab) / np.dot(ab, ab), 0.0), 1.0)
        best = min(best, float(np.hypot(*(a + u * ab - p))))
    return best if inside else -best


@pytest.mark.parametrize("scene", [DIAMOND, pytest.param(EX / "cup.json", marks=pytest.mark.slow)],
                         ids=["diamond", "cup"])
def test_every_drawn_pose_is_collision_free_and_below_the_upper_bound(scene):
    s = load_scene(scene)
    r = depth(s)
    assert r.escape.certified and not r.caged
    p = problem_of(s)
    poses = escape_poses(r, p.center_of_mass)
    assert [q["what"] for q in poses[:2]] == ["grasp", "lift"]
    assert len(poses) == 2 + len(r.escape.chain)
    b = np.array([float(v) for v in p.center_of_mass])
    size = max(float(np.ptp([float(v[0]) for v in p.polygon.vertices])), 1.0)
    for k, q in enumerate(poses[1:]):
        th = q["theta"]
        R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        for P, x in zip(p.polygons, p.finger_points):
            V = (np.array([[float(a), float(c)] for a, c in P.vertices]) - b) @ R.T + np.array(q["center"])
            xf = np.array([float(x[0]), float(x[1])])
            assert _depth_inside(V, xf) < 1e-9 * size, q
            if k == len(poses) - 2:
                # The chain ends where a straight fall is free: each polygon wholly below or
                # wholly beside its finger.
                assert V[:, 1].max() <= xf[1] + 1e-9 or V[:, 0].min() >= xf[0] - 1e-9 \
                    or V[:, 0].max() <= xf[0] + 1e-9, q
    upper = float(r.escape.upper)
    assert max(q["height"][1] for q in poses) <= upper + 1e-12


def test_the_figure_shows_the_grasp_and_the_limiting_pose(tmp_path):
    out = plot_escape(load_scene(DIAMOND), str(tmp_path / "e.png"))
    img = _image(out)
    assert (img.min(axis=-1) < 0.9).mean() > 0.05
    assert _pixels(img, "#1a9850") > 40, "no grasp colour"
    assert _pixels(img, "#d73027") > 40, "no limiting-pose colour"


def test_a_cage_is_drawn_and_said(tmp_path):
    with open(Path(__file__).parent / "data" / "escape_scenes.json") as fh:
        scene = json.load(fh)["caught-again-1"]["scene"]
    s = load_scene(scene)
    r = depth(s)
    assert r.caged
    assert escape_poses(r, problem_of(s).center_of_mass) == []
    out = plot_escape(s, str(tmp_path / "c.png"), r)
    assert _pixels(_image(out), "#1a9850") > 40


def test_plot_escape_cli(tmp_path, capsys):
    out = tmp_path / "d.png"
    scene = tmp_path / "diamond.json"
    scene.write_text(json.dumps(DIAMOND))
    assert main(["plot", "escape", str(scene), "-o", str(out)]) == 0
    assert out.stat().st_size > 10_000
    assert "wrote" in capsys.readouterr().out


def test_an_unproved_bracket_is_drawn_without_a_path(tmp_path):
    # A box budget too small for the cup: the figure shows the grasp and says what is proved.
    s = load_scene(EX / "cup.json")
    r = depth(s, max_boxes=3000)
    assert not r.escape.certified and r.escape.lower is not None
    assert escape_poses(r, problem_of(s).center_of_mass) == []
    out = plot_escape(s, str(tmp_path / "b.png"), r)
    assert _pixels(_image(out), "#1a9850") > 40
