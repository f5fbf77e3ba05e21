"""Exact depth against the independent brute-force configuration-space search (tests/bruteforce.py).

The brute force voxelises (x, y, theta), thresholds the potential and follows connected
components to the box boundary (escape); its ``[depth_low, depth_high]`` is a rigorous
resolution bracket.  The exact depth must lie in it.  The scenes (tests/data/depth_scenes.json)
cover convex and non-convex parts, a shifted centre of mass with an edge and a concave
vertex, a cup, and every kind of limiting stance.
"""
from __future__ import annotations

import json
import os

import pytest

from exactgrasp import depth, load_scene

bf = pytest.importorskip("bruteforce")

with open(os.path.join(os.path.dirname(__file__), "data", "depth_scenes.json"), encoding="utf-8") as fh:
    SCENES = json.load(fh)

AGREE = [k for k in SCENES if k not in ("star-single-vertex", "hanging-cup")]


def _limiting_kind(r):
    c = r.limiting[0]
    return c.stance.kind if c.source.startswith("contour") else "single-" + c.stance.kind


def _compare(name, cells):
    entry = SCENES[name]
    s = load_scene(entry["scene"])
    r = depth(s)
    assert r.basket
    b = bf.brute_force_depth(entry["scene"]["vertices"], [float(c) for c in s.center_of_mass],
                             entry["scene"]["fingers"], cells=cells)
    return r, b


@pytest.mark.parametrize("name", AGREE)
def test_exact_depth_inside_brute_force_bracket_coarse(name):
    r, b = _compare(name, 40)
    assert b["depth_low"] <= float(r.depth) <= b["depth_high"], (name, float(r.depth), b)
    assert _limiting_kind(r) == SCENES[name]["limiting_kind"]


@pytest.mark.slow
@pytest.mark.parametrize("name", AGREE)
def test_exact_depth_inside_brute_force_bracket_fine(name):
    r, b = _compare(name, 100)
    assert b["depth_low"] <= float(r.depth) <= b["depth_high"], (name, float(r.depth), b)


def test_limiting_kinds_are_all_covered():
    kinds = {SCENES[k]["limiting_kind"] for k in AGREE}
    assert {"edge-edge", "vertex-edge", "edge-vertex", "single-edge", "single-vertex"} <= kinds


def test_caged_pinch_is_a_conservative_lower_bound():
    r, b = _compare("star-single-vertex", 40)
    assert _limiting_kind(r) == "single-vertex"
    assert float(r.depth) <= b["depth_high"]


def test_hanging_inside_a_cup_is_a_lower_bound():
    """A documented limitation (exactgrasp/basket/depth.py): the single-finger stratum is not
    followed, so a part that can hang on one finger inside its cavity gets a depth below the
    true escape height -- never above it."""
    r, b = _compare("hanging-cup", 40)
    assert float(r.depth) <= b["depth_high"]
    assert float(r.depth) < b["depth_low"]  # the known gap; if this fails the limitation is lifted
