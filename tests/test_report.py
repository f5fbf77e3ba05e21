"""JSON reports: the streamed layout report is the plain report's text, written in O(output)."""
from __future__ import annotations

import io
import json
import os
import sys

import pytest
from hypothesis import example, given, settings, strategies as st

from exactgrasp import layout, load_scene
from exactgrasp.api import grasp_status, problem_of
from exactgrasp.cli import main
from exactgrasp.io.jsonout import Encoder, Streamed, dumps, write_json
from exactgrasp.io.report import contact_json, grasp_json, layout_json, num
from exactgrasp.numbers import Quadratic, Rational
from exactgrasp.testing import any_polygons, polygons_with_horizontal_edges, scenes

EX = os.path.join(os.path.dirname(__file__), "..", "examples")
BENCH = os.path.join(os.path.dirname(__file__), "..", "benchmarks")


def _streamed_text(L, grasp=None):
    enc = Encoder()
    out = layout_json(L, grasp, enc)
    assert isinstance(out["stances"], Streamed)
    return dumps(out, enc)


@pytest.mark.parametrize("name", ["cup", "diamond", "hexagon", "notched-block", "disc-notched-block",
                                  "not-a-basket"])
def test_streamed_layout_report_is_the_plain_report(name):
    s = load_scene(os.path.join(EX, f"{name}.json"))
    L = layout(s, mode="auto")
    g = None
    if s.fingers is not None:
        p = problem_of(s)
        g = grasp_json(grasp_status(p))
        g["pieces"] = L.pieces_holding(*p.fingers)
    assert _streamed_text(L, g) == json.dumps(layout_json(L, g), indent=2)


@settings(max_examples=25)
@given(scenes(st.one_of(any_polygons(), polygons_with_horizontal_edges())))
def test_streamed_layout_report_on_random_parts(data):
    L = layout(load_scene(data))
    assert _streamed_text(L) == json.dumps(layout_json(L), indent=2)


def test_benchmark_star_layout_report():
    sys.path.insert(0, BENCH)
    try:
        import scenes as bench_scenes
    finally:
        sys.path.remove(BENCH)
    L = layout(load_scene(bench_scenes.scene_input(bench_scenes.verified_scene("star-generic", 32, 0))))
    assert len(L.pieces) > 400
    assert _streamed_text(L) == json.dumps(layout_json(L), indent=2)


def test_lazy_report_iterates_the_same_stances():
    L = layout(load_scene(os.path.join(EX, "hexagon.json")))
    lazy = layout_json(L, lazy=True)
    assert isinstance(lazy["stances"], Streamed)
    assert list(lazy["stances"]) == layout_json(L)["stances"]


def test_cli_layout_json_is_the_plain_report(capsys):
    path = os.path.join(EX, "cup.json")
    assert main(["layout", path, "--json", "--stats"]) == 0
    out = capsys.readouterr().out
    s = load_scene(path)
    L = layout(s, mode="auto")
    g = grasp_json(grasp_status(s, mode="auto"))
    g["pieces"] = L.pieces_holding(*s.fingers)
    ref = layout_json(L, g)
    got = json.loads(out)
    ref.update({k: got[k] for k in ("mode", "certain", "fell_back", "filter", "notes")})
    ref = {"format": got["format"], "version": got["version"], **ref}
    assert out == json.dumps(ref, indent=2) + "\n"


@pytest.mark.parametrize("u", [Rational(0), Rational(1), Rational(3, 7), Quadratic(Rational(1, 3), Rational(1, 5), 2)])
def test_contact_json(u):
    from exactgrasp.contact.space import arclength_decimal

    P = load_scene(os.path.join(EX, "hexagon.json")).polygon
    c = contact_json(P, 2, u)
    if u == 1:
        assert c["edge"] == 3 and c["vertex"] == 3 and c["u"] == num(Rational(0))
    else:
        assert c["edge"] == 2 and ("vertex" in c) == (u == 0) and c["u"] == num(u)
        assert c["s"]["decimal"] == arclength_decimal(P, 2, u, 30) and c["s"]["exact"] is None
        assert c["s"]["float"] == float(c["s"]["decimal"]) and c["s"]["reason"]


