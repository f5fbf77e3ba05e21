"""Fast path (modes ``auto`` / ``float``) against the exact path: property tests.

``auto`` must equal ``exact`` exactly (same combinatorics, same exact numbers);
``float`` must agree whenever it claims to be certain (its enclosures contain
the exact values), on generic and on degenerate strategies (symmetric parts,
horizontal edges, contours through corners).  A failing example is printed as
scene JSON (``note``) that can be fed to ``exactgrasp depth``.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import example, given, note, settings
from hypothesis import strategies as st

from exactgrasp import drop_off, grasp_status, layout, load_scene
from exactgrasp import depth as _depth
from exactgrasp.errors import UncertainPredicateError
from exactgrasp.modes import InvalidModeError
from exactgrasp.testing import (assert_agree, basket_scenes, polygons_with_horizontal_edges, scene_json,
                                scenes, symmetric_polygons)


def depth(scene, **kw):
    """The contour search alone: this module tests it (the proof: tests/test_proved.py)."""
    return _depth(scene, fast=True, **kw)


DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
           "fingers": [["1/2", "-1/2"], ["7/2", "-1/2"]]}
# A cup: horizontal edges, a contour through rectangle corners.
CUP = {"vertices": [["0", "0"], ["4", "0"], ["4", "3"], ["3", "3"], ["3", "1"], ["1", "1"], ["1", "3"], ["0", "3"]],
       "fingers": [["1", "2"], ["3", "2"]]}
TILTED = {"vertices": [["-24/13", "-10/13"], ["48/25", "14/25"], ["70/37", "24/37"], ["108/13", "45/13"],
                       ["45/17", "24/17"]],
          "fingers": [["70/37", "24/37"], ["235584305257027217631/139185723418859088400",
                                           "66006564090968461247/69592861709429544200"]]}

def drop_off_fast(s, **kw):
    """The water filling (the proved opening takes seconds; its exactness does not depend on the mode)."""
    return drop_off(s, fast=True, **kw)


ENGINE = (grasp_status, depth, drop_off_fast)
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


TOTALS = {"examples": 0, "calls": 0, "float_certain": 0, "float_uncertain": 0}


@pytest.fixture(scope="module", autouse=True)
def _report_totals():
    """With EXACTGRASP_MODES_STATS=FILE, write the run's totals (examples, filter counts) there."""
    from exactgrasp.numbers.ball import filter_stats

    before = filter_stats()
    yield
    path = os.environ.get("EXACTGRASP_MODES_STATS")
    if path:
        after = filter_stats()
        out = dict(TOTALS, filter={k: after[k] - before[k] for k in after})
        Path(path).write_text(json.dumps(out, indent=1))


def _check(data, fns=ENGINE):
    note(scene_json(data))
    scene = load_scene(data)
    TOTALS["examples"] += 1
    certain = 0
    for fn in fns:
        exact = fn(scene)
        auto = fn(scene, mode="auto")
        assert auto.mode == "auto" and {"certified", "fallback", "uncertain"} <= set(auto.filter)
        # the fallbacks by filter add up to the total
        assert sum(v for k, v in auto.filter.items() if k.startswith("fallback_")) == auto.filter["fallback"]
        assert_agree(exact, auto)
        TOTALS["calls"] += 1
        try:
            fl = fn(scene, mode="float")
        except UncertainPredicateError:
            TOTALS["float_uncertain"] += 1
            continue
        assert fl.mode == "float" and fl.filter["uncertain"] == 0
        assert_agree(exact, fl, rel_tol=1e-6)
        TOTALS["float_certain"] += 1
        certain += 1
    return certain


@given(basket_scenes())
@example(DIAMOND)
@example(CUP)
@example(TILTED)
def test_auto_equals_exact_and_float_agrees_when_certain(data):
    _check(data)


@given(basket_scenes(polygons=symmetric_polygons()))
@example(DIAMOND)
def test_symmetric_parts_never_certain_and_wrong(data):
    _check(data)


