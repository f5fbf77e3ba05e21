"""What a user feels (issue 19): start-up, the command line against the API, the Crown.

Every measurement runs the exactgrasp sources that :mod:`run` imported (children get
``PYTHONPATH`` pointing at them), in child processes where a whole process is the point:

* :func:`measure_startup` -- ``python -X importtime -c "import exactgrasp.cli"`` (the
  cumulative import time of ``exactgrasp.cli``), the wall time of a whole
  ``python -m exactgrasp depth EXAMPLE`` process, and, in as many fresh processes, the best
  first ``exactgrasp.depth`` call against the best warm call.  The package is byte-compiled first
  (as ``pip install`` does), so the children do not compile sources (an environment with
  ``PYTHONDONTWRITEBYTECODE`` would otherwise recompile every module in every process).
* :func:`measure_cli` -- ``python -m exactgrasp layout|depth|drop-off SCENE --json`` (output
  to ``/dev/null``) against the same run's in-process API time (auto mode, the command
  line's default) on the same scene.
* :func:`measure_crown` -- the 7-vertex Crown (:func:`scenes.crown_scene`): the best of 20
  in-process depth calls per mode and the first call in a fresh process, beside the figures
  of the paper's lab code quoted from issue 19 (:data:`LAB_CODE`).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence

HERE = Path(__file__).resolve().parent

#: The paper's lab code on the Crown, as issue 19 reports it (not re-run here: MATLAB code
#: run in Octave on a machine of this kind, the same basket rebuilt exactly, the same answer
#: to 1e-6; wall time of one run per resolution).
LAB_CODE = {
    "source": "issue 19 (measured by its author; not re-run by this suite)",
    "how": ("the paper's lab code (MATLAB) run in Octave on a 2-core machine like this one, the Crown's "
            "basket rebuilt exactly, same depth to 1e-6; wall time of one run"),
    "res_20_seconds": 16.5,
    "res_100_seconds": 86.0,
    "exactgrasp_before": "9.4 ms in-process (best of 20), first call in a process 84 ms, 0.6-1.2 s as a process",
}

_COMMANDS = {"layout": "layout", "depth": "depth", "drop-off": "drop-off"}


def _env(package_root: Path) -> Dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(package_root) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def package_root() -> Path:
    """The directory holding the imported ``exactgrasp`` package (the children import the same)."""
    import exactgrasp

    return Path(exactgrasp.__file__).resolve().parent.parent


def compile_package(root: Path) -> None:
    """Byte-compile the package (what ``pip install`` does), so children do not compile sources."""
    env = _env(root)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(root / "exactgrasp")], env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)


def _wall(cmd: Sequence[str], env: Dict[str, str], timeout: Optional[float] = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(list(cmd), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True,
                   timeout=timeout)
    return time.perf_counter() - t0


def _import_time(env: Dict[str, str]) -> float:
    """Seconds ``-X importtime`` reports for ``exactgrasp.cli`` (cumulative, its own line)."""
    proc = subprocess.run([sys.executable, "-X", "importtime", "-c", "import exactgrasp.cli"], env=env,
                          capture_output=True, text=True, check=True)
    for line in proc.stderr.splitlines():
        parts = [p.strip() for p in line.split("|")]
        if len(parts) == 3 and parts[2] == "exactgrasp.cli":
            return int(parts[1]) * 1e-6
    raise RuntimeError("exactgrasp.cli not in the importtime output")


_FIRST_CALL = r"""
import json, sys, time
path, mode, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
t0 = time.perf_counter()
import exactgrasp
from exactgrasp import depth, load_scene
t1 = time.perf_counter()
s = load_scene(json.loads(path) if path.startswith("{") else path)
t2 = time.perf_counter()
depth(s, mode=mode, fast=True)
t3 = time.perf_counter()
warm = []
for _ in range(reps):
    s = load_scene(json.loads(path) if path.startswith("{") else path)
    a = time.perf_counter(); depth(s, mode=mode, fast=True); warm.append(time.perf_counter() - a)
