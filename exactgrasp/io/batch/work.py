"""What a batch worker does with one task: read, pose, certify, and write the JSON line's text.

The line's text is computed here, in the worker, by one function whatever the backend (a
process of the local pool, a Dask worker, the calling process), from the task alone: no time,
host or process id enters it, and the kernel's caches are cleared before every task (so a
part's line does not depend on which parts the same worker ran before).  Hence a catalog gives
the same lines, byte for byte, on every backend; what differs (seconds, worker, memory) is
returned beside the line, not in it.

**Budget.**  ``Job.budget_seconds`` bounds the wall-clock time of a part (all its operations):
a watchdog thread raises :class:`~exactgrasp.errors.BudgetExceededError` asynchronously in the
thread computing the part (``PyThreadState_SetAsyncExc``; it takes effect between Python
bytecodes, so one long native call finishes first).  A part whose budget ran out is a
``"budget"`` line; results computed after the watchdog fired are discarded, never reported.
The engine's own budget parameters (the proved escape's) are passed through: an operation
whose API function takes ``budget`` gets the :class:`Budget`; an
:class:`~exactgrasp.errors.EngineLimitError` whose ``limit`` starts with ``budget`` is a budget
hit too.

**Operations** (:data:`OPS`): ``layout``, ``depth``, ``drop-off``; an operation is a function
``(problem, job, task) -> dict`` registered with :func:`register_op` (grasp selection plugs in
here once ``exactgrasp.select`` exists).  ``detail="summary"`` (default) keeps each result's
headline numbers; ``detail="full"`` the complete JSON report of the single-part command.

Examples
--------
>>> from exactgrasp.io.batch.catalog import catalog_of_objects
>>> (task,) = catalog_of_objects([("diamond", {"vertices": [[0, 0], [2, -2], [4, 0], [2, 2]],
...                                             "fingers": [[1, -1], [3, -1]]})])
>>> line, meta = run_task(task, Job(ops=("depth",)))
>>> import json; rec = json.loads(line)
>>> rec["status"], rec["results"]["depth"]["depth"]["exact"]
('ok', 'root([-1, 2, 1], [2/5, 3/7])')
"""
from __future__ import annotations

import ctypes
import functools
import inspect
import json
import os
import resource
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Tuple

from ...errors import BudgetExceededError, EngineLimitError, ExactGraspError, InvalidCatalogError

__all__ = ["Job", "Budget", "OPS", "register_op", "run_task", "error_json", "error_line", "LINE_FORMAT"]

#: The ``format`` of every line (changes when the line's meaning changes).
LINE_FORMAT = "exactgrasp-batch/1"


@dataclass(frozen=True)
class Budget:
    """A per-part budget: wall-clock ``seconds`` (``None``: none), plus engine budget parameters
    (``engine``: keyword arguments for an API function that takes ``budget``)."""

    seconds: Optional[float] = None
    engine: Tuple[Tuple[str, Any], ...] = ()


@dataclass(frozen=True)
class Job:
    """What every task of a batch runs: operations, number mode, reading options, budget, detail."""

    ops: Tuple[str, ...] = ("depth", "drop-off")
    mode: str = "auto"
    round_digits: Optional[int] = None
    flatten: Optional[str] = None
    budget: Budget = Budget()
    detail: str = "summary"
    stats: bool = False
    fast: bool = False


# --------------------------------------------------------------------------- operations
def _call(fn, problem, job: Job):
    kwargs = {"mode": job.mode}
    if job.budget.engine or job.budget.seconds is not None:
        try:
            if "budget" in inspect.signature(fn).parameters:
                kwargs["budget"] = job.budget
        except (TypeError, ValueError):  # pragma: no cover - builtins without a signature
            pass
    return fn(problem, **kwargs)


def _filter(out: Dict[str, Any], res, job: Job) -> Dict[str, Any]:
    if job.stats:
        out["filter"] = dict(getattr(res, "filter", None) or {})
    return out


