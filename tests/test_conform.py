"""exactgrasp.conform: the answer schema, the exact comparison, the suites and the oracle."""
from __future__ import annotations

import json

import pytest

from exactgrasp.conform import GraspOracle, load_suite
from exactgrasp.conform.compare import Verdict, compare_answer
from exactgrasp.conform.exact import exact_answers
from exactgrasp.conform.generate import suite_path
from exactgrasp.conform.schema import ClaimKind, parse_fields, read_answer
from exactgrasp import load_scene
from exactgrasp.conform import scenes as _scenes
from exactgrasp.conform.scenes import SUITE_VERSIONS
from exactgrasp.errors import InvalidOptionError, MalformedAnswerError, OracleDisagreementError
from exactgrasp.numbers import Rational

TOL = Rational(1, 10**6)
_FIXED = {"basic": _scenes.basic(), "degenerate": _scenes.degenerate(), "non-convex": _scenes.fixed_non_convex()}


def _case(suite, cid):
    return next(c for c in load_suite(suite).cases if c.id == cid)


def _verdicts(exact, answer, tol=TOL, fields=None):
    return {o.quantity: str(o.verdict) for o in compare_answer(exact, read_answer(answer, fields), tol)}


# ----------------------------------------------------------------------------- schema
@pytest.mark.parametrize("raw, kind", [
    (0.5, ClaimKind.APPROX), ("3/8", ClaimKind.APPROX), ("1e-3", ClaimKind.APPROX),
    ([1, 2], ClaimKind.INTERVAL), ({"interval": ["1/3", "1/2"]}, ClaimKind.INTERVAL),
    ({"lower": 1, "upper": 2}, ClaimKind.INTERVAL), ({"value": 1.5, "interval": [1, 2]}, ClaimKind.APPROX),
    ({"exact": "root([-2, 0, 1], [1, 2])"}, ClaimKind.EXACT), ("inf", ClaimKind.INFINITE),
])
def test_number_forms(raw, kind):
    assert read_answer({"depth": raw}).get("depth").kind == kind


def test_numbers_are_read_at_their_digits():
    # JSON text 0.1 is 1/10 (decimal digits), a Python double is its exact binary value.
    assert read_answer('{"depth": 0.1}').get("depth").value == Rational(1, 10)
    assert read_answer({"depth": 0.1}).get("depth").value != Rational(1, 10)


@pytest.mark.parametrize("text, field", [
    ("not json", "output"), ("[1, 2]", "output"), ('{"basket": "yes"}', "basket"),
    ('{"depth": [2, 1]}', "depth"), ('{"depth": "NaN"}', "depth"), ('{"depth": {"note": 1}}', "depth"),
    ('{"limiting_kind": 3}', "limiting_kind"), ('{"depth": {"exact": "root(x)"}}', "depth"),
    ('{"caged": 1}', "caged"),
])
def test_malformed_answers_name_the_field(text, field):
    with pytest.raises(MalformedAnswerError) as e:
        read_answer(text)
    assert e.value.field.startswith(field)


def test_field_mappings_paths_lists_and_alternatives():
    out = {"r": {"ok": True, "esc": [{"k": "single-finger-edge"}, {"k": "single-finger-edge"}]},
           "d": None, "fallback": {"lower": "0.4", "upper": "0.5"}}
    a = read_answer(out, parse_fields(["basket=r.ok", "depth=d|fallback", "limiting_kind=r.esc.*.k"]))
    assert a.get("basket") is True
    assert a.get("depth").interval == (Rational(2, 5), Rational(1, 2))
    assert a.get("limiting_kind") == ("single-finger-edge",)
    assert read_answer({"first_puncture": "1/4"}).get("depth_theorem1").value == Rational(1, 4)
    with pytest.raises(InvalidOptionError):
        parse_fields(["colour=x"])
    with pytest.raises(InvalidOptionError):
        parse_fields(["nonsense"])


