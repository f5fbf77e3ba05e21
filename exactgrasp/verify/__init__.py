"""Independent checker of depth and drop-off certificates (``exactgrasp-certificate/1``, ``/2``, ``/3``).

:func:`verify` re-checks, with exact arithmetic only, every claim of a
certificate written by :func:`exactgrasp.io.certificate.depth_certificate`.
It deliberately does *not* import the engine that produced the certificate
(``exactgrasp.contact``, ``exactgrasp.basket``, ``exactgrasp.statics``): it
uses the scene loader, the geometry helpers and the exact number kernel, and
re-derives everything else from the paper's definitions (sections II, III
and V of ``Geometric Characterization of Two-Finger Basket Grasps of 2-D
Objects: Contact Space Formulation``).

Conventions (body frame = world frame at the grasp pose, gravity ``-y``):

* a contact ``(edge, u)`` is ``p = P[edge] + u (P[edge+1] - P[edge])``;
  ``u == 0`` (or ``u == 1``) is a vertex contact;
* ``P`` is the polygon of the contact's finger: format ``/1`` has one polygon
  (``scene.vertices``) for both; format ``/2`` (disc fingers of unequal radii)
  has ``P1 = scene.vertices`` for finger 1 and ``P2 = scene.finger2_vertices``
  for finger 2, and every finger-2 contact, finger-2 single-finger stance,
  trace rectangle ``k`` and second saddle feature is read on ``P2``;
* the rotation ``(c, s)`` is ``R = [[c, -s], [s, c]]``; the part at a stance
  has the body point ``q`` at ``R q + d`` in the world, so the up direction
  in the body frame is ``g = R^T e = (s, c)``;
* inward normals are ``n_j = rot90(P[j+1] - P[j])`` (not unit);
* a two-finger stance's multipliers are the coefficients of the contact
  wrenches ``(n, (p - b) x n)``: one column per edge contact, two per vertex
  contact (previous edge's normal, then next edge's), finger 1 first.

Claims checked (in this order; the report's ``failure`` is the first that
does not hold):

``scene``
    It loads (:func:`exactgrasp.scene.load_scene`), has two fingers, and is
    in normal form (validation kept the vertex list, so edge indices mean
    what they say).  Format ``/2``: ``P1`` and ``P2`` each load as a simple
    polygon of exact rationals in normal form, the centre of mass lies in
    ``P1``'s convex hull, both fingers are ``{"edge", "u"}`` contacts on their
    own polygon (edge in range, rational ``0 <= u <= 1``) at distinct points,
    and the polygons differ (one polygon is format ``/1``).
``sigma0_squared``, ``h0``
    ``|x1 - x2|^2`` of the fingers and the centre-of-mass height.
numbers
    Every exact number parses; a ``root(...)`` interval isolates exactly one
    root of its squarefree polynomial (:meth:`Algebraic.from_text`).
two-finger stances
    ``0 <= u <= 1``; features agree with ``u``; ``c^2 + s^2 == 1``;
    ``R (p1 - p2) == x1 - x2``; ``height == x1_y + (R (b - p1))_y``; ``t`` and
    ``chart`` (when given) reproduce the rotation
    (``R = rot(chart * 90 deg) rot(2 atan t)``); the multipliers solve force
    (``sum lam_i n_i == g``) and moment (``sum lam_i (p_i - b) x n_i == 0``)
    balance exactly.  Multipliers ``>= 0`` make a compressive equilibrium;
    the engine also records stationary points of the height that no
    compressive forces hold (a negative multiplier, or no multipliers at a
    vertex kink: then it is checked that no non-negative multipliers exist);
    ``feasible``, when given, must agree.
single-finger stances
    The rotation turns the stated up direction (the edge's inward normal, or
    ``+-(b - V)`` inside the vertex's normal cone) to ``+y``; the centre of
    mass is straight above or below the contact; ``height == x_y + (R (b -
    p))_y``; the stance is a saddle (an edge with the centre of mass off the
    contact's level, a concave vertex with the centre of mass above or a
    convex one with it below); the other finger is not strictly inside the
    rotated part (format ``/2``: the other finger's own polygon).
``order``
    Lists every stance exactly once, tied heights exactly equal inside a
    group, groups strictly increasing.
``first_puncture``
    The exits of the basket (``exit_of == "basket"``) lie above it and are not
    baskets; ``first_puncture == min(height - h0)`` over them.
``path``, ``limiting``, ``depth``
    The path is an escape route: it starts with an exit of the basket; every
    basket on it (a compressive minimum) is entered over the compressive
    maximum just before it, which is higher, and is not the route's end; a
    single-finger exit on it lies above the basket it leaves; it ends where
    the part escapes (a single-finger exit, a stance no compressive forces
    hold, or a neutral barrier); ``limiting[0]``
    is on it and is its highest stance; the limiting stances tie;
    ``depth == height(limiting) - h0``; ``first_puncture <= depth <=`` every
    single-finger exit of the basket (those let the part fall).
``drop_off``
    ``sigma1_squared == |p1 - p2|^2`` for every saddle; ``sigma1 >= sigma0``;
    ``margin == sqrt(sigma1^2) - sqrt(sigma0^2)``; each saddle is a
    frictionless antipodal equilibrium that squeezes the part (the fingers
    open and the part slips between them): ``p2 - p1`` lies in the cone of
    the inward normals at ``p1`` and ``p1 - p2`` in the cone at ``p2``; for an
    ``edge-edge`` (parallel edges) saddle the chord is perpendicular to both
    edges and points inward from both.

``passage`` (format ``/3``, :mod:`.passage`)
    The box proof of the drop-off opening: the normalised frame re-derived from the fingers,
    the 4-D box tree, the region of the lower bound, the lift and chain of the upper bound,
    every box re-decided exactly; then the checker's own enumeration of the candidate openings
    (:mod:`.passage_values`) must find the claimed ``mu = (sigma1/sigma0)^2`` the only one in the
    bracket.  ``VerifyReport.passage`` holds the proved bracket and value.  A *drop-off
    certificate* (``exactgrasp drop-off --certificate``) is format ``/3`` without the depth's
    entries (``stances``, ``depth``, ``trace``, ``escape``...): only the scene, ``sigma0_squared``,
    ``h0`` and ``passage`` (or the water filling's ``drop_off``) are checked.

Not checkable from the certificate (listed in ``VerifyReport.unchecked``):
that the contour barriers are the *first* equilibria met along the contour,
that no other single-finger saddle was swept, that consecutive stances of the
path are joined by the contour, that no other route escapes lower, the
stances' roles (``min``/``max``), and that the drop-off saddle is the lowest
one reachable by water filling.  An entry the certificate states that no claim reads (a key
its format does not have, a value beside a proof that does not claim it) is listed there too:
the verdict is then ``partial``, never ``verified``.

Examples
--------
>>> from exactgrasp.verify import verify
>>> verify({"format": "exactgrasp-certificate/1", "basket": False, "reason": "no",
...         "scene": {"vertices": [["0", "0"], ["1", "0"], ["0", "1"]]}}).ok
False
"""
from __future__ import annotations

