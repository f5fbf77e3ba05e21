"""exactgrasp as an oracle inside another project's tests: :class:`GraspOracle`.

``GraspOracle().check(answer, scene)`` compares an answer (a mapping in the conformance
schema, :mod:`exactgrasp.conform.schema`, or an object with attributes of those names) with
exactgrasp's exact answers for the scene and raises
:class:`~exactgrasp.errors.OracleDisagreementError` (an ``AssertionError``) naming every
disagreeing quantity.  Exact answers are taken from the bundled suite when the scene is a
suite case, else computed once per scene and kept for the oracle's lifetime.  The pytest
plugin (:mod:`exactgrasp.conform.pytest_plugin`) hands one out as the ``grasp_oracle``
fixture.
"""
from __future__ import annotations

import json
from typing import Any, Dict, Iterable, List, Mapping, Optional

from ..errors import OracleDisagreementError
from .compare import Outcome, Verdict, compare_answer
from .schema import QUANTITIES, read_answer
from .suites import Case, load_suite

__all__ = ["GraspOracle"]


class GraspOracle:
    """Check answers of another grasp planner against exactgrasp's exact ones.

    Parameters
    ----------
    tolerance : str or Rational
        A number is right within ``tolerance * max(1, |exact|)`` or when its stated interval
        holds the exact value (default ``"1e-6"``).
    fields : mapping
        Where each quantity is in the answer (see :func:`~exactgrasp.conform.schema.read_answer`).
    require : iterable of str
        Quantities the answer must report (a missing one fails instead of being skipped).
    budget_seconds : float
        Proof budget for scenes whose exact answers are computed.

    Examples
    --------
    >>> oracle = GraspOracle(require=["basket"])
    >>> diamond = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...            "fingers": [["1", "-1"], ["3", "-1"]]}
    >>> [str(o.verdict) for o in oracle.check({"basket": True, "depth": 0.41421356237}, diamond)][:2]
    ['agree', 'agree']
    >>> oracle.check({"basket": True, "depth": 0.5}, diamond)
    Traceback (most recent call last):
    ...
    exactgrasp.errors.OracleDisagreementError: scene 'scene': depth off (by 0.0858): exact 0.414213562373095048, got 0.5
    """

    def __init__(self, tolerance: Any = "1e-6", fields: Optional[Mapping[str, str]] = None,
                 require: Iterable[str] = (), budget_seconds: Optional[float] = None) -> None:
        from ..numbers import parse_rational

        self.tolerance = parse_rational(tolerance) if isinstance(tolerance, (str, int)) else tolerance
        self.fields = dict(fields or {})
        self.require = tuple(require)
        self.budget_seconds = budget_seconds
        self._cache: Dict[str, Dict[str, Any]] = {}

    def suite(self, name: str) -> List[Case]:
        """The cases of a suite (bundled ones carry their exact answers)."""
        return list(load_suite(name).cases)

    def exact(self, scene: Any) -> Dict[str, Any]:
        """The exact answers record for a scene (mapping, path, loaded Scene or suite :class:`Case`)."""
        if isinstance(scene, Case) and scene.exact is not None:
            return scene.exact
        from ..scene import Scene, load_scene
        from .exact import exact_answers

        data = scene.scene if isinstance(scene, Case) else scene
        sc = data if isinstance(data, Scene) else load_scene(data)
        key = json.dumps(sc.to_mapping() | {"name": ""}, sort_keys=True)
        if key not in self._cache:
            self._cache[key] = exact_answers(sc, budget_seconds=self.budget_seconds)
        return self._cache[key]

    def compare(self, answer: Any, scene: Any) -> List[Outcome]:
        """Every quantity's :class:`~exactgrasp.conform.compare.Outcome` (no exception)."""
        if not isinstance(answer, (Mapping, str, bytes)):
            answer = {q: getattr(answer, q) for q in QUANTITIES + ("caged",) if hasattr(answer, q)}
        out = compare_answer(self.exact(scene), read_answer(answer, self.fields), self.tolerance)
        return [Outcome(o.quantity, Verdict.WRONG, o.exact, detail="required but not reported")
                if (o.verdict == Verdict.SKIPPED and o.quantity in self.require) else o for o in out]

    def check(self, answer: Any, scene: Any) -> List[Outcome]:
        """Compare and raise :class:`~exactgrasp.errors.OracleDisagreementError` on any disagreement."""
        out = self.compare(answer, scene)
        bad = [o for o in out if o.disagrees]
        if bad:
            name = scene.id if isinstance(scene, Case) else (
                scene.get("name", "scene") if isinstance(scene, Mapping) else str(getattr(scene, "name", "") or scene))
            parts = []
            for o in bad:
                diff = f" (by {o.difference:.3g})" if o.difference is not None else ""
                sides = ", ".join(x for x in (f"exact {o.exact}" if o.exact else "", f"got {o.other}" if o.other else "")
                                  if x)
                parts.append(f"{o.quantity} {o.verdict}{diff}" + (f": {sides}" if sides else "")
                             + (f" ({o.detail})" if o.detail and o.verdict != Verdict.OFF else ""))
            raise OracleDisagreementError(f"scene {name!r}: " + "; ".join(parts), scene=name, outcomes=bad)
        return out
