"""Shared test configuration: hypothesis profiles.

Profiles: ``dev`` (default, 50 examples), ``ci`` (derandomized, no example
database, bounded so CI stays fast; chosen automatically when ``CI`` is set)
and ``nightly`` (thousands of examples).  Select with
``HYPOTHESIS_PROFILE=nightly python -m pytest``.
"""
from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile("dev", max_examples=50, deadline=None)
settings.register_profile("ci", max_examples=40, deadline=None, derandomize=True, database=None,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("nightly", max_examples=5000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev"))


import pytest  # noqa: E402


@pytest.fixture
def bench_scene():
    """``bench_scene("star-128")`` (or ``"star-128.json"``): the seeded benchmark scene, as a mapping."""
    import sys
    from pathlib import Path

    here = str(Path(__file__).resolve().parent.parent / "benchmarks")

    def make(name: str):
        if here not in sys.path:
            sys.path.insert(0, here)
        import scenes

        family, n = name.removesuffix(".json").rsplit("-", 1)
        return scenes.scene_input(scenes.make_scene(family, int(n), 0))

    return make
