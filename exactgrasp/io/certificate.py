"""Depth certificates: every claim of a depth result with its exact numbers.

A certificate lets a third party re-check a depth without trusting the
tracing code (see :mod:`exactgrasp.verify`).  Format ``exactgrasp-certificate/1``
(both fingers touch one polygon) or ``exactgrasp-certificate/2`` (each finger
touches its own polygon, see *Two polygons* below):

``scene``
    The validated scene in the public JSON format (exact strings).  For disc
    fingers it is the reduced point-finger scene (:func:`exactgrasp.fingers.reduce`):
    ``vertices`` is the c-obstacle polygon and the fingers are the disc centres.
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
``first_puncture``
    Theorem 1's value: ``min`` over the basket's exits (the ``stances`` whose
    ``exit_of`` is ``"basket"``) of the height, minus ``h0``.
``path``
    The best escape route: ids of the stances passed in order -- the barriers
    crossed, the baskets between them and the final exit (a barrier, a
    single-finger saddle, or a ``leave`` point: a contour minimum that no
    compressive forces hold, marked ``"feasible": false``); its highest
    stance is ``limiting``.
``depth``
    The exact escape depth ``height(limiting) - h0``; ``order`` lists all ids
    sorted by height (ties grouped in sub-lists).
``trace``
    For each direction, the sigma0-contour from the grasp to its first barrier
    (``exit``): segments with their rectangle ``[j, k]``, ``kind`` (``arc`` with
    ``chart`` and the ``t`` range, or ``line``) and exact end points (contacts
    and rotation), so the claim "the barrier is the first equilibrium met" can
    be re-checked.
``drop_off`` (optional)
    ``sigma1_squared``, the saddle(s) as contacts ``(edge, u)`` and ``margin``.

Rotations are ``(cos, sin)`` of the part's orientation relative to the grasp
pose; a two-finger stance that is a root of the contour quartic also carries
``t`` and ``chart`` with ``R = rot(chart * 90 deg) rot(2 atan t)``.  Every
contour stance says whether compressive multipliers hold it (``feasible``).
Exact numbers use the tool-wide text form: ``p/q`` or
``root([c0, ..., cn], [lo, hi])``.

Two polygons (``exactgrasp-certificate/2``)
    Disc fingers of unequal radii reduce to point fingers on *different*
    polygons ``P1`` (finger 1) and ``P2`` (finger 2), see
    :attr:`exactgrasp.scene.Scene.polygons`.  The certificate then has the
    format ``exactgrasp-certificate/2`` and ``scene`` carries one extra key,
    ``finger2_vertices``: ``P2``'s vertices as exact strings, in normal form
    (counter-clockwise, as validation leaves them), beside ``vertices``
    (``P1``).  Both fingers are ``{"edge": j, "u": t}`` contacts,
    ``fingers[0]`` on ``P1`` and ``fingers[1]`` on ``P2``.  Every other entry
    keeps its meaning, with each finger's data read on its own polygon:
    ``finger1`` contacts, finger-1 single-finger stances and a trace
    rectangle's ``j`` on ``P1``; ``finger2`` contacts, finger-2 single-finger
    stances and a trace rectangle's ``k`` on ``P2``; a drop-off saddle's first
    feature and contact on ``P1``, its second on ``P2``.  A single-finger
    stance's other finger must be clear of the *other* polygon.  The version
    differs from ``/1`` so that a reader that knows only one polygon rejects
    the certificate instead of reading finger 2's indices on ``P1`` (and
    ``load_scene`` rejects ``finger2_vertices`` as an unknown key for the same
    reason).  With one polygon (point fingers, or equal radii) the certificate
    is ``/1`` and has no ``finger2_vertices``: those certificates are exactly
    as before.
"""
from __future__ import annotations

from typing import Any, Dict, List, Optional

from ..numbers.kernel import compare, to_algebraic
from ..numbers import Algebraic, Quadratic


