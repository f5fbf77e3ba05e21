#!/usr/bin/env python
"""exactgrasp benchmark suite.

Usage::

    python benchmarks/run.py [--sizes 8 32 128 ...] [--repeat R] [--budget SECONDS]
                             [--families ...] [--memory both|rss|tracemalloc|none]
                             [--memory-size N] [--memory-timeout S]
                             [--out benchmarks/results.json] [--smoke] [--profile [SPEC]]

Workloads (each per mode in ``MODES``), on seeded convex and star-shaped scenes
(:mod:`scenes`: the mirror-symmetric ``convex`` and ``star`` and the symmetry-free
``convex-generic`` and ``star-generic``, on which float mode is certain) of the given sizes
and on the bundled basket examples:

``layout``               ``exactgrasp.layout(scene)``
``depth``                ``exactgrasp.depth(scene, fast=True)`` (the contour search; the proved
                         escape has its own benchmark, ``benchmarks/proved.py``)
``drop-off``             ``exactgrasp.basket.dropoff.drop_off(scene)``
``depth+drop-off+cert``  depth, drop-off and ``depth_certificate`` serialised with ``json.dumps``
                         (what ``exactgrasp depth --drop-off --certificate`` does)
``brute-force``          ``tests/bruteforce.py: brute_force_depth(..., cells=40)`` (float voxel
                         reference, no mode) on scenes with ``n <= 32`` and the examples

Timing: ``time.perf_counter`` around the call only; a *fresh* ``Scene`` is built with
``exactgrasp.load_scene`` (untimed) before every call, and every ``functools.lru_cache`` found
in the loaded ``exactgrasp`` modules is cleared before every call.  exactgrasp keeps no other
global state: the only caches are two ``lru_cache``s in the number kernel
(``numbers.algebraic._isolated``, ``numbers.quadratic._squarefree_int``) and per-object
``cached_property`` values on ``Polygon`` (new with every scene).  The median over the calls
is reported.

Budget: a per-call budget in seconds.  A size is skipped (and reported with the reason) when
the previous size of the same workload and family took longer than the budget, or - unless
``--no-predict`` - when the time extrapolated from the last two sizes exceeds the budget.
Repeats stop early once the calls of one cell have used up the budget (at least one call).

Memory: the peak memory of ``exactgrasp.layout`` at ``--memory-size`` edges (default 2048,
whatever ``--sizes`` is), per family, in child processes with a time limit and an
address-space limit; what does not fit is reported as "not measured: reason".

Targets: :func:`targets` states where each of issue 7's targets stands, per family, from
this run's cells only; the mode ratios are medians over the generic families.

Modes: ``MODES`` lists the modes benchmarked (``exact``, ``auto``, ``float``; see
``exactgrasp.modes``); in ``float`` mode the certificate workload times depth and drop-off only
(a certificate holds exact numbers), and an uncertain float result is reported as such.  :func:`call_with_mode`
passes ``mode=`` when the API function accepts a ``mode`` parameter (detected with
``inspect.signature``), so adding ``"auto"``/``"float"`` to ``MODES`` (or ``--modes``) is all
that is needed once the engine has them; a mode that the API does not accept is reported as
skipped.
"""
from __future__ import annotations

import argparse
import cProfile
import gc
import inspect
import json
import math
import os
import platform
import pstats
import resource
import statistics
import subprocess
import sys
import time
import tracemalloc
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
for p in (str(HERE), str(ROOT / "tests")):
    if p not in sys.path:
        sys.path.insert(0, p)

import exactgrasp  # noqa: E402
from exactgrasp import drop_off  # noqa: E402
from exactgrasp.io.certificate import depth_certificate  # noqa: E402

import scenes as scene_gen  # noqa: E402
import userfacing  # noqa: E402