def _pick(d: Dict[str, Any], *keys: str) -> Dict[str, Any]:
    return {k: d[k] for k in keys if k in d}


def _stance(c: Optional[Dict[str, Any]]) -> Optional[Dict[str, Any]]:
    return None if c is None else _pick(c, "kind", "features", "relative_height")


def op_layout(problem, job: Job, task) -> Dict[str, Any]:
    """Every equilibrium stance at the pose (paper section II): stance counts, and the grasp's status."""
    from ...api import grasp_status, layout
    from ..report import grasp_json, layout_json

    L = _call(layout, problem, job)
    g = None
    if problem.fingers is not None:
        g = grasp_json(_call(grasp_status, problem, job))
        g["pieces"] = L.pieces_holding(*problem.fingers)
    if job.detail == "full":
        return _filter(layout_json(L, g), L, job)
    counts: Dict[str, int] = {}
    for p in L.pieces:  # the counts of layout_json, without writing every stance
        counts[str(p.stability)] = counts.get(str(p.stability), 0) + 1
    out: Dict[str, Any] = {"pieces": len(L.pieces), "counts": dict(sorted(counts.items()))}
    if g is not None:
        out["grasp"] = _pick(g, "equilibrium", "basket", "kind", "reason", "pieces")
    return _filter(out, L, job)


def op_depth(problem, job: Job, task) -> Dict[str, Any]:
    """The depth of the basket grasp: the proved escape height (``proofs/escape_critical_values.md``),
    with Theorem 1's first puncture and the contour search's value beside it; ``job.fast``: the
    contour search only (paper section III and the escape search: not a certified bound; an upper
    bound when its escape route is certified)."""
    from ...api import depth
    from ..report import depth_json

    kwargs: Dict[str, Any] = {"mode": job.mode, "fast": job.fast}
    if not job.fast and job.budget.seconds is not None:
        # The proof stops by itself a little before the part's wall-clock budget, so a part
        # whose proof is long reports its certified bracket instead of a budget line.
        kwargs["budget_seconds"] = 0.8 * job.budget.seconds
    kwargs.update(dict(job.budget.engine))
    res = depth(problem, **kwargs)
    if job.detail == "full":
        out = depth_json(res)
        if out.get("escape"):
            out["escape"].pop("seconds", None)  # a line holds no time (same bytes on every backend)
        return _filter(out, res, job)
    if not res.basket:
        return _filter({"basket": False, "reason": res.reason}, res, job)
    # The headline entries of depth_json, built without writing the contour (twice the cost
    # of the computation on small parts).
    from ..report import _candidate_json, num, reduction_json

    def opt(x):
        return num(x) if x is not None else None

    out: Dict[str, Any] = {"basket": True, "sigma0": num(res.sigma0), "h0": num(res.h0),
                           "depth": opt(res.depth), "fast_depth": opt(res.fast_depth),
                           "first_puncture": opt(res.first_puncture), "caged": res.caged}
    out["limiting"] = _stance(_candidate_json(res.tracer, res.limiting[0], res.h0)) if res.limiting else None
    if len(res.limiting) > 1:
        out["ties"] = len(res.limiting)
    proof = res.escape
    if proof is None:
        out["escape"] = {"proved": False, "fast_escape_certified": res.escape_certified,
                         "fast_depth_upper_bound": opt(res.depth_upper_bound)}
    else:
        def rel(x):
            return num(x - res.h0) if x is not None else None
        out["escape"] = {"proved": bool(proof.certified), "caged": proof.caged, "lower": rel(proof.lower),
                         "upper": rel(proof.upper), "boxes": proof.boxes, "budget": proof.budget}
    out["notes"] = list(res.notes)
    out.update(reduction_json(res.reduction))
    return _filter(out, res, job)