def exact_text(x: Any) -> str:
    if isinstance(x, Quadratic):
        x = x.to_algebraic()
    if isinstance(x, Algebraic):
        return x.to_text()
    from ..numbers import rational_to_text

    return rational_to_text(x)


def _contact(e: int, u: Any, n: int) -> Dict[str, Any]:
    if not isinstance(u, (Algebraic, Quadratic)) and u == 1:
        e, u = e + 1, 0
    return {"edge": int(e) % n, "u": exact_text(u)}


def _contour_stance(sid: str, st, n1: int, n2: int) -> Dict[str, Any]:
    pt = st.point
    d = {"id": sid, "kind": st.kind, "role": st.role,
         "features": [[k, int(i)] for k, i in st.features],
         "finger1": _contact(*pt.f1, n1), "finger2": _contact(*pt.f2, n2),
         "rotation": [exact_text(pt.c), exact_text(pt.s)],
         "multipliers": [exact_text(x) for x in st.multipliers],
         "height": exact_text(st.height), "feasible": bool(st.feasible)}
    if st.t is not None:
        d["t"] = exact_text(st.t)
        d["chart"] = st.chart
    return d


def _point_entry(pt, n1: int, n2: Optional[int] = None) -> Dict[str, Any]:
    # n2 defaults to n1: one polygon for both fingers (the call of format /1).
    n2 = n1 if n2 is None else n2
    return {"finger1": _contact(*pt.f1, n1), "finger2": _contact(*pt.f2, n2),
            "rotation": [exact_text(pt.c), exact_text(pt.s)]}


def _trace_entry(tr, n1: int, n2: int, by_obj) -> Dict[str, Any]:
    """The contour walked from the grasp to one of its exits, segment by segment."""
    segs = []
    for seg in tr.segments:
        d = {"rect": [seg.j % n1, seg.k % n2], "kind": seg.kind, "start": _point_entry(seg.start, n1, n2),
             "end": _point_entry(seg.end, n1, n2)}
        if seg.kind == "arc":
            d["chart"] = seg.chart
            d["t"] = [exact_text(seg.t_start), exact_text(seg.t_end)]
        segs.append(d)
    return {"direction": tr.label, "closed": tr.closed,
            "exit": by_obj.get(id(tr.stop)) if tr.stop is not None else None, "segments": segs}


def _saddle_entry(sd, n1: int, n2: int) -> Dict[str, Any]:
    d = {"kind": sd.kind, "features": [[k, int(i)] for k, i in sd.features],
         "finger1": _contact(*sd.contacts[0], n1), "finger2": _contact(*sd.contacts[1], n2)}
    if sd.reached_at is not None:
        # Met by the flooded region only above its own value (after a merge).
        d["sigma_squared"] = exact_text(sd.sigma2)
    if sd.segment is not None:
        # Parallel-edge saddle: the segment of antipodal grasps, as (u1, u2) on the feature edges.
        d["segment"] = [[exact_text(a), exact_text(b)] for a, b in sd.segment]
    return d


def _critical_entry(c, n1: int, n2: int) -> Dict[str, Any]:
    """A critical point of the height (:class:`~exactgrasp.basket.critical.Critical`)."""
    d: Dict[str, Any] = {"kind": str(c.kind), "height": exact_text(c.height),
                         "rotation": [exact_text(c.rotation[0]), exact_text(c.rotation[1])]}
    for i, (contact, n) in enumerate(zip(c.contacts, (n1, n2)), start=1):
        d[f"finger{i}"] = _contact(contact[0], contact[1], n) if contact is not None else None
    return d


