"""Depth certificates: every claim of a depth result with its exact numbers.

A certificate lets a third party re-check a depth without trusting the
tracing code (see :mod:`exactgrasp.verify`).  Format ``exactgrasp-certificate/1``:

``scene``
    The validated scene in the public JSON format (exact strings).
``sigma0_squared``, ``h0``
    Exact rationals.
``stances``
    One entry per candidate stance, each with an ``id``, ``kind``
    (``edge-edge``, ``vertex-edge``, ``edge-vertex``, ``vertex-vertex``,
    ``degenerate``, ``single-finger-edge``, ``single-finger-vertex``), the
    features, both contacts as ``(edge, u)`` with exact ``u``, the part's
    rotation ``(cos, sin)``, the multipliers on the non-unit inward normals
    (two per vertex contact, in the order previous edge, next edge), and the
    centre-of-mass height.  Two-finger stances also carry the orientation
    parameter ``t`` and chart when they are roots of the contour quartic.
``depth``
    The exact depth, ``limiting`` the ids achieving the minimum and ``order``
    all ids sorted by height (ties grouped).

Exact numbers use the tool-wide text form: ``p/q`` or
``root([c0, ..., cn], [lo, hi])``.
"""
from __future__ import annotations

from typing import Any, Dict, List

from ..contact.exact import compare, to_algebraic
from ..numbers import Algebraic, Quadratic


def exact_text(x: Any) -> str:
    if isinstance(x, Quadratic):
        x = x.to_algebraic()
    if isinstance(x, Algebraic):
        return x.to_text()
    from ..numbers import rational_to_text

    return rational_to_text(x)


def _contact(e: int, u: Any, n: int) -> Dict[str, Any]:
    return {"edge": int(e) % n, "u": exact_text(u)}


def depth_certificate(scene, res) -> Dict[str, Any]:
    """Build the certificate of a :class:`~exactgrasp.basket.depth.DepthResult`."""
    from ..numbers import rational_to_text

    n = scene.polygon.n
    cert: Dict[str, Any] = {"format": "exactgrasp-certificate/1", "scene": scene.to_mapping()}
    if not res.basket:
        cert["basket"] = False
        cert["reason"] = res.reason
        return cert
    cert["basket"] = True
    cert["sigma0_squared"] = rational_to_text(scene.sigma0_squared)
    cert["h0"] = rational_to_text(res.h0)
    stances: List[Dict[str, Any]] = []
    ids = []
    for c in res.candidates:
        st = c.stance
        if c.source.startswith("contour"):
            pt = st.point
            d = {"id": f"contour{c.source[-1]}", "kind": st.kind, "role": st.role,
                 "features": [[k, int(i)] for k, i in st.features],
                 "finger1": _contact(*pt.f1, n), "finger2": _contact(*pt.f2, n),
                 "rotation": [exact_text(pt.c), exact_text(pt.s)],
                 "multipliers": [exact_text(x) for x in st.multipliers],
                 "height": exact_text(st.height)}
            if st.t is not None:
                d["t"] = exact_text(st.t)
                d["chart"] = st.chart
        else:
            d = {"id": f"finger{st.finger + 1}-{st.kind}-{st.feature}", "kind": f"single-finger-{st.kind}",
                 "finger": st.finger + 1, "features": [[st.kind, st.feature]],
                 "contact": {"edge": st.feature, "u": exact_text(st.u)},
                 "rotation": [exact_text(st.rotation[0]), exact_text(st.rotation[1])],
                 "height": exact_text(st.height)}
        stances.append(d)
        ids.append((d["id"], c.height))
    cert["stances"] = stances
    cert["depth"] = exact_text(res.depth) if res.depth is not None else None
    order = sorted(ids, key=lambda x: to_algebraic(x[1]))
    cert["order"] = [i for i, _ in order]
    cert["limiting"] = [i for i, h in ids if res.limiting and compare(h, res.limiting[0].height) == 0]
    return cert
