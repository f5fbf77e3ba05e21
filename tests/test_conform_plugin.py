"""The pytest plugin: another project's tests use grasp_oracle and the grasp_oracle marker."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

# pytester's in-process runs drop the modules first imported during a run: import what the
# example projects use beforehand (a C extension such as numpy cannot be loaded twice).
import exactgrasp.api  # noqa: F401,E402
import exactgrasp.conform.oracle  # noqa: F401,E402
import exactgrasp.testing  # noqa: F401,E402
import numpy  # noqa: F401,E402

pytest_plugins = ["pytester"]

HERE = Path(__file__).resolve().parent


def _installed() -> bool:
    from importlib.metadata import entry_points

    return any(ep.value == "exactgrasp.conform.pytest_plugin" for ep in entry_points(group="pytest11"))


#: Load the plugin by hand unless the installed entry point already does (the same name either way).
_PLUGIN = [] if _installed() else ["-p", "exactgrasp.conform.pytest_plugin"]


def test_plugin_example_project(pytester):
    # The example project of the README: the naive float planner checked on the degenerate suite.
    shutil.copy(HERE / "naive_planner.py", pytester.path / "naive_planner.py")
    pytester.makepyfile(test_planner='''
import pytest
from naive_planner import plan

@pytest.mark.grasp_oracle(suite="degenerate", tolerance="1e-6", require=["basket"])
def test_conforms(grasp_oracle, grasp_case):
    grasp_oracle.check(plan(grasp_case.scene), grasp_case)

@pytest.mark.grasp_oracle(tolerance="1e-3")
def test_one_scene(grasp_oracle):
    diamond = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}
    grasp_oracle.check({"basket": True, "depth": 0.4142}, diamond)
    assert grasp_oracle.tolerance == 1 / 1000 or str(grasp_oracle.tolerance) == "1/1000"
''')
    res = pytester.runpytest_inprocess(*_PLUGIN, "-p", "no:xdist", "-p", "no:cacheprovider", "-q")
    out = res.stdout.str()
    for cid in ("lemma-zero", "lemma-positive-1e-12", "moment-1e-12", "horizontal-both"):
        assert f"test_conforms[{cid}]" in out and "FAILED" in out, out
    assert "test_one_scene PASSED" in out or "test_one_scene" not in out.split("short test summary")[-1]
    outcomes = res.parseoutcomes()
    assert outcomes["failed"] >= 4 and outcomes["passed"] >= 5


def test_plugin_registers_the_marker(pytester):
    pytester.makepyfile(test_m='''
import pytest

@pytest.mark.grasp_oracle(tolerance="1e-9")
def test_fixture(grasp_oracle):
    assert str(grasp_oracle.tolerance) == "1/1000000000"
''')
    res = pytester.runpytest_inprocess(*_PLUGIN, "-p", "no:xdist", "--strict-markers", "-q")
    res.assert_outcomes(passed=1)


@pytest.mark.slow
def test_plugin_with_hypothesis_strategies(pytester):
    # The recipe of exactgrasp.testing's docstring: drawn basket scenes checked by the fixture.
    pytester.makepyfile(test_h='''
import pytest
from hypothesis import HealthCheck, given, settings
from exactgrasp.testing import basket_scenes

@pytest.mark.grasp_oracle(budget_seconds=2, require=["basket"])
@settings(max_examples=2, deadline=None, database=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(scene=basket_scenes())
def test_planner_says_basket(grasp_oracle, scene):
    grasp_oracle.check({"basket": True}, scene)
''')
    res = pytester.runpytest_subprocess(*_PLUGIN, "-p", "no:xdist", "-q")
    res.assert_outcomes(passed=1)
