"""Run another implementation's command on every scene of a suite and compare with the exact answers.

:func:`run_conformance` writes each scene to a file, runs the command template (``{scene}``
is the scene file, ``{out}`` the file the command writes its answer to -- without ``{out}``
the answer is read from standard output -- and ``{id}`` the case id) with a per-run timeout,
several runs at a time, reads the answer (:mod:`exactgrasp.conform.schema`) and compares it
(:mod:`exactgrasp.conform.compare`).  A command that crashes (non-zero exit status), hangs
(killed with its process group at the timeout) or prints something that is not an answer is
reported for that scene; the run goes on.
"""
from __future__ import annotations

import json
import os
import shlex
import signal
import subprocess
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional

from ..errors import InvalidOptionError, MalformedAnswerError
from .compare import Outcome, Verdict, compare_answer, scene_outcomes
from .schema import QUANTITIES, read_answer
from .suites import Case, Suite

__all__ = ["RunStatus", "RunResult", "CaseResult", "Report", "run_command", "run_conformance", "format_table", "write_worst"]


class RunStatus(StrEnum):
    """How one run of the other command ended."""

    OK = "ok"
    CRASHED = "crashed"          # could not start, or a non-zero exit status
    TIMED_OUT = "timed out"      # killed (with its process group) at the timeout


@dataclass
class RunResult:
    """One run of the other command: its :class:`RunStatus`, output, stderr, exit status and time."""

    status: RunStatus
    output: str = ""
    stderr: str = ""
    returncode: Optional[int] = None
    seconds: float = 0.0


@dataclass
class CaseResult:
    case: Case
    run: RunResult
    outcomes: List[Outcome]

    @property
    def disagrees(self) -> bool:
        return any(o.disagrees for o in self.outcomes)

    def to_json(self) -> Dict[str, Any]:
        return {"id": self.case.id, "family": self.case.family, "label": self.case.label,
                "run": {"status": str(self.run.status), "returncode": self.run.returncode,
                        "seconds": round(self.run.seconds, 3), "stderr": self.run.stderr[-400:]},
                "outcomes": [o.to_json() for o in self.outcomes]}


@dataclass
class Report:
    suite: str
    command: str
    tolerance: str
    results: List[CaseResult] = field(default_factory=list)
    seconds: float = 0.0
    worst_dir: Optional[str] = None

    @property
    def disagreements(self) -> int:
        """How many scenes have at least one disagreeing quantity (or no usable answer)."""
        return sum(r.disagrees for r in self.results)

    def counts(self) -> Dict[str, int]:
        c: Dict[str, int] = {str(v): 0 for v in Verdict}
        for r in self.results:
            for o in r.outcomes:
                c[str(o.verdict)] += 1
        return c

    def by_family(self) -> Dict[str, Dict[str, Dict[str, Any]]]:
        """``{family: {quantity: {verdict: count, ..., "max_difference": float}}}``."""
        out: Dict[str, Dict[str, Dict[str, Any]]] = {}
        for r in self.results:
            fam = out.setdefault(r.case.family, {})
            for o in r.outcomes:
                q = fam.setdefault(o.quantity, {})
                q[str(o.verdict)] = q.get(str(o.verdict), 0) + 1
                if o.verdict == Verdict.OFF and o.difference is not None:
                    q["max_difference"] = max(q.get("max_difference", 0.0), abs(o.difference))
        return out

    def worst(self, k: int = 5) -> List[CaseResult]:
        """The disagreeing scenes, worst first: no answer, then wrong verdicts, then the largest differences."""
        def key(r: CaseResult):
            rank = 3
            diff = 0.0
            for o in r.outcomes:
                if o.verdict in (Verdict.CRASHED, Verdict.TIMED_OUT, Verdict.MALFORMED):
                    rank = min(rank, 0)
                elif o.verdict == Verdict.WRONG:
                    rank = min(rank, 1)
                elif o.verdict == Verdict.OFF:
                    rank = min(rank, 2)
                    diff = max(diff, abs(o.difference or 0.0))
            return (rank, -diff)
        return sorted((r for r in self.results if r.disagrees), key=key)[:k]

    def to_json(self, worst: int = 5) -> Dict[str, Any]:
        return {"format": "exactgrasp-conform-report/1", "suite": self.suite, "command": self.command,
                "tolerance": self.tolerance, "scenes": len(self.results), "seconds": round(self.seconds, 3),
                "disagreements": self.disagreements, "counts": self.counts(), "by_family": self.by_family(),
                "worst": [r.case.id for r in self.worst(worst)], "worst_dir": self.worst_dir,
                "cases": [r.to_json() for r in self.results]}


