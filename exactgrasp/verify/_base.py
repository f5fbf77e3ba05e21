"""The checker's foundation: claims, exact numbers, and the geometry of contacts.

Every claim family (:mod:`.scene`, :mod:`.stances`, :mod:`.route`, :mod:`.trace`,
:mod:`.dropoff`) is a mixin of :class:`Base`; :class:`exactgrasp.verify.Checker` combines
them.  Nothing here imports the engine that wrote the certificate.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from ..errors import InvalidCertificateError, InvalidNumberError
from ..geometry.vector import cross, dot, norm2, sub
from ..numbers import Algebraic, rational_to_text

FORMAT = "exactgrasp-certificate/1"
#: Each finger on its own polygon (disc fingers of unequal radii): ``scene.finger2_vertices``.
FORMAT2 = "exactgrasp-certificate/2"
#: The proved escape (``escape``: a box proof of both bounds, ``depth`` the true escape
#: height, ``fast_depth`` the contour search's); one polygon or two (``finger2_vertices``).
FORMAT3 = "exactgrasp-certificate/3"
FORMATS = (FORMAT, FORMAT2, FORMAT3)
#: Keys of a format-/2 scene: the reduced point-finger problem has no radius to state.
SCENE2_KEYS = ("vertices", "finger2_vertices", "center_of_mass", "fingers", "name", "description")
TWO_FINGER_KINDS = ("edge-edge", "vertex-edge", "edge-vertex", "vertex-vertex", "degenerate")
SINGLE_FINGER_KINDS = ("single-finger-edge", "single-finger-vertex")
ROLES = ("max", "min", "degenerate")
EXITS = ("basket", "path")
SADDLE_KINDS = ("vertex-edge", "edge-vertex", "vertex-vertex", "edge-edge")
_QUARTER = ((1, 0), (0, 1), (-1, 0), (0, -1))

#: Claims a certificate in this format cannot substantiate (reported on success).
UNCHECKABLE = [
    "no vertex contact met at a junction of the traced contour pieces is an equilibrium barrier "
    "before the exit (the trace is checked for continuity and for equilibria inside its arcs only)",
    "the single-finger exits are all the free single-finger saddles swept by the fingers (needs the trace)",
    "consecutive stances of the path are joined by the sigma0-contour (needs the trace)",
    "no other route escapes lower (the exits of the baskets off the route are not recorded)",
    "the drop-off saddle is the lowest saddle of sigma reachable from the basket (water filling)",
    "the stances' roles (min / max / degenerate; Lemma II.2 second-order data is not recorded)",
]


@dataclass
class VerifyReport:
    """Outcome of :func:`verify`.

    Attributes
    ----------
    ok : bool
        Whether every checked claim holds.
    checked : list of str
        The claims verified, in order.
    failure : str or None
        The first claim that fails (with the stance id and what is wrong).
    unchecked : list of str
        Claims of the result that the certificate does not allow checking.
    """

    ok: bool
    checked: List[str] = field(default_factory=list)
    failure: Optional[str] = None
    unchecked: List[str] = field(default_factory=list)
    #: ``"verified"`` (every claim the headline needs holds), ``"partial"`` (the claims checked
    #: hold, but the headline rests on one listed in ``unchecked``) or ``"rejected"``.
    verdict: str = "verified"
    #: The results the checked claims prove, as statements ("depth = ...", "depth > ...").
    proved: List[str] = field(default_factory=list)
    #: The proved drop-off opening, when the certificate has a ``passage`` entry that checks:
    #: ``sigma1`` (exact text, or ``None`` for a bracket), ``lower_over_sigma0`` /
    #: ``upper_over_sigma0`` (the proved bracket of ``sigma1 / sigma0``), ``lower_closed``
    #: (``sigma1 >= sigma0`` by definition, not a box proof), ``exact`` (the checker's own
    #: enumeration confirmed ``sigma1`` the only candidate in the bracket).
    passage: Optional[Dict[str, Any]] = None

    def to_json(self) -> Dict[str, Any]:
        return {"ok": self.ok, "verdict": self.verdict, "failure": self.failure, "proved": list(self.proved),
                "checked": list(self.checked), "unchecked": list(self.unchecked), "passage": self.passage}


class _ClaimFailed(Exception):
    pass


def _text(x: Any) -> str:
    if isinstance(x, Algebraic):
        return f"{x.to_text()} ~ {x.to_decimal(12)}"
    return rational_to_text(x)


def _malformed(message: str, where: str) -> InvalidCertificateError:
    return InvalidCertificateError(f"{where}: {message}" if where else message, field=where)


def _get(m: Mapping, key: str, types, where: str, optional: bool = False):
    if not isinstance(m, Mapping):
        # Untrusted input: an entry that should be an object may be anything.
        raise _malformed(f"expected an object with key {key!r}, got {type(m).__name__}", where)
    if key not in m:
        if optional:
            return None
        raise _malformed(f"missing key {key!r}", where)
    v = m[key]
    if optional and v is None:
        return None
    if isinstance(v, bool) and bool not in (types if isinstance(types, tuple) else (types,)):
        raise _malformed(f"{key!r} must be {_tname(types)}, got {v!r}", where)
    if not isinstance(v, types):
        raise _malformed(f"{key!r} must be {_tname(types)}, got {type(v).__name__}", where)
    return v


def _tname(types) -> str:
    types = types if isinstance(types, tuple) else (types,)
    return " or ".join(t.__name__ for t in types)


class Base:
    """Claims and exact numbers; the contact geometry every family reads."""

    def __init__(self, cert: Mapping) -> None:
        self.cert = cert
        self.checked: List[str] = []
        #: Entries the certificate states that no claim checks (reported as not proved).
        self.ignored: List[str] = []

    # -- claims and numbers ---------------------------------------------------------
    def claim(self, name: str, holds: bool, why: str = "") -> None:
        if not holds:
            raise _ClaimFailed(f"{name}: {why}" if why else name)
        self.checked.append(name)

    def not_checked(self, m: Mapping, keys, where: str, why: str) -> None:
        """Record every entry of ``keys`` that ``m`` states (not null, not empty) but no claim reads:
        a stated value the checker ignores must not pass for a verified one."""
        for key in keys:
            if m.get(key) not in (None, [], {}):
                self.ignored.append(f"'{where}{key}' is stated but not checked ({why})")

    def unknown_keys(self, m: Mapping, known, where: str, what: str) -> None:
        """Record the entries of ``m`` outside ``known`` (:meth:`not_checked`)."""
        self.not_checked(m, sorted(k for k in m if k not in known), where, f"not an entry of {what}")

    def claim_quiet(self, name: str, holds: bool, why: str = "") -> None:
        """A claim checked many times over (one per box): a failure names it, success is
        recorded once by the summary claim that follows."""
        if not holds:
            raise _ClaimFailed(f"{name}: {why}" if why else name)

    def num(self, value: Any, where: str):
        """An exact number (text); rationals come back as ``mpq``."""
        if isinstance(value, bool) or not isinstance(value, str):
            raise _malformed(f"an exact number must be a string, got {value!r}", where)
        try:
            a = Algebraic.from_text(value)
        except InvalidNumberError as exc:
            raise _ClaimFailed(f"{where}: not a valid exact number: {exc}") from None
        return a.as_rational() if a.is_rational else a

    # -- scene ------------------------------------------------------------------------
    def contact(self, c: Any, where: str, finger: int) -> Tuple[int, Any]:
        """``(edge, u)`` of a contact mapping of ``finger`` (0 or 1), checked to lie on a closed
        edge of that finger's polygon."""
        if not isinstance(c, dict):
            raise _malformed(f"a contact must be an object {{'edge': j, 'u': t}}, got {c!r}", where)
        e = _get(c, "edge", int, where)
        u = self.num(_get(c, "u", str, where), f"{where}.u")
        n = self.Ps[finger].n
        self.claim(f"{where}: edge index in range", 0 <= e < n,
                   f"edge {e} not in 0..{n - 1}{self.on_whose(finger)}")
        self.claim(f"{where}: 0 <= u <= 1", 0 <= u <= 1, f"u = {_text(u)}")
        return e, u

    def on_whose(self, finger: int) -> str:
        """Which polygon an index refers to, for failure messages (format /2 only)."""
        if self.Ps[0] is self.Ps[1]:
            return ""
        return f" (finger {finger + 1}'s polygon {'P1' if finger == 0 else 'P2'})"

    def feature(self, e: int, u: Any, finger: int) -> Tuple[str, int]:
        if u == 0:
            return ("vertex", e)
        if u == 1:
            return ("vertex", (e + 1) % self.Ps[finger].n)
        return ("edge", e)

    def point(self, e: int, u: Any, finger: int):
        P = self.Ps[finger]
        a, b = P.vertex(e), P.vertex(e + 1)
        return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))

    def normals(self, e: int, u: Any, finger: int) -> List[Tuple[Any, Any]]:
        P = self.Ps[finger]
        kind, i = self.feature(e, u, finger)
        if kind == "vertex":
            return [P.inward_normal(i - 1), P.inward_normal(i)]
        return [P.inward_normal(e)]

    def in_cone(self, d, normals) -> bool:
        """Whether ``d`` is a non-negative combination of the contact's normal(s)."""
        if len(normals) == 1:
            n = normals[0]
            return cross(n, d) == 0 and dot(n, d) > 0
        a, c = normals
        det = cross(a, c)
        alpha = cross(d, c) / det
        beta = cross(a, d) / det
        return alpha >= 0 and beta >= 0 and (alpha > 0 or beta > 0)

    def rotation(self, st: Mapping, where: str):
        rot = _get(st, "rotation", list, where)
        if len(rot) != 2:
            raise _malformed("'rotation' must be [cos, sin]", where)
        c = self.num(rot[0], f"{where}.rotation[0]")
        s = self.num(rot[1], f"{where}.rotation[1]")
        self.claim(f"{where}: rotation has cos^2 + sin^2 == 1", c * c + s * s == 1,
                   f"cos^2 + sin^2 = {_text(c * c + s * s)}")
        return c, s

    def features(self, st: Mapping, where: str, count: int) -> List[Tuple[str, int]]:
        feats = _get(st, "features", list, where)
        out = []
        for f in feats:
            if (not isinstance(f, list) or len(f) != 2 or f[0] not in ("edge", "vertex")
                    or isinstance(f[1], bool) or not isinstance(f[1], int)):
                raise _malformed(f"a feature must be ['edge'|'vertex', index], got {f!r}", where)
            out.append((f[0], f[1]))
        if len(out) != count:
            raise _malformed(f"expected {count} feature(s), got {len(out)}", where)
        return out

    # -- stances --------------------------------------------------------------------