def test_fast_decimal_is_to_decimal():
    import random

    import gmpy2

    from exactgrasp.io.report import _decimal
    from exactgrasp.numbers import to_decimal

    rnd = random.Random(4)
    qs = [gmpy2.mpq(rnd.randrange(-10 ** rnd.randrange(1, 80), 10 ** rnd.randrange(1, 80)),
                    rnd.randrange(1, 10 ** rnd.randrange(1, 80))) for _ in range(3000)]
    qs += [gmpy2.mpq(1, 2), gmpy2.mpq(5, 10 ** 40), gmpy2.mpq(10 ** 40, 3), gmpy2.mpq(10 ** 30 - 1),
           gmpy2.mpq(10 ** 31 - 5, 10), gmpy2.mpq(-1, 8), gmpy2.mpq(0), gmpy2.mpq(10 ** 100, 7)]
    for q in qs:
        assert _decimal(q, 30) == to_decimal(q, 30)
        assert str(q) == __import__("exactgrasp.numbers", fromlist=["rational_to_text"]).rational_to_text(q)


_q = st.builds(lambda a, b: __import__("gmpy2").mpq(a, b), st.integers(-10 ** 60, 10 ** 60),
               st.integers(1, 10 ** 60))


def _mpq(a, b=1):
    import gmpy2

    return gmpy2.mpq(a, b)


@settings(max_examples=400)
@given(_q, st.sampled_from([1, 2, 5, 17, 30, 45, 70]), st.sampled_from([None, 1.0, 10.0, 0.1, 1e5]))
@example(_mpq(999995, 10 ** 6), 5, 1.0)        # rounds up into a new leading digit: 1.0000
@example(_mpq(25, 100), 1, 1.0)                # a tie: half to even, 0.2
@example(_mpq(35, 100), 1, 1.0)                # a tie: half to even, 0.4
@example(_mpq(10 ** 40 + 1, 10 ** 40), 30, 1.0)  # just above a power of ten (the double is 1.0)
@example(_mpq(10 ** 40 - 1, 10 ** 40), 30, 1.0)  # just below it (the double is 1.0 too)
@example(_mpq(10 ** 400, 3), 30, 1.0)          # beyond the doubles: the digit counts guess
@example(_mpq(-1, 10 ** 330), 30, 1.0)         # below the normal doubles
@example(_mpq(0), 30, 1.0)
def test_decimal_is_to_decimal_whatever_the_exponent_guess(q, digits, scale):
    """``_decimal`` fixes its exponent guess exactly: a good guess (``float(q)``), one or five
    decades off, or none at all give ``to_decimal``'s digits."""
    from exactgrasp.io.report import _decimal
    from exactgrasp.numbers import to_decimal

    try:
        approx = None if scale is None else float(q) * scale
    except OverflowError:
        approx = None
    assert _decimal(q, digits, approx) == to_decimal(q, digits)


TWO_DISCS = os.path.join(os.path.dirname(__file__), "data", "reports", "rectangle-two-discs.json")


@pytest.mark.parametrize("mode", ["auto", "exact", "float"])
@pytest.mark.parametrize("path", [TWO_DISCS, os.path.join(EX, "cup.json")])
def test_layout_writer_on_one_and_on_two_finger_polygons(path, mode):
    """Both fingers on one polygon share the contact texts; discs of two radii give two polygons,
    whose contacts must not be mixed up."""
    L = layout(load_scene(path), mode=mode)
    assert (L.polygons[0] is L.polygons[1]) == (path != TWO_DISCS)
    assert _streamed_text(L) == json.dumps(layout_json(L), indent=2)


@pytest.fixture(scope="module")
def two_discs_layout():
    L = layout(load_scene(TWO_DISCS))
    return L, json.dumps(layout_json(L), indent=2)


@pytest.mark.parametrize("limit", [1, 5, 200_000])
@pytest.mark.parametrize("batch", [1, 7, 256])
def test_layout_writer_caches_and_batches_do_not_change_the_text(two_discs_layout, limit, batch):
    """The writer's bounded caches (cleared when full) and its batches give the plain report's text."""
    from exactgrasp.io.jsonout import StreamedText
    from exactgrasp.io.report import _Memo

    L, plain = two_discs_layout
    enc = Encoder(limit=limit)
    memo = _Memo(enc)
    out = layout_json(L)
    out["stances"] = StreamedText(len(L.pieces), lambda: memo.table_batches(L.pieces, L.polygons, 2, batch), 2)
    assert dumps(out, enc) == plain
    assert dumps(out, enc) == plain  # a second pass over the same writer


def test_a_full_writer_cache_forgets_its_older_half():
    from exactgrasp.io.report import TABLE_CACHE, _Memo, _forget_older_half

    d = {k: str(k) for k in range(7)}
    _forget_older_half(d)
    assert list(d) == [4, 5, 6]
    assert _Memo(Encoder()).limit == TABLE_CACHE and _Memo(Encoder(limit=3)).limit == 3