def _argv(template: str, scene: str, out: str, cid: str) -> List[str]:
    try:
        parts = shlex.split(template)
    except ValueError as exc:
        raise InvalidOptionError(f"--run: {exc}", field="--run") from None
    if not parts:
        raise InvalidOptionError("--run: empty command", field="--run")
    return [p.replace("{scene}", scene).replace("{out}", out).replace("{id}", cid) for p in parts]


def run_command(argv: List[str], timeout: float, out_path: Optional[str] = None) -> RunResult:
    """Run ``argv`` in its own process group; kill the group at ``timeout`` seconds.

    The answer is the file ``out_path`` when given (missing: empty), else standard output.

    Examples
    --------
    >>> import sys
    >>> r = run_command([sys.executable, "-c", "print('{}')"], timeout=30)
    >>> str(r.status), r.output.strip(), r.returncode
    ('ok', '{}', 0)
    >>> str(run_command([sys.executable, "-c", "import time; time.sleep(30)"], timeout=0.5).status)
    'timed out'
    """
    t0 = time.perf_counter()
    try:
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                             start_new_session=True, text=True, errors="replace")
    except OSError as exc:
        return RunResult(RunStatus.CRASHED, stderr=f"could not start: {exc}", seconds=time.perf_counter() - t0)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except OSError:
            p.kill()
        out, err = p.communicate()
        return RunResult(RunStatus.TIMED_OUT, out or "", err or "", None, time.perf_counter() - t0)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        return RunResult(RunStatus.CRASHED, out or "", err or "", p.returncode, dt)
    if out_path is not None:
        try:
            out = Path(out_path).read_text(encoding="utf-8", errors="replace")
        except OSError:
            out = ""
    return RunResult(RunStatus.OK, out, err or "", 0, dt)


def _one(case: Case, template: str, timeout: float, fields: Mapping[str, str], tolerance: Any,
         work: Path) -> CaseResult:
    d = work / case.id
    d.mkdir(parents=True, exist_ok=True)
    scene_file = d / "scene.json"
    scene_file.write_text(json.dumps(case.scene, indent=1), encoding="utf-8")
    out_file = d / "answer.json"
    uses_out = "{out}" in template
    run = run_command(_argv(template, str(scene_file), str(out_file), case.id), timeout,
                      str(out_file) if uses_out else None)
    if run.status == RunStatus.TIMED_OUT:
        return CaseResult(case, run, scene_outcomes(Verdict.TIMED_OUT, f"killed after {timeout} s"))
    if run.status == RunStatus.CRASHED:
        last = run.stderr.strip().splitlines()[-1:] or [""]
        return CaseResult(case, run, scene_outcomes(Verdict.CRASHED, f"exit {run.returncode}: {last[0][:200]}"))
    if case.exact is None or "error" in case.exact:
        why = (case.exact or {}).get("error", "no exact answer")
        return CaseResult(case, run, [Outcome(q, Verdict.NA, detail=f"exact side failed: {why}") for q in QUANTITIES])
    try:
        ans = read_answer(run.output if run.output.strip() else "", fields)
    except MalformedAnswerError as exc:
        return CaseResult(case, run, scene_outcomes(Verdict.MALFORMED, str(exc)))
    return CaseResult(case, run, compare_answer(case.exact, ans, tolerance))


