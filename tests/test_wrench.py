"""Exact frictionless equilibrium feasibility (exactgrasp/statics/wrench.py)."""
from __future__ import annotations

from hypothesis import example, given, strategies as st

from exactgrasp.numbers import Rational as Q
from exactgrasp.mechanics import wrench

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


def _cramer_off(cols, target):
    """The generic search alone for three columns (the Cramer path switched off by a fourth, zero column)."""
    lam = _subset_search(list(cols) + [(Q(0), Q(0), Q(0))], target)
    return None if lam is None else lam[:3]


@given(st.lists(_COL, min_size=3, max_size=3), st.one_of(st.just(UP), _COL))
@example([(Q(0), Q(1), Q(-1)), (Q(0), Q(1), Q(1)), (Q(1), Q(0), Q(0))], UP)   # interior of the cone
@example([(Q(0), Q(1), Q(-1)), (Q(0), Q(1), Q(1)), (Q(1), Q(1), Q(0))], UP)   # on a face: one zero multiplier
@example([(Q(0), Q(1), Q(1)), (Q(0), Q(1), Q(2)), (Q(1), Q(0), Q(0))], UP)    # infeasible
def test_three_column_cramer_agrees_with_the_subset_search(cols, target):
    """Regular 3x3 systems: the cofactor solution is the unique one, feasible iff non-negative."""
    lam = wrench.solve_multipliers(cols, target)
    if wrench.det3(*cols) != 0:
        assert lam == _cramer_off(cols, target)


def test_interval_filter_agrees_with_the_exact_solution():
    # certainly_infeasible is True only where solve_multipliers finds no non-negative solution.
    import random

    from exactgrasp.mechanics.wrench import certainly_infeasible, solve_multipliers
    from exactgrasp.numbers import Rational as R
    from exactgrasp.numbers.ball import Ball, ball_sqrt

    rnd = random.Random(3)
    decided = 0
    for _ in range(400):
        cols = [tuple(R(rnd.randrange(-5, 6), rnd.randrange(1, 4)) for _ in range(3)) for _ in range(3)]
        s = ball_sqrt(R(rnd.randrange(1, 50), rnd.randrange(1, 9))) / 7
        target = (s, Ball.lazy(R(rnd.randrange(-3, 4), 2)), 0 * s)
        if certainly_infeasible(cols, target):
            decided += 1
            assert solve_multipliers(cols, target) is None
    assert decided > 50
