"""Conformance suites: bundled and versioned (``basic/2``, ``degenerate/2``, ``non-convex/2``),
generated (``random-N``) or a directory of scene files.

A bundled suite is a file in ``exactgrasp/conform/suites/`` written by
``python -m exactgrasp.conform.generate``: every scene with its family, its label (what makes
it hard) and its exact answers, so a run compares without re-proving anything.  A planner
can cite ``"passes exactgrasp conformance degenerate/2"``: the version changes whenever a
scene or the meaning of an answer changes.

``random-N`` draws ``N`` basket scenes from :func:`exactgrasp.testing.basket_scenes` (seeds
``seed .. seed+N-1``, the same draws as ``exactgrasp vectors``); its exact answers are
computed when the suite is run.  A directory holds scene files (``*.json`` in the public
format, or ``exactgrasp vectors`` files, whose ``scene`` entry is used).
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Dict, List, Optional

from ..errors import InvalidOptionError

__all__ = ["Case", "Suite", "load_suite", "bundled_suites", "solve_missing"]

_RANDOM = re.compile(r"^random-(\d+)$")


@dataclass(frozen=True)
class Case:
    """One scene of a suite: ``id``, ``family`` (table group), ``label`` (what makes it hard),
    ``scene`` (public JSON mapping) and ``exact`` (the answers record, or ``None`` until solved)."""

    id: str
    family: str
    label: str
    scene: Dict[str, Any]
    exact: Optional[Dict[str, Any]] = None


@dataclass(frozen=True)
class Suite:
    """A named, versioned list of cases (``id`` is ``name/version``)."""

    id: str
    name: str
    version: Any
    cases: List[Case] = field(default_factory=list)


def _suite_dir() -> Path:
    return Path(__file__).resolve().parent / "suites"


def bundled_suites() -> List[str]:
    """Names of the bundled suites.

    Examples
    --------
    >>> bundled_suites()
    ['basic', 'degenerate', 'non-convex']
    """
    return sorted(p.stem for p in _suite_dir().glob("*.json"))


def _bundled(name: str, version: Optional[str]) -> Suite:
    doc = json.loads((_suite_dir() / f"{name}.json").read_text(encoding="utf-8"))
    if version is not None and str(doc["version"]) != version:
        raise InvalidOptionError(f"suite {name}/{version} is not bundled with this exactgrasp (it has {doc['id']})",
                                 field="--suite")
    cases = [Case(c["id"], c["family"], c["label"], c["scene"], c["exact"]) for c in doc["cases"]]
    return Suite(doc["id"], name, doc["version"], cases)


def _random(n: int, seed: int) -> Suite:
    try:
        import hypothesis  # noqa: F401 - the scenes are drawn by exactgrasp.testing's strategies
    except ImportError:
        raise InvalidOptionError("random-N suites are drawn with hypothesis: pip install hypothesis "
                                 "(or exactgrasp[test])", field="--suite") from None
    from ..io.vectors import generated_scene
    from ..scene import load_scene

    cases: List[Case] = []
    s = seed
    while len(cases) < n and s < seed + 20 * n + 20:
        data = generated_scene(s)
        s += 1
        if data is None:
            continue
        P = load_scene(data).polygon
        fam = f"random {'convex' if P.is_convex else 'non-convex'}"
        cases.append(Case(f"seed{s - 1}", fam, f"basket_scenes() hypothesis seed {s - 1}, {P.n} vertices",
                          dict(data, name=f"seed{s - 1}")))
    try:
        import hypothesis

        hv = hypothesis.__version__
    except Exception:  # noqa: BLE001
        hv = "?"
    return Suite(f"random-{n}/seed{seed}/hypothesis-{hv}", f"random-{n}", f"seed{seed}", cases)


def _directory(path: Path) -> Suite:
    cases: List[Case] = []
    for p in sorted(path.glob("*.json")):
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
        except ValueError as exc:
            raise InvalidOptionError(f"{p}: not JSON ({exc})", field="--suite") from None
        if not isinstance(data, dict):
            continue
        if "scene" in data and isinstance(data["scene"], dict):  # an exactgrasp vector file
            data = data["scene"]
        if "vertices" not in data:
            continue  # index.json and other companions
        cases.append(Case(p.stem, p.parent.name, str(data.get("description", p.name)), data))
    if not cases:
        raise InvalidOptionError(f"{path}: no scene files (*.json with 'vertices')", field="--suite")
    return Suite(f"dir:{path}", path.name, None, cases)


def load_suite(spec: str, *, seed: int = 0) -> Suite:
    """The suite named by ``spec``: ``basic``, ``degenerate/2``, ``non-convex``, ``random-N`` or a directory.

    Examples
    --------
    >>> s = load_suite("degenerate")
    >>> s.id, s.cases[0].id, s.cases[0].exact["stability"]
    ('degenerate/2', 'lemma-zero', 'degenerate')
    >>> load_suite("basic/9")
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidOptionError: suite basic/9 is not bundled with this exactgrasp (it has basic/2)
    """
    name, _, version = spec.partition("/")
    if name in bundled_suites():
        return _bundled(name, version or None)
    m = _RANDOM.match(spec)
    if m:
        return _random(int(m.group(1)), seed)
    p = Path(spec)
    if p.is_dir():
        return _directory(p)
    raise InvalidOptionError(f"unknown suite {spec!r}: one of {', '.join(bundled_suites())}, random-N or a directory",
                             field="--suite")


def _solve(args):
    data, budget = args
    from .exact import exact_answers

    try:
        return exact_answers(data, budget_seconds=budget)
    except Exception as exc:  # noqa: BLE001 - recorded per scene, never stops the run
        return {"error": f"{type(exc).__name__}: {exc}"}


def solve_missing(suite: Suite, *, jobs: int = 1, budget_seconds: Optional[float] = None) -> Suite:
    """The suite with every case's exact answers filled in (computed in a process pool of ``jobs``).

    Each missing record is :func:`exactgrasp.conform.exact.exact_answers` of the case (an
    engine failure is recorded as ``{"error": ...}`` and reported per scene by the runner).

    Examples
    --------
    >>> s = load_suite("basic")
    >>> solve_missing(s) is s          # bundled suites carry their answers
    True
    """
    todo = [i for i, c in enumerate(suite.cases) if c.exact is None]
    if not todo:
        return suite
    args = [(suite.cases[i].scene, budget_seconds) for i in todo]
    if jobs > 1 and len(todo) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(min(jobs, len(todo))) as pool:
            results = list(pool.map(_solve, args))
    else:
        results = [_solve(a) for a in args]
    cases = list(suite.cases)
    for i, r in zip(todo, results):
        cases[i] = replace(cases[i], exact=r)
    return replace(suite, cases=cases)