def _openings(res, openings) -> List[Dict[str, Any]]:
    from ...numbers import parse_rational
    from ...numbers.kernel import to_algebraic
    from ..report import num

    out = []
    s1 = to_algebraic(res.sigma1) if res.sigma1 is not None else None
    for o in openings:
        try:
            sigma = parse_rational(str(o) if not isinstance(o, (int, str)) else o)
        except ValueError as exc:
            raise InvalidCatalogError(f"openings: {exc}", path="openings") from None
        if sigma <= 0:
            raise InvalidCatalogError(f"openings: a finger opening is > 0, got {o}", path="openings")
        entry: Dict[str, Any] = {"opening": num(sigma)}
        if s1 is None:
            entry.update(held=None, margin=None)
        else:
            entry.update(held=bool(s1 > sigma), margin=num(s1 - sigma))
        out.append(entry)
    return out


def op_drop_off(problem, job: Job, task) -> Dict[str, Any]:
    """The drop-off opening sigma1 and margin (paper section V), and the task's openings held or not."""
    from ...api import drop_off
    from ..report import dropoff_json

    # Batch lines hold the water filling (paper section V, milliseconds); the proved opening
    # (drop_off's default, seconds per part) is not run in batch yet.
    res = _call(functools.partial(drop_off, fast=True), problem, job)
    full = dropoff_json(res)
    if job.detail == "full":
        out = full
    elif not full["basket"]:
        out = _pick(full, "basket", "reason")
    else:
        out = _pick(full, "basket", "sigma0", "sigma1", "margin", "notes")
        out["saddle"] = None if full.get("saddle") is None else _pick(full["saddle"], "kind", "features")
        out.update({k: v for k, v in full.items() if k == "disc"})
    if task.openings and full["basket"]:
        # Held at opening sigma: the fingers, opened from sigma0 to sigma, still carry the part
        # (sigma < sigma1, paper section V); exact comparison of algebraic numbers.
        out["openings"] = _openings(res, task.openings)
    return _filter(out, res, job)


#: Operation name -> function ``(problem, job, task) -> dict``; run in the order the job lists.
OPS: Dict[str, Callable[..., Dict[str, Any]]] = {"layout": op_layout, "depth": op_depth, "drop-off": op_drop_off}


def register_op(name: str, fn: Callable[..., Dict[str, Any]]) -> None:
    """Add an operation (e.g. grasp selection) under ``name``; ``fn(problem, job, task) -> dict``.

    Pool and Dask workers import the function by its module, so register it at import time of
    a module the workers import too.

    Examples
    --------
    >>> register_op("vertices", lambda problem, job, task: {"n": problem.polygons[0].n})
    >>> sorted(OPS)
    ['depth', 'drop-off', 'layout', 'vertices']
    >>> del OPS["vertices"]
    """
    OPS[name] = fn


