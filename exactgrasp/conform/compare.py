"""Comparing another implementation's answer with the exact one, quantity by quantity.

Every decision here is exact: the other side's numbers are read as rationals (a double at
its binary value, a decimal text at its digits) and compared with exactgrasp's exact
algebraic values by :func:`exactgrasp.numbers.kernel.compare`; floats appear only in the
displayed differences.  A number is right when it lies within ``tolerance * max(1, |exact|)``
of the exact value (absolute below 1, relative above) *or* its stated interval holds the
exact value.  When the exact side only has a certified bracket ``lower < depth <= upper``
(the proof's budget stopped it), an answer inside the bracket is ``consistent (bracket)``,
never ``agree``.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Dict, List, Optional

from .exact import exact_value
from .schema import QUANTITIES, Answer, Claim, ClaimKind

__all__ = ["Verdict", "Outcome", "compare_answer", "DISAGREEING", "scene_outcomes"]


class Verdict(StrEnum):
    """The outcome of one comparison (or of one whole run of the other command)."""

    AGREE = "agree"
    CONSISTENT = "consistent (bracket)"
    OFF = "off"
    WRONG = "wrong verdict"
    SKIPPED = "skipped"          # the other implementation does not report this quantity
    NA = "n/a"                   # the quantity does not exist for this scene (not a basket...)
    CRASHED = "crashed"
    TIMED_OUT = "timed out"
    MALFORMED = "malformed"


#: The verdicts that make a run fail (exit 1).
DISAGREEING = frozenset({Verdict.OFF, Verdict.WRONG, Verdict.CRASHED, Verdict.TIMED_OUT, Verdict.MALFORMED})


@dataclass(frozen=True)
class Outcome:
    """One quantity of one scene: the verdict, both sides as text, the difference (display)."""

    quantity: str
    verdict: Verdict
    exact: str = ""
    other: str = ""
    difference: Optional[float] = None
    detail: str = ""

    @property
    def disagrees(self) -> bool:
        return self.verdict in DISAGREEING

    def to_json(self) -> Dict[str, Any]:
        return {"quantity": self.quantity, "verdict": str(self.verdict), "exact": self.exact, "other": self.other,
                "difference": self.difference, "detail": self.detail}


def _dec(rec: Optional[Dict[str, str]]) -> str:
    return rec["decimal"][:20] if rec else ""


def _within(x: Any, v: Any, tol: Any) -> bool:
    from ..numbers.kernel import compare

    scale = v if compare(v, 1) > 0 else (-v if compare(v, -1) < 0 else 1)
    w = tol * scale
    return compare(x, v - w) >= 0 and compare(x, v + w) <= 0


def _holds(iv, v: Any) -> bool:
    from ..numbers.kernel import compare

    return iv is not None and compare(iv[0], v) <= 0 <= compare(iv[1], v)


def _diff(c: Claim, v: Any) -> Optional[float]:
    try:
        fv = float(v)
        if c.value is not None:
            return float(c.value) - fv
        lo, hi = float(c.interval[0]), float(c.interval[1])
        return lo - fv if fv < lo else (hi - fv if fv > hi else 0.0)
    except (TypeError, ValueError, OverflowError):
        return None


def _number(name: str, c: Claim, rec: Optional[Dict[str, str]], tol: Any) -> "Outcome":
    """A claim against a proved exact value ``rec``."""
    from ..numbers.kernel import compare

    v = exact_value(rec)
    shown = _dec(rec)
    if c.kind == ClaimKind.INFINITE:
        return Outcome(name, Verdict.WRONG, shown, c.text, detail="claims no escape (caged); the exact value is finite")
    if c.kind == ClaimKind.EXACT:
        ok = compare(c.value, v) == 0
        return Outcome(name, Verdict.AGREE if ok else Verdict.OFF, shown, c.text[:40], None if ok else _diff(c, v),
                       "" if ok else "an exact claim that is not the exact value")
    ok = (c.value is not None and _within(c.value, v, tol)) or _holds(c.interval, v)
    if ok:
        return Outcome(name, Verdict.AGREE, shown, c.text[:40], _diff(c, v))
    why = "interval misses the exact value" if c.value is None else "outside the tolerance"
    return Outcome(name, Verdict.OFF, shown, c.text[:40], _diff(c, v), why)


def _bracket(name: str, c: Claim, dep: Dict[str, Any], tol: Any) -> "Outcome":
    """A claim against a certified bracket ``lower < depth <= upper`` (upper may be unknown)."""
    from ..numbers.kernel import compare

    lo = exact_value(dep["lower"])
    up = exact_value(dep["upper"]) if dep.get("upper") else None
    shown = f"({_dec(dep['lower'])[:12]}, {_dec(dep['upper'])[:12] if up is not None else 'inf'}]"
    if c.kind == ClaimKind.INFINITE:
        ok = up is None
        return Outcome(name, Verdict.CONSISTENT if ok else Verdict.WRONG, shown, c.text,
                       detail="" if ok else "claims no escape; an escape route is certified")
    if c.value is not None and c.kind != ClaimKind.INTERVAL:
        x = c.value
        ok = compare(x, lo - tol * (abs(lo) if compare(abs(lo), 1) > 0 else 1)) >= 0 and (
            up is None or compare(x, up + tol * (abs(up) if compare(abs(up), 1) > 0 else 1)) <= 0)
        if c.kind == ClaimKind.EXACT:
            ok = compare(x, lo) > 0 and (up is None or compare(x, up) <= 0)
    else:
        a, b = c.interval
        ok = compare(b, lo) > 0 and (up is None or compare(a, up) <= 0)
    if ok:
        return Outcome(name, Verdict.CONSISTENT, shown, c.text[:40],
                       detail="the exact side has only a certified bracket (the proof's budget stopped it)")
    ref = lo if compare(c.value if c.value is not None else c.interval[1], lo) <= 0 else up
    return Outcome(name, Verdict.OFF, shown, c.text[:40], _diff(c, ref), "outside the certified bracket")


def _kinds(name: str, got, want) -> "Outcome":
    shown = ",".join(want)
    ok = set(got) <= set(want)
    return Outcome(name, Verdict.AGREE if ok else Verdict.WRONG, shown, ",".join(got),
                   detail="" if ok else "a limiting kind that is not the exact one")


def compare_answer(exact: Dict[str, Any], answer: Answer, tolerance: Any) -> List[Outcome]:
    """One :class:`Outcome` per quantity of :data:`~exactgrasp.conform.schema.QUANTITIES`.

    Parameters
    ----------
    exact : dict
        The record of :func:`exactgrasp.conform.exact.exact_answers`.
    answer : Answer
        The other implementation's answer (:func:`exactgrasp.conform.schema.read_answer`).
    tolerance : Rational
        Absolute below 1, relative above.

    Examples
    --------
    >>> from exactgrasp.conform.exact import exact_answers
    >>> from exactgrasp.conform.schema import read_answer
    >>> from exactgrasp.numbers import Rational
    >>> ex = exact_answers({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                     "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> out = compare_answer(ex, read_answer({"basket": True, "depth": 0.4142, "sigma1": 2.9}), Rational(1, 10**6))
    >>> [(o.quantity, str(o.verdict)) for o in out][:4]
    [('basket', 'agree'), ('depth', 'off'), ('depth_theorem1', 'skipped'), ('sigma1', 'off')]
    """
    out: List[Outcome] = []
    eb = exact["basket"]
    ob = answer.get("basket")
    for name in QUANTITIES:
        got = answer.get(name)
        if name == "depth" and answer.caged:
            # "caged": true is the claim, whatever else the output holds for the depth
            got = Claim(ClaimKind.INFINITE, text="caged: true")
        if name == "basket":
            if got is None:
                out.append(Outcome(name, Verdict.SKIPPED, str(eb).lower()))
            else:
                ok = got == eb
                out.append(Outcome(name, Verdict.AGREE if ok else Verdict.WRONG, str(eb).lower(), str(got).lower(),
                                   detail="" if ok else f"exact: {exact['stability']} ({exact['reason']})"))
            continue
        if got is None:
            out.append(Outcome(name, Verdict.SKIPPED if (eb or ob) else Verdict.NA))
            continue
        if not eb:
            # A value for a grasp that is not a basket is itself a wrong verdict, unless the other
            # side also said "not a basket" (then the extra number is ignored).
            if ob is False:
                out.append(Outcome(name, Verdict.NA))
            else:
                out.append(Outcome(name, Verdict.WRONG, "none (not a basket)", getattr(got, "text", str(got))[:40],
                                   detail=f"a value for a grasp that is not a basket ({exact['stability']})"))
            continue
        if ob is False:
            out.append(Outcome(name, Verdict.NA, detail="the other side says it is not a basket"))
            continue
        if name in ("limiting_kind", "limiting_kind_theorem1"):
            want = exact.get(name)
            out.append(_kinds(name, got, want) if want else Outcome(name, Verdict.NA, detail="no exact limiting kind"))
            continue
        if name == "depth":
            dep = exact["depth"]
            st = dep["status"]
            if st == "proved":
                out.append(_number(name, got, dep["value"], tolerance))
            elif st == "caged":
                ok = got.kind == ClaimKind.INFINITE
                out.append(Outcome(name, Verdict.AGREE if ok else Verdict.WRONG, "inf (caged)", got.text[:40],
                                   detail="" if ok else "the part is caged (proved): the depth is infinite"))
            elif st == "bracket":
                out.append(_bracket(name, got, dep, tolerance))
            else:
                out.append(Outcome(name, Verdict.NA, detail="the exact depth is not determined"))
            continue
        rec = exact.get(name)
        if rec is None:
            out.append(Outcome(name, Verdict.NA, detail="not determined on the exact side"))
            continue
        out.append(_number(name, got, rec, tolerance))
    return out


def scene_outcomes(verdict: Verdict, detail: str) -> List[Outcome]:
    """The outcomes of a run that produced no answer (crash, timeout, malformed): one per quantity."""
    return [Outcome(name, verdict, detail=detail) for name in QUANTITIES]
