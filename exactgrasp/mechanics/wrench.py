"""Contact wrenches and the exact feasibility of frictionless equilibrium.

A frictionless point contact at ``c`` pushing along the (non-unit) inward
normal ``n`` exerts the wrench ``(n, (c - b_cm) x n)`` per unit multiplier.
Gravity (``-y``, weight normalised to 1) is balanced when the multipliers
``lambda >= 0`` solve ``sum lambda_i w_i = (g, 0)`` where ``g`` is the upward
direction in the body frame.  A finger at a vertex may push along any
direction of the cone of its two adjacent inward normals (the paper's
small-disc model, section III), so it contributes two wrench columns.

Everything here is generic over an ordered field: it uses only ``+ - * /``
and comparisons, so rationals, quadratic numbers and floats all work.
"""
from __future__ import annotations

from itertools import combinations
from typing import Any, List, Optional, Sequence, Tuple

from ..geometry.vector import Vec, cross, sub
from ..numbers import Rational

Wrench = Tuple[Any, Any, Any]

#: The upward direction (gravity is -y) and the wrench a unit weight's support must supply.
E_UP = (Rational(0), Rational(1))
UP_WRENCH = (Rational(0), Rational(1), Rational(0))


def contact_wrench(point: Vec, normal: Vec, com: Vec) -> Wrench:
    """Wrench ``(n_x, n_y, (c - b) x n)`` of a unit multiplier on ``normal`` at ``point``.

    Examples
    --------
    >>> contact_wrench((1, 0), (0, 1), (0, 0))
    (0, 1, 1)
    """
    return (normal[0], normal[1], cross(sub(point, com), normal))


def det3(a: Wrench, b: Wrench, c: Wrench) -> Any:
    """``det [a b c]`` of three column wrenches.

    Examples
    --------
    >>> det3((1, 0, 0), (0, 1, 0), (0, 0, 1))
    1
    """
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1])
            + c[0] * (a[1] * b[2] - a[2] * b[1]))


def _cross3(a: Wrench, b: Wrench) -> Wrench:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot3(a: Wrench, b: Wrench) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def interior_of_cone(cols: Sequence[Wrench], t: Wrench) -> bool:
    """Whether ``t``, known to lie in the closed cone of ``cols``, lies in its interior.

    The cone must be full-dimensional (three independent columns); then ``t`` is on its boundary
    iff it lies on a facet, a plane through two columns with every column on one side.  (A basic
    solution of :func:`solve_multipliers` with a zero multiplier does not show a boundary point:
    with four columns every basic solution has one.)  Used where a balance "on a face" is the
    degenerate, second-order case of ``proofs/escape_critical_values.md`` section 2.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> e = [(Q(1), Q(0), Q(0)), (Q(0), Q(1), Q(0)), (Q(0), Q(0), Q(1))]
    >>> interior_of_cone(e, (Q(1), Q(1), Q(1))), interior_of_cone(e, (Q(1), Q(1), Q(0)))
    (True, False)
    >>> interior_of_cone(e[:2], (Q(1), Q(1), Q(0)))   # not full-dimensional
    False
    """
    if all(det3(a, b, c) == 0 for a, b, c in combinations(cols, 3)):
        return False
    for g, h in combinations(cols, 2):
        m = _cross3(g, h)
        if (m[0] == 0 and m[1] == 0 and m[2] == 0) or _dot3(m, t) != 0:
            continue
        if len({(x > 0) - (x < 0) for x in (_dot3(m, q) for q in cols)} - {0}) <= 1:
            return False
    return True