def problem_mapping(problem) -> Dict[str, Any]:
    """A point-finger problem in the public scene format (exact strings): finger 1's polygon as
    ``vertices``, the contacts as ``{"edge", "u"}`` on their own polygons.

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["0", "3"]], "fingers": [["1", "0"], ["0", "1"]]})
    >>> problem_mapping(problem_of(s))["fingers"]
    [{'edge': 0, 'u': '1/4'}, {'edge': 2, 'u': '2/3'}]
    """
    from ..numbers import rational_to_text

    P = problem.polygon
    out: Dict[str, Any] = {
        "vertices": [[rational_to_text(x), rational_to_text(y)] for x, y in P.vertices],
        "center_of_mass": [rational_to_text(v) for v in problem.center_of_mass],
    }
    if problem.contacts is not None:
        out["fingers"] = [{"edge": c.edge, "u": rational_to_text(c.u)} for c in problem.contacts]
    if problem.name:
        out["name"] = problem.name
    return out


def depth_certificate(scene, res, dropoff=None) -> Dict[str, Any]:
    """Build the certificate of a :class:`~exactgrasp.basket.depth.DepthResult`.

    Parameters
    ----------
    scene : Scene
        The scene ``res`` (and ``dropoff``) were computed for; disc fingers are
        reduced to point fingers here, as the engine does.
    res : DepthResult
        Exact (an ``auto``-mode result must be exactified first).
    dropoff : DropOffResult, optional
        Adds the ``drop_off`` entry.

    Returns
    -------
    dict
        JSON-ready, format ``exactgrasp-certificate/1``, or ``/2`` when the two
        fingers touch different polygons (unequal disc radii; see the module
        docstring).

    Examples
    --------
    >>> from exactgrasp import load_scene, depth
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> c = depth_certificate(s, depth(s))
    >>> c["depth"], c["limiting"][:1]
    ('root([-1, 2, 1], [2/5, 3/7])', ['contour-'])

    Discs of unequal radii: finger 2's polygon is stated beside finger 1's.

    >>> u = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]], "finger_radius": ["1/4", "1/8"]})
    >>> c = depth_certificate(u, depth(u, fast=True))
    >>> c["format"], len(c["scene"]["finger2_vertices"]) > 4
    ('exactgrasp-certificate/2', True)

    With the proved escape (the default) the format is ``/3`` and the box evidence is in
    ``escape``:

    >>> c = depth_certificate(s, depth(s))
    >>> c["format"], c["escape"]["method"], c["depth"] == c["fast_depth"]
    ('exactgrasp-certificate/3', 'boxes/1', True)
    """
    from ..api import problem_of

    problem = problem_of(scene)  # disc fingers: the certificate is of the point-finger problem on P
    P1, P2 = problem.polygons
    n, n2 = P1.n, P2.n
    proved = getattr(res, "escape", None) is not None
    one = P2 is P1 or P2.vertices == P1.vertices
    # One polygon: format /1, byte for byte what it was before there were two.
    fmt = "exactgrasp-certificate/3" if proved else "exactgrasp-certificate/1" if one else "exactgrasp-certificate/2"
    cert = _certificate_head(problem, fmt, res, res.h0)
    if not res.basket:
        return cert
    stances: List[Dict[str, Any]] = []
    ids = []
    by_obj = {}
    for c in res.candidates:
        st = c.stance
        if c.source.is_contour:
            d = _contour_stance(str(c.source), st, n, n2)
        else:
            d = {"id": f"finger{st.finger + 1}-{st.kind}-{st.feature}", "kind": f"single-finger-{st.kind}",
                 "finger": st.finger + 1, "features": [[st.kind, st.feature]],
                 "contact": {"edge": st.feature, "u": exact_text(st.u)},
                 "rotation": [exact_text(st.rotation[0]), exact_text(st.rotation[1])],
                 "height": exact_text(st.height)}
        d["exit_of"] = "basket"
        stances.append(d)
        ids.append((d["id"], c.height))
        by_obj[id(st)] = d["id"]
    def single_entry(sid, st):
        return {"id": sid, "kind": f"single-finger-{st.kind}", "finger": st.finger + 1,
                "features": [[st.kind, st.feature]], "contact": {"edge": st.feature, "u": exact_text(st.u)},
                "rotation": [exact_text(st.rotation[0]), exact_text(st.rotation[1])],
                "height": exact_text(st.height)}

    path = []
    for st in res.path:
        if id(st) in by_obj:
            path.append(by_obj[id(st)])
            continue
        if not hasattr(st, "point"):
            sid = f"barrier{len(stances)}"
            d = single_entry(sid, st)
        elif st.is_basket:
            sid = f"basket{len(stances)}"
            d = _contour_stance(sid, st, n, n2)
        elif st.feasible:
            sid = f"barrier{len(stances)}"
            d = _contour_stance(sid, st, n, n2)
        else:
            # Where the part leaves the two-finger stratum (no compressive forces hold it).
            sid = f"leave{len(stances)}"
            d = _contour_stance(sid, st, n, n2)
            d["feasible"] = False
        d["exit_of"] = "path"
        stances.append(d)
        by_obj[id(st)] = sid
        path.append(sid)
        ids.append((sid, st.height))
    for c in res.limiting:
        if id(c.stance) not in by_obj:
            sid = f"barrier{len(stances)}"
            d = _contour_stance(sid, c.stance, n, n2) if c.source.is_contour else single_entry(sid, c.stance)
            d["exit_of"] = "path"
            stances.append(d)
            by_obj[id(c.stance)] = sid
            ids.append((sid, c.height))
    cert["stances"] = stances
    cert["first_puncture"] = exact_text(res.first_puncture) if res.first_puncture is not None else None
    if proved:
        cert["fast_depth"] = exact_text(res.fast_depth) if res.fast_depth is not None else None
        cert["depth"] = exact_text(res.depth) if res.depth is not None else None
        cert["caged"] = bool(res.caged)
        cert["critical"] = [_critical_entry(c, n, n2) for c in (res.escape.critical if res.depth is not None else [])]
    else:
        cert["depth"] = exact_text(res.fast_depth) if res.fast_depth is not None else None
    cert["limiting"] = [by_obj[id(c.stance)] for c in res.limiting]
    cert["path"] = path
    order: List[Any] = []
    for sid, h in sorted(ids, key=lambda x: to_algebraic(x[1])):
        if order and compare(h, order[-1][1]) == 0:
            order[-1][0].append(sid)
        else:
            order.append(([sid], h))
    cert["order"] = [group for group, _ in order]
    cert["trace"] = [_trace_entry(tr, n, n2, by_obj) for tr in res.traces]
    if proved:
        esc = res.escape
        # Nothing proved (the budget ran out before even a lower bound): no escape entry.
        cert["escape"] = (escape_certificate_block(problem, esc)
                          if esc.certified or esc.caged or esc.lower is not None else None)
    if dropoff is not None:
        _dropoff_entries(cert, problem, dropoff)
    return cert