from typing import Any, Mapping

from ..errors import InvalidCertificateError
from ..geometry.vector import norm2, sub
from ._base import (FORMAT, FORMAT2, FORMAT3, FORMATS, UNCHECKABLE, Base, VerifyReport, _ClaimFailed, _get,
                    _malformed, _text, cone_feasible)
from .dropoff import DropOffClaims
from .escape import EscapeClaims, ProvedDepthClaims
from .passage import PassageClaims
from .route import RouteClaims
from .scene import SceneClaims
from .stances import StanceClaims
from .trace import TraceClaims

__all__ = ["verify", "VerifyReport", "FORMAT", "FORMAT2", "FORMAT3", "FORMATS", "UNCHECKABLE", "Checker"]

#: The depth's entries: a drop-off certificate (format /3 without ``depth``) has none of them.
DEPTH_KEYS = ("stances", "first_puncture", "path", "limiting", "order", "trace", "escape", "fast_depth", "caged",
              "critical")

#: The top-level entries of formats /1 and /2 (``reason`` and ``grasp``: a certificate of no basket).
TOP_KEYS = ("format", "scene", "basket", "reason", "grasp", "sigma0_squared", "h0", "stances", "first_puncture",
            "depth", "limiting", "path", "order", "trace", "drop_off", "passage")
