"""JSON reports (exactgrasp/io/report.py): float-mode intervals enclose the exact values.

A float-mode number is written ``{"exact": null, "interval": [lo, hi]}``; ``lo`` and ``hi``
are the ball's exact rational ends rounded outward to doubles (``null`` beyond the range of
doubles).  The property runs the same scene in float and in exact mode and checks, number by
number, that every written interval contains the exact value (an independent check: the
exact run's own number, read back from its JSON text).
"""
from __future__ import annotations

import math

from hypothesis import example, given, note, settings
from hypothesis import strategies as st

from exactgrasp import depth, drop_off, load_scene
from exactgrasp.errors import EngineError, UncertainPredicateError
from exactgrasp.io.report import depth_json, dropoff_json, num
from exactgrasp.numbers import Rational, number_from_json
from exactgrasp.numbers.ball import Ball
from exactgrasp.numbers.kernel import compare
from exactgrasp.testing import basket_scenes, scene_json

HEXAGON = {"vertices": [["-4", "0"], ["-2", "-3"], ["3", "-3"], ["5", "-1"], ["4", "2"], ["-3", "3"]],
           "fingers": [["-3487/1079", "-2487/2158"], ["3817/996", "-2159/996"]]}


def _pairs(fl, ex, path=""):
    """Yield (path, float-mode number, exact-mode number) for every number of the two reports."""
    if isinstance(fl, dict) and "interval" in fl:
        yield path, fl, ex
        return
    # The numbers sit in the same places (same combinatorics, tests/test_modes.py); notes and
    # the escape certificate, which float mode leaves undecided, may differ and are skipped.
    if isinstance(fl, dict) and isinstance(ex, dict):
        for k in fl:
            if k in ex:
                yield from _pairs(fl[k], ex[k], f"{path}.{k}")
    elif isinstance(fl, list) and isinstance(ex, list) and len(fl) == len(ex):
        for i, (a, b) in enumerate(zip(fl, ex)):
            yield from _pairs(a, b, f"{path}[{i}]")


def _contains(interval, value) -> bool:
    lo, hi = interval
    return ((lo is None or compare(Rational(lo), value) <= 0)
            and (hi is None or compare(value, Rational(hi)) <= 0))


def _check(data, k):
    f = Rational(10) ** k
    s = load_scene(data).transformed(lambda p: (p[0] * f, p[1] * f))
    written = 0
    fast_depth = lambda s, mode: depth(s, mode=mode, fast=True)  # noqa: E731  (the contour search: milliseconds)
    fast_drop = lambda s, mode: drop_off(s, mode=mode, fast=True)  # noqa: E731  (the water filling)
    for fn, to_json in ((fast_depth, depth_json), (fast_drop, dropoff_json)):
        try:
            fl = to_json(fn(s, mode="float"))
        except (UncertainPredicateError, EngineError):  # declined, or an engine limit in every mode
            continue
        ex = to_json(fn(s, mode="exact"))
        for path, a, b in _pairs(fl, ex):
            value = number_from_json(b)
            assert _contains(a["interval"], value), f"{path}: {a['interval']} misses {b['exact']}"
            for end in a["interval"]:
                assert end is None or math.isfinite(end)
            written += 1
    return written


@settings(max_examples=max(8, settings.default.max_examples // 4))
@given(basket_scenes(), st.sampled_from([0, 0, 0, -30, 30, -310, 310, -320]))
@example(HEXAGON, 0)
@example(HEXAGON, 400)   # beyond the doubles: unbounded ends are null
@example(HEXAGON, -330)  # subnormal doubles
def test_float_intervals_contain_the_exact_values(data, k):
    note(f"{scene_json(data)}\nscaled by 10**{k}")
    _check(data, k)


def test_num_of_a_float_ball_rounds_outward_and_writes_null_beyond_doubles():
    # A ball narrower than a double's spacing: rounding both ends to nearest gave one double,
    # a point "interval" that cannot contain 1/3 (on random scenes 20 in 100 reports missed).
    third = Ball.float(Rational(1, 3))
    lo, hi = num(third)["interval"]
    assert Rational(lo) < Rational(1, 3) < Rational(hi) and lo != hi
    huge = num(Ball.float(Rational(10) ** 400))
    assert huge["interval"][1] is None and huge["float"] is None and huge["interval"][0] is not None
    tiny = num(Ball.float(Rational(1, 10 ** 400)))
    assert tiny["interval"][0] <= 0 < tiny["interval"][1]
