"""The scenes of the bundled conformance suites, each labelled with what makes it hard.

These are the *definitions*; ``python -m exactgrasp.conform.generate`` turns them into the
versioned suite files (scenes plus exact answers) in ``exactgrasp/conform/suites/``.  A scene
is ``(id, family, label, mapping)``: ``family`` groups the table rows, ``label`` says in one
line which feature is the hard part.
"""
from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path
from typing import Any, Dict, List, Tuple

__all__ = ["SUITE_VERSIONS", "suite_definitions"]

Case = Tuple[str, str, str, Dict[str, Any]]

#: Current version of each bundled suite: bump when a scene is added, removed or changed,
#: or when an exact answer changes (a value, or its meaning: ``ANSWERS_FORMAT``).
SUITE_VERSIONS = {"basic": 2, "degenerate": 2, "non-convex": 2}

_DIAMOND = [(0, 0), (2, -2), (4, 0), (2, 2)]
_KITE = [(0, 0), (2, -2), (4, 0), (2, 5)]


def _t(x) -> str:
    x = Fraction(x)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _pts(pts) -> List[List[str]]:
    return [[_t(x), _t(y)] for x, y in pts]


def _scaled(k: Fraction, pts):
    return [(k * x, k * y) for x, y in pts]


def _example(name: str) -> Dict[str, Any]:
    root = Path(__file__).resolve().parent.parent.parent / "examples"
    data = json.loads((root / f"{name}.json").read_text(encoding="utf-8"))
    data.pop("description", None)
    return data


def basic() -> List[Case]:
    """The examples bundled in the repository's ``examples/``."""
    return [
        ("diamond", "example", "square on a corner: mirror-symmetric, four tied exits", _example("diamond")),
        ("hexagon", "example", "generic convex part, vertex-edge limiting stance", _example("hexagon")),
        ("cup", "example", "cup: a finger in a concave corner (vertex contact), caught-again routes", _example("cup")),
        ("notched-block", "example", "notched block: rotated rational coordinates, finger at a concave vertex",
         _example("notched-block")),
        ("not-a-basket", "example", "fingers whose forces balance but whose moment does not", _example("not-a-basket")),
        ("disc-notched-block", "example", "disc fingers (r = 1/5): the certified polygon for B + D_r",
         _example("disc-notched-block")),
    ]


def degenerate() -> List[Case]:
    """Ties, near-ties, horizontal and parallel edges, vertex contacts, symmetry, tiny and huge scales."""
    F = Fraction
    kite = {"vertices": _pts(_KITE), "fingers": _pts([(1, -1), (3, -1)])}
    # The kite's Lemma II.2 value is -1 with its centroid (2, 1): the value is the centre of mass's
    # height minus a constant, so a centre of mass at height 2 makes it exactly zero.
    tie = 2
    out: List[Case] = [
        ("lemma-zero", "tie", "Lemma II.2 value exactly zero: second-order degenerate, not a basket",
         dict(kite, center_of_mass=["2", _t(tie)])),
        ("lemma-positive-1e-12", "tie", "Lemma II.2 value +1e-12: unstable (a float test with a tolerance says basket)",
         dict(kite, center_of_mass=["2", _t(tie + F(1, 10**12))])),
        ("lemma-negative-1e-3", "tie", "Lemma II.2 value -1e-3: a shallow basket next to the tie",
         dict(kite, center_of_mass=["2", _t(tie - F(1, 1000))])),
        ("moment-1e-12", "not-a-basket", "a finger 1e-12 off the equilibrium: the moment does not balance",
         dict(kite, fingers=_pts([(1, -1), (3 + F(1, 10**12), -1 + F(1, 10**12))]))),
        ("not-equilibrium-tiny", "not-a-basket", "not-a-basket scaled by 1e-10: an absolute float tolerance hides the moment",
         {"vertices": _pts(_scaled(F(1, 10**10), _DIAMOND)),
          "fingers": _pts(_scaled(F(1, 10**10), [(1, -1), (F(7, 2), F(-1, 2))]))}),
        ("horizontal-both", "horizontal", "both fingers on a horizontal edge: a level 2-D patch, degenerate",
         {"vertices": _pts([(0, 0), (4, 0), (4, 2), (0, 2)]), "fingers": _pts([(1, 0), (3, 0)])}),
        ("horizontal-one", "horizontal", "one finger on a horizontal edge carries the whole load: a saddle",
         {"vertices": _pts([(0, 0), (4, 0), (5, 2), (-1, 2)]), "center_of_mass": ["2", "1"],
          "fingers": _pts([(2, 0), (F(9, 2), 1)])}),
        ("kite", "symmetric", "mirror-symmetric kite: contour-stationary escape", kite),
        ("diamond-symmetric", "symmetric", "square on a corner: four exactly tied exits", _example("diamond")),
        ("convex-vertex", "vertex", "a point finger at a convex vertex: never a minimum",
         {"vertices": _pts(_DIAMOND), "fingers": _pts([(2, -2), (3, -1)])}),
        ("concave-vertex", "vertex", "a finger in a concave corner, strictly inside its force cone",
         _example("cup")),
        ("collinear", "vertex", "extra collinear vertices under the fingers (merged: the fingers are on edges)",
         {"vertices": _pts([(0, 0), (1, -1), (2, -2), (3, -1), (4, 0), (2, 2)]), "fingers": _pts([(1, -1), (3, -1)])}),
        ("clockwise", "vertex", "the diamond listed clockwise (reversed on reading)",
         {"vertices": _pts(list(reversed(_DIAMOND))), "fingers": _pts([(1, -1), (3, -1)])}),
        ("parallel-edges", "parallel", "a hexagon with three pairs of parallel edges (parallel-edge saddles)",
         {"vertices": _pts([(0, 0), (2, -2), (4, -2), (6, 0), (4, 2), (2, 2)]), "fingers": _pts([(1, -1), (5, -1)])}),
        ("scale-1e3", "scale", "the diamond scaled by 1000",
         {"vertices": _pts(_scaled(F(1000), _DIAMOND)), "fingers": _pts(_scaled(F(1000), [(1, -1), (3, -1)]))}),
        ("scale-1e-3", "scale", "the diamond scaled by 1/1000",
         {"vertices": _pts(_scaled(F(1, 1000), _DIAMOND)), "fingers": _pts(_scaled(F(1, 1000), [(1, -1), (3, -1)]))}),
        ("scale-1e9", "scale", "the diamond scaled by 1e9 (coordinates beyond a float's integer precision ratio)",
         {"vertices": _pts(_scaled(F(10**9), _DIAMOND)), "fingers": _pts(_scaled(F(10**9), [(1, -1), (3, -1)]))}),
    ]
    for i, (cid, fam, lab, data) in enumerate(out):
        data = dict(data)
        data["name"] = cid
        out[i] = (cid, fam, lab, data)
    return out


