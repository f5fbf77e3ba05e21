"""Batch certification of part catalogs: a local process pool or a Dask cluster.

``exactgrasp.batch(catalog, ...)`` (and ``exactgrasp batch CATALOG``) runs the operations of a
:class:`~exactgrasp.io.batch.work.Job` (``layout``, ``depth``, ``drop-off``) on every part and
pose of a catalog (:mod:`exactgrasp.io.batch.catalog`) and yields a :class:`PartResult` per task
**as it completes**.  With ``output`` each result is also a line of a crash-safe, resumable
JSONL file (:mod:`exactgrasp.io.batch.output`): parts already there are skipped, and the
finished file is in catalog order, the same bytes whichever backend ran it.

Backends:

* ``workers=N`` (default: the number of CPUs): a local process pool (``forkserver``).  A worker
  process that dies (killed, out of memory) fails no innocent part: the parts it may have been
  running are run again one at a time, and a part that kills its worker twice is an error line.
  ``memory_limit`` (bytes) sets ``RLIMIT_AS`` in each worker, so an oversized part raises
  ``MemoryError`` (an error line) instead of taking the machine down.
* ``workers=0``: in the calling process (for debugging).
* ``scheduler="tcp://HOST:PORT"``: an existing Dask distributed cluster (its workers need
  exactgrasp installed; part files travel with the tasks, no shared file system is needed).
* ``dask_local=N``: a Dask ``LocalCluster`` of ``N`` single-threaded worker processes bound
  to 127.0.0.1, started for the batch and closed after it.

Dask is the optional extra ``dask`` (``pip install "exactgrasp[dask]"``), imported only for
those backends.  The paper sections each operation relies on are those of the single-part
commands (section II layout, III depth, V drop-off).

Examples
--------
>>> import exactgrasp
>>> parts = [("diamond", {"vertices": [[0, 0], [2, -2], [4, 0], [2, 2]], "fingers": [[1, -1], [3, -1]]}),
...          ("bad", {"vertices": [[0, 0], [1, 0]]})]
>>> [(r.key, r.status) for r in exactgrasp.batch(parts, ops=("depth",), workers=0)]
[('diamond', 'ok'), ('bad', 'error')]
"""
from __future__ import annotations

import collections
import json
import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Deque, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

from ...errors import InvalidCatalogError
from .catalog import Task, catalog_of_objects, read_catalog
from .work import OPS, Budget, Job, error_json, error_line, register_op, run_task

__all__ = ["batch", "BatchRun", "PartResult", "Job", "Budget", "OPS", "register_op"]


@dataclass(frozen=True)
class PartResult:
    """One finished task: its line (the JSON text written to the output) and what it cost.

    Attributes
    ----------
    key, id, pose : str
        ``key`` is ``id`` or ``id@pose``.
    status : str
        ``"ok"``, ``"error"`` or ``"budget"``.
    line : str
        The JSON line (no newline): identical on every backend.
    seconds : float
        Wall-clock time in the worker.
    worker : str
        Which worker ran it (``"pid 123"``, a Dask worker address, ``"main"``).
    peak_rss_kib : int
        The worker process's peak resident memory so far (KiB).
    """

    key: str
    id: str
    pose: Optional[str]
    status: str
    line: str
    seconds: float = 0.0
    worker: str = "main"
    peak_rss_kib: int = 0

    @property
    def record(self) -> Dict[str, Any]:
        """The line as a dict."""
        return json.loads(self.line)


def _result(task: Task, line: str, meta: Dict[str, Any], worker: str) -> PartResult:
    status = json.loads(line)["status"]
    return PartResult(task.key, task.part_id, task.pose_label, status, line, meta.get("seconds", 0.0), worker,
                      meta.get("maxrss_kib", 0))


def _dead_line(task: Task, job: Job, what: str) -> str:
    return error_line(task, job, {"type": "WorkerDied", "exit_status": 4, "internal": True,
                                  "message": f"the worker process died while running this part ({what})"})


# --------------------------------------------------------------------------- backends
def _init_worker(memory_limit: Optional[int]) -> None:
    if memory_limit:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (memory_limit, memory_limit))
    import exactgrasp.api  # noqa: F401 - warm the engine once per worker


