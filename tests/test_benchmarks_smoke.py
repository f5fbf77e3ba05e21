"""Smoke test of the benchmark suite (``benchmarks/run.py --smoke``), so it never rots.

Runs the real command in a child process (smallest size, one call per cell, brute force on
the ``diamond`` example only, memory children and the profiler included) and checks that it
prints the markdown table and writes finite times; plus quick checks of the scene
generators and of the helpers that the full run relies on.  Takes a few seconds.
"""
from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

#: The smoke run of the whole benchmark suite takes half a minute: run by hand (-m slow).
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "benchmarks"


def _load(name: str):
    """Import ``benchmarks/<name>.py`` (not a package) under a private module name, once."""
    key = f"_exactgrasp_bench_{name}"
    if key in sys.modules:
        return sys.modules[key]
    if str(BENCH) not in sys.path:
        sys.path.insert(0, str(BENCH))
    spec = importlib.util.spec_from_file_location(key, BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[key] = mod  # dataclasses resolve annotations through sys.modules
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench") / "results.json"
    proc = subprocess.run([sys.executable, str(BENCH / "run.py"), "--smoke", "--profile", "--out", str(out)],
                          capture_output=True, text=True, timeout=120, cwd=str(ROOT))
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout, json.loads(out.read_text())


def test_smoke_prints_table(smoke):
    stdout, _ = smoke
    head = "| family | n | " + " | ".join(f"{w} [{m}]" for w in ("layout", "depth", "drop-off", "depth+drop-off+cert")
                                         for m in ("exact", "auto", "float")) + " | brute-force | brute/exact depth |"
    assert head in stdout
    for row in ("| convex | 8 |", "| star | 8 |", "| convex-generic | 8 |", "| star-generic | 8 |",
                "| example `diamond` | 4 |"):
        assert row in stdout
    assert "| target | status | detail |" in stdout
    assert "cProfile of" in stdout


def test_smoke_times_are_finite(smoke):
    _, report = smoke
    run = _load("run")
    cells = report["results"]
    assert report["meta"]["sizes"] == [8]
    for fam in ("convex", "star", "convex-generic", "star-generic", "example"):
        for w in run.WORKLOADS:
            got = [c for c in cells if c["family"] == fam and c["workload"] == w and c["mode"] == "exact"]
            assert got, (fam, w)
            for c in got:
                assert c["status"] == "ok", c
                assert len(c["times"]) == 1
                assert all(math.isfinite(t) and t > 0 for t in c["times"])
                assert math.isfinite(c["median"]) and c["median"] > 0
    brute = [c for c in cells if c["workload"] == "brute-force"]
    assert [c["scene"] for c in brute] == ["diamond"]
    (ratio,) = report["ratios"]
    assert math.isfinite(ratio["ratio"]) and ratio["ratio"] > 0
    assert ratio["in_bracket"] is True  # exact depth sqrt(2) - 1 inside the voxel bracket
    assert report["memory"]["rss"]["ru_maxrss_after_kib"] > 0
    hwm = report["memory"]["rss"]["vm_hwm_after_kib"]  # Linux only
    assert hwm is None or hwm > 0
    assert report["memory"]["tracemalloc"]["tracemalloc_peak_bytes"] > 0
    assert sorted(report["memory"]["families"]) == sorted(report["meta"]["families"])
    assert report["profile"]["top_tottime"]


def test_smoke_user_facing_targets(smoke):
    """Issue 19's rows are formed in the smoke run too (start-up, CLI vs API, first call, the Crown)."""
    stdout, report = smoke
    user = report["user"]
    assert 0 < user["startup"]["import_cli_seconds"] < 5
    assert all(v["seconds"] > 0 for v in user["startup"]["depth_process"].values())
    assert all(v["first"] > 0 and v["warm_best"] > 0 for v in user["startup"]["first_call"].values())
    crown = user["crown"]
    assert crown["n"] == 7 and crown["modes"]["auto"]["best"] > 0
    assert crown["modes"]["auto"]["depth"] == pytest.approx(crown["modes"]["exact"]["depth"])
    assert [r["status"] for r in user["cli"]] == ["ok"] and user["cli"][0]["ratio"] > 0
    names = [t["target"] for t in report["user_targets"]]
    for key in ("CLI within 1.5x", "importtime", "whole process", "first depth call", "the Crown",
                "128-edge family", "drop-off <= 5 s", "peak memory", "verify"):
        assert any(key in name for name in names), key
    assert "| target | previous | this run | status |" in stdout


def test_smoke_float_is_certain_on_generic_scenes(smoke):
    """The generic families exist so that float mode can be measured: it must give a result
    (not decline) there, and the auto/float and exact/float targets must be formed from them."""
    _, report = smoke
    run = _load("run")
    scenes = _load("scenes")
    cells = report["results"]
    for fam in scenes.GENERIC_FAMILIES:
        for w in run.WORKLOADS:
            (c,) = [c for c in cells if c["family"] == fam and c["workload"] == w and c["mode"] == "float"]
            assert c["status"] == "ok", c  # not "uncertain": float decided every predicate
            assert c["n"] == 8 and math.isfinite(c["median"]) and c["median"] > 0
        depth = {c["mode"]: c["info"]["depth"] for c in cells
                 if c["family"] == fam and c["workload"] == "depth"}
        assert depth["float"] == pytest.approx(depth["exact"], rel=1e-9, abs=1e-12)
        assert depth["auto"] == depth["exact"]
    by_target = {t["target"]: t for t in report["targets"]}
    for key in ("auto/float", "exact/float"):
        (t,) = [t for name, t in by_target.items() if name.startswith(key)]
        assert t["status"] == "met", t
        assert "DECLINED" not in t["detail"]


def test_scenes_are_exact_baskets():
    import exactgrasp

    scenes = _load("scenes")
    assert set(scenes.GENERIC_FAMILIES) <= set(scenes.FAMILIES)
    for fam in scenes.FAMILIES:
        m = scenes.verified_scene(fam, 8)
        assert m == scenes.make_scene(fam, 8)  # seeded: reproducible
        s = exactgrasp.load_scene(scenes.scene_input(m))
        assert s.polygon.n == 8
        assert s.polygon.is_convex == fam.startswith("convex")
        # The constructed grasp is one of the layout's edge-edge basket pieces.
        baskets = [p for p in exactgrasp.layout(s).by_stability("basket")
                   if p.features == (("edge", 7), ("edge", 0))]
        assert baskets
        (c1, c2) = s.fingers
        assert any(p.start[0][1] <= c1.u <= p.end[0][1] or p.end[0][1] <= c1.u <= p.start[0][1]
                   for p in baskets)
    for fam in scenes.GENERIC_FAMILIES:  # no symmetry left for float mode to tie on
        m = scenes.make_scene(fam, 8)
        V = [tuple(Fraction(x) for x in v) for v in m["vertices"]]
        com = tuple(Fraction(x) for x in m["center_of_mass"])
        (x1, y1), (x2, y2) = (tuple(Fraction(x) for x in f) for f in m["fingers"])
        assert V[0][0] != 0 and com[0] != 0 and com[0] != V[0][0]  # bottom and com off the axis
        right, left = (V[1][0] - V[0][0], V[1][1] - V[0][1]), (V[0][0] - V[-1][0], V[0][1] - V[-1][1])
        assert right[1] * left[0] != -left[1] * right[0]  # the V edges' slopes are not mirror images
        assert (x1 + x2, y1) != (2 * com[0], y2)  # fingers not mirror images about the com
        assert Fraction(m["lemma_value"]) < 0
        assert max(Fraction(x).denominator for v in m["vertices"][:2] + m["vertices"][-1:] + [m["center_of_mass"]]
                   for x in v) < 10 ** 4  # short V and centre of mass
    big = scenes.make_scene("star", 128)
    s = exactgrasp.load_scene(scenes.scene_input(big))
    assert s.polygon.n == 128 and not s.polygon.is_convex


def test_mode_dispatch_and_fit():
    run = _load("run")
    assert run.MODES == ["exact", "auto", "float"]
    assert all(run.supports_mode(f) for f in run._api_fns("depth+drop-off+cert"))

    def no_mode(scene):
        return ("plain", scene)

    def with_mode(scene, mode="exact"):
        return (mode, scene)

    assert run.call_with_mode(no_mode, 1, "exact") == ("plain", 1)
    with pytest.raises(run.ModeUnsupported):
        run.call_with_mode(no_mode, 1, "float")
    assert run.call_with_mode(with_mode, 1, "float") == ("float", 1)
    assert run.fit_exponent([(8, 1.0), (16, 4.0), (32, 16.0)]) == pytest.approx(2.0)
    assert run.fit_exponent([(8, 1.0)]) is None
