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

Disc fingers of unequal radii (last section): the reference blocks finger i at its own radius
r_i (``radius=(r1, r2)``); the margin is 3 cells plus the engine's disc bound eta1 + eta2.
"""
from __future__ import annotations

import json
import math
import os

import pytest

from exactgrasp import drop_off, load_scene
from exactgrasp.testing import disc_centers_float
from exactgrasp.io.report import dropoff_json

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
    r = drop_off(s, fast=True)
    assert r.basket and r.sigma1 is not None
    return float(r.sigma0), float(r.sigma1), [float(c) for c in s.center_of_mass]


def _passes(scene, sigma, cells, com):
    return bf.brute_force_passes(scene["vertices"], scene["fingers"], sigma, cells=cells, com=com,
                                 mode="carried")


def test_scene_file_has_the_non_convex_cases():
    kinds = {k: drop_off(load_scene(v), fast=True) for k, v in SCENES.items()}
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
    r = drop_off(scene, fast=True)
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


# ----------------------------------------------------------------------------- disc fingers, unequal radii
# Finger i is a disc of radius r_i; the engine reduces it to a point on a certified polygon P_i
# within eta_i of B + D_{r_i} (exactgrasp/disc.py), the brute force blocks finger i where its centre
# is closer than r_i to the part (the exact grown part, radius=(r1, r2)).

_CUP, _STEP = SCENES["deep-cup"], SCENES["step-block"]
UNEQUAL = {
    # convex: a point finger next to a disc (sigma1 = width + r2)
    "diamond-0-1/4": dict(DIAMOND, finger_radius=["0", "1/4"]),
    # non-convex: a disc wedged in the step's concave corner, a smaller disc on the slanted underside
    "step-1/2-1/4": dict(_STEP, fingers=[{"center": ["9/2", "3/2"]}, ["13/2", "1/2"]], finger_radius=["1/2", "1/4"]),
    # convex: two discs on the turned rectangle (sigma1 = width 2 + r1 + r2)
    "rectangle-1/5-1/10": dict(RECTANGLE, finger_radius=["1/5", "1/10"]),
    # non-convex: a disc wedged in the upturned cup's inner corner, a smaller disc on the inner wall
    "cup-1/2-1/4": dict(_CUP, fingers=[{"center": ["-3/2", "11/2"]}, ["2", "9/2"]], finger_radius=["1/2", "1/4"]),
}
# Cells per scene (the non-convex scenes cost ~4 s a brute-force call at 20 cells, the cup ~5 s at 24).
# Not used: the hexagon of tests/test_disc.py with radii (1/5, 1/10): the carried search passes at
# 7.56 < 8.07 = the engine's sigma1 (28 cells), just above sigma0 = 7.366, likely by rolling over its
# top hull edge (length 7.071 + r1 + r2 = 7.371 >= sigma0), which section V excludes (see
# test_notched_block_rolls_over_the_fingers_at_sigma0_which_is_not_a_drop_off).
UNEQUAL_CELLS = {"diamond-0-1/4": 20, "step-1/2-1/4": 20, "rectangle-1/5-1/10": 20, "cup-1/2-1/4": 24}
UNEQUAL_CI = ("rectangle-1/5-1/10",)  # the others run with the slow ones (README test time)
# Resolution of the carried search, in cells h = rho / cells (rho: largest distance from the centre
# of mass to a vertex, the brute force's own scale): the voxel answer is not reliable within a few
# cells of the critical opening (voxel-centre test, plus the carried-set slacks carry_ext = 1.5,
# carry_tol = 2 and carry_pen = 0.75 cells that let a pass appear up to ~2 cells early).
RES_CELLS = 3.0


def _centres(s):
    """Disc centres (floats) of a loaded scene: rational (centre form) or contact point + r n."""
    return disc_centers_float(s)


def _disc_case(data, cells):
    """Engine sigma0, sigma1, the tolerance and the brute-force arguments of a disc scene."""
    s = load_scene(data)
    r = drop_off(s, fast=True)
    assert r.basket and r.sigma1 is not None, r.reason
    com = [float(c) for c in s.center_of_mass]
    rho = max(math.hypot(float(v[0]) - com[0], float(v[1]) - com[1]) for v in s.polygon.vertices)
    # Tolerance: the brute force's resolution (RES_CELLS cells) plus the disc approximation bound the
    # engine reports: sigma1 is computed on polygons P_i within eta_i of B + D_{r_i}, which moves
    # sigma1 by at most eta1 + eta2 to first order (proofs/disc_bound.md; the ``disc`` summary's
    # sigma1_first_order_error).  Both are added, never fitted to the observed answers.
    info = r.reduction.info if r.reduction is not None else None  # None: point fingers, no approximation
    eta = float(sum(info.etas)) if info is not None else 0.0
    if info is not None:
        assert eta == pytest.approx(dropoff_json(r)["disc"]["sigma1_first_order_error"])
    tol = RES_CELLS * rho / cells + eta
    args = dict(vertices=data["vertices"], fingers=_centres(s), com=com, cells=cells,
                radius=tuple(float(x) for x in s.finger_radius), mode="carried")
    return float(r.sigma0), float(r.sigma1), tol, args


def _disc_agrees(name):
    s0, s1, tol, args = _disc_case(UNEQUAL[name], UNEQUAL_CELLS[name])
    below, above = s1 - tol, s1 + tol
    assert below > s0, (name, s0, s1, tol)  # the fingers really open below sigma1
    assert not bf.brute_force_passes(sigma=below, **args), (name, s1, below)
    assert bf.brute_force_passes(sigma=above, **args), (name, s1, above)


def test_unequal_radius_scenes():
    radii = {k: load_scene(v).finger_radius for k, v in UNEQUAL.items()}
    assert any(0 in r and r[0] != r[1] for r in radii.values())
    assert sum(0 not in r and r[0] != r[1] for r in radii.values()) >= 3


@pytest.mark.parametrize("name", UNEQUAL_CI)
def test_unequal_radii_sigma1_agrees_with_brute_force(name):
    _disc_agrees(name)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(set(UNEQUAL) - set(UNEQUAL_CI)))
def test_unequal_radii_sigma1_agrees_with_brute_force_slow(name):
    _disc_agrees(name)


def test_brute_force_passes_pair_of_equal_radii_is_the_scalar_radius():
    """The reference itself: (r, r) gives the same numbers as r, and 0 as point fingers."""
    s = load_scene(dict(DIAMOND, finger_radius="1/4"))
    args = dict(vertices=DIAMOND["vertices"], fingers=_centres(s), sigma=3.4, cells=12, mode="carried", details=True)
    a = bf.brute_force_passes(radius=0.25, **args)
    b = bf.brute_force_passes(radius=(0.25, 0.25), **args)
    for k in ("passes", "sigmas", "reached_end_words", "grid_shape", "start_components"):
        assert a[k] == b[k]
    p = dict(args, fingers=DIAMOND["fingers"])
    a, b = bf.brute_force_passes(**p), bf.brute_force_passes(radius=(0.0, 0.0), **p)
    assert a["reached_end_words"] == b["reached_end_words"] and a["passes"] == b["passes"]


def test_brute_force_passes_blocks_each_finger_at_its_own_radius():
    """On the diamond (sigma1 = width + r1 + r2) a disc of radius 1 on either finger raises the
    brute-force critical opening by 1, as it raises the engine's: halfway between the point-finger
    and the disc value the part passes between point fingers and not with the disc on finger 1 or
    on finger 2 (half a radius = 4 cells from both critical openings)."""
    cells = 16
    point = _disc_case(DIAMOND, cells)
    a, b = (_disc_case(dict(DIAMOND, finger_radius=rad), cells) for rad in (["1", "0"], ["0", "1"]))
    assert a[3]["fingers"] != b[3]["fingers"] and a[3]["radius"] == (1.0, 0.0) and b[3]["radius"] == (0.0, 1.0)
    assert abs(a[1] - point[1] - 1) <= a[2] - point[2] and abs(b[1] - point[1] - 1) <= b[2] - point[2]
    mid = point[1] + 0.5
    assert bf.brute_force_passes(sigma=mid, **point[3])
    assert not bf.brute_force_passes(sigma=mid, **a[3])
    assert not bf.brute_force_passes(sigma=mid, **b[3])


def test_swapping_the_radii_on_an_asymmetric_scene():
    """The step block held by a disc wedged in its concave corner and a disc on the slanted
    underside: swapping the radii moves the corner disc's centre, the second contact's centre and
    sigma0, but not the engine's sigma1 (its saddle is a vertex-vertex pair, value d + r1 + r2).
    The reference, run with the swapped radii at the swapped centres, agrees (the unswapped order
    is test_unequal_radii_sigma1_agrees_with_brute_force[step-1/2-1/4])."""
    swapped = dict(_STEP, fingers=[{"center": ["19/4", "7/4"]}, ["13/2", "1/2"]], finger_radius=["1/4", "1/2"])
    s0, s1, tol, args = _disc_case(swapped, 16)
    t0, t1, _, targs = _disc_case(UNEQUAL["step-1/2-1/4"], 16)
    assert targs["radius"] == args["radius"][::-1] and targs["fingers"] != args["fingers"]
    assert s1 == t1 and abs(s0 - t0) > 0.1
    assert s1 - tol > max(s0, t0)
    assert not bf.brute_force_passes(sigma=s1 - tol, **args)
    assert bf.brute_force_passes(sigma=s1 + tol, **args)