# --------------------------------------------------------------------------- poses
def _rotation(spec: Any):
    """The exact rational rotation ``(c, s)`` of a pose's ``rotation`` entry."""
    import math
    from fractions import Fraction

    import gmpy2

    from ...numbers import parse_rational, rational_to_text

    def q(v, where):
        try:
            return parse_rational(str(v) if not isinstance(v, (int, str)) else v)
        except ValueError as exc:
            raise InvalidCatalogError(f"pose rotation.{where}: {exc}", path="rotation") from None

    if not isinstance(spec, dict) or len(spec) != 1 and set(spec) != {"cos", "sin"}:
        raise InvalidCatalogError("a pose rotation is one of {'t': T}, {'cos': C, 'sin': S}, {'pair': [A, B]}, "
                                  "{'degrees': D}", path="rotation")
    if "t" in spec:
        t = q(spec["t"], "t")
        d = 1 + t * t
        return (1 - t * t) / d, 2 * t / d
    if set(spec) == {"cos", "sin"}:
        c, s = q(spec["cos"], "cos"), q(spec["sin"], "sin")
        if c * c + s * s != 1:
            raise InvalidCatalogError(f"pose rotation: cos^2 + sin^2 = {rational_to_text(c * c + s * s)}, not 1",
                                      path="rotation")
        return c, s
    if "pair" in spec:
        p = spec["pair"]
        if not isinstance(p, list) or len(p) != 2 or not all(isinstance(v, int) and not isinstance(v, bool)
                                                              for v in p):
            raise InvalidCatalogError("pose rotation.pair is two integers [a, b]", path="rotation")
        a, b = p
        h2 = a * a + b * b
        h = gmpy2.isqrt(h2)
        if h2 == 0 or h * h != h2:
            raise InvalidCatalogError(f"pose rotation.pair [{a}, {b}]: a^2 + b^2 = {h2} is not a square, so the "
                                      "rotation is not rational", path="rotation")
        return gmpy2.mpq(a, int(h)), gmpy2.mpq(b, int(h))
    if "degrees" in spec:
        deg = q(spec["degrees"], "degrees")
        turns = {0: (1, 0), 90: (0, 1), 180: (-1, 0), 270: (0, -1)}
        k = deg % 360
        if k in turns:
            c, s = turns[int(k)]
            return gmpy2.mpq(c), gmpy2.mpq(s)
        t = Fraction(math.tan(math.radians(float(deg)) / 2)).limit_denominator(1000)
        raise InvalidCatalogError(f"a rotation by {rational_to_text(deg)} degrees is not rational; give "
                                  f"{{'t': '{t}'}} (t = tan(theta/2), {math.degrees(2 * math.atan(t)):.6f} degrees) "
                                  "or a Pythagorean {'cos': C, 'sin': S}", path="rotation")
    raise InvalidCatalogError(f"unknown pose rotation {sorted(spec)}; use t, cos/sin, pair or degrees",
                              path="rotation")


def _posed(mapping: Dict[str, Any], pose: Dict[str, Any]):
    """The scene mapping turned by the pose's rotation (exact text), with the pose's fingers."""
    from ...numbers import parse_rational, rational_to_text

    for k in pose:
        if k not in ("rotation", "fingers", "openings", "name"):
            raise InvalidCatalogError(f"unknown pose key {k!r}; allowed: rotation, fingers, openings, name",
                                      path=str(k))
    m = dict(mapping)
    rot = None
    if "rotation" in pose:
        c, s = _rotation(pose["rotation"])
        rot = (c, s)

        def turn(p, where):
            from ...scene import _listed

            p = _listed(p)
            if not isinstance(p, (list, tuple)) or len(p) != 2:
                return p  # load_scene reports the bad entry
            try:
                x, y = (parse_rational(str(v) if not isinstance(v, (int, str)) else v) for v in p)
            except ValueError:
                return p
            return [rational_to_text(c * x - s * y), rational_to_text(s * x + c * y)]

        from ...scene import _listed

        verts = _listed(m.get("vertices"))
        if isinstance(verts, (list, tuple)):
            m["vertices"] = [turn(v, "vertices") for v in verts]
        if m.get("center_of_mass") is not None:
            m["center_of_mass"] = turn(m["center_of_mass"], "center_of_mass")
        fingers = m.get("fingers")
        if isinstance(fingers, (list, tuple)):
            m["fingers"] = [{"center": turn(f["center"], "center")} if isinstance(f, dict) and "center" in f
                            else f if isinstance(f, dict) else turn(f, "fingers") for f in fingers]
    if "fingers" in pose:
        m["fingers"] = pose["fingers"]
    return m, rot