def _pool_results(tasks: Iterator[Task], job: Job, workers: int, memory_limit: Optional[int],
                  window: int) -> Iterator[PartResult]:
    import multiprocessing

    from concurrent.futures.process import BrokenProcessPool

    ctx = multiprocessing.get_context("forkserver" if sys.platform.startswith("linux") else "spawn")

    def new_pool():
        return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                                   initargs=(memory_limit,))

    pool = new_pool()
    retry: Deque[Task] = collections.deque()
    inflight: Dict[Any, Tuple[Task, int]] = {}
    exhausted = False
    finished = False
    try:
        while True:
            if retry:
                # Suspects of a dead worker run alone, so a second death is theirs.
                if not inflight:
                    t = retry.popleft()
                    inflight[pool.submit(run_task, t, job)] = (t, 2)
            else:
                while not exhausted and len(inflight) < window:
                    t = next(tasks, None)
                    if t is None:
                        exhausted = True
                        break
                    inflight[pool.submit(run_task, t, job)] = (t, 1)
            if not inflight:
                if exhausted and not retry:
                    finished = True
                    return
                continue
            done, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
            broken: List[Tuple[Task, int]] = []
            for f in done:
                t, attempt = inflight.pop(f)
                try:
                    line, meta = f.result()
                except BrokenProcessPool:
                    broken.append((t, attempt))
                    continue
                except Exception as exc:  # noqa: BLE001 - e.g. a task that does not pickle
                    yield _result(t, error_line(t, job, error_json(exc)), {}, "pool")
                    continue
                yield _result(t, line, meta, f"pid {meta.get('pid')}")
            if broken:
                broken.extend(inflight.values())
                inflight.clear()
                pool.shutdown(wait=False, cancel_futures=True)
                pool = new_pool()
                for t, attempt in broken:
                    if attempt >= 2:
                        yield _result(t, _dead_line(t, job, "killed or out of memory, twice"), {}, "pool")
                    else:
                        retry.append(t)
    finally:
        # Interrupted (Ctrl-C, the consumer stopped): do not wait for running parts.
        pool.shutdown(wait=finished, cancel_futures=True)


def _dask_results(tasks: Iterator[Task], job: Job, scheduler: Optional[str], dask_local: Optional[int],
                  window: Optional[int]) -> Iterator[PartResult]:
    from ..formats._extras import require

    distributed = require("distributed", "dask", "the Dask backend")
    cluster = None
    if scheduler is not None:
        try:
            client = distributed.Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise InvalidCatalogError(f"cannot reach the Dask scheduler {scheduler}: {exc}", path=scheduler) from None
    else:
        import logging

        cluster = distributed.LocalCluster(n_workers=dask_local, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", dashboard_address=None,
                                           # Its own close races (worker heartbeats to a closed
                                           # scheduler) are no news; task failures are lines.
                                           silence_logs=logging.CRITICAL)
        client = distributed.Client(cluster)
    try:
        slots = max(1, sum(client.nthreads().values()))
        limit = window or 4 * slots
        ac = distributed.as_completed()
        owner: Dict[str, Task] = {}
        exhausted = False

        def submit() -> bool:
            t = next(tasks, None)
            if t is None:
                return False
            fut = client.submit(run_task, t, job, pure=False)
            owner[fut.key] = t
            ac.add(fut)
            return True

        while len(owner) < limit and submit():
            pass
        exhausted = len(owner) < limit
        for fut in ac:
            t = owner.pop(fut.key)
            try:
                line, meta = fut.result()
                yield _result(t, line, meta, str(meta.get("worker", "dask")))
            except Exception as exc:  # noqa: BLE001 - KilledWorker and the like
                yield _result(t, _dead_line(t, job, f"{type(exc).__name__}: {exc}".splitlines()[0])
                              if type(exc).__name__ == "KilledWorker" else error_line(t, job, error_json(exc)),
                              {}, "dask")
            fut.release()
            if not exhausted and not submit():
                exhausted = True
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _serial_results(tasks: Iterator[Task], job: Job) -> Iterator[PartResult]:
    for t in tasks:
        line, meta = run_task(t, job)
        yield _result(t, line, meta, "main")


