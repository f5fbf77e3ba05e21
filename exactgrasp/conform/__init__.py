"""A reference oracle for other grasp planners: conformance suites, a runner and a pytest plugin.

* :func:`load_suite` -- bundled, versioned suites (``basic/2``, ``degenerate/2``,
  ``non-convex/2``) with cached exact answers, ``random-N`` or a directory of scenes;
* :func:`run_conformance` -- run another implementation's command on every scene (per-run
  timeout, several at a time) and compare its answers (:mod:`exactgrasp.conform.schema`)
  with the exact ones (:mod:`exactgrasp.conform.compare`); ``exactgrasp conform`` on the
  command line;
* :class:`GraspOracle` -- the same comparison inside another project's tests (the pytest
  fixture ``grasp_oracle`` of :mod:`exactgrasp.conform.pytest_plugin`).

The quantities are those of paper sections II, III and V plus the proved escape: see
:mod:`exactgrasp.conform.exact`.

Examples
--------
>>> from exactgrasp.conform import load_suite
>>> s = load_suite("basic")
>>> s.id, [c.id for c in s.cases][:3]
('basic/2', ['diamond', 'hexagon', 'cup'])
"""
from __future__ import annotations

from .oracle import GraspOracle
from .runner import Report, run_conformance
from .suites import Case, Suite, load_suite, solve_missing

__all__ = ["GraspOracle", "run_conformance", "Report", "load_suite", "solve_missing", "Case", "Suite"]
