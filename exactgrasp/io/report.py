"""JSON reports of exactgrasp results in the tool-wide number convention.

Every number is ``{"exact": ..., "decimal": ..., "float": ...}``
(:func:`exactgrasp.numbers.number_to_json`): ``exact`` is ``p/q`` for a
rational and ``root([c0, ..., cn], [lo, hi])`` for an irrational algebraic
number (integer coefficients low to high degree, rational isolating interval).
"""
from __future__ import annotations

import math
from typing import Any, Dict, List

from ..numbers.kernel import to_algebraic
from ..contact.space import arclength_decimal, perimeter_decimal
from ..numbers import Algebraic, Quadratic, number_to_json
from ..numbers.doubles import double_above, double_below, to_double


def num(x: Any) -> Dict[str, Any]:
    """A number in the tool-wide convention.

    A ball from ``auto`` mode is written by its exact value; a ``float``-mode
    ball has ``"exact": null`` and its certified enclosure ``"interval"``: the
    ball's exact rational ends rounded *outward* to doubles (the lower end down,
    the upper end up, :func:`~exactgrasp.numbers.doubles.double_below` /
    :func:`~exactgrasp.numbers.doubles.double_above`), so the written interval
    contains the exact value; an end beyond the range of doubles is ``null``
    (unbounded on that side), as is ``"float"`` there.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> from exactgrasp.numbers.ball import Ball
    >>> out = num(Ball.float(Rational(1, 10)))
    >>> lo, hi = out["interval"]
    >>> Rational(lo) <= Rational(1, 10) <= Rational(hi), out["exact"]
    (True, None)
    """
    from ..numbers.ball import Ball

    if isinstance(x, Ball):
        if not x.has_exact:
            lo, hi = x.bounds()
            return {"exact": None, "decimal": x.to_decimal(16), "float": _finite(to_double((lo + hi) / 2)),
                    "interval": [_finite(double_below(lo)), _finite(double_above(hi))]}
        x = x.exact()
    if isinstance(x, Quadratic) and not x.is_rational:
        x = x.to_algebraic()
    return number_to_json(x)


def _finite(f: float):
    """A double for JSON, which has no infinities: ``None`` beyond the range of doubles."""
    return f if math.isfinite(f) else None


def features_json(feats) -> List[List[Any]]:
    return [[kind, int(idx)] for kind, idx in feats]


def contact_json(polygon, edge: int, u: Any) -> Dict[str, Any]:
    n = polygon.n
    e = edge % n
    if _is_one(u):
        e, u = (e + 1) % n, 0
    out = {"edge": e, "u": num(u), "s": arclength_decimal(polygon, e, u, 20)}
    if _is_zero(u):
        out["vertex"] = e
    return out


def _is_zero(u):
    try:
        return u == 0
    except Exception:  # noqa: BLE001 - exotic types compare via algebraic
        return to_algebraic(u).sign() == 0


def _is_one(u):
    try:
        return u == 1
    except Exception:  # noqa: BLE001
        return to_algebraic(u) == 1


def scene_summary(scene) -> Dict[str, Any]:
    """What ``exactgrasp check`` prints."""
    P = scene.polygon
    out: Dict[str, Any] = {
        "vertices": P.n,
        "orientation": "counter-clockwise",
        "convex": P.is_convex,
        "area": num(P.area),
        "centroid": [num(v) for v in P.centroid],
        "center_of_mass": [num(v) for v in scene.center_of_mass],
        "perimeter": perimeter_decimal(P, 30),
        "notes": list(scene.notes),
    }
    if scene.fingers is not None:
        out["fingers"] = [dict(contact_json(P, c.edge, c.u), point=[num(v) for v in p])
                          for c, p in zip(scene.fingers, scene.finger_points)]
        out["sigma0"] = num(Algebraic.sqrt(scene.sigma0_squared))
        out["sigma0_squared"] = num(scene.sigma0_squared)
    r1, r2 = scene.finger_radius
    if r1 != 0 or r2 != 0:
        from ..api import problem_of
        from ..fingers import report_for

        red = problem_of(scene)
        out["finger_radius"] = num(r1) if r1 == r2 else [num(r1), num(r2)]
        out["disc_centers"] = [[num(v) for v in p] for p in red.finger_points]
        out["sigma0"] = num(Algebraic.sqrt(red.sigma0_squared))
        out["sigma0_squared"] = num(red.sigma0_squared)
        out.update(reduction_json(report_for(red, None, None)))
        out["notes"].append("disc fingers: sigma0 is the distance of the disc centres used (within eta of exact)")
    return out


