"""Drop-off opening sigma1 (paper section V) against an independent configuration-space search.

``tests/bruteforce.py`` (numpy/scipy, no ``exactgrasp`` import) searches the part's
configuration space between the two opened fingers without gravity, in the paper's model
(``mode="carried"``: the part stays carried on a chord of at least sigma0 spanned by the
finger bar, openings in [sigma0, sigma], until it has passed the gap; see the docstring of
``brute_force_passes``).  Below the engine's sigma1 the part must not be able to pass between
the fingers, above it, it must.

Scenes: two convex parts (sigma0 below their width, where sigma1 is the width) and two
non-convex parts of tests/data/dropoff_scenes.json: an upturned thick-walled cup held in its
cavity (concave corner + inner wall) and a stepped block held in the step's concave corner
and on a slanted underside (edge + concave vertex).

The margins (0.9 / 1.1 sigma1 in CI, 0.95 / 1.05 in the slow tests) are a few voxels wide:
the voxel answer is not reliable within a few cells of sigma1.
"""
from __future__ import annotations

import json
import os

import pytest

from exactgrasp import drop_off, load_scene

bf = pytest.importorskip("bruteforce")

HERE = os.path.dirname(__file__)
EXAMPLES = os.path.join(HERE, "..", "examples")
with open(os.path.join(HERE, "data", "dropoff_scenes.json")) as fh:
    SCENES = json.load(fh)

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
           "fingers": [["1", "-1"], ["3", "-1"]]}
# A 4 x 2 rectangle turned by a 3-4-5 rotation, held near its narrow end (sigma1 = width 2).
RECTANGLE = {"vertices": [["0", "0"], ["16/5", "12/5"], ["2", "4"], ["-6/5", "8/5"]],
             "fingers": [["251/200", "753/800"], ["-51/200", "17/50"]]}

CASES = {"diamond": DIAMOND, "rectangle": RECTANGLE, **{k: v for k, v in SCENES.items()}}


def _engine(scene):
    s = load_scene(scene)
    r = drop_off(s)
    assert r.basket and r.sigma1 is not None
    return float(r.sigma0), float(r.sigma1), [float(c) for c in s.center_of_mass]


def _passes(scene, sigma, cells, com):
    return bf.brute_force_passes(scene["vertices"], scene["fingers"], sigma, cells=cells, com=com,
                                 mode="carried")


def test_scene_file_has_the_non_convex_cases():
    kinds = {k: drop_off(load_scene(v)) for k, v in SCENES.items()}
    assert set(kinds) == {"deep-cup", "step-block"}
    for r in kinds.values():
        # both grasps use a concave vertex of the part (edge + concave vertex baskets)
        assert r.basket and "concave vertex" in r.reason
        assert r.sigma1 is not None and float(r.margin) > 0.3 * float(r.sigma0)


@pytest.mark.parametrize("name", sorted(CASES))
def test_cannot_pass_below_and_can_pass_above_sigma1(name):
    scene = CASES[name]
    s0, s1, com = _engine(scene)
    below, above = 0.9 * s1, 1.1 * s1
    assert below > s0  # the check below sigma1 is not vacuous (the fingers really open)
    assert not _passes(scene, below, 20, com)
    assert _passes(scene, above, 20, com)


def test_carried_agrees_with_global_on_a_convex_part():
    """For a convex part both formalisations give the width law (the modes differ only on
    non-convex parts)."""
    s0, s1, com = _engine(RECTANGLE)
    for mode in ("global", "carried"):
        v, f = RECTANGLE["vertices"], RECTANGLE["fingers"]
        assert not bf.brute_force_passes(v, f, 0.9 * s1, cells=20, com=com, mode=mode)
        assert bf.brute_force_passes(v, f, 1.1 * s1, cells=20, com=com, mode=mode)


def test_notched_block_rolls_over_the_fingers_at_sigma0_which_is_not_a_drop_off():
    # The carried search lets the notched block pass just above sigma0: its sigma0-contour
    # rolls it over the fingers until it hangs below them on a hull edge, with no saddle
    # of sigma crossed.  A convex part can do the same in some orientations, and the
    # issue's convex law (sigma1 = minimum width) excludes it from the drop-off, so the
    # engine's sigma1 stays the first saddle reached by the water filling (paper section V).
    # This pins both facts: the carried formalisation is wider than section V here.
    scene = load_scene(os.path.join(EXAMPLES, "notched-block.json"))
    with open(os.path.join(EXAMPLES, "notched-block.json")) as fh:
        data = json.load(fh)
    r = drop_off(scene)
    assert r.saddles[0].kind == "vertex-vertex" and r.sigma1 > r.sigma0
    com = [float(c) for c in scene.center_of_mass]
    assert bf.brute_force_passes(data["vertices"], data["fingers"], 1.02 * float(r.sigma0), cells=24,
                                 com=com, mode="carried")


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_cannot_pass_below_and_can_pass_above_sigma1_fine(name):
    scene = CASES[name]
    s0, s1, com = _engine(scene)
    assert not _passes(scene, max(0.95 * s1, s0), 32, com)
    assert _passes(scene, 1.05 * s1, 32, com)