# --------------------------------------------------------------------------- the run
@dataclass
class BatchRun:
    """An iterable batch: iterating runs it and yields :class:`PartResult` as tasks complete.

    After (or during) the iteration ``total`` / ``skipped`` / ``counts`` / ``elapsed`` say how it
    went; :meth:`summary` is the table the command prints.
    """

    tasks: List[Task]
    job: Job
    output: Optional[str] = None
    workers: Optional[int] = None
    scheduler: Optional[str] = None
    dask_local: Optional[int] = None
    memory_limit: Optional[int] = None
    retry_failed: bool = False
    progress: bool = False
    window: Optional[int] = None
    skipped: int = 0
    torn: int = 0
    counts: Dict[str, int] = field(default_factory=dict)
    baskets: int = 0
    elapsed: float = 0.0
    finished: bool = False
    backend: str = ""

    @property
    def total(self) -> int:
        return len(self.tasks)

    def __iter__(self) -> Iterator[PartResult]:
        return self._run()

    def _backend(self, todo: Iterator[Task]) -> Iterator[PartResult]:
        if self.scheduler is not None or self.dask_local is not None:
            self.backend = f"dask {self.scheduler}" if self.scheduler else f"dask LocalCluster x{self.dask_local}"
            return _dask_results(todo, self.job, self.scheduler, self.dask_local, self.window)
        workers = os.cpu_count() or 1 if self.workers is None else self.workers
        if workers == 0:
            self.backend = "in-process"
            return _serial_results(todo, self.job)
        self.backend = f"process pool x{workers}"
        return _pool_results(todo, self.job, workers, self.memory_limit, self.window or 2 * workers)

    def _run(self) -> Iterator[PartResult]:
        from contextlib import ExitStack

        t0 = time.perf_counter()
        with ExitStack() as stack:
            out = None
            done: Dict[str, dict] = {}
            if self.output is not None:
                out = stack.enter_context(_results_file(self.output))
                done = out.load()
                self.torn = out.torn
            todo_list = []
            for t in self.tasks:
                rec = done.get(t.key)
                if rec is not None and rec.get("mode") == self.job.mode and rec.get("ops") == list(self.job.ops) \
                        and rec.get("detail") == self.job.detail and not (self.retry_failed and rec.get("status") != "ok"):
                    self.skipped += 1
                    continue
                todo_list.append(t)
            bar = _progress(len(todo_list), self.progress)
            try:
                for r in self._backend(t.loaded() for t in todo_list):
                    if out is not None:
                        out.append(r.line)
                    self.counts[r.status] = self.counts.get(r.status, 0) + 1
                    if r.status == "ok" and '"basket":true' in r.line:
                        self.baskets += 1
                    if bar is not None:
                        bar.update(1)
                        bad = sum(v for k, v in self.counts.items() if k != "ok")
                        if bad:
                            bar.set_postfix_str(f"failed {bad}", refresh=False)
                    self.elapsed = time.perf_counter() - t0
                    yield r
            finally:
                if bar is not None:
                    bar.close()
            if out is not None:
                out.finalize({t.key: t.index for t in self.tasks})
            self.elapsed = time.perf_counter() - t0
            self.finished = True

    @property
    def failed(self) -> int:
        return sum(v for k, v in self.counts.items() if k != "ok")

    def summary(self) -> str:
        """The summary table (plain text)."""
        ran = sum(self.counts.values())
        rate = ran / self.elapsed if self.elapsed > 0 else 0.0
        rows = [("tasks in catalog", str(self.total)),
                ("already in the output (skipped)", str(self.skipped)),
                ("run now", str(ran)),
                ("ok", str(self.counts.get("ok", 0))),
                ("  of them basket grasps", str(self.baskets)),
                ("error", str(self.counts.get("error", 0))),
                ("budget exceeded", str(self.counts.get("budget", 0))),
                ("backend", self.backend or "-"),
                ("wall time", f"{self.elapsed:.1f} s ({rate:.2f} tasks/s)")]
        if self.torn:
            rows.append(("torn last line cut off", f"{self.torn} bytes"))
        if self.output:
            rows.append(("output", self.output))
        w = max(len(a) for a, _ in rows)
        line = "+" + "-" * (w + 2) + "+" + "-" * (max(len(b) for _, b in rows) + 2) + "+"
        body = [f"| {a:<{w}} | {b:<{len(line) - w - 7}} |" for a, b in rows]
        return "\n".join([line] + body + [line])


def _results_file(path: str):
    from .output import ResultsFile

    return ResultsFile(path)


def _progress(total: int, enabled: bool):
    if not enabled or total == 0:
        return None
    import tqdm

    return tqdm.tqdm(total=total, unit="part", file=sys.stderr, dynamic_ncols=True, smoothing=0.1,
                     desc="certifying")


