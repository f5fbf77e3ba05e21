"""Regenerate the bundled suite files: ``python -m exactgrasp.conform.generate [NAME ...]``.

Each suite's scenes (:mod:`exactgrasp.conform.scenes`) are solved once, exactly
(:func:`exactgrasp.conform.exact.exact_answers`, with a box budget rather than a time budget
so that the file does not depend on the machine), and written to
``exactgrasp/conform/suites/<name>.json`` with the suite's version.  Runs in a process pool.
"""
from __future__ import annotations

import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any, Dict, List

__all__ = ["SUITE_FORMAT", "GENERATION_BUDGET", "generate", "suite_path"]

SUITE_FORMAT = "exactgrasp-conform-suite/1"

#: The escape proof's budgets for the cached answers: the box budget decides, the seconds are a backstop.
GENERATION_BUDGET = {"max_boxes": 400_000, "budget_seconds": 600.0}


def suite_path(name: str) -> Path:
    return Path(__file__).resolve().parent / "suites" / f"{name}.json"


def _solve(args):
    data = args
    from .exact import exact_answers

    try:
        return exact_answers(data, **GENERATION_BUDGET)
    except Exception as exc:  # noqa: BLE001 - an engine failure is recorded in the suite, not hidden
        return {"error": f"{type(exc).__name__}: {exc}"}


def generate(name: str, workers: int = 2) -> Dict[str, Any]:
    """Solve suite ``name`` and write its file; returns the document.

    Takes minutes (every escape is proved, up to :data:`GENERATION_BUDGET`); run by hand
    after changing :mod:`exactgrasp.conform.scenes` (and bump the suite's version there).

    Examples
    --------
    >>> suite_path("basic").name
    'basic.json'
    >>> generate("basic")   # doctest: +SKIP
    """
    from .. import __version__
    from .exact import ANSWERS_FORMAT
    from .scenes import SUITE_VERSIONS, suite_definitions

    cases = suite_definitions(name)
    with ProcessPoolExecutor(workers) as pool:
        answers = []
        for c, a in zip(cases, pool.map(_solve, [c[3] for c in cases])):
            print(f"  {name}/{c[0]}: {a.get('seconds', a.get('error'))} s", flush=True)
            answers.append(a)
    version = SUITE_VERSIONS[name]
    doc = {"format": SUITE_FORMAT, "suite": name, "version": version, "id": f"{name}/{version}",
           "answers_format": ANSWERS_FORMAT, "generated_by": f"exactgrasp {__version__}",
           "budget": GENERATION_BUDGET, "cases": []}
    for (cid, fam, label, data), ans in zip(cases, answers):
        doc["cases"].append({"id": cid, "family": fam, "label": label, "scene": data, "exact": ans})
    path = suite_path(name)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    return doc


def main(argv: List[str]) -> int:
    from .scenes import SUITE_VERSIONS

    for name in argv or list(SUITE_VERSIONS):
        doc = generate(name)
        bad = [c["id"] for c in doc["cases"] if "error" in c["exact"]]
        print(f"{doc['id']}: {len(doc['cases'])} scenes" + (f", engine errors on {bad}" if bad else ""))
        for c in doc["cases"]:
            e = c["exact"]
            dep = (e.get("depth") or {}).get("status") if e.get("basket") else "-"
            print(f"  {c['id']:<22} basket={e.get('basket')} depth={dep} {e.get('seconds', '')} s {e.get('error', '')}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(sys.argv[1:]))