#: A cup whose float-mode first puncture was enclosed only in [0.063, 0.80] (exact 0.4417...):
#: float mode declines it (``api.FLOAT_REPORT_WIDTH``) rather than report that.
WIDE_PUNCTURE = {"vertices": [["0", "0"], ["1", "0"], ["1", "4"], ["5", "4"], ["5", "0"], ["6", "0"], ["6", "5"],
                              ["0", "5"]], "fingers": [["1", "4"], ["0", "1"]]}


@given(basket_scenes(polygons=polygons_with_horizontal_edges()))
@example(CUP)
@example(WIDE_PUNCTURE)
def test_horizontal_edges_never_certain_and_wrong(data):
    _check(data)


def test_a_float_enclosure_too_wide_to_report_is_declined():
    """Every sign was certified, but the first puncture's ball is 0.74 wide: float mode exits 3
    (``UncertainPredicateError`` naming the number) instead of reporting it; auto is exact."""
    s = load_scene(WIDE_PUNCTURE)
    with pytest.raises(UncertainPredicateError, match="first_puncture is enclosed only in"):
        _depth(s, mode="float", fast=True)
    assert _depth(s, mode="auto", fast=True).first_puncture == _depth(s, fast=True).first_puncture


@given(scenes())
@example({"vertices": DIAMOND["vertices"]})
@example({"vertices": CUP["vertices"]})
def test_layout_auto_equals_exact(data):
    note(scene_json(data))
    s = load_scene(data)
    exact = layout(s)
    assert_agree(exact, layout(s, mode="auto"))
    try:
        fl = layout(s, mode="float")
    except UncertainPredicateError:
        return
    assert_agree(exact, fl, rel_tol=1e-6)


def test_auto_headline_numbers_are_exact_values():
    s = load_scene(DIAMOND)
    e, a = depth(s), depth(s, mode="auto")
    assert type(a.depth) is type(e.depth) and a.depth == e.depth
    d_e, d_a = drop_off(s, fast=True), drop_off(s, mode="auto", fast=True)
    assert d_a.sigma1 == d_e.sigma1 and d_a.margin == d_e.margin


def test_float_mode_enclosures_contain_the_exact_values():
    from exactgrasp.numbers.kernel import compare

    s = load_scene(EXAMPLES / "hexagon.json")
    e, f = depth(s), depth(s, mode="float")
    lo, hi = f.depth.bounds()
    assert compare(lo, e.depth) <= 0 <= compare(hi, e.depth) and lo < hi
    assert_agree(e, f, rel_tol=1e-12)


def test_fallbacks_are_counted_on_ties():
    # The diamond is mirror-symmetric: exact ties the intervals cannot decide.
    r = depth(load_scene(DIAMOND), mode="auto")
    assert r.filter["fallback"] > 0 and r.filter["uncertain"] == 0
    with pytest.raises(UncertainPredicateError):
        depth(load_scene(DIAMOND), mode="float")


def test_exact_mode_does_not_filter():
    r = depth(load_scene(DIAMOND), mode="exact")
    assert r.mode == "exact" and set(r.filter.values()) == {0}


def test_unknown_mode_is_rejected():
    with pytest.raises(InvalidModeError) as ei:
        depth(load_scene(DIAMOND), mode="fast")
    assert ei.value.mode == "fast" and isinstance(ei.value, ValueError)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "exactgrasp", *args], capture_output=True, text=True)


def test_cli_float_mode_reports_uncertain_not_a_guess(tmp_path):
    path = tmp_path / "diamond.json"
    path.write_text(json.dumps(DIAMOND))
    r = _cli("depth", str(path), "--mode", "float", "--json", "--fast")
    assert r.returncode == 3, r.stderr
    out = json.loads(r.stdout)
    assert out["certain"] is False and out["mode"] == "float"
    r = _cli("depth", str(path), "--mode", "auto", "--json", "--stats", "--fast")
    out = json.loads(r.stdout)
    assert r.returncode == 0 and out["mode"] == "auto" and out["fell_back"] is True
    assert out["filter"]["fallback"] > 0
    exact = json.loads(_cli("depth", str(path), "--mode", "exact", "--json", "--fast").stdout)
    assert exact["depth"] == out["depth"]  # bit for bit in the exact fields


