"""Exact frictionless equilibrium feasibility (exactgrasp/statics/wrench.py)."""
from __future__ import annotations

from hypothesis import example, given, strategies as st

from exactgrasp.numbers import Rational as Q
from exactgrasp.statics import wrench

_ENTRY = st.integers(-2, 2).map(Q)
_COL = st.tuples(_ENTRY, _ENTRY, _ENTRY)
UP = (Q(0), Q(1), Q(0))


def _subset_search(cols, target):
    """The Caratheodory subset search alone (the four-column shortcut switched off)."""
    saved = wrench._four_columns
    wrench._four_columns = lambda c, t: wrench._SINGULAR
    try:
        return wrench.solve_multipliers(cols, target)
    finally:
        wrench._four_columns = saved


@given(st.lists(_COL, min_size=4, max_size=4), st.one_of(st.just(UP), _COL))
@example([(Q(0), Q(1), Q(-1)), (Q(0), Q(1), Q(1)), (Q(1), Q(1), Q(0)), (Q(-1), Q(1), Q(0))], UP)
@example([(Q(0), Q(1), Q(0))] * 4, UP)
@example([(Q(0), Q(2), Q(1)), (Q(0), Q(2), Q(-1)), (Q(1), Q(0), Q(0)), (Q(-1), Q(0), Q(0))], UP)
def test_four_column_shortcut_returns_what_the_subset_search_returns(cols, target):
    assert wrench.solve_multipliers(cols, target) == _subset_search(cols, target)


@given(st.lists(_COL, min_size=1, max_size=4), st.one_of(st.just(UP), _COL))
def test_solutions_are_non_negative_and_balance(cols, target):
    lam = wrench.solve_multipliers(cols, target)
    if lam is not None:
        assert all(x >= 0 for x in lam)
        assert wrench.net_wrench(cols, lam, target) == (0, 0, 0)