# ----------------------------------------------------------------------------- comparison
def test_tolerance_boundary_is_decided_exactly():
    # A rational exact value: v + tol is inside, v + tol + 1e-30 is not (no float could tell them apart).
    ex = {"basket": True, "stability": "basket", "reason": "", "depth": {"status": "proved",
          "value": {"exact": "1/3", "decimal": "0.333"}}, "sigma1": {"exact": "1000", "decimal": "1000"}}
    third = Rational(1, 3)
    assert _verdicts(ex, {"depth": str(third + TOL)})["depth"] == "agree"
    assert _verdicts(ex, {"depth": str(third + TOL + Rational(1, 10**30))})["depth"] == "off"
    assert _verdicts(ex, {"depth": str(third - TOL)})["depth"] == "agree"
    # above 1 the tolerance is relative: 1000 * 1e-6 = 1e-3
    assert _verdicts(ex, {"sigma1": "1000.001"})["sigma1"] == "agree"
    assert _verdicts(ex, {"sigma1": "1000.0011"})["sigma1"] == "off"
    # an interval is right when it holds the value, whatever its width
    assert _verdicts(ex, {"sigma1": [0, 10**6]})["sigma1"] == "agree"
    assert _verdicts(ex, {"sigma1": ["1000.5", 1001]})["sigma1"] == "off"
    # an exact claim must be equal
    assert _verdicts(ex, {"depth": {"exact": "1/3"}})["depth"] == "agree"
    assert _verdicts(ex, {"depth": {"exact": "333333/1000000"}})["depth"] == "off"


def test_irrational_depth_against_diamond():
    ex = _case("basic", "diamond").exact
    v = _verdicts(ex, {"basket": True, "depth": 0.41421356237, "depth_theorem1": [0.41, 0.42],
                       "sigma1": 2.828427, "limiting_kind": "single-finger-edge", "caged": False})
    assert v == {"basket": "agree", "depth": "agree", "depth_theorem1": "agree", "sigma1": "agree",
                 "margin": "skipped", "limiting_kind": "agree", "limiting_kind_theorem1": "skipped"}
    bad = _verdicts(ex, {"basket": True, "depth": 0.4143, "sigma1": "inf", "limiting_kind": ["contour-stationary"]})
    assert (bad["depth"], bad["sigma1"], bad["limiting_kind"]) == ("off", "wrong verdict", "wrong verdict")
    assert _verdicts(ex, {"basket": True, "caged": True})["depth"] == "wrong verdict"


def test_not_a_basket_verdicts():
    ex = _case("basic", "not-a-basket").exact
    assert _verdicts(ex, {"basket": False, "depth": 1})["depth"] == "n/a"
    v = _verdicts(ex, {"basket": True, "depth": 1})
    assert v["basket"] == v["depth"] == "wrong verdict"
    assert _verdicts(ex, {"depth": 1})["depth"] == "wrong verdict"  # a depth claims a basket
    assert _verdicts(ex, {})["basket"] == "skipped"


def test_a_bracket_is_consistent_not_agree():
    ex = {"basket": True, "stability": "basket", "reason": "",
          "depth": {"status": "bracket", "value": None, "lower": {"exact": "1/4", "decimal": "0.25"},
                    "upper": {"exact": "1/2", "decimal": "0.5"}}}
    assert _verdicts(ex, {"depth": 0.3})["depth"] == "consistent (bracket)"
    assert _verdicts(ex, {"depth": [0.1, 0.26]})["depth"] == "consistent (bracket)"
    assert _verdicts(ex, {"depth": 0.6})["depth"] == "off"
    assert _verdicts(ex, {"depth": "inf"})["depth"] == "wrong verdict"
    caged = dict(ex, depth={"status": "caged", "value": None, "lower": None, "upper": None})
    assert _verdicts(caged, {"depth": "inf"})["depth"] == "agree"
    assert _verdicts(caged, {"caged": True})["depth"] == "agree"
    assert _verdicts(caged, {"depth": 3})["depth"] == "wrong verdict"