#: Format /3 adds the proved escape's entries.
TOP_KEYS3 = TOP_KEYS + ("fast_depth", "caged", "critical", "escape")

#: The name the checker's tests know for the exact cone-feasibility test.
_cone_feasible = cone_feasible


class Checker(SceneClaims, StanceClaims, RouteClaims, TraceClaims, DropOffClaims, EscapeClaims, ProvedDepthClaims,
              PassageClaims, Base):
    """Every claim family of a certificate, run in order by :meth:`run`."""

    #: Whether the certificate states the depth (a drop-off certificate does not).
    depth_claims = True
    #: The problem the certificate must be about (:func:`verify`'s ``problem``), or ``None``.
    expected = None

    def run(self) -> None:
        fmt = self.cert.get("format")
        if fmt not in FORMATS:
            raise _malformed(f"unknown certificate format {fmt!r} (expected one of {', '.join(FORMATS)})", "format")
        self.scene()
        if self.expected is not None:
            self.same_scene(self.expected)
        basket = _get(self.cert, "basket", bool, "")
        if not basket:
            _get(self.cert, "reason", str, "")
            return
        self.sigma0_sq = self.num(_get(self.cert, "sigma0_squared", str, ""), "sigma0_squared")
        x1, x2 = self.x
        s0 = norm2(sub(x1, x2))
        self.claim("sigma0_squared == |x1 - x2|^2", self.sigma0_sq == s0,
                   f"stated {_text(self.sigma0_sq)}, computed {_text(s0)}")
        self.unknown_keys(self.cert, TOP_KEYS3 if fmt == FORMAT3 else TOP_KEYS, "", f"format {fmt}")
        self.h0 = self.num(_get(self.cert, "h0", str, ""), "h0")
        self.claim("h0 is the centre-of-mass height", self.h0 == self.b[1],
                   f"stated {_text(self.h0)}, centre of mass y = {_text(self.b[1])}")
        if fmt == FORMAT3 and "depth" not in self.cert and ("passage" in self.cert or "drop_off" in self.cert):
            # A drop-off certificate (``exactgrasp drop-off --certificate``): no depth claims.
            for key in DEPTH_KEYS:
                if key in self.cert:
                    raise _malformed(f"{key!r} without 'depth' (a drop-off certificate states no depth claims)",
                                     key)
            self.depth_claims = False
        else:
            self.stances()
            self.order()
            self.depth()
            self.trace()
        self.drop_off()
        # The passage before the escape: both are box proofs, and the drop-off's is usually the
        # smaller certificate (a closed lower bound needs no region).
        self.passage()
        if fmt == FORMAT3 and self.depth_claims:
            self.escape()
            self.proved_depth()

    # -- the traced contour ------------------------------------------------------------

