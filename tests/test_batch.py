"""Batch certification (exactgrasp.io.batch, ``exactgrasp batch``): 50 parts with 5 bad ones, a SIGKILL
half-way and a resume that loses and repeats nothing, a torn last line, budgets, poses, openings,
and the Dask backend on a LocalCluster bound to 127.0.0.1 writing the same file as the pool."""
from __future__ import annotations

import importlib.util
import json
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import exactgrasp
from exactgrasp.cli import main
from exactgrasp.errors import InvalidCatalogError
from exactgrasp.io.batch.output import ResultsFile

ROOT = Path(__file__).resolve().parent.parent
DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}
DIAMOND_DEPTH = "root([-1, 2, 1], [2/5, 3/7])"


def _scenes():
    key = "_exactgrasp_bench_scenes"
    if key not in sys.modules:
        spec = importlib.util.spec_from_file_location(key, ROOT / "benchmarks" / "scenes.py")
        mod = importlib.util.module_from_spec(spec)
        sys.modules[key] = mod
        spec.loader.exec_module(mod)
    return sys.modules[key]


def part(i: int, n: int = 8, with_id: bool = True):
    sc = _scenes()
    m = sc.scene_input(sc.make_scene(sc.FAMILIES[i % len(sc.FAMILIES)], n, seed=i))
    if with_id:
        m["id"] = f"part-{i:03d}"
    return m


BAD = [
    "{not json",
    json.dumps({"id": "two-vertices", "vertices": [[0, 0], [1, 0]]}),
    json.dumps({"id": "off-boundary", "vertices": [[0, 0], [4, 0], [0, 3]], "fingers": [[1, 1], [0, 1]]}),
    json.dumps({"id": "unknown-key", "vertices": [[0, 0], [4, 0], [0, 3]], "fingerz": []}),
    json.dumps({"id": "no-fingers", "vertices": [[0, 0], [4, 0], [0, 3]]}),
]


def write_catalog(path: Path, good: int, bad=(), n: int = 8):
    lines = [json.dumps(part(i, n)) for i in range(good)]
    for k, b in enumerate(bad):  # spread the bad lines through the catalog
        lines.insert(min(len(lines), 7 * k + 3), b)
    path.write_text("\n".join(lines) + "\n")
    return path