# ----------------------------------------------------------------------------- suites
@pytest.mark.parametrize("name", sorted(SUITE_VERSIONS))
def test_suite_files_match_their_definitions(name):
    doc = json.loads(suite_path(name).read_text(encoding="utf-8"))
    assert doc["id"] == f"{name}/{SUITE_VERSIONS[name]}"
    # The fixed scenes must be the definitions' (the drawn ones are fixed by the file itself: a new
    # hypothesis may draw others, which is a new version of the suite only when it is regenerated).
    drawn = "drawn by exactgrasp.testing"
    fixed = [tuple(d) for d in _FIXED[name]]
    assert [(c["id"], c["family"], c["label"], c["scene"]) for c in doc["cases"] if drawn not in c["label"]] == fixed, \
        "the suite's scenes changed: regenerate it (python -m exactgrasp.conform.generate) and bump its version"
    for c in doc["cases"]:
        if drawn in c["label"]:
            assert load_scene(c["scene"]).fingers is not None and c["exact"]["basket"]
    assert all("error" not in c["exact"] for c in doc["cases"]), "an engine error is cached in the suite"
    assert len({c["id"] for c in doc["cases"]}) == len(doc["cases"])


@pytest.mark.parametrize("suite, cid", [("basic", "not-a-basket"), ("basic", "diamond"), ("degenerate", "lemma-zero"),
                                        ("degenerate", "horizontal-both"), ("degenerate", "moment-1e-12"),
                                        ("degenerate", "convex-vertex")])
def test_cached_answers_are_recomputed_identically(suite, cid):
    c = _case(suite, cid)
    fresh = exact_answers(c.scene)
    strip = lambda d: {k: v for k, v in d.items() if k != "seconds"}  # noqa: E731
    assert strip(fresh) == strip(c.exact)


def test_degenerate_suite_has_the_hard_cases():
    s = load_suite("degenerate/2")
    fams = {c.family for c in s.cases}
    assert {"tie", "not-a-basket", "horizontal", "vertex", "symmetric", "scale", "parallel"} <= fams
    st = {c.id: c.exact["stability"] for c in s.cases}
    assert (st["lemma-zero"], st["lemma-positive-1e-12"], st["horizontal-both"]) == ("degenerate", "unstable", "degenerate")
    assert st["moment-1e-12"] == "not-equilibrium"


def test_random_suite_draws_basket_scenes():
    s = load_suite("random-3", seed=5)
    assert len(s.cases) == 3 and s.id.startswith("random-3/seed5/")
    assert all(c.exact is None for c in s.cases)
    assert len({json.dumps(c.scene, sort_keys=True) for c in s.cases}) == 3


def test_directory_suite(tmp_path):
    from exactgrasp.io.vectors import write_vectors

    (tmp_path / "a.json").write_text(json.dumps({"vertices": [["0", "0"], ["1", "0"], ["0", "1"]]}))
    (tmp_path / "index.json").write_text("{}")
    s = load_suite(str(tmp_path))
    assert [c.id for c in s.cases] == ["a"]
    with pytest.raises(InvalidOptionError):
        load_suite(str(tmp_path / "missing"))
    del write_vectors


def test_unknown_suite_and_version():
    with pytest.raises(InvalidOptionError):
        load_suite("nope")
    with pytest.raises(InvalidOptionError):
        load_suite("degenerate/0")


# ----------------------------------------------------------------------------- oracle
def test_oracle_check_and_require():
    c = _case("basic", "diamond")
    oracle = GraspOracle(require=["basket", "sigma1"])
    with pytest.raises(OracleDisagreementError) as e:
        oracle.check({"basket": True}, c)
    assert isinstance(e.value, AssertionError) and "sigma1" in str(e.value)
    oracle.check({"basket": True, "sigma1": 2.8284271247}, c)

    class Result:  # an object with attributes is read like a mapping
        basket = True
        depth = 0.41421356237

    GraspOracle().check(Result(), c)
    # a scene that is not a suite case is solved once and cached
    out = oracle.check({"basket": False}, _case("basic", "not-a-basket").scene)
    assert str(out[0].verdict) == "agree"
    assert Verdict.AGREE == "agree"