def test_cli_float_mode_certain_result():
    path = EXAMPLES / "hexagon.json"  # sigma1 = 28/13 sqrt(13): irrational, so a float enclosure
    # The water filling (--fast): the proved opening is exact in every mode, as the proved depth.
    r = _cli("drop-off", str(path), "--mode", "float", "--json", "--stats", "--fast")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["certain"] is True and out["sigma1"]["exact"] is None
    lo, hi = out["sigma1"]["interval"]
    exact = json.loads(_cli("drop-off", str(path), "--mode", "exact", "--json", "--fast").stdout)
    assert lo <= exact["sigma1"]["float"] <= hi


@pytest.mark.parametrize("name", ["hexagon", "cup", "notched-block", "diamond"])
def test_auto_certificates_equal_exact_ones(name):
    from exactgrasp.io.certificate import depth_certificate
    from exactgrasp.modes import exactify

    s = load_scene(EXAMPLES / f"{name}.json")
    exact = depth_certificate(s, depth(s), drop_off(s, fast=True))
    auto = depth_certificate(s, exactify(depth(s, mode="auto")), exactify(drop_off(s, mode="auto", fast=True)))
    assert json.dumps(auto, sort_keys=True) == json.dumps(exact, sort_keys=True)


def test_exactify_refuses_float_results():
    from exactgrasp.modes import exactify

    r = drop_off(load_scene(EXAMPLES / "hexagon.json"), mode="float", fast=True)
    with pytest.raises(UncertainPredicateError):
        exactify(r)


# ----------------------------------------------------------------------------- every scale
#: Issue #20: a rhombus 2 wide and 2e-10 high (also 2e-20, 2e-30) made auto mode fail
#: ("man_exp requires an exact, finite value": a ball lost its finite enclosure) where exact
#: mode answers.
def _rhombus(h: str):
    from exactgrasp.numbers import parse_rational, rational_to_text

    half = rational_to_text(-parse_rational(h) / 2)
    return {"vertices": [["-1", "0"], ["0", f"-{h}"], ["1", "0"], ["0", h]],
            "fingers": [["-1/2", half], ["1/2", half]]}


def _scaled(data, k: int):
    """The scene scaled exactly by 10**k (a similarity: every answer scales by 10**k)."""
    from exactgrasp.numbers import Rational

    f = Rational(10) ** k
    return load_scene(data).transformed(lambda p: (p[0] * f, p[1] * f))