def records(path: Path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def fast_batch(*args, **kw):
    kw.setdefault("fast", True)
    return exactgrasp.batch(*args, **kw)


def run_cli(capsys, *argv):
    # The batch machinery is the point here: depth by the contour search (milliseconds); the
    # proved depth in a batch has its own test below.
    if argv and argv[0] == "batch" and "--fast" not in argv:
        argv = argv + ("--fast",)
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_fifty_parts_five_bad(capsys, tmp_path):
    cat = write_catalog(tmp_path / "c.jsonl", 45, BAD)
    out = tmp_path / "out.jsonl"
    rc, text, err = run_cli(capsys, "batch", str(cat), "-o", str(out), "--workers", "2", "--no-progress")
    assert rc == 1 and "5 part(s) failed" in err
    recs = records(out)
    assert len(recs) == 50 and len({r["key"] for r in recs}) == 50
    assert sum(r["status"] == "ok" for r in recs) == 45
    errors = [r for r in recs if r["status"] == "error"]
    assert len(errors) == 5 and all(r["error"]["exit_status"] == 2 and "\n" not in r["error"]["message"]
                                    for r in errors)
    assert {r["key"] for r in errors} == {"c:4", "two-vertices", "off-boundary", "unknown-key", "no-fingers"}
    assert all(r["results"]["depth"]["basket"] and r["results"]["drop-off"]["sigma1"] for r in recs
               if r["status"] == "ok")
    # The file is in catalog order, whatever order the workers finished in.
    order = [json.loads(l).get("id", f"c:{k + 1}") if l.startswith("{\"") else f"c:{k + 1}"
             for k, l in enumerate(cat.read_text().splitlines())]
    assert [r["key"] for r in recs] == order
    assert "| ok" in text and "45" in text and "| error" in text
    # Resume: nothing to do, same file.
    before = out.read_bytes()
    rc, text, _ = run_cli(capsys, "batch", str(cat), "-o", str(out), "--workers", "2", "--no-progress")
    assert rc == 0 and out.read_bytes() == before and "already in the output (skipped) | 50" in text


def test_sigkill_half_way_then_resume(tmp_path):
    cat = write_catalog(tmp_path / "c.jsonl", 16, n=16)
    out = tmp_path / "out.jsonl"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT)] + sys.path))
    proc = subprocess.Popen([sys.executable, "-m", "exactgrasp", "batch", str(cat), "-o", str(out), "--workers", "2",
                             "--no-progress", "--fast"], env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_bytes().count(b"\n") >= 4:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the main process and its workers, mid-run
    proc.wait()
    written = out.read_bytes()
    n_before = written.count(b"\n")
    assert 4 <= n_before < 16, n_before
    # A crash mid-write leaves at most a torn last line: simulate one on top of the kill.
    with open(out, "ab") as fh:
        fh.write(b'{"key":"part-015","id":"part-0')
    run = fast_batch(str(cat), output=str(out), workers=0)
    assert len(list(run)) == 16 - n_before and run.skipped == n_before and run.torn > 0
    recs = records(out)
    assert sorted(r["key"] for r in recs) == [f"part-{i:03d}" for i in range(16)]  # none lost, none twice
    assert all(r["status"] == "ok" for r in recs)
    # The resumed file is the file of an uninterrupted run, byte for byte.
    ref = tmp_path / "ref.jsonl"
    list(fast_batch(str(cat), output=str(ref), workers=0))
    assert out.read_bytes() == ref.read_bytes()


def test_budget_hits_are_recorded_and_the_worker_goes_on(tmp_path):
    parts = [("heavy", part(1, 256, with_id=False)), ("light", DIAMOND)]
    out = tmp_path / "out.jsonl"
    results = {r.key: r for r in fast_batch(parts, ops=("drop-off",), output=str(out), workers=0, budget=0.1)}
    heavy = results["heavy"].record
    assert heavy["status"] == "budget" and heavy["budget"]["seconds"] == 0.1 and heavy["results"] == {}
    assert results["light"].status == "ok"  # the watchdog left nothing behind in this process
    # Resuming with --retry-failed and no budget finishes the part.
    run = fast_batch(parts, ops=("drop-off",), output=str(out), workers=0, retry_failed=True)
    assert [r.key for r in run] == ["heavy"] and records(out)[0]["status"] == "ok"


def test_poses_openings_and_bad_poses(tmp_path):
    m = dict(DIAMOND, id="d", openings=["2", "3"],
             poses=[{"name": "as-drawn"}, {"name": "quarter", "rotation": {"degrees": 90}},
                    {"name": "t", "rotation": {"t": "1/8"}}, {"name": "pair", "rotation": {"pair": [3, 4]}},
                    {"name": "thirty", "rotation": {"degrees": 30}},
                    {"name": "not-unit", "rotation": {"cos": "1/2", "sin": "1/2"}}])
    recs = {r.key: r.record for r in fast_batch([m], ops=("depth", "drop-off"), workers=0)}
    assert recs["d@as-drawn"]["results"]["depth"]["depth"]["exact"] == DIAMOND_DEPTH
    held = recs["d@as-drawn"]["results"]["drop-off"]["openings"]
    assert [o["held"] for o in held] == [True, False]  # sigma1 = 2 sqrt 2 lies between 2 and 3
    assert held[0]["margin"]["exact"] == "root([-4, 4, 1], [4/5, 5/6])"  # 2 sqrt 2 - 2
    assert recs["d@quarter"]["rotation"] == {"cos": "0", "sin": "1"}
    assert recs["d@t"]["rotation"] == {"cos": "63/65", "sin": "16/65"}
    # Finger lines of action through the centre of mass: still a basket when turned, same depth.
    assert recs["d@t"]["results"]["depth"]["basket"] is True
    assert recs["d@pair"]["rotation"] == {"cos": "3/5", "sin": "4/5"}
    assert recs["d@thirty"]["status"] == "error" and "not rational" in recs["d@thirty"]["error"]["message"]
    assert "'t': '" in recs["d@thirty"]["error"]["message"]
    assert recs["d@not-unit"]["status"] == "error" and "not 1" in recs["d@not-unit"]["error"]["message"]


def test_folder_of_dxf_files_with_sidecars(capsys, tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    folder = tmp_path / "parts"
    (folder / "sub").mkdir(parents=True)
    for name in ("a", "sub/b"):
        doc = ezdxf.new()
        doc.modelspace().add_lwpolyline([(0, 0), (2, -2), (4, 0), (2, 2)], close=True)
        doc.saveas(folder / f"{name}.dxf")
    (folder / "a.json").write_text(json.dumps({"fingers": [["1", "-1"], ["3", "-1"]]}))
    (folder / "c.json").write_text(json.dumps(DIAMOND))
    (folder / "d.json").write_text(json.dumps(dict(DIAMOND, poses=[{"name": "x"}, {"name": "y",
                                                                              "rotation": {"degrees": 180}}])))
    (folder / "notes.txt").write_text("not a part")
    out = tmp_path / "out.jsonl"
    rc, _, _ = run_cli(capsys, "batch", str(folder), "-o", str(out), "--workers", "0", "--ops", "depth")
    recs = {r["key"]: r for r in records(out)}
    assert sorted(recs) == ["a.dxf", "c.json", "d.json@x", "d.json@y", "sub/b.dxf"] and rc == 1  # sub/b: no fingers
    assert recs["d.json@y"]["rotation"] == {"cos": "-1", "sin": "0"} and recs["d.json@y"]["status"] == "ok"
    assert recs["a.dxf"]["results"]["depth"]["depth"]["exact"] == DIAMOND_DEPTH
    assert recs["a.dxf"]["input"]["format"] == "dxf" and recs["a.dxf"]["input"]["floats"] == "shortest-repr"
    assert recs["c.json"]["input"]["floats"].startswith("none")
    assert recs["sub/b.dxf"]["status"] == "error"
    # A glob gives the same ids relative to its fixed prefix.
    out2 = tmp_path / "out2.jsonl"
    run_cli(capsys, "batch", str(folder) + "/**/*.dxf", "-o", str(out2), "--workers", "0", "--ops", "depth")
    assert [r["key"] for r in records(out2)] == ["a.dxf", "sub/b.dxf"]


def test_results_come_as_they_complete_and_resume_rules(tmp_path):
    # Heavy enough that its drop-off outlasts a worker's start-up and three diamonds on the other.
    parts = [("heavy", part(2, 256, with_id=False))] + [(f"light{i}", DIAMOND) for i in range(3)]
    first = next(iter(fast_batch(parts, ops=("drop-off",), workers=2)))
    assert first.key != "heavy" and first.worker.startswith("pid ")
    out = tmp_path / "o.jsonl"
    list(fast_batch(parts[1:], ops=("depth",), output=str(out), workers=0))
    # Lines computed with other operations are run again (and replaced), the rest skipped.
    run = fast_batch(parts[1:], ops=("depth",), output=str(out), workers=0, mode="exact")
    assert len(list(run)) == 3 and all(r["mode"] == "exact" for r in records(out)) and len(records(out)) == 3


def test_bad_catalogs_and_options_are_one_line(capsys, tmp_path):
    rc, _, err = run_cli(capsys, "batch", str(tmp_path / "missing.jsonl"), "-o", str(tmp_path / "o.jsonl"))
    assert rc == 2 and "no such catalog" in err and err.count("\n") == 1
    cat = write_catalog(tmp_path / "c.jsonl", 1)
    rc, _, err = run_cli(capsys, "batch", str(cat), "-o", str(tmp_path / "o.jsonl"), "--ops", "depth,fly")
    assert rc == 2 and "unknown operation(s) fly" in err
    with pytest.raises(InvalidCatalogError, match="locked"):
        with ResultsFile(str(tmp_path / "o.jsonl")):
            list(fast_batch(str(cat), output=str(tmp_path / "o.jsonl"), workers=0))


def _same(orig, back, where="") -> None:
    """A round-tripped result's report against the original's: exact numbers equal; a float-mode
    enclosure (``"exact": null``) travels as rational bounds rounded outward, so it must contain
    the original one; ``degrees`` (display: ``atan2`` of two floats) may change in the last bits,
    since an auto-mode ball travels as its exact value and gets a fresh enclosure."""
    if isinstance(orig, dict) and orig.get("exact", 0) is None and "interval" in orig:
        (a, b), (c, d) = orig["interval"], back["interval"]
        assert c <= a and b <= d, where
        return
    if isinstance(orig, dict):
        assert sorted(orig) == sorted(back), where
        for k in orig:
            if k == "degrees":  # {"exact": null, "decimal", "float", "reason"}: display only
                assert orig[k]["exact"] is None and back[k]["exact"] is None, where
                assert abs(orig[k]["float"] - back[k]["float"]) < 1e-9, where
            elif k == "seconds":  # the proof's own run time (two computations, not one pickled)
                continue
            elif k == "s":  # arclength decimal (of an enclosure in float mode): exact null, display only
                a, b = float(orig[k]["decimal"]), float(back[k]["decimal"])
                assert orig[k]["exact"] is None and abs(a - b) <= 1e-12 * max(1.0, abs(a)), where
            else:
                _same(orig[k], back[k], f"{where}.{k}")
    elif isinstance(orig, list):
        assert len(orig) == len(back), where
        for i, (a, b) in enumerate(zip(orig, back)):
            _same(a, b, f"{where}[{i}]")
    else:
        assert orig == back, where


def _generic_scene():
    return part(2, 8, with_id=False)  # convex-generic: float mode is certain on it


@pytest.mark.slow  # every result type in three modes through a process pool; test_api pickles them in-process
def test_results_pickle_round_trip():
    from exactgrasp.io.report import depth_json, dropoff_json, grasp_json, layout_json

    s = exactgrasp.load_scene(_generic_scene())
    for mode in ("exact", "auto", "float"):
        for fn, js in ((exactgrasp.depth, depth_json), (exactgrasp.drop_off, dropoff_json),
                       (exactgrasp.layout, layout_json), (exactgrasp.grasp_status, grasp_json)):
            r = fn(s, mode=mode)
            back = pickle.loads(pickle.dumps(r))
            assert type(back) is type(r) and back.mode == mode
            _same(js(r), js(back))


# --------------------------------------------------------------------------- Dask
@pytest.fixture(scope="module")
def dask_cluster():
    distributed = pytest.importorskip("distributed")
    import logging

    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=logging.ERROR)
    yield cluster
    cluster.close()


def _on_worker(scene_mapping, mode):
    import exactgrasp as eg

    s = eg.load_scene(scene_mapping)
    # The proof once (exact); auto and float carry the contour search (their own tests prove).
    return [eg.depth(s, mode=mode, fast=mode != "exact"), eg.drop_off(s, mode=mode, fast=True), eg.layout(s, mode=mode), eg.grasp_status(s, mode=mode)]


def test_dask_output_file_equals_the_pool_file(dask_cluster, capsys, tmp_path):
    assert dask_cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    cat = write_catalog(tmp_path / "c.jsonl", 14, BAD[:2])
    with open(cat, "a") as fh:
        fh.write(json.dumps(dict(DIAMOND, id="posed", openings=["2"],
                                 poses=[{"name": "a"}, {"name": "b", "rotation": {"t": "1/3"}}])) + "\n")
    pool, dask = tmp_path / "pool.jsonl", tmp_path / "dask.jsonl"
    rc1, _, _ = run_cli(capsys, "batch", str(cat), "-o", str(pool), "--workers", "2", "--ops", "layout,depth,drop-off")
    rc2, text, _ = run_cli(capsys, "batch", str(cat), "-o", str(dask), "--scheduler", dask_cluster.scheduler_address,
                           "--ops", "layout,depth,drop-off")
    assert rc1 == rc2 == 1 and "dask tcp://127.0.0.1" in text
    assert pool.read_bytes() == dask.read_bytes()
    assert len(records(pool)) == 18


@pytest.mark.slow  # three modes through a Dask worker: the pool file test covers the Dask path quickly
def test_results_round_trip_through_a_dask_worker(dask_cluster):
    distributed = pytest.importorskip("distributed")
    from exactgrasp.io.report import depth_json, dropoff_json, grasp_json, layout_json

    scene = _generic_scene()
    with distributed.Client(dask_cluster) as client:
        for mode in ("exact", "auto", "float"):
            # Computed on a worker process, pickled back to this one.
            remote = client.submit(_on_worker, scene, mode, pure=False).result()
            mine = _on_worker(scene, mode)
            assert remote[0].depth is not None
            for js, a, b in zip((depth_json, dropoff_json, layout_json, grasp_json), remote, mine):
                assert type(a) is type(b) and a.mode == mode
                _same(js(b), js(a))


@pytest.mark.slow
def test_dask_local_cluster_from_the_command_line(capsys, tmp_path):
    pytest.importorskip("distributed")
    cat = write_catalog(tmp_path / "c.jsonl", 4, BAD[:1])
    pool, dask = tmp_path / "pool.jsonl", tmp_path / "dask.jsonl"
    run_cli(capsys, "batch", str(cat), "-o", str(pool), "--workers", "1")
    rc, text, _ = run_cli(capsys, "batch", str(cat), "-o", str(dask), "--dask-local", "2")
    assert rc == 1 and "dask LocalCluster x2" in text and pool.read_bytes() == dask.read_bytes()


@pytest.mark.slow
def test_benchmark_smoke(tmp_path):
    out = tmp_path / "b.json"
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "batch.py"), "--parts", "3", "--noop", "10",
                           "--no-dask", "--out", str(out)], capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT)] + sys.path)))
    assert proc.returncode == 0, proc.stderr[-2000:]
    rep = json.loads(out.read_text())
    assert rep["identical_files"] is True and [r["parts"] for r in rep["runs"]] == [3, 3]
    assert all(r["peak_rss_mib_per_worker"] and r["parts_per_second"] > 0 for r in rep["runs"])
    assert "| pool x1 |" in proc.stdout


