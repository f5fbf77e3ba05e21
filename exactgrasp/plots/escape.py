"""The certified escape path: the part at poses along it, with the height on the way.

What the proved escape certifies (``proofs/escape_critical_values.md`` §5) is a path: an exact
free motion lifting the part off both fingers, then a chain of boxes of configuration space
proved free, each sharing a point with the next, ending where a straight fall is free.  Every
pose drawn here is the centre of one of those boxes (or an end of the lift), so every pose
drawn is collision free; the line between two consecutive poses is only a guide for the eye
(the certified path runs through the shared faces of the boxes, within the boxes).  The
limiting pose is the critical point of ``U`` whose height the proof pins as the escape level.
"""
from __future__ import annotations

import math
from typing import List, Optional, Tuple

import numpy as np

from .figures import _draw_part, _fmt, _not_a_basket, _outside_legend, _plt, _save

__all__ = ["plot_escape", "escape_poses"]

#: Poses drawn along the chain at most (the chain of a fine proof has hundreds of boxes).
MAX_POSES = 7


def _box_pose(tree, idx: int) -> Tuple[float, float, float, Tuple[float, float]]:
    """``(cx, cy, theta, (cy_lo, cy_hi))`` of a box: its centre and the range of heights it spans."""
    cxl, cxh, cyl, cyh, chart, tl, th = tree.bounds(tree.key(int(idx)))
    t = (float(tl) + float(th)) / 2
    theta = 2 * math.atan(t) + (math.pi if chart else 0.0)
    return ((float(cxl) + float(cxh)) / 2, (float(cyl) + float(cyh)) / 2, theta, (float(cyl), float(cyh)))


def escape_poses(result, center_of_mass) -> List[dict]:
    """The poses of the certified escape path of a proved :func:`~exactgrasp.depth` result.

    Parameters
    ----------
    result : DepthResult
        A result whose ``escape`` is a certified, not caged, proof (``depth(scene)``).
    center_of_mass : pair of exact numbers
        The part's centre of mass at the grasp (``scene.center_of_mass``), where the lift starts.

    Returns
    -------
    list of dict
        In path order: ``{"what": "grasp" | "lift" | "box", "center": (x, y), "theta": float,
        "height": (lo, hi)}`` (floats of exact values; ``height`` is the range of the centre of
        mass's height over the box, a single value at the grasp and the lift's end).  Empty
        when the result carries no certified path.

    Notes
    -----
    The path is the one the proof certifies (``proofs/escape_critical_values.md`` §5, upper
    bound): the grasp pose, the end of the exact lift, then the chain of proved-free boxes.

    Examples
    --------
    >>> from exactgrasp import depth, load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> poses = escape_poses(depth(s), s.center_of_mass)
    >>> poses[0]["what"], poses[1]["what"], poses[-1]["what"]
    ('grasp', 'lift', 'box')
    """
    proof = getattr(result, "escape", None)
    if proof is None or not proof.certified or proof.caged or proof.tree is None or not proof.chain:
        return []
    b = center_of_mass
    tree = proof.tree
    bx, by = float(b[0]), float(b[1])
    out = [{"what": "grasp", "center": (bx, by), "theta": 0.0, "height": (by, by)}]
    if proof.lift is not None:
        ex, ey, et = proof.lift.end(b)
        out.append({"what": "lift", "center": (float(ex), float(ey)), "theta": 2 * math.atan(float(et)),
                    "height": (float(ey), float(ey))})
    for idx in proof.chain:
        cx, cy, th, hr = _box_pose(tree, idx)
        out.append({"what": "box", "center": (cx, cy), "theta": th, "height": hr})
    return out


def _critical_pose(problem, crit) -> Optional[Tuple[float, float, float]]:
    from ..basket.proved import _configuration

    try:
        return _configuration(problem, crit)
    except (TypeError, ValueError, IndexError):  # a critical point with no contact to place it by
        return None


def _sampled(n: int, most: int) -> List[int]:
    """Indices ``0 .. n-1`` thinned to at most ``most``, always keeping both ends."""
    if n <= most:
        return list(range(n))
    return sorted({round(k * (n - 1) / (most - 1)) for k in range(most)})