def grasp_json(g) -> Dict[str, Any]:
    out = {"equilibrium": g.equilibrium, "basket": g.basket, "stability": g.stability, "kind": g.kind,
           "features": features_json(g.features), "reason": g.reason}
    if g.multipliers is not None:
        out["multipliers"] = [num(x) for x in g.multipliers]
    if g.net_wrench is not None:
        out["net_wrench"] = [num(x) for x in g.net_wrench]
    if g.lemma_value is not None:
        out["lemma_II2"] = num(g.lemma_value)
    return out


def layout_json(L, grasp=None) -> Dict[str, Any]:
    P = L.polygons
    stances = []
    for p in L.pieces:
        d = {"kind": p.kind, "features": features_json(p.features),
             "from": _pair(P, p.start), "to": _pair(P, p.end), "stability": p.stability}
        if p.multipliers:
            d["multipliers"] = [num(x) for x in p.multipliers]
        if p.region:
            d["region_u"] = [[num(a), num(b)] for a, b in p.region]
        stances.append(d)
    out: Dict[str, Any] = {"stances": stances, "counts": _counts(L)}
    if grasp is not None:
        out["grasp"] = grasp
    out.update(reduction_json(L.reduction))
    return out


def _counts(L) -> Dict[str, int]:
    c: Dict[str, int] = {}
    for p in L.pieces:
        c[p.stability] = c.get(p.stability, 0) + 1
    return c


def _pair(polys, pos) -> Dict[str, Any]:
    """Both contacts; finger ``i``'s arclength is on its own polygon ``polys[i]``."""
    return {"finger1": contact_json(polys[0], *pos[0]), "finger2": contact_json(polys[1], *pos[1])}


def stance_json(tracer, st) -> Dict[str, Any]:
    """A contour stance (two-finger) as JSON."""
    pt = st.point
    out = {"kind": st.kind, "features": features_json(st.features), "role": st.role,
           "height": num(st.height),
           "finger1": contact_json(tracer.P, *pt.f1), "finger2": contact_json(tracer.P2, *pt.f2),
           "rotation": {"cos": num(pt.c), "sin": num(pt.s), "degrees": _deg(pt)},
           "multipliers": [num(x) for x in st.multipliers]}
    if st.t is not None:
        out["t"] = num(st.t)
        out["chart"] = st.chart
    return out


def single_json(st, swept: bool, h0) -> Dict[str, Any]:
    return {"kind": f"single-finger-{st.kind}", "finger": st.finger + 1,
            "features": [[st.kind, st.feature]], "u": num(st.u), "height": num(st.height),
            "rotation": {"cos": num(st.rotation[0]), "sin": num(st.rotation[1]),
                         "degrees": _deg_cs(*st.rotation)},
            "cm_above_contact": st.cm_above,
            # Only swept stances are tested for the other finger (the test is O(n)).
            "other_finger_free": st.free if swept else None, "swept": swept,
            "counted": bool(swept and st.free and to_algebraic(st.height) > to_algebraic(h0))}


def _deg(pt) -> float:
    return _deg_cs(pt.c, pt.s)


def _deg_cs(c, s) -> float:
    return math.degrees(math.atan2(float(s), float(c)))


def reduction_json(report) -> Dict[str, Any]:
    """How the front door reduced the fingers (a result's ``reduction``), or ``{}`` for point fingers.

    Each finger shape's report writes its own block (``report.json_key``: ``"disc"`` for
    :mod:`exactgrasp.fingers.disc`) with this module's number convention.
    """
    if report is None:
        return {}
    return {report.json_key: report.to_json(num)}


def depth_json(res) -> Dict[str, Any]:
    if not res.basket:
        return dict({"basket": False, "reason": res.reason, "grasp": grasp_json(res.grasp)}, **reduction_json(res.reduction))
    tracer = res.tracer
    out: Dict[str, Any] = {"basket": True, "sigma0": num(res.sigma0), "h0": num(res.h0)}
    out["depth"] = num(res.depth) if res.depth is not None else None
    lim = []
    for c in res.limiting:
        lim.append(_candidate_json(tracer, c, res.h0))
    out["limiting"] = lim[0] if len(lim) == 1 else (lim[0] if lim else None)
    if len(lim) > 1:
        out["ties"] = lim
    out["contour"] = []
    for tr in res.traces:
        d = {"direction": tr.label, "closed": tr.closed, "segments": len(tr.segments),
             "stop": stance_json(tracer, tr.stop) if tr.stop is not None else None,
             "passed": [dict(stance_json(tracer, s), feasible=s.feasible) for s in tr.passed]}
        out["contour"].append(d)
    out["stances"] = [_candidate_json(tracer, c, res.h0) for c in res.candidates]
    out["single_finger"] = [single_json(st, sw, res.h0) for st, sw in res.single]
    out["first_puncture"] = num(res.first_puncture) if res.first_puncture is not None else None
    out["path"] = [stance_json(tracer, st) if hasattr(st, "point") else single_json(st, True, res.h0)
                   for st in res.path]
    # The contour search's own answer (exactgrasp/basket/depth.py): escape_certified true --
    # the part provably slides off level past the limiting exit; false -- its depth is a
    # lower bound of that exit, with the lowest certified route as an upper bound when one
    # was found; null -- not checked (a single-finger exit, float mode).
    out["fast"] = {"depth": num(res.fast_depth) if res.fast_depth is not None else None,
                   "escape_certified": res.escape_certified,
                   "depth_upper_bound": num(res.depth_upper_bound) if res.depth_upper_bound is not None else None}
    out["caged"] = res.caged
    out["escape"] = escape_json(res.escape, res.h0, (tracer.P, tracer.P2))
    out["grasp"] = grasp_json(res.grasp)
    out["notes"] = list(res.notes)
    out.update(reduction_json(res.reduction))
    return out