# --------------------------------------------------------------------------- the line
def error_json(exc: BaseException) -> Dict[str, Any]:
    """An exception as the ``error`` entry of a line: type, exit status, one-line message, field.

    Examples
    --------
    >>> from exactgrasp.errors import InvalidSceneError
    >>> error_json(InvalidSceneError("expected a point", field="fingers[0]"))
    {'type': 'InvalidSceneError', 'exit_status': 2, 'message': 'fingers[0]: expected a point', 'field': 'fingers[0]'}
    """
    status = getattr(exc, "exit_status", 4)
    msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    out: Dict[str, Any] = {"type": type(exc).__name__, "exit_status": status if isinstance(status, int) else 4,
                           "message": msg}
    field = getattr(exc, "field", None)
    if isinstance(field, str) and field:
        out["field"] = field
    if not isinstance(exc, ExactGraspError):
        out["internal"] = True
    return out


def _head(task, job: Job) -> Dict[str, Any]:
    return {"key": task.key, "id": task.part_id, "pose": task.pose_label, "format": LINE_FORMAT,
            "mode": job.mode, "ops": list(job.ops), "detail": job.detail}


def _dumps(record: Dict[str, Any]) -> str:
    return json.dumps(record, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def error_line(task, job: Job, error: Dict[str, Any], status: str = "error") -> str:
    """The line of a task that failed before any operation ran (a bad catalog entry, a dead worker)."""
    rec = _head(task, job)
    rec.update(status=status, source=task.source, error=error)
    return _dumps(rec)


_CACHES: Optional[List[Any]] = None


def _clear_caches() -> None:
    """Clear every ``functools.lru_cache`` of the loaded exactgrasp modules (reproducible lines)."""
    global _CACHES
    if _CACHES is None or len(_CACHES) == 0:
        found = []
        for name, mod in list(sys.modules.items()):
            if not name.startswith("exactgrasp") or mod is None:
                continue
            for obj in list(vars(mod).values()):
                if isinstance(obj, functools._lru_cache_wrapper):
                    found.append(obj)
        _CACHES = found
    for c in _CACHES:
        c.cache_clear()


class _Watchdog:
    """Raise :class:`BudgetExceededError` in this thread after ``seconds`` (see the module docstring)."""

    def __init__(self, seconds: Optional[float]):
        self.seconds = seconds
        self.fired = False
        self._armed = False
        self._lock = threading.Lock()
        self._tid = threading.get_ident()
        self._timer: Optional[threading.Timer] = None

    def _fire(self) -> None:
        with self._lock:
            if not self._armed:
                return
            if _importing(sys._current_frames().get(self._tid)):
                # An exception inside an import would leave a half-initialised module in
                # sys.modules for every later part of this worker: wait for the import to end.
                self._timer = threading.Timer(0.005, self._fire)
                self._timer.daemon = True
                self._timer.start()
                return
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self._tid),
                                                       ctypes.py_object(BudgetExceededError))
            self.fired = True

    def __enter__(self):
        if self.seconds is not None:
            self._armed = True
            self._timer = threading.Timer(self.seconds, self._fire)
            self._timer.daemon = True
            self._timer.start()
        return self

    def __exit__(self, *exc):
        if self._timer is not None:
            with self._lock:
                self._armed = False
                self._timer.cancel()
            if self.fired:  # a raised-but-not-yet-delivered exception must not escape later
                ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self._tid), None)
        return False