def _drawn(strategy, seed: int) -> Dict[str, Any]:
    """The first basket scene drawn from ``basket_scenes(polygons=strategy)`` with ``seed`` (or None)."""
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as hseed
    from hypothesis.errors import Unsatisfiable

    from ..testing import basket_scenes

    found: List[Dict[str, Any]] = []

    @hseed(seed)
    @settings(max_examples=1, derandomize=True, database=None, deadline=None, phases=[Phase.generate],
              suppress_health_check=list(HealthCheck), print_blob=False)
    @given(basket_scenes(polygons=strategy))
    def collect(data):
        if not found:
            found.append(data)

    try:
        collect()
    except Unsatisfiable:
        return None
    return found[0] if found else None


def fixed_non_convex() -> List[Case]:
    """The non-convex scenes that are not drawn (the bundled examples)."""
    return [
        ("cup", "cup", "a cup held by a finger in its inner corner and one on its wall", _example("cup")),
        ("notched-block", "notch", "a notched block held at the notch's concave vertex", _example("notched-block")),
    ]


def non_convex() -> List[Case]:
    """Cups, L-brackets, hooks and notches (bundled examples and drawn from :mod:`exactgrasp.testing`)."""
    from .. import testing as T

    out: List[Case] = fixed_non_convex()
    for fam, strat, label in (("cup", T.cup_polygons, "a cup (U) in a rational orientation"),
                              ("l-bracket", T.l_brackets, "an L-bracket (concave corner)"),
                              ("hook", T.hooks, "a hook (J): a notch holds a finger from below"),
                              ("notch", T.notched_polygons, "a rectangle with a rectangular or V notch")):
        got = 0
        for seed in range(40):
            data = _drawn(strat(), seed)
            if data is None:
                continue
            cid = f"{fam}-seed{seed}"
            data = dict(data, name=cid)
            out.append((cid, fam, f"{label}; drawn by exactgrasp.testing with seed {seed}", data))
            got += 1
            if got == 2:
                break
    return out


def suite_definitions(name: str) -> List[Case]:
    """The scenes of a bundled suite (``basic``, ``degenerate`` or ``non-convex``).

    Examples
    --------
    >>> [c[0] for c in suite_definitions("basic")][:2]
    ['diamond', 'hexagon']
    """
    return {"basic": basic, "degenerate": degenerate, "non-convex": non_convex}[name]()