@settings(max_examples=max(8, settings.default.max_examples // 4))
@given(basket_scenes(), st.integers(-40, 40))
@example(_rhombus("1e-10"), 0)
@example(_rhombus("1e-20"), 0)
@example(_rhombus("1e-30"), 0)
@example(DIAMOND, -40)
@example(DIAMOND, 40)
def test_auto_equals_exact_at_every_scale(data, k):
    """Parts scaled exactly by 10**k, k in -40..40: auto mode answers wherever exact mode does,
    with the same exact numbers, and the exact answers scale by 10**k (an independent check:
    the unscaled scene's depth, sigma1 and margin times the factor)."""
    from exactgrasp.numbers import Rational

    note(f"{scene_json(data)}\nscaled by 10**{k}")
    s = _scaled(data, k)
    f = Rational(10) ** k
    base = load_scene(data)
    for fn in (grasp_status, depth, drop_off_fast):
        exact = fn(s)
        assert_agree(exact, fn(s, mode="auto"))
        if fn is depth and exact.basket and exact.depth is not None:
            assert exact.depth == depth(base).depth * f
        if fn is drop_off_fast and exact.basket and exact.sigma1 is not None:
            plain = drop_off(base, fast=True)
            assert exact.sigma1 == plain.sigma1 * f and exact.margin == plain.margin * f


# -- the contour walk, trace by trace ----------------------------------------------------
def _text(x):
    from exactgrasp.numbers.kernel import exact_value

    if x is None:
        return None
    x = exact_value(x)
    return x.to_text() if hasattr(x, "to_text") else str(x)


def _walk_record(r):
    """Everything the fast walk decided, as exact text: the rectangles crossed, every segment's
    ends (parameters, contacts, orientation), the stances passed and stopped at, the exits."""
    if not r.basket:
        return ("no basket", r.reason)
    traces = []
    for tr in r.traces:
        segs = [(s.j, s.k, s.kind, s.direction, _text(s.t_start), _text(s.t_end), _text(s.end.f1[1]),
                 _text(s.end.f2[1]), _text(s.end.c), _text(s.end.s)) for s in tr.segments]
        passed = [(str(st.kind), st.features, str(st.role), st.feasible, _text(st.height)) for st in tr.passed]
        stop = None if tr.stop is None else (str(tr.stop.kind), tr.stop.features, _text(tr.stop.height))
        traces.append((tr.label, tr.closed, segs, passed, stop))
    explored = [(s.j, s.k, s.kind, s.direction, _text(s.t_end)) for s in r.explored]
    return (_text(r.depth), _text(r.first_puncture), r.escape_certified, _text(r.depth_upper_bound), traces, explored,
            [(str(c.source), _text(c.height)) for c in r.candidates], [(st.kind, st.feature, sw) for st, sw in r.single],
            len(r.baskets), list(r.notes))


def _same_walk(data):
    note(scene_json(data))
    s = load_scene(data)
    try:
        exact = depth(s)
    except Exception as e:  # the same refusal in both modes (a degenerate contour)
        with pytest.raises(type(e)):
            depth(s, mode="auto")
        return
    auto = depth(s, mode="auto")
    assert _walk_record(auto) == _walk_record(exact)
    assert_agree(exact, auto)


@settings(max_examples=max(6, settings.default.max_examples // 3))
@given(basket_scenes())
@example(DIAMOND)
@example(CUP)
@example(TILTED)
def test_auto_walk_is_the_exact_walk(data):
    """The auto walk's certified double filters (contact/contour.py) decide exactly as exact mode."""
    _same_walk(data)


@settings(max_examples=max(4, settings.default.max_examples // 5))
@given(basket_scenes())
@example(DIAMOND)
@example(CUP)
@example(TILTED)
def test_auto_walk_pickles_as_the_exact_walk(data):
    """A pickled auto result (its balls travel as their exact values, rebuilt from the walk's
    recipes; the tracer with its per-rectangle double balls) is still the exact walk."""
    import pickle

    note(scene_json(data))
    s = load_scene(data)
    try:
        exact = depth(s)
    except Exception:
        return  # the same refusal in both modes: test_auto_walk_is_the_exact_walk
    back = pickle.loads(pickle.dumps(depth(s, mode="auto")))
    assert back.mode == "auto" and _walk_record(back) == _walk_record(exact)


_MANY = st.one_of(basket_scenes(), basket_scenes(polygons=symmetric_polygons()),
                  basket_scenes(polygons=polygons_with_horizontal_edges()))


# A limiting exit whose escape is not certified, with a certified route higher up: the note
# quotes that route's height, in auto mode once from a wide ball's midpoint (0.113582, not 0.132907).
UNCERTIFIED_LIMIT = {"center_of_mass": ["1/8", "7/9"], "fingers": [["283/384", "-101/128"], ["-1367/1920", "-553/640"]],
                     "vertices": [["0", "-3"], ["1", "0"], ["2", "1"], ["0", "4"], ["-2", "1"], ["-1", "0"]]}


def test_auto_walk_notes_quote_exact_heights():
    s = load_scene(UNCERTIFIED_LIMIT)
    auto, exact = depth(s, mode="auto"), depth(s)
    assert _walk_record(auto) == _walk_record(exact)
    assert any("0.132907 above the grasp" in n for n in auto.notes)


@pytest.mark.slow
@settings(max_examples=250, deadline=None)
@given(_MANY)
@example(UNCERTIFIED_LIMIT)
def test_auto_walk_is_the_exact_walk_many(data):
    """The same on 250 random scenes (generic, symmetric, with horizontal edges); run by hand:
    ``python -m pytest -m slow tests/test_modes.py -k walk_many -p no:randomly``."""
    _same_walk(data)