def _importing(frame) -> bool:
    """Whether a thread whose innermost frame is ``frame`` is running an import."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _warm() -> None:
    """Import what the operations import lazily before a watchdog can fire during it."""
    import exactgrasp.api  # noqa: F401
    from .. import report  # noqa: F401
    from ..formats import _exact, text  # noqa: F401


def _budget_hit(exc: BaseException) -> bool:
    return isinstance(exc, BudgetExceededError) or (
        isinstance(exc, EngineLimitError) and str(getattr(exc, "limit", "")).startswith("budget"))


def _compute(task, job: Job, rec: Dict[str, Any], state: Dict[str, Any]) -> None:
    from ..formats import FloatPolicy, PartFile, parse_part, scene_of, with_sidecar

    policy = FloatPolicy(job.round_digits)
    if task.content is not None:
        from ..formats import detect_format

        fmt = detect_format(task.path or task.source, task.content[:4096])
        part = parse_part(task.content, fmt, task.source, policy, job.flatten)
        if task.mapping:
            part = with_sidecar(part, task.mapping, "the sidecar" if task.path else "the catalog line")
    else:
        part = PartFile(dict(task.mapping or {}), "json", task.source)
    rot = None
    if task.pose is not None:
        mapping, rot = _posed(part.mapping, task.pose)
        part = PartFile(mapping, part.format, part.source, part.floats, part.notes, part.catalog)
    if part.format == "json" and part.catalog:
        raise InvalidCatalogError(f"{task.source}: keys {sorted(part.catalog)} belong on the catalog line",
                                  path=task.source)
    rec["input"] = part.report()
    if rot is not None:
        from ...numbers import rational_to_text

        rec["rotation"] = {"cos": rational_to_text(rot[0]), "sin": rational_to_text(rot[1])}
    scene = scene_of(part)
    from ...api import problem_of

    problem = problem_of(scene)
    rec["part"] = {"vertices": scene.polygon.n, "convex": scene.polygon.is_convex,
                   "fingers": scene.fingers is not None, "notes": list(scene.notes)}
    results = rec.setdefault("results", {})
    for op in job.ops:
        state["op"] = op
        fn = OPS.get(op)
        if fn is None:
            raise InvalidCatalogError(f"unknown operation {op!r}; known: {', '.join(OPS)}", path="ops")
        results[op] = fn(problem, job, task)
    state["op"] = None


def run_task(task, job: Job) -> Tuple[str, Dict[str, Any]]:
    """The JSON line of one task (without the newline) and what it cost (``meta``: not in the line).

    Never raises for a bad or failing part: the failure is the line's ``error``.
    """
    t0 = time.perf_counter()
    rec = _head(task, job)
    state: Dict[str, Any] = {"op": None}
    if task.error is not None:
        line = error_line(task, job, task.error)
    else:
        if job.budget.seconds is not None:
            _warm()
        _clear_caches()
        dog = _Watchdog(job.budget.seconds)
        try:
            try:
                with dog:
                    _compute(task, job, rec, state)
                status = "budget" if dog.fired else "ok"
                err = None
            except BaseException as exc:  # noqa: BLE001 - every failure of a part is its line
                if isinstance(exc, (KeyboardInterrupt, SystemExit)) and not dog.fired:
                    raise
                status = "budget" if dog.fired or _budget_hit(exc) else "error"
                err = exc
        except BudgetExceededError as exc:  # delivered while leaving the watchdog
            status, err = "budget", exc
        rec["status"] = status
        if status == "ok":
            pass
        elif status == "budget":
            # Whatever an operation returned after the watchdog fired is not reported.
            done = {k: v for k, v in rec.get("results", {}).items() if k != state.get("op")}
            if dog.fired:
                done = {}
            rec["results"] = done
            rec["budget"] = {"seconds": job.budget.seconds, "op": state.get("op"),
                             "limit": getattr(err, "limit", "budget_seconds") if err is not None else "budget_seconds"}
        else:
            rec["error"] = dict(error_json(err), op=state.get("op"))
            if rec.get("results") == {}:
                rec.pop("results")
        if status != "ok":
            rec.setdefault("source", task.source)
        order = ["key", "id", "pose", "format", "mode", "ops", "detail", "status", "source", "input", "rotation", "part",
                 "results", "budget", "error"]
        line = _dumps({k: rec[k] for k in order if k in rec})
    meta = {"seconds": time.perf_counter() - t0, "pid": os.getpid(),
            "maxrss_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}
    if "distributed" in sys.modules:  # on a Dask worker: which one (the pool reports the pid)
        try:
            meta["worker"] = sys.modules["distributed"].get_worker().address
        except (ValueError, AttributeError):
            pass
    return line, meta