def verify(cert: Mapping, problem: Any = None) -> VerifyReport:
    """Check every claim of a depth certificate exactly.

    Parameters
    ----------
    cert : mapping
        A parsed ``exactgrasp-certificate/1`` (one polygon) or ``/2`` (a polygon
        per finger, see :mod:`exactgrasp.io.certificate`) document.
    problem : optional
        The point-finger problem the certificate must be about (anything with
        ``polygons``, ``center_of_mass`` and ``finger_points``, e.g. what
        :func:`exactgrasp.problem_of` makes of the user's scene).  Without it a
        certificate proves its claims about *its own* scene, whatever part that is;
        with it, a certificate of another part (or the same part with other fingers
        or another centre of mass) is rejected before anything else is checked.

    Returns
    -------
    VerifyReport
        ``ok`` with the list of claims checked, or the first failing claim.

    Raises
    ------
    InvalidCertificateError
        When the certificate is malformed (not an object, unknown format,
        missing keys, wrong types, unknown kinds); ``field`` names the entry.

    Examples
    --------
    A format-/2 scene: finger 1 on edge 0 of the outer square, finger 2 on
    edge 2 of the inner one (each finger's own polygon).

    >>> cert = {"format": "exactgrasp-certificate/2", "basket": False, "reason": "no",
    ...         "scene": {"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
    ...                   "finger2_vertices": [["1", "1"], ["3", "1"], ["3", "3"], ["1", "3"]],
    ...                   "fingers": [{"edge": 0, "u": "1/4"}, {"edge": 2, "u": "1/2"}]}}
    >>> verify(cert).ok
    True
    >>> from types import SimpleNamespace
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> outer = Polygon.from_vertices([(0, 0), (4, 0), (4, 4), (0, 4)])
    >>> inner = Polygon.from_vertices([(1, 1), (3, 1), (3, 3), (1, 3)])
    >>> mine = SimpleNamespace(polygons=(outer, inner), center_of_mass=outer.centroid,
    ...                        finger_points=((1, 0), (2, 3)))
    >>> verify(cert, mine).ok
    True
    >>> moved = SimpleNamespace(polygons=(outer, inner), center_of_mass=outer.centroid,
    ...                         finger_points=((2, 0), (2, 3)))
    >>> verify(cert, moved).failure
    "scene: finger 1 is where the given problem puts it: the certificate's finger 1 is at (1, 0), the given problem's at (2, 0)"
    >>> del cert["scene"]["finger2_vertices"]
    >>> verify(cert).failure.startswith("scene: states finger 2's polygon")
    True
    """
    if not isinstance(cert, Mapping):
        raise InvalidCertificateError("a certificate must be a JSON object", field="")
    ch = Checker(cert)
    ch.expected = problem
    try:
        ch.run()
    except _ClaimFailed as exc:
        return VerifyReport(False, ch.checked, str(exc), verdict="rejected")
    proved, unchecked = _what_is_proved(cert, ch)
    # "verified" means the certificate proves every result it states; anything short of that
    # is "partial" with what is and is not proved (issue 20: a certificate that overstates
    # never verifies).
    verdict = "verified" if not unchecked else "partial"
    return VerifyReport(True, ch.checked, None, unchecked, verdict, proved, _passage_json(cert, ch.passage_result))


def _passage_json(cert: Mapping, pr):
    if pr is None or pr.get("empty"):
        return None
    from ..numbers import rational_to_text

    if pr.get("lemma"):
        return {"sigma1": cert["passage"]["sigma1"], "mu": cert["passage"]["mu"], "lower_over_sigma0": None,
                "lower_closed": True, "upper_over_sigma0": None, "exact": True, "lemma": pr["lemma"]}
    return {"sigma1": cert["passage"]["sigma1"] if pr["unique"] else None,
            "mu": cert["passage"]["mu"] if pr["unique"] else None,
            "lower_over_sigma0": rational_to_text(pr["lam_lower"]), "lower_closed": pr["closed"],
            "upper_over_sigma0": rational_to_text(pr["lam_upper"]) if pr["lam_upper"] is not None else None,
            "exact": bool(pr["unique"])}