def escape_certificate_block(problem, proof) -> Dict[str, Any]:
    """The ``escape`` entry of a format-/3 certificate (:mod:`exactgrasp.verify.escape`).

    The k-d tree is written in preorder as 2-bit codes (``0`` leaf, ``1``/``2``/``3``: halve
    ``cx``/``cy``/``t``), pruned to the subtrees that hold a box the proof uses -- the lower
    bound's region, the leaves touching it, the upper bound's chain -- so that everything else
    is one leaf each; ``region`` is a bit mask over the written leaves, ``chain`` their
    ordinals.
    """
    from ..basket.boxes import ROOTS
    from ..numbers import rational_to_text

    tree = proof.tree
    region = set(int(i) for i in proof.region)
    kept = region | _neighbours(tree, region) | set(int(i) for i in proof.chain)
    codes, ordinal, mask = _pruned_preorder(tree, [ROOTS[0], ROOTS[1]], kept, region)

    d = tree.domain
    out: Dict[str, Any] = {
        "method": "boxes/1",
        "domain": {"x0": rational_to_text(d.x0), "y0": rational_to_text(d.y0), "size": rational_to_text(d.size)},
        "nodes": len(codes),
        "tree": _pack(codes, 2),
        "region": _pack(mask, 1),
        "caged": bool(proof.caged),
        "lower": rational_to_text(proof.lower) if not proof.caged else None,
    }
    if not proof.caged and not proof.certified:
        # A budget stopped the proof: the lower bound (if any) is the claim, no upper one.
        out["upper"] = None
    elif not proof.caged:
        lift = proof.lift
        out["upper"] = rational_to_text(proof.upper)
        out["lift"] = {"dc": [rational_to_text(lift.dc[0]), rational_to_text(lift.dc[1])],
                       "dt": rational_to_text(lift.dt), "length": rational_to_text(lift.length)}
        out["chain"] = [ordinal[int(i)] for i in proof.chain]
    else:
        out["upper"] = None
    return out


