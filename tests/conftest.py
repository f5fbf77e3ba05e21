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