def _what_is_proved(cert: Mapping, ch: Checker):
    """``(proved, unchecked)``: the results the checked claims prove, and those they do not."""
    proved: list = []
    if cert.get("basket") is False:
        return proved, ["the fingers do not form a basket grasp (a negative claim; the certificate "
                        "carries no evidence for it)"]
    unchecked: list = list(ch.ignored)
    if not ch.depth_claims:
        pass  # a drop-off certificate: it states no depth
    elif cert.get("format") != FORMAT3:
        # The depth of formats /1 and /2 is the contour search's: the escape is not proved.
        unchecked.append("that 'depth' is the part's escape height (formats /1 and /2 state the contour "
                         "search's value; format /3 proves the escape)")
        unchecked.extend(u for u in UNCHECKABLE if "drop-off" not in u)
    elif cert.get("caged") is True:
        proved.append("caged: no collision-free motion frees the part")
    else:
        lower, upper, _ = ch.escape_bracket
        h0 = ch.h0
        if cert.get("depth") is None:
            if lower is not None:
                proved.append(f"depth > {_text(lower - h0)}")
            if upper is not None:
                proved.append(f"depth <= {_text(upper - h0)}")
            unchecked.append("the part's escape height: the proof stopped at its budget; "
                             + (f"only the lower bound {_text(lower - h0)} is certified" if lower is not None
                                else "no bound on it is certified"))
        else:
            proved.append(f"{_text(lower - h0)} < depth <= {_text(upper - h0)}")
            if ch.depth_unique is True:
                proved.append(f"depth = {cert['depth']} (the escape height: the only critical value of "
                              "the height inside the proved bracket)")
            else:
                unchecked.append("that the proved bracket holds no other critical value than the depth (the "
                                 "bounds are verified; the checker's own enumeration of critical values "
                                 "did not confirm it)")
    if cert.get("drop_off") is not None:
        if all("sigma_squared" in sd for sd in cert["drop_off"]["saddles"]):
            # Every saddle is met above its own value: sigma1_squared is the merge level of the
            # water filling, which no stated saddle is at.
            unchecked.append("the drop-off block's sigma1_squared: every saddle states its own, lower opening "
                             "(met after a merge), so the level itself is not checked")
        unchecked.append("the drop-off block is the paper's water filling (paper_sigma1): its saddle is checked "
                         "to be a squeezing equilibrium at that opening, but not that it is the lowest one "
                         "reachable from the basket; the proved passage opening (drop-off's sigma1) is not "
                         "in this certificate (it is written when the proof runs: drop-off without --fast)")
    pr = ch.passage_result
    if pr is not None:
        _passage_statements(cert, ch, pr, proved, unchecked)
    return proved, unchecked


def _passage_statements(cert: Mapping, ch: Checker, pr, proved: list, unchecked: list) -> None:
    """What the checked passage claims prove about the drop-off opening ``sigma1``."""
    from ..numbers import Algebraic

    if pr.get("empty"):
        unchecked.append("the drop-off opening: the passage entry is null (the proof found no basket side: "
                         "a vertical finger line through the centre of mass), nothing about sigma1 is proved")
        return
    if pr.get("lemma"):
        proved.append(f"sigma1 = {cert['passage']['sigma1']} (the drop-off opening: the convex lemma of "
                      "proofs/passage.md section 9, every hypothesis checked; (sigma1/sigma0)^2 = "
                      f"{cert['passage']['mu']} = max(1, (w/sigma0)^2) with the checker's minimum width w)")
        return
    sigma0 = Algebraic.sqrt(ch.sigma0_sq)
    lo, hi = pr["lam_lower"], pr["lam_upper"]

    def times(lam) -> str:
        return f"{_text(lam)} sigma0 (= {(sigma0 * lam).to_decimal(12)})"

    low = ("sigma1 >= sigma0 (by definition)" if pr["closed"] else
           f"sigma1 > {times(lo)} (the passage boxes seal the grasp's region up to that opening)")
    up = f"sigma1 <= {times(hi)} (an exact passage: the lift and a chain of free boxes)" if hi is not None else None
    if pr["unique"]:
        proved.append(f"{low} and {up}")
        proved.append(f"sigma1 = {cert['passage']['sigma1']} (the drop-off opening: (sigma1/sigma0)^2 = "
                      f"{cert['passage']['mu']} is the only candidate opening inside the proved bracket)")
        return
    proved.append(low + ("" if up is None else f" and {up}"))
    why = {"budget_seconds": "the time budget", "max_boxes": "the box budget"}.get(pr.get("budget"), "the search")
    unchecked.append(f"the drop-off opening's exact value: {why} stopped the proof, only the bracket above is "
                     "certified")
