"""JSON reports: the streamed layout report is the plain report's text, written in O(output)."""
from __future__ import annotations

import io
import json
import os
import sys

import pytest
from hypothesis import given, settings, strategies as st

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