def on_edge(P, j: int, p) -> bool:
    a, b = P.vertex(j), P.vertex(j + 1)
    v, w = sub(b, a), sub(p, a)
    return cross(v, w) == 0 and 0 <= dot(v, w) <= norm2(v)


def cone_feasible(cols: Sequence[Tuple[Any, Any, Any]], target: Tuple[Any, Any, Any]) -> bool:
    """Whether ``sum lam_i cols[i] == target`` has a solution ``lam >= 0`` (exact).

    By Caratheodory a feasible system has a basic solution on linearly
    independent columns: try every subset of at most three columns.
    """
    for size in range(1, min(3, len(cols)) + 1):
        for subset in combinations(cols, size):
            for rows in combinations(range(3), size):
                sol = solve_basic(subset, rows, target)
                if sol is None:
                    continue
                if all(sum((x * col[r] for x, col in zip(sol, subset)), 0) == target[r] for r in range(3)) \
                        and all(x >= 0 for x in sol):
                    return True
    return False


def solve_basic(cols, rows, target) -> Optional[List[Any]]:
    """Solve the square system of ``rows`` of the columns (Gauss, exact).

    Deliberately the checker's own elimination, a twin of the engine's
    ``mechanics.wrench._solve_square``: the checker must not run the code it checks.
    """
    m = len(cols)
    a = [[cols[c][r] for c in range(m)] + [target[r]] for r in rows]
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