def passage_certificate_block(problem, proof) -> Optional[Dict[str, Any]]:
    """The ``passage`` entry: the box proof of the drop-off opening (:mod:`exactgrasp.verify.passage`).

    ``proof`` is a :class:`~exactgrasp.basket.proved_dropoff.PassageProof` that still holds its
    box tree.  The 4-D k-d tree (``proofs/passage.md`` section 2) is written in preorder over the
    four root boxes as 3-bit codes (``0`` a leaf, ``1``/``2``/``3``/``4``: halve ``x``/``y``/``t``/
    ``lambda``, lower half first), pruned to the subtrees that hold a leaf the proof uses: the
    lower bound's region at ``lam_lower``, every leaf adjacent to it and, when the region
    reaches the domain's side on the basket side, every basket-side leaf on that side; the
    upper bound's chain.  ``region`` is a bit mask over the written leaves, ``null`` when
    ``lam_lower`` is 1 (the lower bound ``sigma1 >= sigma0`` is the definition, no evidence).
    ``None`` when the proof holds nothing to check (no frame, or no tree).  A proof by the convex
    lemma is written as ``method: "passage-convex/1"`` with the frame, ``mu`` and ``sigma1`` only.

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> from exactgrasp.basket.proved_dropoff import prove_drop_off
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> b = passage_certificate_block(p, prove_drop_off(p, max_boxes=3000, lemma=False))
    >>> b["method"], b["frame"]["fixed"], b["certified"], b["lam_lower"]
    ('passage-boxes/1', 0, False, '1')

    A convex part settled by the convex lemma (``proofs/passage.md`` section 9): no boxes.

    >>> b = passage_certificate_block(p, prove_drop_off(p))
    >>> b["method"], b["mu"], "tree" in b
    ('passage-convex/1', '2', False)
    """
    import numpy as np

    from ..basket.boxes import PASSAGE_ROOTS
    from ..numbers import rational_to_text

    tree = proof.tree
    fr = proof.frame
    if getattr(proof, "method", "boxes") == "convex-lemma" and fr is not None:
        # proofs/passage.md section 9: no boxes; the checker re-decides the lemma's hypotheses
        # and computes the minimum width (two nested polygons: the mixed width, section 9.1) itself.
        q = rational_to_text
        return {"method": "passage-convex/1",
                "frame": {"origin": [q(fr.origin[0]), q(fr.origin[1])], "d": [q(fr.d[0]), q(fr.d[1])],
                          "fixed": int(fr.fixed)},
                "mu": exact_text(proof.mu), "sigma1": exact_text(proof.sigma1), "certified": True, "budget": None}
    if tree is None or fr is None or proof.lam_lower is None:
        return None
    with_region = proof.lam_lower != 1
    region = set(int(i) for i in proof.region) if with_region else set()
    kept = region | _neighbours(tree, region)
    if region:
        n = tree.n
        side = tree.alive[:n] & tree.boundary[:n] & tree.upper_side[:n]
        if side[list(region)].any():
            # The region reaches the outer region: the checker re-decides every leaf beside it.
            kept |= set(np.flatnonzero(side).tolist())
    kept |= set(int(i) for i in proof.chain)
    codes, ordinal, mask = _pruned_preorder(tree, list(PASSAGE_ROOTS), kept, region)
    d = tree.domain
    q = rational_to_text
    out: Dict[str, Any] = {
        "method": "passage-boxes/1",
        "frame": {"origin": [q(fr.origin[0]), q(fr.origin[1])], "d": [q(fr.d[0]), q(fr.d[1])],
                  "fixed": int(fr.fixed)},
        "domain": {"x0": q(d.x0), "size": q(d.size), "width": q(d.width)},
        "nodes": len(codes),
        "tree": _pack(codes, 3),
        "region": _pack(mask, 1) if with_region else None,
        "lam_lower": q(proof.lam_lower),
        "certified": bool(proof.certified),
        "budget": proof.budget,
    }
    if proof.certified:
        lift = proof.lift
        out["lam_upper"] = q(proof.lam_upper)
        out["lift"] = {"dc": [q(lift.dc[0]), q(lift.dc[1])], "dt": q(lift.dt), "length": q(lift.length)}
        out["chain"] = [ordinal[int(i)] for i in proof.chain]
        out["mu"] = exact_text(proof.mu)
        out["sigma1"] = exact_text(proof.sigma1)
        out["critical"] = [{"kind": str(c.kind), "features": [list(f) if f is not None else None for f in c.features]}
                           for c in proof.critical]
    else:
        # A budget stopped the proof: the lower bound is the claim, no upper one.
        out["lam_upper"] = None
    return out


