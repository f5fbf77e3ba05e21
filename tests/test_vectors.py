"""The exact test-vector writer :func:`exactgrasp.io.vectors.write_vectors`."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from exactgrasp.io.vectors import FORMAT, generated_scene, write_vectors
from exactgrasp.numbers import Algebraic
from exactgrasp.verify import verify

ROOT = Path(__file__).resolve().parent.parent
SEEDS = range(4)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("vectors")
    return out, write_vectors(out, seeds=SEEDS)


@pytest.mark.slow  # every bundled example proved: about a minute
def test_files_written(written):
    out, paths = written
    names = [os.path.basename(p) for p in paths]
    assert names[-2:] == ["index.json", "README.md"]
    assert all(os.path.isfile(p) for p in paths)
    assert sorted(os.listdir(out)) == sorted(names)
    for stem in ("cup", "diamond", "hexagon", "not-a-basket", "notched-block"):
        assert f"example-{stem}.json" in names
    generated = [n for n in names if n.startswith("generated-")]
    assert len(generated) >= 3


@pytest.mark.slow  # every bundled example proved: about a minute
def test_index_and_readme(written):
    out, paths = written
    index = json.loads((out / "index.json").read_text(encoding="utf-8"))
    assert index["format"] == FORMAT
    assert "root([c0, c1, ..., cn], [lo, hi])" in index["number_convention"]
    files = [os.path.basename(p) for p in paths[:-2]]
    assert [e["file"] for e in index["vectors"]] == files
    readme = (out / "README.md").read_text(encoding="utf-8")
    assert "Number convention" in readme and "exactgrasp-certificate/1" in readme


@pytest.mark.slow  # every bundled example proved: about a minute
def test_every_certificate_verifies(written):
    out, paths = written
    index = json.loads((out / "index.json").read_text(encoding="utf-8"))
    for entry in index["vectors"]:
        v = json.loads((out / entry["file"]).read_text(encoding="utf-8"))
        assert set(v) == {"format", "name", "source", "scene", "layout", "depth", "drop_off", "certificate"}
        cert = v["certificate"]
        r = verify(cert)
        assert r.ok, (entry["file"], r.failure)
        assert entry["verified"] is True and entry["verify_failure"] is None
        assert v["scene"] == cert["scene"]
        assert entry["depth"] == cert.get("depth")
        if cert["basket"] and cert["depth"] is not None:
            # The report and the certificate state the same exact depth.
            assert Algebraic.from_text(v["depth"]["depth"]["exact"]) == Algebraic.from_text(cert["depth"])
        if v["drop_off"].get("sigma1") is not None:
            assert entry["sigma1_squared"] == cert["drop_off"]["sigma1_squared"]
            assert v["drop_off"]["margin"]["exact"] == cert["drop_off"]["margin"]


@pytest.mark.slow  # every bundled example proved: about a minute
def test_deterministic_across_processes(written, tmp_path):
    """A second run, in a fresh interpreter with another hash seed, writes the same bytes."""
    out, paths = written
    other = tmp_path / "again"
    code = ("import sys; from exactgrasp.io.vectors import write_vectors; "
            "write_vectors(sys.argv[1], seeds=range(2), examples=False)")
    env = dict(os.environ, PYTHONHASHSEED="12345", PYTHONPATH=str(ROOT))
    subprocess.run([sys.executable, "-c", code, str(other)], check=True, env=env)
    again = [n for n in os.listdir(other) if n.startswith("generated-")]
    assert again
    for name in again:
        assert (other / name).read_bytes() == (out / name).read_bytes(), name


@pytest.mark.slow
def test_one_generated_vector_is_verified(tmp_path):
    """One generated scene (the CLI's test in tests/test_cli.py is the quick run of the same), its proved certificate verified and its report and
    certificate stating the same depth (same bytes on a rerun: the slow tests)."""
    a = write_vectors(tmp_path / "a", seeds=range(1), examples=False)
    index = json.loads((tmp_path / "a" / "index.json").read_text(encoding="utf-8"))
    assert index["vectors"]
    for entry in index["vectors"]:
        v = json.loads((tmp_path / "a" / entry["file"]).read_text(encoding="utf-8"))
        cert = v["certificate"]
        assert verify(cert).ok and entry["verified"] is True
        assert cert["format"] == "exactgrasp-certificate/3" and entry["depth"] == cert.get("depth")


def test_generated_scene_is_deterministic():
    assert generated_scene(3) == generated_scene(3)
    assert generated_scene(3) != generated_scene(4)


@pytest.mark.slow
def test_rerun_in_process_same_bytes(tmp_path):
    a = write_vectors(tmp_path / "a", seeds=range(1), examples=False)
    b = write_vectors(tmp_path / "b", seeds=range(1), examples=False)
    assert [os.path.basename(p) for p in a] == [os.path.basename(p) for p in b]
    for p, q in zip(a, b):
        assert Path(p).read_bytes() == Path(q).read_bytes()
