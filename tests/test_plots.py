"""Figures: every figure on a small and on a 128-edge part is a real picture, the basket colour
shows where a basket is (and not where none is), labels thin out, the drop-off flood follows
the torus, and each figure is drawn in seconds."""
from __future__ import annotations

import importlib.util
import os
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from exactgrasp import depth, drop_off, layout, load_scene  # noqa: E402
from exactgrasp.api import problem_of  # noqa: E402
from exactgrasp.plots import plot_depth, plot_drop_off, plot_layout  # noqa: E402
from exactgrasp.plots.figures import (COLORS, _torus_components, label_step,  # noqa: E402
                                      theorem1_stances)

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"
#: Seconds one figure may take here (the target is 5 s on a quiet machine; shared CI is slower).
FIGURE_SECONDS = 12.0


def _bench_scene(family: str, n: int):
    spec = importlib.util.spec_from_file_location("_bench_scenes_plots", ROOT / "benchmarks" / "scenes.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return load_scene(mod.scene_input(mod.make_scene(family, n)))


def _image(path):
    import matplotlib.image as mpimg

    return mpimg.imread(str(path))[..., :3]


def _colour_pixels(img, hex_colour: str, tol: float = 0.06) -> int:
    rgb = np.array([int(hex_colour[i:i + 2], 16) / 255 for i in (1, 3, 5)])
    return int((np.abs(img - rgb).max(axis=-1) < tol).sum())


def _not_blank(img) -> None:
    ink = (img.min(axis=-1) < 0.9).mean()
    assert ink > 0.05, f"only {ink:.1%} of the image is not white"
    assert img.std() > 0.05


@pytest.fixture(scope="module")
def small():
    s = problem_of(load_scene(EX / "cup.json"))
    return s, layout(s), depth(s, fast=True), drop_off(s, fast=True)


@pytest.fixture(scope="module")
def large():
    s = problem_of(_bench_scene("convex", 128))
    return s, layout(s), depth(s, fast=True), drop_off(s, fast=True)


def _render_all(case, tmp_path):
    s, L, D, F = case
    out = {}
    for name, fn, res in (("layout", plot_layout, L), ("depth", plot_depth, D), ("drop-off", plot_drop_off, F)):
        p = tmp_path / f"{name}.png"
        t = time.perf_counter()
        fn(s, str(p), res)
        out[name] = (p, time.perf_counter() - t)
    return out


@pytest.mark.parametrize("case", ["small", "large"])
def test_every_figure_is_a_picture_with_the_basket_colour(request, tmp_path, case):
    figs = _render_all(request.getfixturevalue(case), tmp_path)
    for name, (p, seconds) in figs.items():
        img = _image(p)
        _not_blank(img)
        assert _colour_pixels(img, COLORS["basket"]) > 40, f"{case} {name}: no basket colour"
        assert seconds < FIGURE_SECONDS, f"{case} {name} took {seconds:.1f} s"


def test_large_layout_shows_the_basket_pieces_over_the_unstable_ones(large, tmp_path):
    s, L, _, _ = large
    counts = L.counts()
    assert counts.get("basket", 0) > 100 and counts.get("unstable", 0) > counts["basket"]
    p = tmp_path / "l.png"
    plot_layout(s, str(p), L)
    img = _image(p)
    # Drawn last and opaque, the basket pieces are not buried under the (more numerous) unstable ones.
    assert _colour_pixels(img, COLORS["basket"]) > 0.5 * _colour_pixels(img, COLORS["unstable"], 0.12)


def test_not_a_basket_is_drawn_without_the_basket_colour(tmp_path):
    s = problem_of(load_scene(EX / "not-a-basket.json"))
    for fn in (plot_depth, plot_drop_off):
        p = tmp_path / f"{fn.__name__}.png"
        fn(s, str(p))
        img = _image(p)
        _not_blank(img)
        assert _colour_pixels(img, COLORS["basket"]) == 0


def test_labels_thin_out_with_size():
    assert [label_step(n) for n in (3, 16, 17, 128, 512)] == [1, 1, 2, 8, 32]
    assert 512 // label_step(512) <= 16


def test_theorem1_panels_name_the_paper_quantities(small):
    _, _, D, _ = small
    t = theorem1_stances(D)
    assert [e["name"] for e in t] == ["h⁻", "h⁺", "h₁", "h₂"]
    lim = [e for e in t if e["limiting"]]
    # The cup's limiting exit is one of the contour's two stances, at the reported depth.
    assert len(lim) == 1 and lim[0]["relative_height"] == D.fast_depth


def test_flood_is_followed_across_the_torus_seams():
    band = np.zeros((6, 6), bool)
    band[2, 0] = band[2, 5] = True  # one region cut by the left/right seam
    band[0, 3] = band[5, 3] = True  # and one cut by the bottom/top seam
    band[3, 3] = True  # an island
    lab = _torus_components(band)
    assert lab[2, 0] == lab[2, 5] and lab[0, 3] == lab[5, 3]
    assert len({lab[2, 0], lab[0, 3], lab[3, 3]}) == 3


def test_plot_depth_of_a_non_basket_exits_like_depth(capsys, tmp_path):
    from exactgrasp.cli import main

    scene = str(EX / "not-a-basket.json")
    assert main(["depth", scene, "--fast"]) == 0
    out = tmp_path / "d.png"
    assert main(["plot", "depth", scene, "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "not a basket grasp" in text and out.stat().st_size > 10000


def test_contact_axes_name_vertices_a_label_apart():
    # A disc finger's grown polygon has clusters of short edges at the part's corners: the axis
    # names of contact space keep a label's width apart, one or two per cluster, v0 always.
    import matplotlib.pyplot as plt
    from exactgrasp.plots.figures import MAX_LABELS, _Boundary, _contact_axes

    P = problem_of(load_scene(EX / "disc-notched-block.json")).polygons[0]
    B = _Boundary(P)
    fig, ax = plt.subplots()
    try:
        _contact_axes(ax, B, "t")
        top = [a for a in ax.child_axes if len(a.get_xticks())][0]
        pos = sorted(top.get_xticks())
        names = [t.get_text() for t in top.get_xticklabels()]
    finally:
        plt.close(fig)
    gaps = [b - a for a, b in zip(pos, pos[1:])] + [B.L - pos[-1] + pos[0]]
    assert P.n > 2 * MAX_LABELS and "v0" in names and 4 <= len(pos) <= 2 * MAX_LABELS
    assert min(gaps) >= B.L / (2 * MAX_LABELS) - 1e-9