def _neighbours(tree, region: set) -> set:
    """The leaves adjacent to the region's (by the tree's own adjacency), the checker's walls."""
    import numpy as np

    if not region:
        return set()
    u, v = tree.edges()
    on = np.zeros(tree.n, dtype=bool)
    on[list(region)] = True
    return set(np.concatenate([v[on[u]], u[on[v]]]).tolist())


def _pruned_preorder(tree, roots, kept: set, region: set):
    """``(codes, ordinal, mask)``: the box tree in preorder over ``roots``, pruned so that only the
    ancestors of the ``kept`` leaves stay split (everything else is written as one leaf);
    ``codes`` are ``0`` for a leaf and ``dim + 1`` for a split, ``ordinal`` maps a written
    leaf's row to its position among the leaves and ``mask`` marks the region's leaves."""
    import numpy as np

    n = tree.n
    sdim = tree.sdim[:n].tolist()
    split = np.flatnonzero(tree.sdim[:n])
    parent = np.full(n, -1, dtype=np.int64)
    first = tree.kid[split]
    parent[first] = split
    parent[first + 1] = split
    parent = parent.tolist()
    alive = tree.alive[:n].tolist()
    ancestors = set()
    for r in kept:
        p = parent[r]
        while p >= 0 and p not in ancestors:
            ancestors.add(p)
            p = parent[p]
    kid = tree.kid[:n].tolist()
    codes: List[int] = []
    ordinal: Dict[int, int] = {}
    mask: List[int] = []
    # The roots are the tree's first rows, in the order of ``roots``.
    stack = list(range(len(roots)))[::-1]
    while stack:
        r = stack.pop()
        if r in ancestors:
            codes.append(sdim[r])
            stack.append(kid[r] + 1)
            stack.append(kid[r])
            continue
        codes.append(0)
        ordinal[r] = len(mask)
        mask.append(1 if alive[r] and r in region else 0)
    return codes, ordinal, mask


