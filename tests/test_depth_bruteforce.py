"""Exact depth against the independent brute-force configuration-space search (tests/bruteforce.py).

The brute force voxelises (x, y, theta), thresholds the potential and follows connected
components to the box boundary (escape); its ``[depth_low, depth_high]`` is a rigorous
resolution bracket.  The proved depth must lie in it, and so must the contour search's
(``fast_depth``) wherever it is the escape height.  The scenes (tests/data/depth_scenes.json)
cover convex and non-convex parts, a shifted centre of mass with an edge and a concave
vertex, a cup, and every kind of limiting stance.
"""
from __future__ import annotations

import functools
import json
import os

import pytest

from exactgrasp import depth, load_scene

bf = pytest.importorskip("bruteforce")

with open(os.path.join(os.path.dirname(__file__), "data", "depth_scenes.json"), encoding="utf-8") as fh:
    SCENES = json.load(fh)

#: Scenes where the part is caught again past the contour search's exit: its fast depth is a
#: lower bound there, the proved depth is the escape height.
CAUGHT_AGAIN = ("hanging-cup",)
#: The brute force finds no escape at any height: the proof must say caged.
CAGED = ("star-single-vertex",)
AGREE = [k for k in SCENES if k not in CAUGHT_AGAIN + CAGED]
#: Run by default (one of each kind: convex, non-convex, caught again, caged); the rest are slow.
QUICK = ("diamond", "notched-block", "hanging-cup", "star-single-vertex")
#: A proof is given a box budget, not a time budget: the same result on every machine.
PROOF = {"budget_seconds": float("inf"), "max_boxes": 200_000}


def _limiting_kind(r):
    """The kind of the contour search's limiting stance (what ``fast_depth`` is the height of)."""
    c = r.limiting[0]
    return c.stance.kind if c.source.startswith("contour") else "single-" + c.stance.kind


@functools.lru_cache(maxsize=None)
def _compare(name, cells):
    entry = SCENES[name]
    s = load_scene(entry["scene"])
    r = depth(s, **PROOF)
    assert r.basket
    b = bf.brute_force_depth(entry["scene"]["vertices"], [float(c) for c in s.center_of_mass],
                             entry["scene"]["fingers"], cells=cells)
    return r, b


def _params(names):
    return [n if n in QUICK else pytest.param(n, marks=pytest.mark.slow) for n in names]


@pytest.mark.parametrize("name", _params(list(SCENES)))
def test_proved_depth_inside_brute_force_bracket_coarse(name):
    r, b = _compare(name, 40)
    assert r.escape.certified, (name, r.escape)
    if name in CAGED:
        assert r.caged and r.depth is None and b["caged"]
        return
    assert r.depth is not None and not r.caged
    assert b["depth_low"] <= float(r.depth) <= b["depth_high"], (name, float(r.depth), b)
    # The proof's own bracket holds the value too (relative to the grasp).
    assert r.escape.lower - r.h0 < float(r.depth) <= r.escape.upper - r.h0
    if name in AGREE:
        assert r.depth == r.fast_depth and _limiting_kind(r) == SCENES[name]["limiting_kind"]


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in SCENES if n not in CAGED])
def test_proved_depth_inside_brute_force_bracket_fine(name):
    r, b = _compare(name, 100)
    assert b["depth_low"] <= float(r.depth) <= b["depth_high"], (name, float(r.depth), b)


def test_limiting_kinds_are_all_covered():
    kinds = {SCENES[k]["limiting_kind"] for k in AGREE}
    assert {"edge-edge", "vertex-edge", "edge-vertex", "single-edge", "single-vertex"} <= kinds


@pytest.mark.parametrize("name", CAUGHT_AGAIN)
def test_caught_again_fast_depth_is_below_the_bracket_and_the_proof_lifts_it(name):
    """Past the contour search's exit the part hangs on one finger inside the cup's cavity and
    is caught again: ``fast_depth`` stays below the true escape height, the proved depth is
    inside the brute force's bracket."""
    r, b = _compare(name, 40)
    assert float(r.fast_depth) < b["depth_low"] <= float(r.depth) <= b["depth_high"]