def batch(catalog: Union[str, os.PathLike, Iterable[Any]], ops: Sequence[str] = ("depth", "drop-off"), *,
          output: Optional[str] = None, mode: str = "auto", workers: Optional[int] = None,
          scheduler: Optional[str] = None, dask_local: Optional[int] = None, budget: Optional[float] = None,
          detail: str = "summary", floats: Optional[int] = None, flatten: Any = None, stats: bool = False,
          retry_failed: bool = False, memory_limit: Optional[int] = None, progress: bool = False,
          window: Optional[int] = None, fast: bool = False) -> BatchRun:
    """Certify a catalog of parts; iterate the returned :class:`BatchRun` for results as they complete.

    Parameters
    ----------
    catalog : path, glob or iterable
        A JSONL file, a folder, a glob, one part file or ``"-"``
        (:mod:`exactgrasp.io.batch.catalog`); or Python objects: scene mappings, ``Scene``
        objects, paths, or ``(id, ...)`` pairs of them.
    ops : sequence of str
        Operations per task, from :data:`OPS` (``layout``, ``depth``, ``drop-off``).
    output : path, optional
        The JSONL results file: resumed if it exists, canonical (catalog order) when done.
    mode : str
        ``"auto"`` (default), ``"exact"`` or ``"float"`` (:mod:`exactgrasp.modes`).
    workers, scheduler, dask_local :
        The backend (module docstring); default a process pool with one worker per CPU.
    budget : float, optional
        Seconds per task (all its operations); a task over it is a ``"budget"`` line.
    detail : str
        ``"summary"`` (headline numbers) or ``"full"`` (the single-part command's JSON).
    floats, flatten :
        Reading options of :func:`exactgrasp.io.formats.read_part` (``--round``, ``--flatten``).
    stats : bool
        Add each operation's filter counts.
    fast : bool
        ``depth`` by the contour search only (no escape proof; its value is not a certified
        bound: an upper bound when the line's ``escape.fast_escape_certified`` is true).
    retry_failed : bool
        On resume, run ``error`` and ``budget`` lines again.
    memory_limit : int, optional
        Address-space limit of each pool worker in bytes.
    progress : bool
        Show a progress bar on stderr (tqdm: tasks done, rate, ETA, failures).

    Returns
    -------
    BatchRun

    Examples
    --------
    >>> import exactgrasp
    >>> run = exactgrasp.batch([{"vertices": [[0, 0], [4, 0], [0, 3]]}], ops=("layout",), workers=0)
    >>> [r.record["results"]["layout"]["counts"] for r in run]
    [{'degenerate': 8, 'unstable': 14}]
    """
    if detail not in ("summary", "full"):
        raise InvalidCatalogError(f"detail must be 'summary' or 'full', got {detail!r}", path="detail")
    if mode not in ("auto", "exact", "float"):
        raise InvalidCatalogError(f"mode must be auto, exact or float, got {mode!r}", path="mode")
    ops = tuple(ops)
    unknown = [o for o in ops if o not in OPS]
    if not ops or unknown:
        raise InvalidCatalogError(f"unknown operation(s) {', '.join(unknown) or '(none given)'}; known: "
                                  f"{', '.join(OPS)}", path="ops")
    if scheduler is not None and dask_local is not None:
        raise InvalidCatalogError("give --scheduler or --dask-local, not both", path="scheduler")
    if budget is not None and not budget > 0:
        raise InvalidCatalogError(f"the budget is a number of seconds > 0, got {budget!r}", path="budget")
    if workers is not None and workers < 0 or dask_local is not None and dask_local < 1:
        raise InvalidCatalogError("the number of workers is >= 0 (pool) or >= 1 (Dask)", path="workers")
    if flatten is not None:
        from ..formats import _tolerance

        _tolerance(flatten)
    if floats is not None:
        from ..formats import FloatPolicy

        FloatPolicy(floats)
    if isinstance(catalog, (str, os.PathLike)):
        tasks = read_catalog(os.fspath(catalog))
    else:
        tasks = catalog_of_objects(catalog)
    job = Job(ops=ops, mode=mode, round_digits=floats, flatten=None if flatten is None else str(flatten),
              budget=Budget(seconds=budget), detail=detail, stats=stats, fast=fast)
    return BatchRun(tasks, job, output=None if output is None else os.fspath(output), workers=workers,
                    scheduler=scheduler, dask_local=dask_local, memory_limit=memory_limit, retry_failed=retry_failed,
                    progress=progress, window=window)