def _solve_square(cols: Sequence[Wrench], rows: Sequence[int], rhs: Sequence[Any]) -> Optional[List[Any]]:
    """Solve the square system made of ``rows`` of the column wrenches (Gauss, exact)."""
    m = len(cols)
    a = [[cols[c][r] for c in range(m)] + [rhs[i]] for i, r in enumerate(rows)]
    for col in range(m):
        piv = next((r for r in range(col, m) if a[r][col] != 0), None)
        if piv is None:
            return None
        a[col], a[piv] = a[piv], a[col]
        for r in range(m):
            if r != col and a[r][col] != 0:
                f = a[r][col] / a[col][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return [a[i][m] / a[i][i] for i in range(m)]


def solve_multipliers(cols: Sequence[Wrench], target: Wrench) -> Optional[List[Any]]:
    """A non-negative solution of ``sum lambda_i cols[i] == target``, or ``None``.

    Exact linear-programming feasibility by Caratheodory: if any non-negative
    solution exists, one exists supported on linearly independent columns, so
    it suffices to try every independent subset of at most three columns.
    Among feasible basic solutions the one with most non-zero multipliers is
    returned (it shows an interior point of the cone when there is one).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> solve_multipliers([(Q(0), Q(1), Q(-1)), (Q(0), Q(1), Q(1))], (Q(0), Q(1), Q(0)))
    [mpq(1,2), mpq(1,2)]
    >>> solve_multipliers([(Q(0), Q(1), Q(1))], (Q(0), Q(1), Q(0))) is None
    True
    """
    m = len(cols)
    if m == 3:
        # Three independent wrenches in 3-D: the solution is unique (Cramer), and feasible
        # iff non-negative; only a singular system needs the subsets.  The cofactor vectors
        # come from the columns alone, so only three dot products involve the target.
        a, b, c = cols
        cof = (_cross3(b, c), _cross3(c, a), _cross3(a, b))
        det = _dot3(a, cof[0])
        if det != 0:
            num = [_dot3(target, k) for k in cof]
            # Feasible iff no numerator has the sign opposite to det's: one comparison each.
            if any((x < 0) for x in num) if det > 0 else any((x > 0) for x in num):
                return None
            return [x / det for x in num]
    if m == 4:
        found = _four_columns(cols, target)
        if found is not _SINGULAR:
            return found
    best: Optional[List[Any]] = None
    best_support = -1
    for size in range(1, min(3, m) + 1):
        for subset in combinations(range(m), size):
            sub_cols = [cols[i] for i in subset]
            sol = None
            for rows in combinations(range(3), size):
                cand = _solve_square(sub_cols, rows, [target[r] for r in rows])
                if cand is None:
                    continue
                # The square subsystem is regular; the remaining rows must agree.
                ok = all(sum((cand[i] * sub_cols[i][r] for i in range(size)), 0 * target[0]) == target[r]
                         for r in range(3) if r not in rows)
                if ok:
                    sol = cand
                break
            if sol is None or any(x < 0 for x in sol):
                continue
            full = [0 * target[0]] * m
            for i, x in zip(subset, sol):
                full[i] = x
            support = sum(1 for x in full if x != 0)
            if support > best_support:
                best, best_support = full, support
    return best


def certainly_infeasible(cols: Sequence[Wrench], target: Wrench) -> bool:
    """Whether interval enclosures prove that three wrench columns have no non-negative solution.

    A filter in front of :func:`solve_multipliers` for ball-valued (``auto`` / ``float``
    mode) systems: Cramer's determinant and numerators are evaluated on the entries' arb
    enclosures; ``True`` only when the determinant has a certain sign and some numerator
    the certain opposite sign -- exactly the case where :func:`solve_multipliers` returns
    ``None`` by its Cramer branch.  ``False`` means "not decided here".

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> from exactgrasp.numbers.ball import Ball
    >>> up = (Q(0), Ball.lazy(Q(1)), Q(0))
    >>> certainly_infeasible([(Q(1), Q(0), Q(0)), (Q(0), Q(1), Q(0)), (Q(0), Q(0), Q(1))], up)
    False
    >>> certainly_infeasible([(Q(-1), Q(0), Q(0)), (Q(0), Q(-1), Q(0)), (Q(0), Q(0), Q(1))], up)
    True
    """
    if len(cols) != 3:
        return False
    from ..numbers.ball import certain_sign, enclosure

    a, b, c = ([enclosure(x) for x in col] for col in cols)
    t = [enclosure(x) for x in target]
    cof = (_cross3(b, c), _cross3(c, a), _cross3(a, b))
    sd = certain_sign(_dot3(a, cof[0]))
    if sd is None:
        return False
    for k in cof:
        if certain_sign(_dot3(t, k)) == -sd:
            return True
    return False


def certainly_infeasible_doubles(cols, target) -> bool:
    """:func:`certainly_infeasible` on double balls (:mod:`exactgrasp.numbers._dball`): three
    columns and the target as ``(m, r)`` pairs enclosing the exact entries.  ``True`` only when
    Cramer's determinant has a certain sign and some numerator the certain opposite sign.

    Each 3x3 determinant is evaluated at the midpoints; for every matrix in the balls it differs
    from that value by at most ``perm(|M| + R) - perm(|M|)`` (the determinant is multilinear: the
    difference expands into products with at least one radius factor), and the evaluation's
    own rounding by ``8 u perm(|M|)``; the permanents (sums of positive products) round by a
    few ulps, covered by a ``2^-48`` relative margin.  Each column's absolute values are formed
    once (:func:`_prepared`): the contour walk asks this at every vertex it crosses.

    Examples
    --------
    >>> e = lambda x: (float(x), 0.0)
    >>> up = (e(0), e(1), e(0))
    >>> certainly_infeasible_doubles([(e(-1), e(0), e(0)), (e(0), e(-1), e(0)), (e(0), e(0), e(1))], up)
    True
    >>> certainly_infeasible_doubles([(e(1), e(0), e(0)), (e(0), e(1), e(0)), (e(0), e(0), e(1))], up)
    False
    """
    a, b, c = (_prepared(x) for x in cols)
    sd = _sign_prepared(a, b, c)
    if sd is None:
        return False
    t = _prepared(target)
    return any(_sign_prepared(*m) == -sd for m in ((t, b, c), (a, t, c), (a, b, t)))


_E48, _E1000 = 2.0 ** -48, 2.0 ** -1000


def certainly_feasible_doubles(cols, target) -> bool:
    """Whether double balls (as in :func:`certainly_infeasible_doubles`) prove that three wrench
    columns have a non-negative solution: Cramer's determinant and all three numerators of one
    certain sign.  Then :func:`certainly_infeasible` cannot say otherwise (its enclosures hold the
    same exact numbers) and :func:`solve_multipliers`'s Cramer branch finds the solution.

    Examples
    --------
    >>> e = lambda x: (float(x), 0.0)
    >>> cols = [(e(1), e(0), e(0)), (e(0), e(1), e(0)), (e(0), e(0), e(1))]
    >>> certainly_feasible_doubles(cols, (e(1), e(1), e(1))), certainly_feasible_doubles(cols, (e(1), e(1), e(0)))
    (True, False)
    """
    a, b, c = (_prepared(x) for x in cols)
    sd = _sign_prepared(a, b, c)
    if sd is None:
        return False
    t = _prepared(target)
    return all(_sign_prepared(*m) == sd for m in ((t, b, c), (a, t, c), (a, b, t)))


def _prepared(col) -> Tuple[float, ...]:
    """A double-ball column ``((m, r), (m, r), (m, r))`` as its midpoints, their absolute values and
    ``|m| + r``: formed once per column, however many determinants it enters."""
    (m0, r0), (m1, r1), (m2, r2) = col
    a0, a1, a2 = abs(m0), abs(m1), abs(m2)
    return (m0, m1, m2, a0, a1, a2, a0 + r0, a1 + r1, a2 + r2)


def _sign_prepared(x, y, z) -> Optional[int]:
    """The certain sign of ``det [x y z]`` over :func:`_prepared` columns, or ``None``."""
    x0, x1, x2, ax0, ax1, ax2, bx0, bx1, bx2 = x
    y0, y1, y2, ay0, ay1, ay2, by0, by1, by2 = y
    z0, z1, z2, az0, az1, az2, bz0, bz1, bz2 = z
    det = x0 * (y1 * z2 - y2 * z1) - y0 * (x1 * z2 - x2 * z1) + z0 * (x1 * y2 - x2 * y1)
    p0 = ax0 * (ay1 * az2 + ay2 * az1) + ay0 * (ax1 * az2 + ax2 * az1) + az0 * (ax1 * ay2 + ax2 * ay1)
    p1 = bx0 * (by1 * bz2 + by2 * bz1) + by0 * (bx1 * bz2 + bx2 * bz1) + bz0 * (bx1 * by2 + bx2 * by1)
    err = (p1 - p0) + p1 * _E48 + _E1000
    if det > err:
        return 1
    if det < -err:
        return -1
    return None


def net_wrench(cols: Sequence[Wrench], multipliers: Sequence[Any], target: Wrench) -> Wrench:
    """``sum lambda_i cols[i] - target``: zero exactly at an equilibrium."""
    return tuple(sum((l * c[r] for l, c in zip(multipliers, cols)), 0 * target[r]) - target[r]
                 for r in range(3))


_SINGULAR = object()


def _four_columns(cols: Sequence[Wrench], target: Wrench):
    """:func:`solve_multipliers`'s answer for four columns from the four triples' Cramer solutions.

    Returns ``_SINGULAR`` when that shortcut does not apply.  Why the answer is
    the same as the subset search's: that search keeps the first basic feasible
    solution of largest support, subsets taken by size and then in combinations
    (lexicographic) order.  A strictly positive solution of a regular triple has
    the largest possible support, 3, and singular triples yield none there, so the
    first such triple is the answer.  When all four triples are regular, every
    basic feasible solution (support on an independent set of at most 3 columns)
    is the unique solution of each triple containing its support, so the basic
    feasible solutions are exactly the non-negative triple solutions; the answer
    is the one of largest support whose support comes first lexicographically.
    """
    zero = 0 * target[0]
    solutions = []
    regular = True
    # The four triples share their column pairs: six cross products give every
    # determinant (a_i . (a_j x a_k)) and Cramer numerator (target . cofactor).
    X = {(i, j): _cross3(cols[i], cols[j]) for i, j in combinations(range(4), 2)}
    for tri in combinations(range(4), 3):
        i, j, k = tri
        det = _dot3(cols[i], X[j, k])
        if det == 0:
            regular = False
            continue
        sol = [_dot3(target, X[j, k]) / det, -_dot3(target, X[i, k]) / det, _dot3(target, X[i, j]) / det]
        full = [zero] * 4
        for m, x in zip(tri, sol):
            full[m] = x
        if all(x > 0 for x in sol):
            return full
        if regular and all(x >= 0 for x in sol):
            solutions.append(full)
    if not regular:
        return _SINGULAR
    if not solutions:
        return None
    def rank(full):
        support = tuple(i for i, x in enumerate(full) if x != 0)
        return (-len(support), support)
    return min(solutions, key=rank)