def test_a_budget_hit_during_the_first_imports_leaves_the_worker_sound():
    # In a fresh process the engine's modules (numpy, flint...) are imported by the first part:
    # a watchdog firing inside an import would leave numpy half-initialised and every later
    # part of the worker failing ("cannot load module more than once per process").
    code = ("import json, sys, exactgrasp\n"
            "sys.path.insert(0, 'tests')\n"
            "import test_batch as tb\n"
            "heavy = tb.part(1, 64, with_id=False)\n"
            "hits = [list(exactgrasp.batch([heavy], ops=('layout', 'drop-off'), workers=0, budget=b))[0].status\n"
            "        for b in (0.02, 0.05, 0.1)]\n"
            "again = list(exactgrasp.batch([tb.DIAMOND], ops=('layout', 'depth', 'drop-off'), workers=0))[0]\n"
            "print(json.dumps([hits, again.status, again.record['results']['depth']['depth']['exact']]))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=str(ROOT),
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT)] + sys.path)))
    assert proc.returncode == 0, proc.stderr[-2000:]
    hits, again, depth = json.loads(proc.stdout)
    assert hits == ["budget"] * 3 and again == "ok" and depth == DIAMOND_DEPTH


def test_proved_depth_in_a_batch_line():
    """Without ``fast`` a batch line carries the proved escape: the diamond's depth is sqrt(2) - 1
    with its certified bracket (proofs/escape_critical_values.md)."""
    (r,) = list(exactgrasp.batch([("diamond", DIAMOND)], ops=("depth",), workers=0))
    d = r.record["results"]["depth"]
    assert r.status == "ok" and d["escape"]["proved"] is True
    assert d["depth"]["exact"] == "root([-1, 2, 1], [2/5, 3/7])"
    lo, hi = (float(d["escape"][k]["float"]) for k in ("lower", "upper"))
    assert lo < d["depth"]["float"] <= hi
