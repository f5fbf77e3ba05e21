"""Shared test configuration: hypothesis profiles.

Profiles: ``dev`` (default, 50 examples), ``ci`` (derandomized, no example
database, bounded so CI stays fast; chosen automatically when ``CI`` is set),
``ci-random`` (a few *fresh* random examples per property, no database: CI runs the
property tests once more with it and a printed seed, ``.ci/run``, so a failure the
README's own command can draw is not hidden by ``ci``'s fixed examples) and
``nightly`` (thousands of examples).  Select with
``HYPOTHESIS_PROFILE=nightly python -m pytest``.
"""
from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile("dev", max_examples=50, deadline=None)
settings.register_profile("ci", max_examples=9, deadline=None, derandomize=True, database=None,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("ci-random", max_examples=6, deadline=None, derandomize=False, database=None,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("nightly", max_examples=5000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev"))


#: Cases that keep the README's test command within its three minutes on 2 cores: each has a
#: quicker sibling in the default run and runs with the long ones (``python -m pytest -m slow``).
MOVED_TO_SLOW = {
    "tests/test_dropoff.py::test_brute_force_cannot_pass_below_and_can_pass_above_sigma1[scene1]",
    "tests/test_dropoff_bruteforce.py::test_swapping_the_radii_on_an_asymmetric_scene",
    "tests/test_dropoff_bruteforce.py::test_brute_force_passes_blocks_each_finger_at_its_own_radius",
    "tests/test_disc.py::test_continuity_as_the_radii_become_equal",
    "tests/test_disc.py::test_unequal_radii_invariances",
    "tests/test_bruteforce.py::test_dropoff_rectangle",
    "tests/test_verify.py::test_example_certificates_verify[disc-notched-block]",
    "tests/test_certificate_radii.py::test_two_polygon_check_runs_without_the_engine",
    "tests/test_certificate_radii.py::test_unequal_radius_certificate_verifies[diamond-1/4-1/8]",
    "tests/test_certificate_radii.py::test_one_polygon_certificates_unchanged[diamond-disc-1/4]",
    # The passage proof's bisection (10 s; the convex two-test path and the hexagon's width guess
    # stay in the default run), a brute-force drop-off case and the large figures with quicker
    # siblings.
    "tests/test_proved_dropoff.py::test_a_wrong_hint_is_corrected_by_bisection",
    "tests/test_dropoff.py::test_brute_force_cannot_pass_below_and_can_pass_above_sigma1[scene0]",
    "tests/test_plots.py::test_every_figure_is_a_picture_with_the_basket_colour[large]",
    "tests/test_dropoff_bruteforce.py::test_unequal_radii_sigma1_agrees_with_brute_force[rectangle-1/5-1/10]",
    # Siblings in the default run cover each: two-polygon certificates (test_certificate_radii),
    # the escape figure (test_plots_escape), the brute force's own checks and its drop-off cases
    # (deep cup), the arc slope's symbolic check (cup).
    "tests/test_proved.py::test_unequal_disc_fingers_give_a_verified_two_polygon_certificate",
    "tests/test_report_page.py::test_a_proved_report_draws_the_certified_escape",
    "tests/test_bruteforce.py::test_dropoff_triangle",
    "tests/test_dropoff_bruteforce.py::test_cannot_pass_below_and_can_pass_above_sigma1[step-block]",
    "tests/test_dropoff_bruteforce.py::test_cannot_pass_below_and_can_pass_above_sigma1[diamond]",
    "tests/test_verify.py::test_the_arc_height_slope_is_the_symbolic_one[notched-block]",
    "tests/test_contour.py::test_whole_contour_loops_are_exact",
}


def _move_to_slow(items):
    import pytest

    for item in items:
        if item.nodeid in MOVED_TO_SLOW:
            item.add_marker(pytest.mark.slow)


def pytest_collection_modifyitems(config, items):
    _move_to_slow(items)
    """Under ``ci-random`` every property runs at most that profile's few examples, also those
    that state their own ``max_examples`` (which would otherwise win over the profile): the
    pass is about *fresh* examples for every property, quickly, not about many."""
    if settings.default.max_examples != settings.get_profile("ci-random").max_examples or \
            os.environ.get("HYPOTHESIS_PROFILE") != "ci-random":
        return
    cap = settings.default.max_examples
    for item in items:
        fn = getattr(item, "obj", None)
        own = getattr(fn, "_hypothesis_internal_use_settings", None)  # hypothesis reads it at run time
        if own is not None and own.max_examples > cap:
            fn._hypothesis_internal_use_settings = settings(own, max_examples=cap)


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
