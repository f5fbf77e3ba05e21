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


def _dsign_det_reference(x, y, z):
    """The certain sign of ``det [x y z]`` over double-ball columns, or ``None`` (the filter's rule,
    one determinant at a time: midpoint determinant against ``perm(|M| + R) - perm(|M|)`` plus a
    ``2^-48`` relative and a ``2^-1000`` absolute margin)."""
    (x0, rx0), (x1, rx1), (x2, rx2) = x
    (y0, ry0), (y1, ry1), (y2, ry2) = y
    (z0, rz0), (z1, rz1), (z2, rz2) = z
    det = x0 * (y1 * z2 - y2 * z1) - y0 * (x1 * z2 - x2 * z1) + z0 * (x1 * y2 - x2 * y1)

    def perm(a, b, c):
        return (a[0] * (b[1] * c[2] + b[2] * c[1]) + b[0] * (a[1] * c[2] + a[2] * c[1])
                + c[0] * (a[1] * b[2] + a[2] * b[1]))

    ab = [[abs(m) for m, _ in col] for col in (x, y, z)]
    bb = [[abs(m) + r for m, r in col] for col in (x, y, z)]
    p0, p1 = perm(*ab), perm(*bb)
    err = (p1 - p0) + p1 * 2.0 ** -48 + 2.0 ** -1000
    return 1 if det > err else (-1 if det < -err else None)


def test_double_ball_filter_is_the_per_determinant_rule_and_sound():
    # certainly_infeasible_doubles (the four determinants written out) decides exactly as the rule
    # applied determinant by determinant, and only where the exact Cramer solution is infeasible;
    # certainly_feasible_doubles only where it is feasible.
    import random

    from exactgrasp.mechanics.wrench import certainly_feasible_doubles, certainly_infeasible_doubles, solve_multipliers
    from exactgrasp.numbers import Rational as R
    rnd = random.Random(5)
    counts = {True: 0, False: 0, "feasible": 0}
    for trial in range(3000):
        exact = [tuple(R(rnd.randrange(-9, 10), rnd.randrange(1, 8)) for _ in range(3)) for _ in range(3)]
        t_exact = (R(rnd.randrange(-9, 10), rnd.randrange(1, 8)), R(rnd.randrange(-9, 10), rnd.randrange(1, 8)), R(0))
        # Balls around the exact entries: one ulp, or wide (some undecided determinants).
        wide = trial % 3 == 0
        ball = (lambda q: (float(q), abs(float(q)) * 2.0 ** -52 + (0.05 if wide else 0.0)))
        cols = [tuple(ball(q) for q in col) for col in exact]
        target = tuple(ball(q) for q in t_exact)
        got = certainly_infeasible_doubles(cols, target)
        sd = _dsign_det_reference(*cols)
        swapped = ((target, cols[1], cols[2]), (cols[0], target, cols[2]), (cols[0], cols[1], target))
        want = sd is not None and any(_dsign_det_reference(*m) == -sd for m in swapped)
        assert got == want
        counts[got] += 1
        if got:
            assert solve_multipliers(exact, t_exact) is None
        # The opposite verdict: Cramer's solution certainly non-negative (it exists, exactly).
        feasible = certainly_feasible_doubles(cols, target)
        assert feasible == (sd is not None and all(_dsign_det_reference(*m) == sd for m in swapped))
        if feasible:
            assert not got
            lam = solve_multipliers(exact, t_exact)
            assert lam is not None and all(x > 0 for x in lam)
            counts["feasible"] += 1
    assert counts[True] > 300 and counts[False] > 300 and counts["feasible"] > 100, counts