def _pack(values: List[int], width: int) -> str:
    """``values`` as ``width``-bit codes, most significant first, zero-padded to whole bytes, base64."""
    import base64

    bits = 0
    for x in values:
        bits = (bits << width) | x
    total = width * len(values)
    nbytes = (total + 7) // 8
    bits <<= 8 * nbytes - total
    return base64.b64encode(bits.to_bytes(nbytes, "big")).decode("ascii")


def dropoff_certificate(scene, dres) -> Dict[str, Any]:
    """The certificate of a drop-off result alone (``exactgrasp drop-off --certificate``).

    The format and the entries are those of :func:`depth_certificate` (``scene``, ``basket``,
    ``sigma0_squared``, ``h0``; the proved opening's ``passage``, or the water filling's
    ``drop_off`` when no proof ran) without the depth's entries (``stances``, ``depth``,
    ``trace``, ``escape``...): :func:`exactgrasp.verify.verify` checks the claims present.

    Examples
    --------
    >>> from exactgrasp import load_scene, drop_off
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> c = dropoff_certificate(s, drop_off(s, fast=True))
    >>> c["format"], c["drop_off"]["sigma1_squared"], "depth" in c
    ('exactgrasp-certificate/3', '8', False)
    """
    from ..api import problem_of

    problem = problem_of(scene)
    cert = _certificate_head(problem, "exactgrasp-certificate/3", dres, problem.center_of_mass[1])
    if dres.basket:
        _dropoff_entries(cert, problem, dres)
    return cert


def _certificate_head(problem, fmt: str, res, h0) -> Dict[str, Any]:
    """A certificate's format, scene (finger 2's polygon after P1's vertices when it has its
    own) and basket entries: ``sigma0_squared`` and ``h0``, or why the fingers hold no basket."""
    from ..numbers import rational_to_text

    P1, P2 = problem.polygons
    mapping = problem_mapping(problem)
    if not (P2 is P1 or P2.vertices == P1.vertices):
        two = {}
        for key, value in mapping.items():
            two[key] = value
            if key == "vertices":
                two["finger2_vertices"] = [[rational_to_text(x), rational_to_text(y)] for x, y in P2.vertices]
        mapping = two
    cert: Dict[str, Any] = {"format": fmt, "scene": mapping}
    if not res.basket:
        from .report import grasp_json

        cert["basket"] = False
        cert["reason"] = res.reason
        cert["grasp"] = grasp_json(res.grasp)
        return cert
    cert["basket"] = True
    cert["sigma0_squared"] = rational_to_text(problem.sigma0_squared)
    cert["h0"] = rational_to_text(h0)
    return cert


def _dropoff_entries(cert: Dict[str, Any], problem, dropoff) -> None:
    """``passage`` (the proved opening) or ``drop_off`` (the water filling, when no proof ran)."""
    from ..numbers import rational_to_text

    P1, P2 = problem.polygons
    n, n2 = P1.n, P2.n
    proof = getattr(dropoff, "passage", None)
    if proof is not None:
        # The proved opening supersedes the water filling: the certificate states sigma1 (or its
        # proved bracket) with the box evidence; paper_sigma1 is in the report, not claimed here.
        cert["passage"] = passage_certificate_block(problem, proof)
        return
    paper = getattr(dropoff, "paper_sigma1", None)
    if paper is None:
        paper = dropoff.sigma1
    if dropoff.basket and paper is not None and dropoff.saddles:
        cert["drop_off"] = {
            "sigma1_squared": rational_to_text(dropoff.saddles[0].reached_at
                                               if dropoff.saddles[0].reached_at is not None
                                               else dropoff.saddles[0].sigma2),
            "margin": exact_text(to_algebraic(paper) - to_algebraic(dropoff.sigma0)),
            "saddles": [_saddle_entry(sd, n, n2) for sd in dropoff.saddles]}
        if dropoff.pose is not None:
            c, s_ = dropoff.pose["rotation"]
            cert["drop_off"]["rotation"] = [exact_text(c), exact_text(s_)]