def _source_digest() -> str:
    """sha256 over the exactgrasp sources as imported (no git needed to tell versions apart)."""
    import hashlib

    h = hashlib.sha256()
    pkg = Path(exactgrasp.__file__).resolve().parent
    for f in sorted(pkg.rglob("*.py")):
        h.update(str(f.relative_to(pkg)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


SOURCE_DIGEST = _source_digest()

MODES: List[str] = ["exact", "auto", "float"]
KNOWN_MODES = ("exact", "auto", "float")
WORKLOADS = ("layout", "depth", "drop-off", "depth+drop-off+cert")
BRUTE = "brute-force"
BRUTE_CELLS = 40
BRUTE_MAX_N = 32
DEFAULT_SIZES = [8, 32, 128, 512]
DEFAULT_OUT = HERE / "results.json"


# --------------------------------------------------------------------------- modes
class ModeUnsupported(Exception):
    """The API function has no ``mode`` parameter and a mode other than ``exact`` was asked."""


def supports_mode(fn: Callable) -> bool:
    """Whether ``fn`` accepts a ``mode`` argument (keyword or ``**kwargs``)."""
    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return False
    return "mode" in params or any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())


def depth_fast(scene, mode: str = "exact"):
    """The contour search's depth (paper section III and the escape search), no proof."""
    return exactgrasp.depth(scene, mode=mode, fast=True)


def call_with_mode(fn: Callable, scene, mode: str):
    """``fn(scene, mode=mode)`` when supported; ``fn(scene)`` for ``exact`` otherwise."""
    if supports_mode(fn):
        return fn(scene, mode=mode)
    if mode == "exact":
        return fn(scene)
    raise ModeUnsupported(f"{fn.__module__}.{fn.__qualname__} has no 'mode' parameter "
                          f"(mode {mode!r} not implemented)")


def mode_support() -> Dict[str, bool]:
    return {"layout": supports_mode(exactgrasp.layout), "depth": supports_mode(depth_fast),
            "drop_off": supports_mode(drop_off)}


def _api_fns(workload: str) -> List[Callable]:
    return {"layout": [exactgrasp.layout], "depth": [depth_fast], "drop-off": [drop_off],
            "depth+drop-off+cert": [depth_fast, drop_off]}[workload]


def check_mode(workload: str, mode: str) -> Optional[str]:
    """None if ``workload`` can run in ``mode``, else the reason it cannot."""
    if mode == "exact":
        return None
    for fn in _api_fns(workload):
        if not supports_mode(fn):
            return f"mode {mode!r} not implemented: {fn.__module__}.{fn.__qualname__} has no 'mode' parameter"
    return None


# --------------------------------------------------------------------------- workloads
def run_layout(scene, mode: str):
    return call_with_mode(exactgrasp.layout, scene, mode)


def run_depth(scene, mode: str):
    return call_with_mode(depth_fast, scene, mode)


def run_dropoff(scene, mode: str):
    return call_with_mode(drop_off, scene, mode)


def run_full(scene, mode: str):
    d = call_with_mode(depth_fast, scene, mode)
    o = call_with_mode(drop_off, scene, mode)
    if mode == "float":
        # A certificate holds exact numbers; float mode has none to give.
        return d, o, None
    if mode == "auto":
        from exactgrasp.modes import exactify

        d, o = exactify(d), exactify(o)
    cert = depth_certificate(scene, d, o)
    return d, o, json.dumps(cert)


RUNNERS: Dict[str, Callable] = {"layout": run_layout, "depth": run_depth, "drop-off": run_dropoff,
                                "depth+drop-off+cert": run_full}


def run_brute(mapping: Dict):
    import bruteforce

    if mapping.get("finger_radius"):
        raise ModeUnsupported("disc-finger scene: the reference is run on point-finger scenes only")

    return bruteforce.brute_force_depth(mapping["vertices"], mapping.get("center_of_mass"),
                                        mapping["fingers"], cells=BRUTE_CELLS)


def clear_caches() -> List[str]:
    """Clear every ``functools.lru_cache`` in the loaded exactgrasp modules; their names."""
    names = []
    for modname, mod in list(sys.modules.items()):
        if not modname.startswith("exactgrasp") or mod is None:
            continue
        for attr, obj in list(vars(mod).items()):
            if callable(getattr(obj, "cache_clear", None)) and callable(getattr(obj, "cache_info", None)):
                if getattr(obj, "__module__", modname) != modname:
                    continue  # re-exported: cleared where it is defined
                obj.cache_clear()
                names.append(f"{modname}.{attr}")
    return sorted(set(names))


def fresh_scene(mapping: Dict):
    return exactgrasp.load_scene(scene_gen.scene_input(mapping))


# --------------------------------------------------------------------------- results
@dataclass
class Cell:
    workload: str
    mode: str
    family: str
    n: int
    scene: str
    status: str = "ok"  # ok | skipped | error | uncertain (float mode declined)
    reason: str = ""
    times: List[float] = field(default_factory=list)
    median: Optional[float] = None
    min: Optional[float] = None
    info: Dict[str, Any] = field(default_factory=dict)


def _summary(workload: str, out: Any) -> Dict[str, Any]:
    """A few facts about a result, to show the work done is real (and comparable)."""
    try:
        if workload == "layout":
            return {"pieces": len(out.pieces), "baskets": len(out.by_stability("basket"))}
        if workload == "depth":
            return {"basket": out.basket, "depth": None if out.depth is None else float(out.depth),
                    "segments": sum(len(t.segments) for t in out.traces) if out.traces else 0}
        if workload == "drop-off":
            return {"basket": out.basket,
                    "sigma1": None if out.sigma1 is None else float(out.sigma1)}
        if workload == "depth+drop-off+cert":
            d, o, text = out
            return {"depth": None if d.depth is None else float(d.depth),
                    "sigma1": None if o.sigma1 is None else float(o.sigma1),
                    "certificate_bytes": None if text is None else len(text)}
        if workload == BRUTE:
            return {"depth": out["depth"], "depth_low": out["depth_low"], "depth_high": out["depth_high"],
                    "grid_shape": list(out["grid_shape"])}
    except Exception as exc:  # pragma: no cover - summaries are best effort
        return {"summary_error": repr(exc)}
    return {}


def measure(workload: str, mode: str, mapping: Dict, repeat: int, budget: float) -> Tuple[List[float], Any]:
    """Median-ready call times of one workload on one scene (fresh scene and caches per call)."""
    times: List[float] = []
    out = None
    for _ in range(max(1, repeat)):
        if workload == BRUTE:
            arg = mapping
            fn: Callable = run_brute
        else:
            arg = fresh_scene(mapping)
            runner = RUNNERS[workload]
            fn = lambda s, _r=runner: _r(s, mode)  # noqa: E731
        out = None  # the previous call's result must not stay alive (memory, GC scans)
        clear_caches()
        gc.collect()
        t0 = time.perf_counter()
        try:
            out = fn(arg)
        except exactgrasp.errors.UncertainPredicateError as exc:
            out = {"uncertain": str(exc)}  # float mode declined to guess: timed, and reported
        times.append(time.perf_counter() - t0)
        if sum(times) + times[-1] > budget:
            break
    return times, out


def fit_exponent(points: Sequence[Tuple[int, float]]) -> Optional[float]:
    """Least-squares slope of log(time) against log(n)."""
    pts = [(math.log(n), math.log(t)) for n, t in points if t and t > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    if sxx == 0:
        return None
    return sum((x - mx) * (y - my) for x, y in pts) / sxx


def reference_exponent(sizes: Sequence[int], fn: Callable[[float], float]) -> Optional[float]:
    """The exponent :func:`fit_exponent` would report for a cost exactly ``fn(n)`` on ``sizes``."""
    return fit_exponent([(n, fn(n)) for n in sizes])


def run_family(family: str, scenes_by_n: Dict[int, Dict], workloads: Sequence[str], modes: Sequence[str],
               repeat: int, budget: float, predict: float, log) -> List[Cell]:
    """All cells of one family.  ``predict``: skip when the extrapolated time exceeds
    ``predict * budget`` (0 disables the extrapolation)."""
    cells: List[Cell] = []
    for workload in workloads:
        for mode in (modes if workload != BRUTE else ["-"]):
            reason_mode = check_mode(workload, mode) if workload != BRUTE else None
            done: List[Tuple[int, float]] = []
            stop_reason = ""
            for n in sorted(scenes_by_n):
                m = scenes_by_n[n]
                cell = Cell(workload, mode, family, n, m.get("name", f"{family}-{n}"))
                if workload == BRUTE and family != "example" and n > BRUTE_MAX_N:
                    continue
                if reason_mode:
                    cell.status, cell.reason = "skipped", reason_mode
                elif stop_reason:
                    cell.status, cell.reason = "skipped", stop_reason
                elif done and family != "example":
                    n_prev, t_prev = done[-1]
                    if t_prev > budget:
                        cell.status = "skipped"
                        cell.reason = (f"previous size n={n_prev} took {fmt_time(t_prev)} > budget "
                                       f"{fmt_time(budget)}")
                    elif predict and len(done) >= 2:
                        k = max(1.0, fit_exponent(done[-2:]) or 1.0)
                        guess = t_prev * (n / n_prev) ** k
                        if guess > predict * budget:
                            cell.status = "skipped"
                            cell.reason = (f"extrapolated {fmt_time(guess)} per call (n^{k:.2f} from "
                                           f"n={done[-2][0]}, {n_prev}) > {predict:g} x budget "
                                           f"{fmt_time(budget)}")
                if cell.status == "skipped":
                    if not reason_mode:
                        stop_reason = stop_reason or f"a smaller size was skipped ({cell.reason})"
                    log(f"  skip {workload:<20} {mode:<6} {family:<14} n={n:<5} {cell.reason}")
                    cells.append(cell)
                    continue
                try:
                    times, out = measure(workload, mode, m, repeat, budget)
                except ModeUnsupported as exc:
                    cell.status, cell.reason = "skipped", str(exc)
                    cells.append(cell)
                    continue
                except Exception as exc:
                    cell.status, cell.reason = "error", f"{type(exc).__name__}: {exc}"
                    log(f"  ERROR {workload} {mode} {family} n={n}: {cell.reason}")
                    cells.append(cell)
                    continue
                cell.times = times
                cell.median = statistics.median(times)
                cell.min = min(times)
                cell.info = _summary(workload, out)
                if isinstance(out, dict) and "uncertain" in out:
                    # float mode declined to guess: timed, but not a result to compare or fit
                    cell.status, cell.reason = "uncertain", out["uncertain"]
                    cells.append(cell)
                    log(f"  {workload:<20} {mode:<6} {family:<14} n={n:<5} uncertain after {fmt_time(cell.median)}: "
                        f"{cell.reason}")
                    continue
                done.append((n, cell.median))
                log(f"  {workload:<20} {mode:<6} {family:<14} n={n:<5} median {fmt_time(cell.median):>9} "
                    f"({len(times)} call{'s' if len(times) != 1 else ''})")
                cells.append(cell)
    return cells


# --------------------------------------------------------------------------- memory / profile
def _vm_hwm_kib() -> Optional[int]:
    """This process's own peak resident set (``VmHWM``, Linux), in KiB; None elsewhere.

    ``resource.getrusage(RUSAGE_SELF).ru_maxrss`` is reported too, but on Linux a child
    started by ``subprocess`` inherits the parent's high-water mark through ``exec`` (vfork
    shares the parent's memory map until then), so in a child of a large benchmark process it
    says more about the parent than about the layout.  ``VmHWM`` belongs to the new memory map.
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def memory_child(family: str, n: int, seed: int, kind: str, limit_mib: int = 0) -> Dict[str, Any]:
    """Run one layout in this (fresh) process; peak memory by tracemalloc or by peak RSS.

    ``limit_mib`` > 0 caps the address space (``RLIMIT_AS``) so that a layout too large for
    the machine fails with ``MemoryError`` (reported) instead of pushing it into swap/OOM.
    """
    if limit_mib > 0:
        try:
            lim = limit_mib * 2 ** 20
            resource.setrlimit(resource.RLIMIT_AS, (lim, lim))
        except (ValueError, OSError):  # pragma: no cover - platform without RLIMIT_AS
            pass
    m = _scene_for(family, n, seed)
    scene = fresh_scene(m)
    gc.collect()
    out: Dict[str, Any] = {"family": family, "n": n, "kind": kind,
                           "vm_hwm_before_kib": _vm_hwm_kib(),
                           "ru_maxrss_before_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}
    if kind == "tracemalloc":
        tracemalloc.start()
        t0 = time.perf_counter()
        L = exactgrasp.layout(scene)
        out["seconds_traced"] = time.perf_counter() - t0
        cur, peak = tracemalloc.get_traced_memory()
        out["tracemalloc_peak_bytes"] = peak
        out["tracemalloc_result_bytes"] = cur  # held while the Layout object is alive
        out["pieces"] = len(L.pieces)
        del L
        gc.collect()
        out["tracemalloc_after_free_bytes"] = tracemalloc.get_traced_memory()[0]
        tracemalloc.stop()
    else:
        t0 = time.perf_counter()
        L = exactgrasp.layout(scene)
        out["seconds"] = time.perf_counter() - t0
        out["pieces"] = len(L.pieces)
    out["vm_hwm_after_kib"] = _vm_hwm_kib()
    out["ru_maxrss_after_kib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return out


MEMORY_SIZE = 2048
MEMORY_TIMEOUT = 600.0
MEMORY_LIMIT_MIB = 8192
TRACE_SLOWDOWN = 3.0  # tracemalloc / untraced layout time seen so far (180 s / 42 s at star 512)


def measure_memory(family: str, n: int, seed: int, kinds: Sequence[str], log,
                   timeout: float = MEMORY_TIMEOUT, limit_mib: int = MEMORY_LIMIT_MIB) -> Dict[str, Any]:
    """Peak memory of ``exactgrasp.layout`` on ``family`` at ``n`` edges, one child process per
    kind (exact mode, as the CLI's layout).  A kind that does not finish within ``timeout``
    seconds or runs out of the ``limit_mib`` address space is reported as
    ``{"not_measured": reason}``; a crash as ``{"error": [last stderr line]}``."""
    res: Dict[str, Any] = {"family": family, "n": n, "workload": "layout",
                           "timeout_seconds": timeout, "limit_mib": limit_mib}
    for kind in kinds:
        untraced = res.get("rss", {}).get("seconds")
        if kind == "tracemalloc" and timeout > 0 and untraced is not None and TRACE_SLOWDOWN * untraced > timeout:
            res[kind] = {"not_measured": f"skipped: the untraced layout took {fmt_time(untraced)}, and tracemalloc "
                                         f"slows it about {TRACE_SLOWDOWN:g}x, past the time limit of "
                                         f"{fmt_time(timeout)} (--memory-timeout)"}
            log(f"    {kind}: {res[kind]['not_measured']}")
            continue
        cmd = [sys.executable, str(Path(__file__).resolve()), "--memory-child", family, str(n), str(seed), kind,
               "--memory-limit-mib", str(limit_mib)]
        log(f"  memory ({kind}): layout {family} n={n} in a child process (time limit {fmt_time(timeout)})")
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout if timeout > 0 else None)
        except subprocess.TimeoutExpired:  # subprocess.run has killed the child
            res[kind] = {"not_measured": f"the layout did not finish within the time limit of {fmt_time(timeout)} "
                                         f"(--memory-timeout)"}
            log(f"    {kind}: {res[kind]['not_measured']}")
            continue
        if proc.returncode != 0:
            last = proc.stderr.strip().splitlines()[-1:] or ["failed"]
            if any("MemoryError" in line for line in last):
                res[kind] = {"not_measured": f"MemoryError: the layout needs more than the {limit_mib} MiB address "
                                             f"space allowed (--memory-limit-mib), after "
                                             f"{fmt_time(time.perf_counter() - t0)}"}
            else:
                res[kind] = {"error": last}
            log(f"    {kind}: {res[kind]}")
            continue
        res[kind] = json.loads(proc.stdout.strip().splitlines()[-1])
    return res


def memory_line(mem: Dict[str, Any]) -> str:
    """One markdown sentence for one :func:`measure_memory` result."""
    tm = mem.get("tracemalloc", {})
    rs = mem.get("rss", {})
    parts = [f"**{mem['family']}, n={mem['n']}**:"]
    if "tracemalloc_peak_bytes" in tm:
        parts.append(f"tracemalloc peak {_fmt_bytes(tm['tracemalloc_peak_bytes'])} of Python "
                     f"allocations, of which the returned Layout holds "
                     f"{_fmt_bytes(tm['tracemalloc_result_bytes'])} ({tm['pieces']} pieces; the layout "
                     f"took {fmt_time(tm['seconds_traced'])} under tracemalloc);")
    elif tm:
        parts.append(f"tracemalloc not measured: {tm.get('not_measured') or 'error ' + ' '.join(tm.get('error', []))};")
    if rs.get("vm_hwm_after_kib") is not None:
        parts.append(f"peak RSS of the child process (VmHWM) {rs['vm_hwm_after_kib'] / 1024:.1f} MiB, "
                     f"{rs['vm_hwm_before_kib'] / 1024:.1f} MiB of it before the layout (interpreter, "
                     f"exactgrasp, numpy, scene), so +"
                     f"{(rs['vm_hwm_after_kib'] - rs['vm_hwm_before_kib']) / 1024:.1f} MiB for the "
                     f"layout ({rs['pieces']} pieces, {fmt_time(rs['seconds'])} untraced);")
    elif rs and "ru_maxrss_after_kib" not in rs:
        parts.append(f"RSS not measured: {rs.get('not_measured') or 'error ' + ' '.join(rs.get('error', []))};")
    if "ru_maxrss_after_kib" in rs:
        parts.append(f"getrusage ru_maxrss {rs['ru_maxrss_after_kib'] / 1024:.1f} MiB (on Linux this "
                     "includes the high-water mark inherited from the parent benchmark process).")
    return " ".join(parts)


def memory_summary(mem: Dict[str, Any]) -> Tuple[bool, str]:
    """(measured, short text) for the targets table."""
    tm = mem.get("tracemalloc", {})
    rs = mem.get("rss", {})
    bits = []
    if "tracemalloc_peak_bytes" in tm:
        bits.append(f"{_fmt_bytes(tm['tracemalloc_peak_bytes'])} Python allocations")
    if rs.get("vm_hwm_after_kib") is not None:
        bits.append(f"+{(rs['vm_hwm_after_kib'] - rs['vm_hwm_before_kib']) / 1024:.1f} MiB RSS "
                    f"({rs['pieces']} pieces)")
    if bits:
        missing = [f"{k} not measured ({d.get('not_measured') or 'error'})" for k, d in (("tracemalloc", tm), ("RSS", rs))
                   if d and "not_measured" in d or d and "error" in d]
        return True, f"{mem['family']}: " + ", ".join(bits + missing)
    why = [d.get("not_measured") or ("error " + " ".join(d.get("error", []))) for d in (rs, tm) if d]
    return False, f"{mem['family']}: not measured: " + ("; ".join(dict.fromkeys(why)) or "no measurement")


def profile_cell(workload: str, mode: str, family: str, n: int, mapping: Dict, top: int = 15) -> Dict[str, Any]:
    scene = fresh_scene(mapping)
    clear_caches()
    prof = cProfile.Profile()
    fn = (lambda: run_brute(mapping)) if workload == BRUTE else (lambda: RUNNERS[workload](scene, mode))
    t0 = time.perf_counter()
    prof.runcall(fn)
    wall = time.perf_counter() - t0
    st = pstats.Stats(prof)
    rows = []
    for (filename, line, func), (cc, nc, tt, ct, _callers) in st.stats.items():
        rows.append({"function": func, "where": f"{_short_path(filename)}:{line}", "ncalls": nc,
                     "primitive_calls": cc, "tottime": tt, "cumtime": ct})
    rows.sort(key=lambda r: r["tottime"], reverse=True)
    by_cum = sorted(rows, key=lambda r: r["cumtime"], reverse=True)
    return {"workload": workload, "mode": mode, "family": family, "n": n, "wall_seconds_profiled": wall,
            "exactgrasp_source_sha256": SOURCE_DIGEST,
            "total_tottime": sum(r["tottime"] for r in rows), "top_tottime": rows[:top],
            "top_cumtime": by_cum[:top]}


def _short_path(filename: str) -> str:
    f = filename.replace("\\", "/")
    for marker in ("/exactgrasp/", "/tests/", "/benchmarks/"):
        if marker in f:
            return marker.strip("/") + "/" + f.split(marker, 1)[1]
    if f.startswith("~") or f.startswith("<"):
        return f
    parts = f.split("/")
    return "/".join(parts[-2:])


# --------------------------------------------------------------------------- report
def fmt_time(t: Optional[float]) -> str:
    if t is None:
        return "-"
    if t < 1e-3:
        return f"{t * 1e6:.0f} us"
    if t < 1:
        return f"{t * 1e3:.1f} ms" if t < 0.1 else f"{t * 1e3:.0f} ms"
    if t < 100:
        return f"{t:.2f} s" if t < 10 else f"{t:.1f} s"
    return f"{t:.0f} s"


def _fmt_bytes(b: Optional[float]) -> str:
    if b is None:
        return "-"
    return f"{b / 2 ** 20:.1f} MiB"


def columns(modes: Sequence[str], with_brute: bool, present: Sequence[str] = WORKLOADS) -> List[Tuple[str, str]]:
    cols = [(w, m) for w in WORKLOADS if w in present for m in modes]
    if with_brute:
        cols.append((BRUTE, "-"))
    return cols


def growth_table(cells: Sequence[Cell]) -> List[Dict[str, Any]]:
    out = []
    keys = sorted({(c.workload, c.mode, c.family) for c in cells if c.family != "example"},
                  key=lambda k: (WORKLOADS.index(k[0]) if k[0] in WORKLOADS else 99, k[1], k[2]))
    for w, m, f in keys:
        pts = [(c.n, c.median) for c in cells if (c.workload, c.mode, c.family) == (w, m, f)
               and c.status == "ok" and c.median]
        pts.sort()
        sizes = [n for n, _ in pts]
        out.append({"workload": w, "mode": m, "family": f, "sizes": sizes,
                    "exponent": fit_exponent(pts), "exponent_last_two": fit_exponent(pts[-2:]),
                    "ref_n_log_n": reference_exponent(sizes, lambda n: n * math.log(n)) if len(sizes) > 1 else None,
                    "ref_n2": 2.0 if len(sizes) > 1 else None})
    return out


def ratio_rows(cells: Sequence[Cell]) -> List[Dict[str, Any]]:
    """brute-force / exact-mode depth time, per scene where both ran."""
    idx = {(c.workload, c.mode, c.scene): c for c in cells}
    rows = []
    for c in cells:
        if c.workload != BRUTE or c.status != "ok":
            continue
        ex = idx.get(("depth", "exact", c.scene))
        if ex is None or ex.status != "ok":
            continue
        bf = c.info
        exact_depth = ex.info.get("depth")
        rows.append({"family": c.family, "n": c.n, "scene": c.scene, "brute_seconds": c.median,
                     "exact_depth_seconds": ex.median, "ratio": c.median / ex.median,
                     "exact_depth": exact_depth, "brute_depth": bf.get("depth"),
                     "brute_bracket": [bf.get("depth_low"), bf.get("depth_high")],
                     "in_bracket": (None if exact_depth is None or bf.get("depth_low") is None else
                                    bf["depth_low"] - 1e-9 <= exact_depth <= bf["depth_high"] + 1e-9)})
    return rows


def mode_ratios(cells: Sequence[Cell], num: str, den: str) -> List[Dict[str, Any]]:
    """``num``-mode time / ``den``-mode time per (workload, scene) where both are ``ok``.

    Keyed by scene, not by (family, n): several bundled examples have the same n."""
    idx = {(c.workload, c.mode, c.family, c.scene): c for c in cells if c.status == "ok"}
    rows = []
    for (w, m, f, scene), c in idx.items():
        if m != num or (w == "depth+drop-off+cert" and "float" in (num, den)):
            continue  # float mode writes no certificate: not the same work
        d = idx.get((w, den, f, scene))
        if d is not None and d.median:
            rows.append({"workload": w, "family": f, "n": c.n, "scene": scene, "ratio": c.median / d.median})
    return rows


def _families_in(cells: Sequence[Cell]) -> List[str]:
    order = list(scene_gen.FAMILIES)
    fams = {c.family for c in cells if c.family != "example" and c.workload != BRUTE}
    return sorted(fams, key=lambda f: (order.index(f) if f in order else 99, f))


def _median(xs: Sequence[float]) -> Optional[float]:
    return statistics.median(xs) if xs else None


def targets(cells: Sequence[Cell], growth: Sequence[Dict[str, Any]],
            memory: Optional[Dict[str, Any]] = None, memory_note: str = "") -> List[Dict[str, str]]:
    """Where each performance target stands, honestly, per family; all from this run's cells.

    ``memory``: the report's memory section (:func:`measure_memory` per family under
    ``families``), or None with ``memory_note`` saying why it was not measured.
    """
    sup = mode_support()
    idx = {(c.workload, c.mode, c.family, c.n): c for c in cells}
    fams = _families_in(cells)
    generic = [f for f in fams if f in scene_gen.GENERIC_FAMILIES]
    out = []

    def add(target, status, detail):
        out.append({"target": target, "status": status, "detail": detail})

    def per_family(workload, mode, n, limit, name):
        if not sup[{"drop-off": "drop_off"}.get(workload, workload)] and mode != "exact":
            add(name, f"not measurable (no {mode} mode)", "the API function has no 'mode' parameter")
            return
        parts, met, measured = [], 0, 0
        for f in fams:
            c = idx.get((workload, mode, f, n))
            if c is None:
                parts.append(f"{f}: not measured (n={n} not in --sizes)")
            elif c.status == "ok":
                measured += 1
                ok = c.median <= limit
                met += ok
                parts.append(f"{f}: {fmt_time(c.median)} ({'met' if ok else f'{c.median / limit:.1f}x the target'})")
            elif c.status == "uncertain":
                parts.append(f"{f}: float declined (uncertain after {fmt_time(c.median)})")
            else:
                parts.append(f"{f}: {c.status} ({c.reason})")
        if not measured:
            status = "not measured"
        elif met == measured == len(fams):
            status = "met"
        elif met == 0:
            status = "not met"
        else:
            status = f"met on {met} of {len(fams)} families"
        add(name, status, "; ".join(parts))

    per_family("depth", "auto", 128, 0.020, "depth, auto mode, 128 edges <= 20 ms")
    per_family("layout", "float", 512, 0.5, "layout, float mode, 512 edges <= 0.5 s")

    for num, den, lim in (("auto", "float", 5.0), ("exact", "float", 50.0)):
        name = f"{num}/{den} time <= {lim:g}x (median over generic scenes)"
        rows = mode_ratios(cells, num, den)
        if not any(sup.values()):
            add(name, "not measurable (no float mode)", "only exact mode exists; no ratio can be formed")
            continue
        gen = [r for r in rows if r["family"] in generic]
        declined = sorted({(c.workload, c.family, c.n) for c in cells
                           if c.mode == "float" and c.status == "uncertain"})
        declined_gen = [d for d in declined if d[1] in generic]
        if not generic:
            add(name, "not measured", "no generic family in this run (--families "
                + " ".join(scene_gen.GENERIC_FAMILIES) + ")")
            continue
        if not gen:
            add(name, "not measured", f"no cell of the generic families has both {num} and float results"
                + (f"; float declined on {len(declined_gen)} of them" if declined_gen else ""))
            continue
        med = _median([r["ratio"] for r in gen])
        worst = max(gen, key=lambda r: r["ratio"])
        by_w = []
        for w in WORKLOADS:
            ws = [r["ratio"] for r in gen if r["workload"] == w]
            if ws:
                by_w.append(f"{w} {_median(ws):.2f}x")
        detail = (f"median {med:.2f}x over {len(gen)} cells ({', '.join(by_w)}; "
                  f"workloads layout, depth, drop-off; sizes "
                  f"{', '.join(map(str, sorted({r['n'] for r in gen})))}); worst {worst['ratio']:.2f}x "
                  f"({worst['workload']}, {worst['family']}, n={worst['n']})")
        if declined_gen:
            detail += ("; float DECLINED on generic cells: "
                       + ", ".join(f"{w} {f} n={n}" for w, f, n in declined_gen))
        sym = [r["ratio"] for r in rows if r["family"] not in generic]
        declined_sym = [d for d in declined if d[1] not in generic]
        if sym or declined_sym:
            detail += (f"; symmetric families and examples (not part of the target): "
                       + (f"median {_median(sym):.2f}x where float is certain" if sym else "no ratio")
                       + (f", float declined on {len(declined_sym)} cells (listed above the growth table)"
                          if declined_sym else ""))
        add(name, "met" if med <= lim else "not met", detail)

    for workload, ref, label in (("depth", "ref_n_log_n", "n log n"), ("layout", "ref_n2", "n^2")):
        gs = [g for g in growth if g["workload"] == workload and g["mode"] == "exact" and g["exponent"] is not None]
        name = f"{workload} growth about {label} (exact mode)"
        if not gs:
            add(name, "not measured", "fewer than two sizes")
            continue
        parts = []
        good = 0
        too_few = all(len(g["sizes"]) < 3 or g["sizes"][-1] < 128 for g in gs)
        for g in gs:
            r = g[ref]
            ok = g["exponent"] <= r + 0.3 and g["exponent_last_two"] <= r + 0.3
            good += ok
            parts.append(f"{g['family']}: n^{g['exponent']:.2f} over n={g['sizes'][0]}..{g['sizes'][-1]} "
                         f"(last two sizes n^{g['exponent_last_two']:.2f}; {label} fits as n^{r:.2f})"
                         + ("" if ok else " - steeper"))
        status = "met" if good == len(gs) else "not met" if good == 0 else f"met on {good} of {len(gs)} families"
        if too_few:
            status = f"not measured (fits over fewer than 3 sizes or none above 128 edges; would read: {status})"
        add(name, status, "; ".join(parts))

    name = f"peak memory of the {MEMORY_SIZE}-edge layout (report)"
    if memory is None:
        add(name, "not measured", memory_note or "no memory measurement in this run")
    else:
        per = memory.get("families") or {memory.get("family"): memory}
        parts, measured = [], 0
        for f, mem in per.items():
            ok, text = memory_summary(mem)
            measured += ok
            parts.append(text)
        sizes = sorted({m.get("n") for m in per.values()})
        if sizes != [MEMORY_SIZE]:
            name = f"peak memory of the layout at n={', '.join(map(str, sizes))} (report; target size {MEMORY_SIZE})"
        status = ("reported" if measured == len(per) else
                  "not measured" if measured == 0 else f"reported for {measured} of {len(per)} families")
        add(name, status, "; ".join(parts))
    return out


def markdown(report: Dict[str, Any]) -> str:
    cells = [Cell(**c) for c in report["results"]]
    modes = report["meta"]["modes"]
    with_brute = any(c.workload == BRUTE for c in cells)
    cols = columns(modes, with_brute, {c.workload for c in cells})
    idx = {(c.workload, c.mode, c.scene): c for c in cells}
    rows_keys = sorted({(c.family, c.n, c.scene) for c in cells},
                       key=lambda k: (k[0] == "example", k[0], k[1], k[2]))
    head = ["family", "n"] + [w if m == "-" else (w if len(modes) == 1 else f"{w} [{m}]") for w, m in cols]
    if with_brute:
        head.append("brute/exact depth")
    lines = []
    if report["meta"].get("warning"):
        lines += [f"**Warning:** {report['meta']['warning']}.", ""]
    lines.append("Median wall time per call (" + ", ".join(f"mode {m}" for m in modes) +
                 f"; brute force: cells={BRUTE_CELLS}). `skip`: see the notes below; `uncertain (t)`: "
                 "float mode declined to guess after t (an exact tie between algebraic numbers), "
                 "left out of ratios and fits.")
    lines.append("")
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join(["---"] * 2 + ["---:"] * (len(head) - 2)) + "|")
    notes: List[str] = []
    declined: Dict[str, List[str]] = {}
    for fam, n, name in rows_keys:
        row = [fam if fam != "example" else f"example `{name}`", str(n)]
        for w, m in cols:
            c = idx.get((w, m, name))
            if c is None:
                row.append("")
            elif c.status == "ok":
                row.append(fmt_time(c.median))
            elif c.status == "uncertain":
                row.append(f"uncertain ({fmt_time(c.median)})")
                declined.setdefault(c.reason, []).append(f"{w} {fam if fam != 'example' else name} n={n}")
            elif c.status == "skipped":
                row.append("skip")
                notes.append(f"{w} {m if m != '-' else ''} {fam} n={n}: {c.reason}".replace("  ", " "))
            else:
                row.append("error")
                notes.append(f"{w} {m} {fam} n={n}: ERROR {c.reason}")
        if with_brute:
            r = next((r for r in report["ratios"] if r["scene"] == name), None)
            row.append(f"{r['ratio']:.1f}x" if r else "")
        lines.append("| " + " | ".join(row) + " |")
    if notes:
        lines.append("")
        lines.append("Skipped / failed:")
        lines.append("")
        lines.extend(f"* {s}" for s in notes)
    if declined:
        lines.append("")
        lines.append("Float mode declined (`UncertainPredicateError`), by message:")
        lines.append("")
        for reason, where in declined.items():
            lines.append(f"* {reason!r}: {', '.join(where)}")
    lines.append("")
    lines.append("Growth exponents (least-squares slope of log time vs log n; `n log n` on the same sizes "
                 "fits as the exponent in the last column):")
    lines.append("")
    lines.append("| workload | mode | family | sizes | exponent | last two sizes | n log n ref |")
    lines.append("|---|---|---|---|---:|---:|---:|")
    for g in report["growth"]:
        if g["exponent"] is None:
            continue
        lines.append(f"| {g['workload']} | {g['mode']} | {g['family']} | {', '.join(map(str, g['sizes']))} | "
                     f"{g['exponent']:.2f} | {g['exponent_last_two']:.2f} | {g['ref_n_log_n']:.2f} |")
    if report["ratios"]:
        lines.append("")
        lines.append("Brute force vs exact depth (same scene):")
        lines.append("")
        lines.append("| scene | n | brute force | exact depth | ratio | exact depth value | brute depth [bracket] | exact in bracket |")
        lines.append("|---|---:|---:|---:|---:|---:|---:|---|")
        for r in report["ratios"]:
            lo, hi = r["brute_bracket"]
            lines.append(f"| {r['scene']} | {r['n']} | {fmt_time(r['brute_seconds'])} | "
                         f"{fmt_time(r['exact_depth_seconds'])} | {r['ratio']:.1f}x | "
                         f"{_f(r['exact_depth'])} | {_f(r['brute_depth'])} [{_f(lo)}, {_f(hi)}] | "
                         f"{'yes' if r['in_bracket'] else 'no' if r['in_bracket'] is not None else '-'} |")
    mem = report.get("memory")
    if mem:
        lines.append("")
        per = mem.get("families") or {mem["family"]: mem}
        sizes = sorted({m["n"] for m in per.values()})
        lines.append(f"Peak memory of `exactgrasp.layout` (exact mode) at n={', '.join(map(str, sizes))}, "
                     "each in its own child process (time limit "
                     f"{fmt_time(mem.get('timeout_seconds'))}, address space {mem.get('limit_mib', '-')} MiB):")
        lines.append("")
        lines.extend(f"* {memory_line(m)}" for m in per.values())
    elif report.get("memory_note"):
        lines.append("")
        lines.append(f"Peak memory: not measured: {report['memory_note']}")
    tg = report.get("targets")
    if tg:
        lines.append("")
        lines.append(f"Targets (issue 7), all from this run (`{report['meta']['command']}`, "
                     f"{report['meta']['date']}):")
        lines.append("")
        lines.append("| target | status | detail |")
        lines.append("|---|---|---|")
        for t in tg:
            lines.append(f"| {t['target']} | {t['status']} | {t['detail']} |")
    ut = report.get("user_targets")
    if ut:
        lines.append("")
        lines.append(f"User-facing targets (issue 19), all from this run (`{report['meta']['command']}`, "
                     f"{report['meta']['date']}); \"previous\" is the issue's figure for main before this work:")
        lines.append("")
        lines.append("| target | previous | this run | status |")
        lines.append("|---|---|---|---|")
        for t in ut:
            lines.append(f"| {t['target']} | {t['previous']} | {t['now']} | {t['status']} |")
    prof = report.get("profile")
    if prof:
        lines.append("")
        lines.append(profile_markdown(prof))
    return "\n".join(lines)


def profile_markdown(prof: Dict[str, Any]) -> str:
    lines = [f"cProfile of `{prof['workload']}` ({prof['mode']}) on {prof['family']} n={prof['n']}: "
             f"{fmt_time(prof['wall_seconds_profiled'])} under the profiler; top {len(prof['top_tottime'])} "
             "functions by own time (tottime):", "",
             "| # | function | where | calls | tottime | % | cumtime |", "|---:|---|---|---:|---:|---:|---:|"]
    tot = prof["total_tottime"] or 1.0
    for i, r in enumerate(prof["top_tottime"], 1):
        lines.append(f"| {i} | `{r['function']}` | {r['where']} | {r['ncalls']} | {fmt_time(r['tottime'])} | "
                     f"{100 * r['tottime'] / tot:.1f} | {fmt_time(r['cumtime'])} |")
    chain = [r for r in prof.get("top_cumtime", []) if not r["where"].startswith("benchmarks/")][:8]
    if chain:
        lines += ["", "By cumulative time (where the time is spent from the top down):", "",
                  "| function | where | calls | cumtime | % of wall |", "|---|---|---:|---:|---:|"]
        for r in chain:
            lines.append(f"| `{r['function']}` | {r['where']} | {r['ncalls']} | {fmt_time(r['cumtime'])} | "
                         f"{100 * r['cumtime'] / (prof['wall_seconds_profiled'] or 1.0):.1f} |")
    return "\n".join(lines)


def _f(x) -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.4f}"


# --------------------------------------------------------------------------- main
def build_scenes(families: Sequence[str], sizes: Sequence[int], seed: int) -> Dict[str, Dict[int, Dict]]:
    return {f: {n: scene_gen.verified_scene(f, n, seed) for n in sizes} for f in families}


def parse_args(argv: Optional[Sequence[str]] = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description="exactgrasp benchmark suite", prog="python benchmarks/run.py")
    ap.add_argument("--sizes", type=int, nargs="+", default=None,
                    help=f"polygon sizes (edges); default {' '.join(map(str, DEFAULT_SIZES))}")
    ap.add_argument("--repeat", type=int, default=5, help="calls per cell (median reported); default 5")
    ap.add_argument("--budget", type=float, default=60.0, help="per-call time budget in seconds; default 60")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="JSON output file")
    ap.add_argument("--markdown", type=Path, default=None, help="also write the markdown report here")
    ap.add_argument("--families", nargs="+", default=list(scene_gen.FAMILIES), choices=scene_gen.FAMILIES)
    ap.add_argument("--modes", nargs="+", default=None, choices=KNOWN_MODES,
                    help=f"modes to benchmark; default {' '.join(MODES)}")
    ap.add_argument("--workloads", nargs="+", default=list(WORKLOADS) + [BRUTE],
                    choices=list(WORKLOADS) + [BRUTE], help="workloads to run; default all")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-examples", action="store_true", help="skip the bundled examples")
    ap.add_argument("--no-brute", action="store_true", help="skip the brute-force reference")
    ap.add_argument("--predict-factor", type=float, default=4.0, metavar="F",
                    help="also skip a size when the time extrapolated from the last two sizes exceeds "
                         "F x budget; 0 disables (default 4)")
    ap.add_argument("--memory", choices=("both", "tracemalloc", "rss", "none"), default="both",
                    help=f"peak memory of the layout at --memory-size edges, per family, in child processes "
                         f"(whatever --sizes is); default both")
    ap.add_argument("--memory-size", type=int, default=None, metavar="N",
                    help=f"edges of the memory measurement; default {MEMORY_SIZE} (--smoke: the smoke size)")
    ap.add_argument("--memory-families", nargs="+", default=None, choices=scene_gen.FAMILIES,
                    help="families of the memory measurement; default those of --families")
    ap.add_argument("--memory-timeout", type=float, default=MEMORY_TIMEOUT, metavar="SECONDS",
                    help=f"time limit per memory child (0: none); default {MEMORY_TIMEOUT:g}")
    ap.add_argument("--memory-limit-mib", type=int, default=MEMORY_LIMIT_MIB, metavar="MIB",
                    help=f"address-space limit of a memory child (0: none); default {MEMORY_LIMIT_MIB}")
    ap.add_argument("--profile", nargs="?", const="auto", default=None, metavar="SPEC",
                    help="cProfile the slowest workload at the largest size ('auto', the default "
                         "when no SPEC is given), or WORKLOAD:FAMILY:N[:MODE]")
    ap.add_argument("--profile-only", default=None, metavar="SPEC",
                    help="only profile WORKLOAD:FAMILY:N[:MODE] (no benchmark run); print its table")
    ap.add_argument("--smoke", action="store_true",
                    help="smallest size only, repeat 1, brute force on the diamond example only")
    ap.add_argument("--dump-scenes", type=Path, default=None, metavar="DIR",
                    help="write the generated scenes as scene JSON files (e.g. benchmarks/cache, "
                         "gitignored) for the CLI: exactgrasp depth DIR/star-512.json")
    ap.add_argument("--cli-sizes", type=int, nargs="*", default=None, metavar="N",
                    help="sizes at which the command line is timed against the API (default 128 512; "
                         "--smoke: the smoke size; none: skip)")
    ap.add_argument("--cli-repeat", type=int, default=1, help="command-line runs per cell (best taken); default 1")
    ap.add_argument("--no-startup", action="store_true", help="skip the start-up and first-call measurements")
    ap.add_argument("--startup-repeat", type=int, default=5, help="runs per start-up figure (best taken); default 5")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--memory-child", nargs=4, metavar=("FAMILY", "N", "SEED", "KIND"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    return args


def main(argv: Optional[Sequence[str]] = None) -> Dict[str, Any]:
    args = parse_args(argv)
    if args.memory_child:
        fam, n, seed, kind = args.memory_child
        print(json.dumps(memory_child(fam, int(n), int(seed), kind, args.memory_limit_mib)))
        return {}
    log = (lambda *_: None) if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    if args.profile_only:
        w, fam, n, mode = _profile_spec(args.profile_only, [], args.modes or MODES)
        mapping = _scene_for(fam, n, args.seed)
        warm_up(log)
        prof = profile_cell(w, mode, fam, n, mapping)
        if args.out and args.out != DEFAULT_OUT:
            args.out.write_text(json.dumps({"profile": prof}, indent=1, default=str) + "\n")
        print(profile_markdown(prof))
        return {"profile": prof}
    modes = args.modes or list(MODES)
    sizes = sorted(set(args.sizes or DEFAULT_SIZES))
    if args.smoke:
        sizes = sizes[:1] if args.sizes else [min(scene_gen.SIZES)]
        args.repeat = 1
    command = "python benchmarks/run.py " + " ".join(sys.argv[1:] if argv is None else list(argv))
    t_start = time.perf_counter()
    log(f"exactgrasp {exactgrasp.__version__}: sizes {sizes}, modes {modes}, repeat {args.repeat}, "
        f"budget {args.budget:g} s")
    scenes = build_scenes(args.families, sizes, args.seed)
    if args.dump_scenes:
        args.dump_scenes.mkdir(parents=True, exist_ok=True)
        for fam in scenes:
            for n, m in scenes[fam].items():
                (args.dump_scenes / f"{m['name']}.json").write_text(
                    json.dumps(scene_gen.scene_input(m), indent=1) + "\n")
    warm_up(log)
    examples = [] if args.no_examples else list(scene_gen.example_scenes()) + [scene_gen.crown_scene()]
    if args.smoke:
        examples = [e for e in examples if e["name"] == "diamond"]
    chosen = [w for w in WORKLOADS if w in args.workloads]
    want_brute = BRUTE in args.workloads
    cells: List[Cell] = []
    for fam in args.families:
        workloads = list(chosen) + ([] if args.no_brute or args.smoke or not want_brute else [BRUTE])
        cells += run_family(fam, scenes[fam], workloads, modes, args.repeat, args.budget,
                            args.predict_factor, log)
    for ex in examples:
        workloads = list(chosen) + ([] if args.no_brute or not want_brute else [BRUTE])
        cells += run_family("example", {ex["n"]: ex}, workloads, modes, args.repeat, args.budget,
                            args.predict_factor, log)
    growth = growth_table(cells)
    report: Dict[str, Any] = {
        "meta": {
            "command": command,
            "exactgrasp_version": exactgrasp.__version__,
            "exactgrasp_source_sha256": SOURCE_DIGEST,
            "python": sys.version.split()[0],
            "platform": platform.platform(),
            "machine": platform.machine(),
            "processor": _cpu_name(),
            "cpus": os.cpu_count(),
            "sizes": sizes,
            "families": list(args.families),
            "modes": modes,
            "mode_support": mode_support(),
            "repeat": args.repeat,
            "budget_seconds": args.budget,
            "predict_factor": args.predict_factor,
            "seed": args.seed,
            "brute_cells": BRUTE_CELLS,
            "caches_cleared_per_call": clear_caches(),
            "caching_note": ("a fresh Scene per call; exactgrasp keeps no global state except the "
                             "lru_caches of the number kernel, cleared before every call"),
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        },
        "results": [asdict(c) for c in cells],
        "growth": growth,
        "ratios": ratio_rows(cells),
    }
    memory_note = ""
    if args.memory == "none":
        memory_note = "--memory none"
    else:
        mem_n = args.memory_size or (sizes[0] if args.smoke else MEMORY_SIZE)
        mem_fams = args.memory_families or list(args.families)
        kinds = {"both": ["rss", "tracemalloc"], "rss": ["rss"], "tracemalloc": ["tracemalloc"]}[args.memory]
        per = {f: measure_memory(f, mem_n, args.seed, kinds, log, args.memory_timeout, args.memory_limit_mib)
               for f in mem_fams}
        if per:
            # Top level: the first family's measurement (the shape of earlier results.json files),
            # every family under "families".
            first = per[mem_fams[0]]
            report["memory"] = dict(first, families=per)
        else:
            memory_note = "no family to measure"
    if memory_note:
        report["memory_note"] = memory_note
    report["targets"] = targets(cells, growth, report.get("memory"), memory_note)
    report["user"] = measure_user(args, cells, scenes, log)
    report["user_targets"] = user_targets(report["user"], cells, growth, report.get("memory"), memory_note)
    if args.profile:
        spec = _profile_spec(args.profile, cells, modes)
        if spec:
            w, fam, n, mode = spec
            mapping = scenes.get(fam, {}).get(n) or _scene_for(fam, n, args.seed)
            log(f"  profiling {w} {mode} {fam} n={n}")
            report["profile"] = profile_cell(w, mode, fam, n, mapping)
    report["meta"]["suite_seconds"] = time.perf_counter() - t_start
    end_digest = _source_digest()
    if end_digest != SOURCE_DIGEST:
        # The modules were imported at the start, but lazy imports, the brute-force reference and
        # the memory / profile children may have seen the newer sources.
        report["meta"]["exactgrasp_source_sha256_end"] = end_digest
        report["meta"]["warning"] = ("the exactgrasp sources changed during the run (sha256 "
                                     f"{SOURCE_DIGEST} at the start, {end_digest} at the end): rerun "
                                     "on a quiet tree before quoting these numbers")
        log(f"  WARNING: {report['meta']['warning']}")
    md = markdown(report)
    report["markdown"] = md
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(report, indent=1, default=str) + "\n")
    if args.markdown:
        args.markdown.write_text(md + "\n")
    print(md)
    log(f"suite took {fmt_time(report['meta']['suite_seconds'])}; JSON written to {args.out}")
    return report


def measure_user(args, cells: Sequence[Cell], scenes: Dict[str, Dict[int, Dict]], log) -> Dict[str, Any]:
    """Issue 19's user-facing measurements (:mod:`userfacing`): start-up, CLI vs API, the Crown."""
    out: Dict[str, Any] = {}
    if not args.no_startup:
        exs = []
        for name in (("diamond",) if args.smoke else ("cup", "diamond")):
            path = scene_gen.EXAMPLES_DIR / f"{name}.json"
            if path.exists():
                exs.append({"name": name, "path": str(path), "n": exactgrasp.load_scene(str(path)).polygon.n})
        out["startup"] = userfacing.measure_startup(exs, 1 if args.smoke else args.startup_repeat, log,
                                                    3 if args.smoke else 20)
    crown = scene_gen.crown_scene()
    out["crown"] = userfacing.measure_crown(scene_gen.scene_input(crown), 3 if args.smoke else 20)
    out["crown"]["repeat"] = 3 if args.smoke else 20
    out["crown"]["scene"] = scene_gen.scene_input(crown)
    log(f"  crown: depth auto best {fmt_time(out['crown']['modes']['auto'].get('best'))}")
    if args.cli_sizes is None:
        cli_sizes = [min(scenes[next(iter(scenes))])] if args.smoke and scenes else [128, 512]
    else:
        cli_sizes = args.cli_sizes
    if cli_sizes:
        workloads = [w for w in ("layout", "depth", "drop-off") if w in args.workloads]
        fams = scenes
        if args.smoke:  # one family and one command: the smoke run only shows the machinery works
            fams = {f: scenes[f] for f in list(scenes)[:1]}
            workloads = workloads[1:2] or workloads
        out["cli"] = userfacing.measure_cli(cells, fams, cli_sizes, workloads, args.cli_repeat, log,
                                            scene_gen.scene_input)
        out["cli_sizes"] = cli_sizes
    return out


#: The figures of issue 19 (main before this work), shown beside this run's.
PREVIOUS = {
    "cli": "128 edges: CLI layout 166 s vs API 1.1 s (150x), 99 % in contact_json's arclengths; 512 edges: "
           "CLI layout did not finish in 300 s (API 23 s), CLI depth 41.7 s vs API 16.9 s",
    "import": "about 0.6 s (gmpy2, flint, algebraic)",
    "process": "0.8-1.6 s per command on small examples (depth itself 10-30 ms)",
    "first": "first call 0.30-0.47 s vs best of 5 in-process 20-29 ms (about 10-20x)",
    "crown": "9.4 ms in-process (best of 20), first call in a process 84 ms",
    "depth128": "11-13 ms on star parts, 35-75 ms on convex ones",
    "dropoff": "15-24 s at 512 edges, growing as n^2.1",
    "memory": "4.4 GiB for the 2048-edge star layout",
    "verify": "2.7-6.9 s on certificates whose depth took 1.3-1.9 s",
}


def user_targets(user: Dict[str, Any], cells: Sequence[Cell], growth: Sequence[Dict[str, Any]],
                 memory: Optional[Dict[str, Any]], memory_note: str) -> List[Dict[str, str]]:
    """Issue 19's targets: ``{target, previous, now, status}`` rows, all from this run."""
    out: List[Dict[str, str]] = []
    idx = {(c.workload, c.mode, c.family, c.n): c for c in cells}
    fams = _families_in(cells)

    def add(target, prev, now, status):
        out.append({"target": target, "previous": prev, "now": now, "status": status})

    def verdict(vals):
        if not vals:
            return "not measured"
        met = sum(1 for v in vals if v)
        return "met" if met == len(vals) else "not met" if met == 0 else f"met on {met} of {len(vals)}"

    for n in user.get("cli_sizes", []):
        rows = [r for r in user.get("cli", []) if r["n"] == n]
        ok = [r for r in rows if r["status"] == "ok"]
        now = "; ".join(f"{r['workload']} {r['family']} {fmt_time(r['cli_seconds'])} vs {fmt_time(r['api_seconds'])} "
                        f"({r['ratio']:.2f}x)" for r in ok)
        now += "".join(f"; {r['workload']} {r['family']}: {r['status']} ({r.get('reason', '')})"
                       for r in rows if r["status"] != "ok")
        add(f"CLI within 1.5x of the API at {n} edges (auto mode, --json to /dev/null, whole process)",
            PREVIOUS["cli"], now or "not measured", verdict([r["ratio"] <= 1.5 for r in ok]))
    st = user.get("startup")
    if st:
        t = st["import_cli_seconds"]
        add("python -X importtime -c 'import exactgrasp.cli' <= 0.15 s", PREVIOUS["import"],
            f"{fmt_time(t)} (best of {st['repeat']}, byte-compiled)", "met" if t <= 0.15 else "not met")
        procs = st["depth_process"]
        add("exactgrasp depth on a bundled 8-vertex example <= 0.35 s, whole process", PREVIOUS["process"],
            "; ".join(f"{k} ({v['n']} vertices) {fmt_time(v['seconds'])}" for k, v in procs.items())
            + f" (python -m exactgrasp, best of {st['repeat']})",
            verdict([v["seconds"] <= 0.35 for v in procs.values()]))
        fc = st["first_call"]
        add("first depth call in a process <= 2x a warm call", PREVIOUS["first"],
            "; ".join(f"{k}: {fmt_time(v['first'])} vs {fmt_time(v['warm_best'])} ({v['ratio']:.2f}x)"
                      for k, v in fc.items()), verdict([v["ratio"] <= 2 for v in fc.values()]))
    cr = user.get("crown")
    if cr:
        a = cr["modes"].get("auto", {})
        lab = cr["lab_code"]
        best = a.get("best")
        now = (f"auto {fmt_time(best)} best of {cr.get('repeat', 20)} (exact {fmt_time(cr['modes'].get('exact', {}).get('best'))}, "
               f"float {fmt_time(cr['modes'].get('float', {}).get('best'))}); first call in a process "
               f"{fmt_time(cr['first_call']['first'])}; {cr['speedup_vs_lab_res20']:,.0f}x the lab code's res-20 "
               f"wall time" if best else "not measured")
        add(f"the Crown ({cr['n']} vertices) <= 4 ms in-process, auto (>= 4000x the lab code at res 20)",
            f"{PREVIOUS['crown']}; lab code (external reference, {lab['how']}): {lab['res_20_seconds']} s at "
            f"res 20, {lab['res_100_seconds']} s at res 100", now,
            "met" if best is not None and best <= 0.004 else "not met")
    vals, parts = [], []
    for f in fams:
        c = idx.get(("depth", "auto", f, 128))
        if c is not None and c.status == "ok":
            vals.append(c.median <= 0.020)
            parts.append(f"{f} {fmt_time(c.median)}")
    add("depth, auto mode, every 128-edge family <= 20 ms", PREVIOUS["depth128"], "; ".join(parts) or "not measured",
        verdict(vals))
    vals, parts = [], []
    for f in fams:
        c = idx.get(("drop-off", "auto", f, 512))
        if c is not None and c.status == "ok":
            vals.append(c.median <= 5.0)
            parts.append(f"{f} {fmt_time(c.median)}")
    add("drop-off <= 5 s at 512 edges (auto mode)", PREVIOUS["dropoff"], "; ".join(parts) or "not measured",
        verdict(vals))
    gs = [g for g in growth if g["workload"] == "drop-off" and g["mode"] == "auto" and g["exponent"] is not None]
    if gs:
        ref = [reference_exponent(g["sizes"], lambda n: n * n * math.log(n)) for g in gs]
        add("drop-off growth exponent (the paper's bound is O(n^2 log n))", PREVIOUS["dropoff"],
            "; ".join(f"{g['family']}: n^{g['exponent']:.2f} over n={g['sizes'][0]}..{g['sizes'][-1]} "
                      f"(last two sizes n^{g['exponent_last_two']:.2f}; n^2 log n fits as n^{r:.2f})"
                      for g, r in zip(gs, ref)), "reported")
    per = (memory or {}).get("families") or {}
    star = per.get("star")
    mem_n = star.get("n", MEMORY_SIZE) if star else MEMORY_SIZE
    name = f"peak memory of the {mem_n}-edge star layout <= 1 GiB" + (
        "" if mem_n == MEMORY_SIZE else f" (target size {MEMORY_SIZE})")
    if star is None:
        add(name, PREVIOUS["memory"], memory_note or "star not in the memory families", "not measured")
    else:
        rs = star.get("rss", {})
        if rs.get("vm_hwm_after_kib") is not None:
            mib = rs["vm_hwm_after_kib"] / 1024
            add(name, PREVIOUS["memory"], f"peak RSS {mib:.0f} MiB (+{(rs['vm_hwm_after_kib'] - rs['vm_hwm_before_kib']) / 1024:.0f} "
                f"MiB for the layout, {rs['pieces']} pieces, {fmt_time(rs['seconds'])})",
                "met" if mib <= 1024 else "not met")
        else:
            add(name, PREVIOUS["memory"], f"not measured: {rs.get('not_measured') or rs.get('error')}", "not measured")
    add("verify no slower than the computation it checks", PREVIOUS["verify"],
        "not measured by this suite (the certificate checker is being rewritten separately)", "not measured")
    return out


def warm_up(log) -> None:
    """One untimed pass of every workload on a small scene: lazy imports and first-use set-up
    of the number kernel (python-flint) do not land in the first timed cell."""
    m = scene_gen.make_scene("convex-generic", 8, 0)  # generic: float mode is certain here
    for mode in MODES:
        for w in WORKLOADS:
            try:
                call = RUNNERS[w]
                if check_mode(w, mode) is None:
                    call(fresh_scene(m), mode)
            except exactgrasp.errors.UncertainPredicateError:
                pass
    clear_caches()
    log("  warm-up done")


def _scene_for(family: str, n: int, seed: int) -> Dict:
    if family == "example":
        for ex in scene_gen.example_scenes():
            if ex["n"] == n or ex["name"] == str(n):
                return ex
        raise SystemExit(f"no bundled example with n={n}")
    return scene_gen.verified_scene(family, n, seed)


def _profile_spec(spec: str, cells: Sequence[Cell], modes: Sequence[str]):
    if spec != "auto":
        parts = spec.split(":")
        w, fam, n = parts[0], parts[1], int(parts[2])
        return w, fam, n, parts[3] if len(parts) > 3 else modes[0]
    ok = [c for c in cells if c.status == "ok" and c.family != "example" and c.workload != BRUTE]
    if not ok:
        return None
    nmax = max(c.n for c in ok)
    c = max((c for c in ok if c.n == nmax), key=lambda c: c.median)
    return c.workload, c.family, c.n, c.mode


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    main()
