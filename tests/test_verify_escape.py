"""Forgeries of the escape proof (``exactgrasp/verify/escape.py``) that a genuine certificate's
own pieces make: each must be rejected (or refused as malformed), never accepted."""
from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from exactgrasp import depth, load_scene
from exactgrasp.api import problem_of
from exactgrasp.errors import InvalidCertificateError
from exactgrasp.io.certificate import _pack, depth_certificate
from exactgrasp.verify import verify
from exactgrasp.verify.escape import decode_tree

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="module")
def diamond():
    """The diamond's proved-depth certificate (format /3), through JSON."""
    s = problem_of(load_scene(EXAMPLES / "diamond.json"))
    return json.loads(json.dumps(depth_certificate(s, depth(s))))


def _verdict(cert):
    try:
        rep = verify(cert)
    except InvalidCertificateError:
        return "malformed", None
    return (rep.verdict if rep.ok else "rejected"), rep


def _complete(dims):
    """Preorder codes of the complete tree halving ``dims`` in turn (2-bit codes, 0 a leaf)."""
    if not dims:
        return [0]
    return [dims[0] + 1] + _complete(dims[1:]) + _complete(dims[1:])


def test_genuine_is_verified(diamond):
    assert _verdict(diamond)[0] == "verified"


def test_a_cage_sealed_away_from_the_grasp_is_rejected(diamond):
    # The diamond hangs between its fingers (depth sqrt(2) - 1): it is not caged.  The forged
    # domain is the square of centre positions within 1/sqrt(2) of finger 1, where finger 1 is
    # deep inside the part at every rotation: every leaf is blocked, so an interior leaf is
    # "sealed by blocked leaves alone".  The grasp pose (centre of mass at (2, 0)) is outside
    # that domain, so no leaf holds it and the region says nothing about the grasp.
    c = copy.deepcopy(diamond)
    e = c["escape"]
    cell = [0, 0, 1, 1, 2, 2, 2]  # 4 x 4 centre positions, 8 angle slices per chart
    codes = _complete(cell) + _complete(cell)
    e.update(domain={"x0": "1/2", "y0": "-3/2", "size": "1"}, nodes=len(codes), tree=_pack(codes, 2), caged=True)
    leaves, _ = decode_tree(e["tree"], e["nodes"], "escape.tree")
    e["region"] = _pack([1 if k[1] in (1, 2) and k[3] in (1, 2) and k[5] < 8 else 0 for k in leaves], 1)
    for key in ("lower", "upper", "lift", "chain"):
        e.pop(key, None)
    c.update(caged=True, depth=None, critical=[])
    verdict, rep = _verdict(c)
    assert verdict == "rejected", (verdict, rep and rep.proved)
    assert "no leaf holds the grasp pose" in rep.failure


def test_an_unknown_escape_method_is_refused(diamond):
    c = copy.deepcopy(diamond)
    c["escape"]["method"] = "trust-me/1"
    assert _verdict(c)[0] == "malformed"
    del c["escape"]["method"]
    assert _verdict(c)[0] == "malformed"


def test_entries_the_escape_check_does_not_read_are_not_verified(diamond):
    # A stated entry no claim reads is reported as not proved (verdict partial), never passed
    # over: an unknown key of the escape entry, critical points of a bracket-only certificate,
    # a route stated beside a stopped proof's missing upper bound.
    c = copy.deepcopy(diamond)
    c["escape"]["note"] = "the part is caged"
    verdict, rep = _verdict(c)
    assert verdict == "partial" and any("'escape.note'" in u for u in rep.unchecked), rep.unchecked
    c = copy.deepcopy(diamond)
    c["depth"] = None  # a bracket: the critical points are of no depth
    verdict, rep = _verdict(c)
    assert verdict == "partial" and any("'critical'" in u for u in rep.unchecked), rep.unchecked
    c = copy.deepcopy(diamond)
    c["escape"]["upper"] = None  # a stopped proof: only the lower bound
    c["depth"] = None
    c["critical"] = []
    verdict, rep = _verdict(c)
    assert verdict == "partial" and any("'escape.chain'" in u for u in rep.unchecked), rep.unchecked


def test_too_many_critical_points_are_refused_quickly(diamond):
    import time

    c = copy.deepcopy(diamond)
    c["critical"] = c["critical"] * (20_000 // len(c["critical"]) + 1)
    t = time.process_time()
    assert _verdict(c)[0] == "malformed"
    assert time.process_time() - t < 10


@pytest.mark.parametrize("prefix", [("escape",), ("critical",)])
def test_escape_entries_of_a_wrong_shape_are_malformed_not_a_crash(diamond, prefix):
    from test_verify import wrong_shapes_sweep

    assert wrong_shapes_sweep(diamond, prefix) > 10