def run_conformance(suite: Suite, command: str, *, tolerance: Any = None, fields: Optional[Mapping[str, str]] = None,
                    timeout: float = 60.0, jobs: int = 1, worst_dir: Optional[str] = None,
                    worst: int = 5) -> Report:
    """Run ``command`` on every case of ``suite`` (exact answers already present) and compare.

    Parameters
    ----------
    suite : Suite
        From :func:`~exactgrasp.conform.suites.load_suite`, solved by
        :func:`~exactgrasp.conform.suites.solve_missing` when it is not a bundled one.
    command : str
        The template, e.g. ``"my-planner --json {scene}"`` or ``"planner {scene} {out}"``
        (split like a shell line, no shell: wrap pipes in ``sh -c '...'``).
    tolerance : Rational
        Absolute below 1, relative above (default ``1e-6``).
    fields : mapping
        Quantity name to path in the command's output (:func:`~exactgrasp.conform.schema.read_answer`).
    timeout : float
        Seconds per run; the process group is killed after it.
    jobs : int
        Runs at a time (threads; each run is its own process).
    worst_dir : str
        Where the worst cases are written for reproduction (``<id>.json`` the scene,
        ``<id>.result.json`` the other side's output and the comparison).

    Examples
    --------
    >>> import sys
    >>> from exactgrasp.conform.suites import load_suite
    >>> import dataclasses
    >>> suite = dataclasses.replace(load_suite("basic"), cases=load_suite("basic").cases[:2])
    >>> r = run_conformance(suite, f"{sys.executable} -c 'print(1/0)'", timeout=20)
    >>> r.disagreements, str(r.results[0].outcomes[0].verdict)
    (2, 'crashed')
    """
    from ..numbers import Rational

    tol = Rational(1, 10**6) if tolerance is None else tolerance
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="exactgrasp-conform-") as tmp:
        work = Path(tmp)
        if jobs > 1:
            with ThreadPoolExecutor(jobs) as pool:
                results = list(pool.map(lambda c: _one(c, command, timeout, fields or {}, tol, work), suite.cases))
        else:
            results = [_one(c, command, timeout, fields or {}, tol, work) for c in suite.cases]
    rep = Report(suite.id, command, str(tol), results, time.perf_counter() - t0)
    if worst_dir is not None:
        write_worst(rep, worst_dir, worst)
    return rep


def write_worst(rep: Report, out_dir: Any, k: int = 5) -> None:
    """Write the ``k`` worst cases into ``out_dir`` (created only when something disagrees).

    ``<id>.json`` is the scene (load it with :func:`exactgrasp.load_scene`, or run the other
    command on it), ``<id>.result.json`` the run, the other side's output, the comparison and
    the exact answers.  ``out_dir=None``: a new temporary directory, only when needed.

    Examples
    --------
    >>> import dataclasses, os, sys, tempfile
    >>> from exactgrasp.conform.suites import load_suite
    >>> one = dataclasses.replace(load_suite("basic"), cases=load_suite("basic").cases[:1])
    >>> rep = run_conformance(one, f"{sys.executable} -c 'print(1)'", timeout=20)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_worst(rep, d, 1)
    ...     sorted(os.listdir(d))
    ['diamond.json', 'diamond.result.json']
    """
    out = Path(tempfile.mkdtemp(prefix="exactgrasp-conform-worst-")) if out_dir is None and rep.worst(k) else out_dir
    if out is None:
        return
    out = Path(out)
    cases = rep.worst(k)
    if not cases:
        return
    out.mkdir(parents=True, exist_ok=True)
    for r in cases:
        (out / f"{r.case.id}.json").write_text(json.dumps(r.case.scene, indent=1) + "\n", encoding="utf-8")
        doc = dict(r.to_json(), output=r.run.output[-4000:], exact=r.case.exact)
        (out / f"{r.case.id}.result.json").write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    rep.worst_dir = str(out)


