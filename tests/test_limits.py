"""The limits of the input (exactgrasp/numbers/limits.py) and the hardened JSON reader
(exactgrasp/numbers/reader.py), through the public entry points: each refusal is one
InvalidSceneError / InvalidCertificateError naming the field, each legal extreme works."""
from __future__ import annotations

import json

import gmpy2
import pytest

from exactgrasp import load_scene
from exactgrasp.errors import EngineLimitError, InvalidCertificateError, InvalidNumberError, InvalidSceneError
from exactgrasp.numbers import Algebraic, Rational, limits, parse_rational, rational_to_text
from exactgrasp.numbers.reader import read_json

TRI = [["0", "0"], ["4", "0"], ["0", "3"]]


def scene_text(**extra) -> str:
    return json.dumps(dict({"vertices": TRI}, **extra))


def refused(source, field=None, match=None, error=InvalidSceneError):
    with pytest.raises(error) as ei:
        if error is InvalidSceneError:
            load_scene(source)
        else:
            read_json(source, error=error, numbers="python", what="certificate")
    if field is not None:
        assert ei.value.field == field, str(ei.value)
    if match is not None:
        assert match in str(ei.value), str(ei.value)
    assert "\n" not in str(ei.value)
    return ei.value


# ----------------------------------------------------------------------------- document
def test_file_size_limit(tmp_path, monkeypatch):
    path = tmp_path / "s.json"
    path.write_text(scene_text(description="x" * 5000))
    monkeypatch.setattr(limits, "MAX_FILE_BYTES", 1000)
    e = refused(str(path), field="", match="more than the limit of 1000")
    assert e.limit == "max_file_bytes"
    refused(scene_text(description="x" * 5000), match="more than the limit")


@pytest.mark.parametrize("depth", [65, 1000, 100_000])
def test_nesting_is_refused_before_parsing(depth):
    text = '{"vertices": ' + "[" * depth + "]" * depth + "}"
    e = refused(text, match="nesting deeper than 64")
    assert e.limit == "max_nesting"


def test_brackets_inside_strings_do_not_count_as_nesting():
    s = load_scene(scene_text(name="[" * 1000 + '\\"{' * 100))
    assert s.name.startswith("[[[")


def test_repeated_keys_are_refused_with_their_field():
    refused('{"vertices": [[0, 0], [1, 0], [0, 1]], "vertices": [[0, 0], [2, 0], [0, 1]]}',
            field="vertices", match="duplicate key")
    text = '{"vertices": [[0,0],[4,0],[0,3]], "fingers": [{"edge": 0, "u": "1/4", "u": "1/2"}, [0, 1]]}'
    refused(text, field="fingers[0].u", match="duplicate key 'u'")


@pytest.mark.parametrize("const", ["NaN", "Infinity", "-Infinity"])
def test_bare_constants_name_their_field(const):
    text = '{"vertices": [[0, 0], [4, 0], [0, %s]]}' % const
    refused(text, field="vertices[2][1]", match=f"{const} is not a finite number")


