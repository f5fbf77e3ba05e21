"""JSON reports of the planning results (:mod:`exactgrasp.planning`), in the tool-wide number convention."""
from __future__ import annotations

from typing import Any, Dict, Optional

from ..numbers import rational_to_text
from .report import features_json, num


def _opt(x: Any) -> Optional[Dict[str, Any]]:
    return None if x is None else num(x)


def _contacts(cs) -> Any:
    return [{"edge": int(e), "u": num(u)} for e, u in cs]


def grasp_json(g) -> Dict[str, Any]:
    """One :class:`~exactgrasp.planning.PlannedGrasp`."""
    chk = g.check
    return {
        "rotation_t": None if g.rotation is None else rational_to_text(g.rotation),
        "piece": g.piece,
        "features": features_json(g.features),
        "t": num(g.t),
        "contacts": _contacts(g.contacts),
        "points": [[num(x), num(y)] for x, y in g.points],
        "sigma_squared": num(g.sigma_squared),
        "sigma": _opt(g.sigma),
        "check": {"equilibrium": chk.get("equilibrium"), "basket": chk.get("basket"),
                  "lemma_II2": _opt(chk.get("lemma")),
                  "multipliers": [num(x) for x in chk.get("multipliers", ())],
                  **({"opening_exact": chk["opening_exact"]} if "opening_exact" in chk else {})},
        "exact_rational": g.exact_rational,
        # Every depth, bound, sigma1 and margin below is that of the evaluated rational stance.
        "numbers_at": "stance" if g.exact_rational else "evaluated",
        "evaluated": {"t": num(g.evaluated_t), "contacts": _contacts(g.evaluated_contacts),
                      "points": None if g.evaluated_points is None else
                      [[num(x), num(y)] for x, y in g.evaluated_points],
                      "sigma": num(g.evaluated_sigma),
                      "distance": _opt(g.evaluated_distance)},
        "fast_depth": _opt(g.fast_depth),
        "fast_depth_is": ("the contour search's value (the ranking value): not a certified bound of the escape "
                          "height; depth_bracket and depth_status say what is certified"),
        "depth": _opt(g.depth),
        "depth_bracket": None if g.depth_bracket is None else [num(g.depth_bracket[0]), _opt(g.depth_bracket[1])],
        "depth_status": str(g.depth_status),
        "proved_sides": g.proved_sides,
        "sigma1": _opt(g.sigma1),
        "margin": _opt(g.margin),
        "scene": g.scene,
        "notes": list(g.notes),
    }


def place_json(r) -> Dict[str, Any]:
    a, b = r.opening
    out: Dict[str, Any] = {"opening": [num(a), num(b)], "basket_pieces": r.basket_pieces, "mode": r.mode}
    if a == b:
        out["grasps"] = [grasp_json(g) for g in r.grasps]
    else:
        out["pieces"] = [{"piece": p.piece, "features": features_json(p.features), "t_from": num(p.t_from),
                          "t_to": num(p.t_to), "sigma_squared_from": num(p.sigma2_from),
                          "sigma_squared_to": num(p.sigma2_to), "contacts_from": _contacts(p.contacts_from),
                          "contacts_to": _contacts(p.contacts_to)} for p in r.pieces]
    out["seconds"] = round(r.seconds, 3)
    out["time_box"] = r.time_box
    out["notes"] = list(r.notes)
    return out


def select_json(r) -> Dict[str, Any]:
    return {
        "grasps": [grasp_json(g) for g in r.grasps],
        "search": r.search,
        "candidates": len(r.candidates),
        "pieces": r.pieces,
        "rotations_t": [None if t is None else rational_to_text(t) for t in r.rotations],
        "dropoffs": r.dropoffs,
        "certified": r.certified,
        "tolerance": rational_to_text(r.tolerance),
        "margin": None if r.margin is None else rational_to_text(r.margin),
        "seconds": round(r.seconds, 3),
        "mode": r.mode,
        "notes": list(r.notes),
        "candidate_list": [{"rotation_t": None if c.rotation is None else rational_to_text(c.rotation),
                            "piece": c.piece, "t": rational_to_text(c.t), "sigma_float": float(c.sigma_squared) ** 0.5,
                            "fast_depth_float": None if c.fast_depth is None else float(c.fast_depth),
                            "margin_float": None if c.margin is None else float(c.margin), "source": c.source,
                            "basket": c.basket} for c in r.candidates],
    }


def snap_json(r) -> Dict[str, Any]:
    return {
        "target": r.target,
        "tolerance": rational_to_text(r.tolerance),
        "piece": r.piece,
        "features": None if r.features is None else features_json(r.features),
        "moves": [{"finger": m.finger, "given": [rational_to_text(x) for x in m.given],
                   "to": [num(x) for x in m.point], "contact": {"edge": m.contact[0], "u": num(m.contact[1])},
                   "distance": num(m.distance)} for m in r.moves],
        "notes": list(r.notes),
    }