def plot_escape(scene, path: str, result=None) -> str:
    """Draw the certified escape path of a basket grasp: poses along it and the height on the way.

    Parameters
    ----------
    scene : Scene
    path : str
        The image file to write (PNG; ``.svg`` / ``.pdf`` by the extension).
    result : DepthResult, optional
        ``depth(scene)`` (computed when not given: the proof takes seconds).

    Returns
    -------
    str
        ``path``.

    Notes
    -----
    Left: the part at the grasp (green), along the lift and the chain of proved-free boxes
    (blue, fading in), and at the limiting critical point (red, the pose of ``U``'s critical
    point at the escape level, which the certified path passes within one box of).  Right: the
    centre of mass's height along the path, each box as the range of heights it spans, with the
    grasp height, the proved escape level and the certified bracket (``proofs/
    escape_critical_values.md`` §5).  A cage, a bracket without a path and a grasp that is not
    a basket are drawn with what is proved.

    Examples
    --------
    >>> import os, tempfile
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> out = plot_escape(s, os.path.join(tempfile.mkdtemp(), "escape.png"))
    >>> os.path.getsize(out) > 10_000
    True
    """
    from ..api import depth, problem_of

    res = depth(scene) if result is None else result
    problem = problem_of(scene)
    if not res.basket:
        return _not_a_basket(problem, path, res.reason, "escape")
    plt = _plt()
    proof = res.escape
    dsc = problem.reduction
    # The part itself (a disc reduction's polygons are the part grown by the radii).
    part = problem.polygon if dsc is None else dsc.source.polygon
    poses = escape_poses(res, problem.center_of_mass)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 5.6), gridspec_kw={"width_ratios": [1.25, 1], "wspace": 0.3})
    fingers = problem.finger_points
    h0 = float(res.h0)
    if not poses:
        _draw_part(ax, problem.polygon, problem.center_of_mass, fingers, disc=dsc, color="#1a9850", alpha=0.4,
                   label="the basket grasp", labels=True)
        if proof is not None and proof.caged:
            what = "caged: no collision-free path frees the part (proved)"
        elif proof is not None and proof.lower is not None:
            up = "—" if proof.upper is None else _fmt(proof.upper - res.h0)
            what = (f"not proved ({proof.budget or 'search'} stopped it): escape height in "
                    f"({_fmt(proof.lower - res.h0)}, {up}] above the grasp; no certified path to draw")
        else:
            what = "no certified escape path (run without --fast)"
        ax.set_title(what, fontsize=9)
        ax2.axis("off")
        _outside_legend(ax, ncol=2)
        return _save(fig, plt, path)
    b = problem.center_of_mass
    bv = np.array([float(b[0]), float(b[1])])

    def placement(cx, cy, th):
        c, s = math.cos(th), math.sin(th)
        R = np.array([[c, -s], [s, c]])
        return (c, s), tuple(np.array([cx, cy]) - R @ bv)

    keep = _sampled(len(poses), MAX_POSES)
    for n, k in enumerate(keep):
        p = poses[k]
        rot, d = placement(p["center"][0], p["center"][1], p["theta"])
        first = p["what"] == "grasp"
        _draw_part(ax, problem.polygon if first else part, problem.center_of_mass, fingers if first else (),
                   rotation=rot, d=d, disc=dsc if first else None, color="#1a9850" if first else "#4575b4",
                   alpha=0.45 if first else 0.08 + 0.22 * n / max(len(keep) - 1, 1),
                   label="the basket grasp" if first else ("poses along the certified path" if n == 1 else None),
                   labels=first, small=not first)
    crit = proof.critical[0] if proof.critical else None
    q = _critical_pose(problem, crit) if crit is not None else None
    if q is not None:
        rot, d = placement(*q)
        _draw_part(ax, part, problem.center_of_mass, (), rotation=rot, d=d, color="#d73027", alpha=0.3,
                   label=f"limiting pose ({crit.kind}), depth {_fmt(res.depth)}", small=True)
    path_xy = np.array([p["center"] for p in poses])
    ax.plot(path_xy[:, 0], path_xy[:, 1], color="black", lw=0.8, ls=":", zorder=9,
            label="centre of mass along the path (guide)")
    ax.set_title("the certified escape: grasp, lift, proved-free boxes", fontsize=10)
    _outside_legend(ax, ncol=2)
    # Height on the way (relative to the grasp).
    k = np.arange(len(poses))
    lo = np.array([p["height"][0] for p in poses]) - h0
    hi = np.array([p["height"][1] for p in poses]) - h0
    ax2.fill_between(k, lo, hi, step="mid", color="#4575b4", alpha=0.3, label="height range of each box")
    ax2.plot(k, (lo + hi) / 2, color="#4575b4", lw=1.0, label="box centres")
    ax2.axhline(0.0, color="#1a9850", lw=1.0, label="the grasp")
    if res.depth is not None:
        ax2.axhline(float(res.depth), color="#d73027", lw=1.4, label=f"proved depth {_fmt(res.depth)}")
    if proof.lower is not None:
        ax2.axhline(float(proof.lower - res.h0), color="#777777", lw=0.8, ls="--",
                    label="certified bracket (lower, upper]")
    if proof.upper is not None:
        ax2.axhline(float(proof.upper - res.h0), color="#777777", lw=0.8, ls="--")
    ax2.set_xlabel("step along the path (0: grasp, 1: end of the lift, then the box chain)", fontsize=8)
    ax2.set_ylabel("height of the centre of mass above the grasp", fontsize=8)
    ax2.set_title(f"height on the way: {len(proof.chain)} proved-free boxes, all below the upper bound\n"
                  "(the depth is the only critical value in the certified bracket)", fontsize=9)
    _outside_legend(ax2, ncol=2)
    fig.suptitle(f"proved depth = {_fmt(res.depth)}   ·   contour search (fast) = {_fmt(res.fast_depth)}"
             f"   ·   first puncture (Theorem 1) = {_fmt(res.first_puncture)}", fontsize=10, y=1.02)
    return _save(fig, plt, path)
