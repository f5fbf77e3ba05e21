"""The answer another implementation gives for one scene, and how it is read.

The documented schema (``exactgrasp-conform-answer/1``) is one JSON object; every key is
optional, and a quantity that is absent (or ``null``) is *not reported*: it is skipped and
counted as such, never failed::

    {
      "basket": true,                  # do the scene's fingers form a basket grasp?
      "depth": 0.41421356,             # escape depth above the grasp (the proved, true one)
      "depth_theorem1": 0.41421356,    # Theorem 1's first puncture min{h-, h+, h1, h2} - h0
      "sigma1": 2.8284271,             # drop-off opening (paper section V)
      "margin": 0.8284271,             # sigma1 - sigma0
      "limiting_kind": "single-finger-edge",       # kind of the critical point at the depth
      "limiting_kind_theorem1": "vertex-edge",     # kind of the stance at the first puncture
      "caged": false                   # no escape at all (then "depth" may be "inf")
    }

``first_puncture`` is accepted for ``depth_theorem1``.  A number may be written as

* a JSON number or a string (``"0.125"``, ``"1e-3"``, ``"3/8"``): an approximation, right
  when it lies within the tolerance of the exact value (read from its decimal digits, so
  ``0.1`` is 1/10; a Python float is taken at its exact binary value);
* ``[lo, hi]``, ``{"interval": [lo, hi]}`` or ``{"lower": lo, "upper": hi}``: a claimed
  enclosure, right when it holds the exact value;
* ``{"value": x, "interval": [lo, hi]}``: both; right when either holds;
* ``{"exact": text}`` (exactgrasp's own convention, ``p/q`` or ``root([...], [lo, hi])``):
  an exact claim, right only when equal (``{"exact": null, "interval": ...}`` is an
  enclosure, exactgrasp's float mode);
* ``"inf"`` / ``"infinity"``: no escape (a caged part).

Kinds are strings or lists of strings (a list claims a tie); they are right when every kind
named is one of the exact ones.

Other output shapes are mapped with :func:`read_answer`'s ``fields``: ``{"depth":
"result.escape.height", ...}`` (dotted paths, list indices as numbers, ``a|b`` for the first
of several paths that is present).  :data:`PRESETS` holds the mapping of exactgrasp's own
``depth --json --drop-off`` output.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from decimal import Decimal
from enum import StrEnum
from typing import Any, Dict, List, Mapping, Optional, Tuple

from ..errors import MalformedAnswerError

__all__ = ["QUANTITIES", "PRESETS", "ClaimKind", "Claim", "Answer", "read_answer", "parse_fields", "SCHEMA"]

SCHEMA = "exactgrasp-conform-answer/1"

#: The quantities compared, in table order.
QUANTITIES = ("basket", "depth", "depth_theorem1", "sigma1", "margin", "limiting_kind", "limiting_kind_theorem1")

_NUMERIC = ("depth", "depth_theorem1", "sigma1", "margin")
_KINDS = ("limiting_kind", "limiting_kind_theorem1")
_ALIASES = {"first_puncture": "depth_theorem1"}

#: Field mappings for known output shapes (``--fields NAME``).
PRESETS: Dict[str, Dict[str, str]] = {
    # exactgrasp depth --json --drop-off SCENE: a stopped proof gives its bracket ("escape" has lower/upper)
    "exactgrasp": {"basket": "basket", "depth": "depth|escape", "depth_theorem1": "first_puncture",
                   "sigma1": "drop_off.sigma1", "margin": "drop_off.margin", "caged": "caged",
                   "limiting_kind": "escape.critical.*.kind"},
}


class ClaimKind(StrEnum):
    """What an answer says about a number."""

    APPROX = "approx"        # a value, right within the tolerance
    INTERVAL = "interval"    # an enclosure, right when it holds the exact value
    EXACT = "exact"          # an exact value, right only when equal
    INFINITE = "infinite"    # no escape


@dataclass(frozen=True)
class Claim:
    """One reported number: ``value`` (Rational or exact number), ``interval`` ``(lo, hi)`` or both."""

    kind: ClaimKind
    value: Any = None
    interval: Optional[Tuple[Any, Any]] = None
    text: str = ""


@dataclass(frozen=True)
class Answer:
    """A parsed answer: each quantity present maps to a bool, a :class:`Claim` or a tuple of kinds."""

    values: Dict[str, Any]
    caged: Optional[bool] = None
    raw: Any = None

    def get(self, name: str) -> Any:
        return self.values.get(name)


def _rational(x: Any, where: str) -> Any:
    import gmpy2

    from ..numbers.rational import parse_rational

    if isinstance(x, bool):
        raise MalformedAnswerError(f"{where}: expected a number, got a boolean", field=where)
    if isinstance(x, float):
        if x != x or x in (float("inf"), float("-inf")):
            raise MalformedAnswerError(f"{where}: not a finite number ({x!r})", field=where)
        return gmpy2.mpq(x)  # a double is exactly its binary value
    if isinstance(x, (int, Decimal, str)):
        try:
            return parse_rational(x)
        except ValueError as exc:
            raise MalformedAnswerError(f"{where}: {exc}", field=where) from None
    try:
        return parse_rational(x)
    except (ValueError, TypeError):
        raise MalformedAnswerError(f"{where}: expected a number, got {type(x).__name__}", field=where) from None


def _interval(pair: Any, where: str) -> Tuple[Any, Any]:
    if not isinstance(pair, (list, tuple)) or len(pair) != 2:
        raise MalformedAnswerError(f"{where}: an interval is [lo, hi]", field=where)
    lo, hi = _rational(pair[0], where + "[0]"), _rational(pair[1], where + "[1]")
    if lo > hi:
        raise MalformedAnswerError(f"{where}: interval with lo > hi", field=where)
    return lo, hi


def _claim(x: Any, where: str) -> Optional[Claim]:
    """A number in any of the documented forms (``None`` for absent)."""
    if x is None:
        return None
    if isinstance(x, str) and x.strip().lower() in ("inf", "+inf", "infinity", "+infinity"):
        return Claim(ClaimKind.INFINITE, text=x)
    if isinstance(x, (list, tuple)):
        return Claim(ClaimKind.INTERVAL, interval=_interval(x, where), text=json.dumps(x, default=str))
    if isinstance(x, Mapping):
        if x.get("exact") is not None:
            from ..numbers import number_from_json

            try:
                return Claim(ClaimKind.EXACT, value=number_from_json(str(x["exact"])), text=str(x["exact"]))
            except ValueError as exc:
                raise MalformedAnswerError(f"{where}.exact: {exc}", field=where) from None
        iv = None
        if x.get("interval") is not None:
            iv = _interval(x["interval"], where + ".interval")
        elif "lower" in x or "upper" in x:
            if x.get("lower") is None or x.get("upper") is None:
                return None  # a one-sided bound claims nothing checkable
            lo = _claim(x["lower"], where + ".lower")
            hi = _claim(x["upper"], where + ".upper")
            iv = (_point(lo), _point(hi))
            if iv[0] > iv[1]:
                raise MalformedAnswerError(f"{where}: lower > upper", field=where)
        val = None
        for key in ("value", "float", "decimal"):
            if x.get(key) is not None:
                val = _rational(x[key], f"{where}.{key}")
                break
        if val is None and iv is None:
            raise MalformedAnswerError(f"{where}: an object number needs 'value', 'interval' or 'exact'", field=where)
        if val is None:
            return Claim(ClaimKind.INTERVAL, interval=iv, text=json.dumps(x, default=str))
        return Claim(ClaimKind.APPROX, value=val, interval=iv, text=json.dumps(x, default=str))
    return Claim(ClaimKind.APPROX, value=_rational(x, where), text=str(x))


def _point(c: Optional[Claim]) -> Any:
    if c is None or c.kind == ClaimKind.INFINITE:
        raise MalformedAnswerError("an interval end must be a number", field="interval")
    if c.value is not None:
        return c.value
    return c.interval[0]


def _kinds(x: Any, where: str) -> Optional[Tuple[str, ...]]:
    if x is None:
        return None
    items = x if isinstance(x, (list, tuple)) else [x]
    if not items or not all(isinstance(k, str) for k in items):
        raise MalformedAnswerError(f"{where}: a kind is a string or a list of strings", field=where)
    return tuple(sorted({k.strip().lower() for k in items}))


_MISSING = object()


def _lookup(obj: Any, path: str) -> Any:
    """The value at a dotted path; ``*`` maps over a list; ``a|b`` is the first present alternative."""
    for alt in path.split("|"):
        v = _walk(obj, [p for p in alt.strip().split(".") if p])
        if v is not _MISSING and v is not None:
            return v
    return None


def _walk(obj: Any, parts: List[str]) -> Any:
    for i, p in enumerate(parts):
        if p == "*":
            if not isinstance(obj, list):
                return _MISSING
            vals = [_walk(o, parts[i + 1:]) for o in obj]
            vals = [v for v in vals if v is not _MISSING and v is not None]
            return vals or _MISSING
        if isinstance(obj, Mapping):
            if p not in obj:
                return _MISSING
            obj = obj[p]
        elif isinstance(obj, list) and p.lstrip("-").isdigit():
            k = int(p)
            if not -len(obj) <= k < len(obj):
                return _MISSING
            obj = obj[k]
        else:
            return _MISSING
    return obj


def parse_fields(items: List[str]) -> Dict[str, str]:
    """``["depth=result.h", ...]`` (``--field`` options) as a mapping; a preset name expands.

    Examples
    --------
    >>> parse_fields(["depth=result.escape.h", "sigma1=drop.s1"])
    {'depth': 'result.escape.h', 'sigma1': 'drop.s1'}
    >>> parse_fields(["exactgrasp"])["sigma1"]
    'drop_off.sigma1'
    """
    from ..errors import InvalidOptionError

    out: Dict[str, str] = {}
    for it in items:
        if "=" not in it:
            if it in PRESETS:
                out.update(PRESETS[it])
                continue
            raise InvalidOptionError(f"--field {it!r}: expected NAME=PATH or a preset ({', '.join(PRESETS)})",
                                     field="--field")
        name, path = (s.strip() for s in it.split("=", 1))
        name = _ALIASES.get(name, name)
        if name not in QUANTITIES and name != "caged":
            raise InvalidOptionError(f"--field {it!r}: unknown quantity {name!r} (one of {', '.join(QUANTITIES)}, caged)",
                                     field="--field")
        out[name] = path
    return out


def read_answer(obj: Any, fields: Optional[Mapping[str, str]] = None) -> Answer:
    """Parse an implementation's answer (a JSON text or an already decoded object).

    Raises :class:`~exactgrasp.errors.MalformedAnswerError` (``.field``) when the output is
    not JSON, not an object, or a present quantity is not in a documented form.

    Examples
    --------
    >>> a = read_answer('{"basket": true, "depth": 0.4142, "sigma1": [2.82, 2.83]}')
    >>> a.get("basket"), str(a.get("depth").kind), a.get("sigma1").interval
    (True, 'approx', (mpq(141,50), mpq(283,100)))
    >>> read_answer({"result": {"d": "1/3"}}, {"depth": "result.d"}).get("depth").value
    mpq(1,3)
    >>> read_answer("oops")
    Traceback (most recent call last):
    ...
    exactgrasp.errors.MalformedAnswerError: output: not JSON (Expecting value at line 1 column 1)
    """
    if isinstance(obj, (str, bytes)):
        try:
            obj = json.loads(obj, parse_float=Decimal)
        except ValueError as exc:
            msg = getattr(exc, "msg", str(exc))
            pos = f" at line {exc.lineno} column {exc.colno}" if hasattr(exc, "lineno") else ""
            raise MalformedAnswerError(f"output: not JSON ({msg}{pos})", field="output") from None
    if not isinstance(obj, Mapping):
        raise MalformedAnswerError(f"output: expected a JSON object, got {type(obj).__name__}", field="output")
    fields = dict(fields or {})
    values: Dict[str, Any] = {}
    for name in QUANTITIES:
        if name in fields:
            raw = _lookup(obj, fields[name])
        else:
            raw = obj.get(name)
            if raw is None:
                for alias, target in _ALIASES.items():
                    if target == name and obj.get(alias) is not None:
                        raw = obj[alias]
        if raw is None:
            continue
        if name == "basket":
            if not isinstance(raw, bool):
                raise MalformedAnswerError(f"basket: expected true or false, got {raw!r}", field="basket")
            values[name] = raw
        elif name in _NUMERIC:
            c = _claim(raw, name)
            if c is not None:
                values[name] = c
        else:
            values[name] = _kinds(raw, name)
    caged_raw = _lookup(obj, fields["caged"]) if "caged" in fields else obj.get("caged")
    if caged_raw is not None and not isinstance(caged_raw, bool):
        raise MalformedAnswerError(f"caged: expected true or false, got {caged_raw!r}", field="caged")
    return Answer(values=values, caged=caged_raw, raw=obj)
