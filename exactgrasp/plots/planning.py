"""``plot select``: the depth and the drop-off margin along the basket pieces, and the chosen grasps.

Pictures of exact results: every plotted value is the float of an exact number computed by
:func:`exactgrasp.select` (candidates) or :func:`exactgrasp.drop_off` (margins along the
chosen pieces); lines join candidates for the eye only and claim nothing between them.
"""
from __future__ import annotations

from typing import Any, Dict, List

from .figures import _draw_part, _plt

__all__ = ["plot_select"]


def _margins_along(result, pieces, limit: int = 48) -> Dict[Any, List[Any]]:
    """``(rotation, piece) -> [(t, margin)]`` at the candidates of the given pieces (drop-off per candidate)."""
    from .. import api
    from ..planning._segments import basket_segments, stance_problem
    from ..planning._grasp import part_problem
    from ..scene import load_scene

    out: Dict[Any, List[Any]] = {}
    n = 0
    for rot, piece, scene in pieces:
        s2 = load_scene(scene) if rot != 0 else scene
        _, problem = part_problem(s2)
        seg = next(s for s in basket_segments(api.layout(problem, mode="auto"), problem.shared) if s.index == piece)
        for c in sorted((c for c in result.candidates if c.rotation == rot and c.piece == piece and c.basket),
                        key=lambda c: c.t):
            if n >= limit:
                break
            m = c.margin if c.margin is not None else api.drop_off(stance_problem(problem, seg, c.t), mode="auto", fast=True).margin
            n += 1
            if m is not None:
                out.setdefault((rot, piece), []).append((float(c.t), float(m)))
    return out


def plot_select(scene, path: str, result=None, **kwargs) -> str:
    """Draw :func:`exactgrasp.select`'s search and choice (``kwargs`` go to ``select`` when ``result`` is None).

    Panels: the contour search's depth (the ranking value; not a certified bound) and drop-off margin along each chosen piece
    against the piece parameter; fast depth of every candidate against the opening, the chosen
    grasps marked with their certified depth; the part with the best grasp's fingers.
    """
    from ..planning import select
    from ..planning._grasp import part_problem

    scene, _ = part_problem(scene)
    if result is None:
        kwargs.setdefault("top", 3)
        result = select(scene, **kwargs)
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    ax1, ax2, ax3 = axes
    cmap = plt.get_cmap("tab10")
    chosen = [(g.rotation, g.piece) for g in result.grasps]
    pieces = [(g.rotation, g.piece, g.scene if g.rotation != 0 else scene) for g in result.grasps]
    margins = _margins_along(result, pieces)
    for i, g in enumerate(result.grasps):
        key = (g.rotation, g.piece)
        cs = sorted((c for c in result.candidates if (c.rotation, c.piece) == key and c.fast_depth is not None),
                    key=lambda c: c.t)
        col = cmap(i % 10)
        lab = f"piece {g.piece}" + ("" if g.rotation == 0 else f" (t={g.rotation})")
        ax1.plot([float(c.t) for c in cs], [float(c.fast_depth) for c in cs], "o-", color=col, ms=3, label=lab)
        if key in margins:
            ts, ms = zip(*margins[key])
            ax1.plot(ts, ms, "s--", color=col, ms=3, alpha=0.7)
        ax1.plot(float(g.t), float(g.fast_depth), "*", color=col, ms=12, mec="black")
    ax1.set_xlabel("piece parameter t (start 0, end 1)")
    ax1.set_ylabel("contour-search depth (solid) / margin sigma1 - sigma (dashed)")
    ax1.set_title("along the chosen basket pieces")
    if result.grasps:
        ax1.legend(fontsize=7)
    others = [c for c in result.candidates if c.fast_depth is not None and (c.rotation, c.piece) not in chosen]
    ax2.scatter([float(c.sigma_squared) ** 0.5 for c in others], [float(c.fast_depth) for c in others], s=6,
                color="#999999", label="candidates (fast depth)")
    for i, g in enumerate(result.grasps):
        key = (g.rotation, g.piece)
        cs = sorted((c for c in result.candidates if (c.rotation, c.piece) == key and c.fast_depth is not None),
                    key=lambda c: c.t)
        ax2.plot([float(c.sigma_squared) ** 0.5 for c in cs], [float(c.fast_depth) for c in cs], "o-",
                 color=cmap(i % 10), ms=3)
        d = g.ranking_depth
        ax2.plot(float(g.evaluated_sigma), float(d) if d is not None else float(g.fast_depth), "*",
                 color=cmap(i % 10), ms=13, mec="black", label=f"#{i + 1}: {g.depth_status}")
    ax2.set_xlabel("opening sigma = |p1 - p2|")
    ax2.set_ylabel("depth")
    ax2.set_title("depth against the opening")
    ax2.legend(fontsize=7)
    if result.grasps:
        g = result.grasps[0]
        from ..scene import load_scene

        s = load_scene(g.scene)
        _draw_part(ax3, s.polygon, s.center_of_mass, fingers=s.finger_points, normals=True)
        ax3.set_title(f"best grasp: piece {g.piece}" + ("" if g.rotation == 0 else f", rotation t = {g.rotation}"))
    fig.suptitle(f"select: {len(result.candidates)} exact candidates, {result.certified} certified", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