warm.sort()
print(json.dumps({"import": t1 - t0, "first_load_scene": t2 - t1, "first": t3 - t2,
                  "warm_best": warm[0], "warm_median": warm[len(warm) // 2]}))
"""


def first_and_warm(scene: Any, env: Dict[str, str], mode: str = "auto", reps: int = 20,
                   processes: int = 1) -> Dict[str, float]:
    """In ``processes`` fresh processes: the first ``depth`` call and the best and median of ``reps``
    warm calls.

    A first call happens once per process, so one process gives one sample of it, and a single
    preemption on a shared machine triples it; the best first call over the processes is set
    against the best warm call over the same processes (each figure the best of its own samples,
    as the whole-process wall time is).
    """
    arg = scene if isinstance(scene, str) else json.dumps(scene)
    runs = []
    for _ in range(max(1, processes)):
        proc = subprocess.run([sys.executable, "-c", _FIRST_CALL, arg, mode, str(reps)], env=env,
                              capture_output=True, text=True, check=True)
        runs.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    out = min(runs, key=lambda r: r["first"])
    out = dict(out, warm_best=min(r["warm_best"] for r in runs), processes=len(runs),
               first_all=[r["first"] for r in runs])
    out["ratio"] = out["first"] / out["warm_best"]
    return out


def measure_startup(examples: Sequence[Dict[str, Any]], repeat: int, log: Callable[[str], None],
                    warm_reps: int = 20) -> Dict[str, Any]:
    """Import time, whole-process depth time per example and first-vs-warm call (see the module docstring)."""
    root = package_root()
    compile_package(root)
    env = _env(root)
    out: Dict[str, Any] = {"repeat": repeat, "bytecode": "compiled before measuring",
                           "python": sys.executable}
    out["import_cli_seconds"] = min(_import_time(env) for _ in range(repeat))
    log(f"  start-up: import exactgrasp.cli {out['import_cli_seconds'] * 1e3:.1f} ms (importtime, best of {repeat})")
    procs, first = {}, {}
    for ex in examples:
        path = ex["path"]
        procs[ex["name"]] = {"n": ex["n"], "seconds": min(_wall([sys.executable, "-m", "exactgrasp", "depth", path, "--fast"],
                                                                  env) for _ in range(repeat))}
        first[ex["name"]] = dict(first_and_warm(path, env, reps=warm_reps, processes=repeat), n=ex["n"])
        log(f"  start-up: exactgrasp depth {ex['name']} {procs[ex['name']]['seconds'] * 1e3:.0f} ms whole process; "
            f"first call {first[ex['name']]['first'] * 1e3:.1f} ms vs warm {first[ex['name']]['warm_best'] * 1e3:.1f} ms")
    out["depth_process"] = procs
    out["first_call"] = first
    return out


def measure_cli(cells, scenes: Dict[str, Dict[int, Dict]], sizes: Sequence[int], workloads: Sequence[str],
                repeat: int, log: Callable[[str], None], scene_input: Callable[[Dict], Dict]) -> List[Dict[str, Any]]:
    """``python -m exactgrasp CMD SCENE --json`` against the run's API cell (auto mode) on the same scene."""
    env = _env(package_root())
    idx = {(c.workload, c.mode, c.family, c.n): c for c in cells}
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="exactgrasp-cli-"))
    try:
        for fam, by_n in scenes.items():
            for n in sizes:
                m = by_n.get(n)
                if m is None:
                    continue
                path = tmp / f"{m['name']}.json"
                path.write_text(json.dumps(scene_input(m)))
                for w in workloads:
                    api = idx.get((w, "auto", fam, n))
                    row: Dict[str, Any] = {"workload": w, "family": fam, "n": n, "scene": m["name"]}
                    if api is None or api.status != "ok":
                        row.update(status="skipped", reason="no API time in this run"
                                   + (f" ({api.status}: {api.reason})" if api is not None else ""))
                        rows.append(row)
                        continue
                    cmd = [sys.executable, "-m", "exactgrasp", _COMMANDS[w], str(path), "--json", "--mode", "auto"]
                    if w in ("depth", "drop-off"):
                        # The API rows are the contour search and the water filling: without
                        # --fast the command would run the proofs (their own benchmarks).
                        cmd.append("--fast")
                    try:
                        t = min(_wall(cmd, env, timeout=max(120.0, 20 * api.median)) for _ in range(repeat))
                    except subprocess.TimeoutExpired:
                        row.update(status="timeout", api_seconds=api.median)
                        rows.append(row)
                        continue
                    row.update(status="ok", cli_seconds=t, api_seconds=api.median, ratio=t / api.median)
                    log(f"  cli {w:<9} {fam:<14} n={n:<5} {t:8.2f} s vs API {api.median:8.3f} s ({t / api.median:.2f}x)")
                    rows.append(row)
    finally:
        for f in tmp.glob("*.json"):
            f.unlink()
        tmp.rmdir()
    return rows


def measure_crown(scene: Dict[str, Any], repeat: int = 20) -> Dict[str, Any]:
    """The Crown's depth: best and median of ``repeat`` in-process calls per mode, and the first call
    in a fresh process (auto), with the lab code's figures (:data:`LAB_CODE`)."""
    import exactgrasp

    out: Dict[str, Any] = {"n": None, "modes": {}, "lab_code": LAB_CODE}
    for mode in ("exact", "auto", "float"):
        times = []
        depth = None
        for _ in range(repeat):
            s = exactgrasp.load_scene(scene)
            t0 = time.perf_counter()
            try:
                r = exactgrasp.depth(s, mode=mode, fast=True)
            except exactgrasp.errors.UncertainPredicateError as exc:
                out["modes"][mode] = {"uncertain": str(exc)}
                break
            times.append(time.perf_counter() - t0)
            depth = r.depth
        else:
            times.sort()
            out["modes"][mode] = {"best": times[0], "median": times[len(times) // 2],
                                  "depth": float(depth) if depth is not None else None}
        out["n"] = exactgrasp.load_scene(scene).polygon.n
    out["first_call"] = first_and_warm(scene, _env(package_root()), "auto", reps=repeat)
    res20 = LAB_CODE["res_20_seconds"]
    out["speedup_vs_lab_res20"] = res20 / out["modes"]["auto"]["best"] if "best" in out["modes"]["auto"] else None
    return out