_COLUMNS = [Verdict.AGREE, Verdict.CONSISTENT, Verdict.OFF, Verdict.WRONG, Verdict.CRASHED, Verdict.TIMED_OUT,
            Verdict.MALFORMED, Verdict.SKIPPED, Verdict.NA]
_SHORT = {Verdict.AGREE: "agree", Verdict.CONSISTENT: "brkt", Verdict.OFF: "off", Verdict.WRONG: "wrong",
          Verdict.CRASHED: "crash", Verdict.TIMED_OUT: "t/o", Verdict.MALFORMED: "bad", Verdict.SKIPPED: "skip",
          Verdict.NA: "n/a"}


def format_table(rep: Report, worst: int = 5) -> str:
    """The human report: one row per (family, quantity), then the worst cases.

    Rows where nothing was compared (the quantity was only skipped or not defined) are folded
    into one line.

    Examples
    --------
    >>> import sys, dataclasses
    >>> from exactgrasp.conform.suites import load_suite
    >>> one = dataclasses.replace(load_suite("basic"), cases=load_suite("basic").cases[:1])
    >>> rep = run_conformance(one, f"{sys.executable} -c 'print(1)'", timeout=20)
    >>> print(format_table(rep).splitlines()[0].split(",")[0])
    exactgrasp conformance basic/2: 1 scenes
    """
    fams = rep.by_family()
    head = f"{'family':<18} {'quantity':<23}" + "".join(f"{_SHORT[v]:>6}" for v in _COLUMNS) + "  max |off|"
    lines = [f"exactgrasp conformance {rep.suite}: {len(rep.results)} scenes, command: {rep.command}",
             f"tolerance {rep.tolerance} (absolute below 1, relative above); {rep.seconds:.1f} s", "", head,
             "-" * len(head)]
    quiet = {str(Verdict.SKIPPED), str(Verdict.NA)}
    hidden: Dict[str, int] = {}
    for fam in sorted(fams):
        for q in QUANTITIES:
            c = fams[fam].get(q, {})
            if set(c) <= quiet:
                # nothing compared: folded into one line below the table
                hidden[q] = hidden.get(q, 0) + c.get(str(Verdict.SKIPPED), 0)
                continue
            md = c.get("max_difference")
            lines.append(f"{fam:<18} {q:<23}" + "".join(f"{c.get(str(v), 0) or '.':>6}" for v in _COLUMNS)
                         + (f"  {md:.3g}" if md is not None else ""))
    tot = rep.counts()
    lines.append("-" * len(head))
    lines.append(f"{'all':<18} {'':<23}" + "".join(f"{tot[str(v)] or '.':>6}" for v in _COLUMNS))
    folded = [f"{q} ({n} skipped)" for q, n in hidden.items() if n]
    if folded:
        lines.append("rows left out (nothing compared, only skipped or n/a): " + ", ".join(folded))
    lines.append("columns: agree; brkt = consistent (bracket): inside the certified bracket where the exact "
                 "depth is only bracketed; off = a number outside the tolerance; wrong = wrong verdict; "
                 "crash / t/o (timed out) / bad (malformed output), per quantity of the scene; "
                 "skip = not reported; n/a = not defined for the scene")
    bad = rep.worst(worst)
    if bad:
        lines += ["", f"worst cases ({rep.disagreements} scenes disagree)"
                  + (f"; scenes written to {rep.worst_dir}" if rep.worst_dir else "") + ":"]
        for r in bad:
            lines.append(f"  {r.case.id} [{r.case.family}] {r.case.label}")
            for o in r.outcomes:
                if o.disagrees:
                    diff = f" (off by {o.difference:.3g})" if o.difference is not None else ""
                    ex = f" exact {o.exact}," if o.exact else ""
                    got = f" got {o.other}" if o.other else ""
                    lines.append(f"    {o.quantity}: {o.verdict}{diff}:{ex}{got} {o.detail}".rstrip())
                    if o.verdict in (Verdict.CRASHED, Verdict.TIMED_OUT, Verdict.MALFORMED):
                        break
    else:
        lines += ["", "no disagreements"]
    return "\n".join(lines)