def test_non_utf8_is_refused_and_a_bom_ignored(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_bytes(scene_text(name="caf").encode() .replace(b"caf", b"caf\xe9"))
    refused(str(bad), match="is not UTF-8 text: byte")
    bom = tmp_path / "bom.json"
    bom.write_bytes(b"\xef\xbb\xbf" + scene_text().encode())
    assert load_scene(str(bom)).polygon.n == 3


@pytest.mark.parametrize("key, value", [("name", {}), ("name", 3), ("name", ["a"]), ("description", True),
                                        ("description", {"a": 1})])
def test_name_and_description_must_be_strings(key, value):
    refused(scene_text(**{key: value}), field=key, match="must be a string")


def test_name_and_description_strings_are_kept():
    assert load_scene(scene_text(name="tri", description="a triangle")).name == "tri"


# ----------------------------------------------------------------------------- numbers
def test_integers_beyond_4300_digits_are_exact():
    big = "7" * 5000
    for text in (scene_text(vertices=[["0", "0"], [big, "0"], ["0", "1"]]),
                 '{"vertices": [[0, 0], [%s, 0], [0, 1]]}' % big):
        s = load_scene(text)
        assert s.polygon.vertices[1][0] == parse_rational(big)
        assert rational_to_text(s.polygon.area) == rational_to_text(parse_rational(big) / 2)


def test_digit_limit_names_the_field():
    big = "1" * (limits.MAX_DIGITS + 1)
    e = refused(scene_text(vertices=[["0", "0"], [big, "0"], ["0", "1"]]), field="vertices[1][0]",
                match="more than the limit of 100000")
    assert len(str(e)) < 400
    refused('{"vertices": [[0, 0], [%s, 0], [0, 1]]}' % big, field="vertices[1][0]", match="digits")
    refused(scene_text(vertices=[["0", "0"], ["1/" + big, "0"], ["0", "1"]]), field="vertices[1][0]",
            match="the denominator has")


@pytest.mark.parametrize("text", ["1e100001", "1e-100001", "1e" + "1" * 5000, "2E+999999999999"],
                         ids=["e100001", "e-100001", "5000-digit-exponent", "e+999999999999"])
def test_exponents_beyond_the_limit(text):
    with pytest.raises(InvalidNumberError, match="exponent"):
        parse_rational(text)


def test_extreme_but_legal_exponents_are_exact():
    assert parse_rational("1e-100000") == Rational(1, 10 ** 100000)
    assert parse_rational("1e" + "0" * 5000 + "7") == 10 ** 7
    assert len(rational_to_text(parse_rational("3e99999"))) == 100000


@pytest.mark.parametrize("coeffs, limit", [
    ([1] * 100_001, "max_root_degree"),
    ([-gmpy2.mpz(10) ** 30000, 0, 1], "max_root_bits"),
    ([-gmpy2.mpz(2) ** 40000] + [0] * 40 + [1], "max_root_size"),
], ids=["degree", "bits", "size"])
def test_root_limits(coeffs, limit):
    text = f"root([{', '.join(str(gmpy2.mpz(c)) for c in coeffs)}], [0, 1])"
    with pytest.raises(InvalidNumberError) as ei:
        Algebraic.from_text(text)
    assert ei.value.limit == limit and len(str(ei.value)) < 400


def test_root_limits_are_checked_by_the_certificate_reader(monkeypatch):
    huge = "root([" + ", ".join(["1"] * 1000) + "], [0, 1])"
    e = refused(json.dumps({"format": "x", "depth": huge}), error=InvalidCertificateError, field="depth",
                match="beyond the limit of 64")
    assert e.limit == "max_root_degree"
    monkeypatch.setattr(limits, "MAX_ROOT_NUMBERS", 2)
    refused(json.dumps({"a": ["root([1, 1], [-2, 0])"] * 3}), error=InvalidCertificateError,
            match="3 root(...) numbers, more than the limit of 2")


def test_certificate_integers_are_indices():
    assert read_json('{"edge": 12, "x": 0.5}', error=InvalidCertificateError, numbers="python") == \
        {"edge": 12, "x": 0.5}
    refused('{"edge": %s}' % ("9" * 5000), error=InvalidCertificateError, field="edge",
            match="limit of 1000 for an index")


def test_root_limits_leave_genuine_numbers_alone():
    x = Algebraic.from_text("root([-2, 0, 1], [1, 2])")
    assert x * x == 2


# ----------------------------------------------------------------------------- disc tolerance
def test_tiny_disc_tolerance_is_an_engine_limit_not_a_crash():
    from exactgrasp import problem_of

    s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]], "fingers": [["1", "0"], ["3", "0"]],
                    "finger_radius": "1", "disc_tolerance": "1e-18"})
    with pytest.raises(EngineLimitError) as ei:
        problem_of(s)
    assert ei.value.limit == "disc_polygon_vertices" and ei.value.exit_status == 4


def test_a_long_edge_index_is_out_of_range_not_a_crash():
    text = '{"vertices": %s, "fingers": [{"edge": %s, "u": "1/2"}, [0, 1]]}' % (json.dumps(TRI), "7" * 5000)
    refused(text, field="fingers[0].edge", match="out of range 0..2")