#: The longest chain of leaves a certificate may state (it is untrusted input).
MAX_CHAIN = 1_000_000


def _chain_and_lift(sec: Mapping, n_leaves: int, where: str, number) -> tuple:
    """The upper bound's ``chain`` (leaf ordinals ``0 .. n_leaves - 1``) and ``lift``
    (``dc``, ``dt``, ``length``) of a certificate section, read strictly; ``number(text, where)``
    reads one number (the caller says which kinds it accepts).  Returns ``(chain, dc, dt, length)``."""
    chain = _get(sec, "chain", list, where)
    if not chain or len(chain) > MAX_CHAIN or not all(isinstance(c, int) and not isinstance(c, bool)
                                                      and 0 <= c < n_leaves for c in chain):
        raise _malformed(f"'chain' must be a non-empty list of leaf ordinals 0..{n_leaves - 1}", f"{where}.chain")
    lift = _get(sec, "lift", dict, where)
    dc_raw = _get(lift, "dc", list, f"{where}.lift")
    if len(dc_raw) != 2:
        raise _malformed("'dc' must be [x, y]", f"{where}.lift.dc")
    dc = (number(dc_raw[0], f"{where}.lift.dc[0]"), number(dc_raw[1], f"{where}.lift.dc[1]"))
    dt = number(_get(lift, "dt", str, f"{where}.lift"), f"{where}.lift.dt")
    length = number(_get(lift, "length", str, f"{where}.lift"), f"{where}.lift.length")
    return chain, dc, dt, length
