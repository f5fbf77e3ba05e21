"""pytest plugin (entry point ``pytest11``): exactgrasp as the oracle of another planner's tests.

Installed with exactgrasp; it provides

* the fixture ``grasp_oracle`` -- a :class:`~exactgrasp.conform.oracle.GraspOracle`; call
  ``grasp_oracle.check(your_answer, scene)`` (an ``AssertionError`` names every disagreeing
  quantity);
* the marker ``@pytest.mark.grasp_oracle(tolerance=..., fields=..., require=..., suite=...)``:
  configures the fixture, and with ``suite="degenerate"`` (or ``"basic/2"``, ``"random-20"``...)
  a test that takes the argument ``grasp_case`` runs once per scene of that suite
  (``grasp_case.scene`` is the public scene mapping, ``grasp_case.exact`` its exact answers).

Example (another project's ``test_planner.py``)::

    import pytest
    from my_planner import plan          # returns {"basket": ..., "depth": ..., "sigma1": ...}

    @pytest.mark.grasp_oracle(suite="degenerate", tolerance="1e-6", require=["basket"])
    def test_conforms(grasp_oracle, grasp_case):
        grasp_oracle.check(plan(grasp_case.scene), grasp_case)

The hypothesis strategies of :mod:`exactgrasp.testing` (``basket_scenes()`` and the polygon
families) draw valid scenes for property tests checked the same way.  Importing this module
loads nothing of the engine; the suite and the engine load when a test uses them.
"""
from __future__ import annotations

import pytest

_MARKER = ("grasp_oracle(tolerance='1e-6', fields=None, require=(), suite=None, budget_seconds=None): "
           "configure exactgrasp's grasp_oracle fixture; with suite=NAME a test taking 'grasp_case' runs once "
           "per scene of that exactgrasp conformance suite")


def pytest_configure(config) -> None:
    config.addinivalue_line("markers", _MARKER)


def _options(node) -> dict:
    m = node.get_closest_marker("grasp_oracle")
    return dict(m.kwargs) if m is not None else {}


def pytest_generate_tests(metafunc) -> None:
    if "grasp_case" not in metafunc.fixturenames:
        return
    m = metafunc.definition.get_closest_marker("grasp_oracle")
    suite = (m.kwargs.get("suite") if m is not None else None) or "basic"
    from .suites import load_suite

    cases = load_suite(suite).cases
    metafunc.parametrize("grasp_case", cases, ids=[c.id for c in cases])


@pytest.fixture
def grasp_oracle(request):
    """A :class:`exactgrasp.conform.GraspOracle` configured by the ``grasp_oracle`` marker."""
    from .oracle import GraspOracle

    opts = _options(request.node)
    opts.pop("suite", None)
    return GraspOracle(**opts)