def escape_json(proof, h0, polygons) -> Any:
    """The proved escape (:class:`~exactgrasp.basket.proved.EscapeProof`), heights relative to the grasp.

    ``null`` when no proof was run (``fast``).  ``lower``/``upper`` are the certified bracket
    ``lower < depth <= upper`` (rationals; ``upper`` null when no escape route was certified);
    ``critical`` the critical point(s) at the proved depth.
    """
    if proof is None:
        return None

    def rel(x):
        return num(x - h0) if x is not None else None

    return {"certified": proof.certified, "caged": proof.caged,
            "depth": num(proof.depth) if proof.depth is not None else None,
            "lower": rel(proof.lower), "upper": rel(proof.upper),
            "critical": [critical_json(c, h0, polygons) for c in proof.critical],
            "candidates": proof.candidates, "boxes": proof.boxes, "seconds": round(proof.seconds, 3),
            "budget": proof.budget, "notes": list(proof.notes)}


def critical_json(c, h0, polygons) -> Dict[str, Any]:
    """A critical point of the height (:class:`~exactgrasp.basket.critical.Critical`)."""
    co, si = c.rotation
    out: Dict[str, Any] = {"kind": str(c.kind), "relative_height": num(to_algebraic(c.height) - h0),
                           "rotation": {"cos": num(co), "sin": num(si), "degrees": _deg_cs(co, si)}}
    for i, (feat, contact) in enumerate(zip(c.features, c.contacts), start=1):
        if contact is None:
            out[f"finger{i}"] = None
            continue
        d = contact_json(polygons[i - 1], *contact)
        d["feature"] = [feat[0], int(feat[1])]
        out[f"finger{i}"] = d
    return out


def dropoff_json(res) -> Dict[str, Any]:
    """Drop-off result in the tool-wide number convention."""
    if not res.basket:
        return dict({"basket": False, "reason": res.reason, "grasp": grasp_json(res.grasp)}, **reduction_json(res.reduction))
    out: Dict[str, Any] = {"basket": True, "sigma0": num(res.sigma0),
                           "sigma1": num(res.sigma1) if res.sigma1 is not None else None,
                           "margin": num(res.margin) if res.margin is not None else None,
                           "notes": list(res.notes)}
    sads = []
    for sd in res.saddles:
        d = {"kind": sd.kind, "features": features_json(sd.features), "sigma_squared": num(sd.sigma2),
             "reached_at_squared": num(sd.reached_at) if sd.reached_at is not None else None,
             "finger1": contact_json(res.polygon, *sd.contacts[0]),
             "finger2": contact_json(res.polygon2 or res.polygon, *sd.contacts[1])}
        if sd.segment is not None:
            d["parallel_segment_u"] = [[num(a), num(b)] for a, b in sd.segment]
        sads.append(d)
    out["saddles"] = sads
    out["saddle"] = sads[0] if sads else None
    if res.pose is not None:
        c, s = res.pose["rotation"]
        out["pose"] = {"rotation": {"cos": num(c), "sin": num(s), "degrees": _deg_cs(c, s)},
                       "note": "part orientation relative to the grasp pose when it slips between the fingers, "
                               "which keep their line and are sigma1 apart"}
    out.update(reduction_json(res.reduction))
    return out


def _candidate_json(tracer, c, h0) -> Dict[str, Any]:
    if c.source.is_contour:
        d = stance_json(tracer, c.stance)
        d["source"] = f"two-finger stance, contour direction {c.source.direction}"
    else:
        d = single_json(c.stance, True, h0)
        d["source"] = f"single-finger stance of finger {c.source.finger}"
    d["relative_height"] = num(to_algebraic(c.height) - h0)
    return d
