"""Figure builders (see the package docstring).

What every figure shares, and why:

* Contact space ``U`` (paper section II-A) is drawn with ``s_i`` the arclength of finger
  ``i``'s contact from vertex 0, counter-clockwise; the bottom/left axes are ``s`` values,
  the top/right axes name the vertices at their ``s`` (every ``k``-th on a large part, plus
  every feature a result names), so "vertex 3 / edge 5" of the text can be found.
* The sigma background carries a colour bar and labelled levels (the paper's Figs. 2(b), 4(b)).
* The part is drawn with its vertex and edge labels thinned the same way, the ``s = 0`` mark
  and an arrow for the direction of ``s`` (Fig. 2(a)).
* On large parts the basket pieces are drawn last, thicker and opaque, the unstable ones thin
  and translucent, every class as one collection (a 128-edge layout has thousands of pieces).
* Legends sit outside the axes and annotations are placed towards the inside, so neither
  covers the part nor is clipped; files are written with a tight bounding box.

Everything drawn is a float of an exact value; the sampled sigma field and the drop-off
flood are backgrounds for orientation, never decisions.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ..contact.space import edge_lengths
from ..numbers.upoly import peval

COLORS = {"basket": "#1a9850", "unstable": "#d73027", "degenerate": "#888888"}
#: Draw order: baskets on top of everything else in contact space.
ZORDER = {"unstable": 3, "degenerate": 2, "basket": 5}
#: How many labels an axis or a part carries at most (plus the features a result names).
MAX_LABELS = 16
#: The sigma colour map holds no green or red, so the stance colours stay unmistakable.
SIGMA_CMAP = "cividis"
DPI = 110


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        from ..errors import ExactGraspError

        raise ExactGraspError('plots need matplotlib: pip install "exactgrasp[plot]"') from exc
    return plt


def label_step(n: int, most: int = MAX_LABELS) -> int:
    """Every how many-th vertex or edge is labelled on an ``n``-gon (1 up to ``most`` labels).

    Examples
    --------
    >>> label_step(8), label_step(16), label_step(128), label_step(512)
    (1, 1, 8, 32)
    """
    return max(1, math.ceil(n / most))


def _labelled(n: int, named: Iterable[int] = ()) -> List[int]:
    k = label_step(n)
    return sorted(set(range(0, n, k)) | {int(i) % n for i in named})


def spaced_labels(cum: Sequence[float], total: float, named: Iterable[int] = (), most: int = MAX_LABELS) -> List[int]:
    """The vertices named on a contact-space axis: none closer than ``total / (2 most)`` in
    arclength to another (about a label's width on the axis; vertices crowd where a polygon
    rounds a corner with short edges, as a disc finger's grown polygon does), so at most about
    ``2 most``; the ``named`` ones always.

    Examples
    --------
    >>> spaced_labels([0, 1, 2, 3], 4)                        # even edges: every vertex
    [0, 1, 2, 3]
    >>> spaced_labels([0, 0.01, 0.02, 2, 2.01, 3], 4, most=2)  # clusters: one name each
    [0, 3, 5]
    >>> spaced_labels([0, 0.01, 0.02, 2, 2.01, 3], 4, named=[4], most=2)
    [0, 4]
    """
    n = len(cum)
    keep = sorted({int(i) % n for i in named})
    gap = total / (2 * most)
    for i in range(n):
        # The circular distance to every kept vertex (the axis is a torus seam: 0 and total meet).
        if all(min(abs(cum[i] - cum[j]), total - abs(cum[i] - cum[j])) >= gap for j in keep):
            keep.append(i)
    return sorted(set(keep))


class _Boundary:
    """Float arclength bookkeeping for drawing (never used for decisions)."""

    def __init__(self, polygon) -> None:
        self.P = polygon
        self.len = [float(x) for x in edge_lengths(polygon, 20)]
        self.cum = np.concatenate([[0.0], np.cumsum(self.len)])
        self.L = float(self.cum[-1])
        self.V = np.array([[float(x), float(y)] for x, y in polygon.vertices])

    def s(self, edge: int, u: Any) -> float:
        e = edge % self.P.n
        return float(self.cum[e] + float(u) * self.len[e])

    def point(self, s: np.ndarray) -> np.ndarray:
        s = np.mod(s, self.L)
        e = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, self.P.n - 1)
        u = (s - self.cum[e]) / np.array(self.len)[e]
        a = self.V[e]
        b = self.V[(e + 1) % self.P.n]
        return a + (b - a) * u[..., None]


def _sigma_field(B: _Boundary, m: int = 220, B2: _Boundary = None):
    """sigma on a grid of contact space; ``B2`` is finger 2's boundary (default ``B``)."""
    B2 = B if B2 is None else B2
    s = np.linspace(0, B.L, m)
    s2 = s if B2 is B else np.linspace(0, B2.L, m)
    pts = B.point(s)
    pts2 = pts if B2 is B else B2.point(s2)
    S1, S2 = np.meshgrid(s, s2, indexing="xy")
    d = pts[None, :, :] - pts2[:, None, :]
    return S1, S2, np.hypot(d[..., 0], d[..., 1])


def _sigma_background(fig, ax, S1, S2, sig, levels: int = 12, mark: Optional[float] = None):
    """Labelled sigma contours with a colour bar (``mark``: one level drawn dotted, e.g. sigma0)."""
    cs = ax.contour(S1, S2, sig, levels=levels, cmap=SIGMA_CMAP, linewidths=0.6, alpha=0.55, zorder=1)
    ax.clabel(cs, cs.levels[1::2], fmt="%.3g", fontsize=6, inline=True)
    cb = fig.colorbar(cs, ax=ax, shrink=0.6, aspect=28, pad=0.1)
    cb.set_label("σ = |x₁ − x₂|, the finger distance", fontsize=8)
    cb.ax.tick_params(labelsize=7)
    if mark is not None:
        cb.ax.axhline(mark, color="black", lw=1.2)
    return cb


def _contact_axes(ax, B: _Boundary, title: str, B2: _Boundary = None,
                  named: Tuple[Sequence[int], Sequence[int]] = ((), ())) -> None:
    """Axes of contact space: ``s`` values below/left, vertex names above/right (thinned)."""
    B2 = B if B2 is None else B2
    for Bi, line in ((B, ax.vlines), (B2, ax.hlines)):
        other = B2 if Bi is B else B
        k = label_step(Bi.P.n, 64)  # edge borders: all of them up to 64 edges, then thinned
        line(Bi.cum[::k], 0, other.L, color="#d9d9d9", lw=0.5, zorder=0)
    if B2 is B:  # with two polygons the fingers never share a contact point: no diagonal
        ax.plot([0, B.L], [0, B.L], color="black", lw=1.5, label="diagonal Δ (obstacle)", zorder=4)
    ax.set_xlim(0, B.L)
    ax.set_ylim(0, B2.L)
    ax.set_aspect("equal")
    ax.set_xlabel("s₁: finger 1's contact, arclength from vertex 0 (counter-clockwise)", fontsize=8)
    ax.set_ylabel("s₂: finger 2's contact, arclength from vertex 0", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(title, fontsize=10, pad=22)
    top = ax.secondary_xaxis("top")
    right = ax.secondary_yaxis("right")
    for sec, Bi, nm in ((top, B, named[0]), (right, B2, named[1])):
        idx = spaced_labels(Bi.cum[:Bi.P.n], Bi.L, nm)
        pos = [Bi.cum[i] for i in idx]
        labels = [f"v{i}" for i in idx]
        (sec.set_xticks if sec is top else sec.set_yticks)(pos, labels)
        sec.tick_params(labelsize=6, colors="#555555")


def _inside_offset(ax, xy, base: float = 7.0) -> Tuple[Tuple[float, float], str, str]:
    """A text offset (points) from ``xy`` towards the inside of the axes, with its alignments."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    right = xy[0] > (x0 + x1) / 2
    up = xy[1] > (y0 + y1) / 2
    return ((-base if right else base), (-base if up else base)), ("right" if right else "left"), \
        ("top" if up else "bottom")


def _annotate_inside(ax, text: str, xy, fontsize: int = 8, **kw) -> None:
    off, ha, va = _inside_offset(ax, xy)
    ax.annotate(text, xy, textcoords="offset points", xytext=off, ha=ha, va=va, fontsize=fontsize,
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8), zorder=9, **kw)


def _place(polygon, rotation=(1.0, 0.0), d=(0.0, 0.0)) -> Tuple[np.ndarray, np.ndarray]:
    c, s = float(rotation[0]), float(rotation[1])
    R = np.array([[c, -s], [s, c]])
    V = np.array([[float(x), float(y)] for x, y in polygon.vertices]) @ R.T + np.array(d, dtype=float)
    return V, R


def _draw_part(ax, polygon, com, fingers=(), rotation=(1.0, 0.0), d=(0.0, 0.0), normals=False,
               color="#4575b4", alpha=0.35, label=None, radius=0.0, disc=None, labels: bool = False,
               named_vertices: Iterable[int] = (), named_edges: Iterable[int] = (), small: bool = False) -> None:
    """The part at a placement, with (``labels``) thinned vertex/edge names, ``s = 0`` and its direction."""
    V, R = _place(polygon, rotation, d)
    if disc is not None:
        # Disc fingers (exactgrasp.fingers.disc): draw the part B, the expanded polygon(s) P_i dashed, the discs.
        polys = disc.polygons or (polygon,)
        for k, Pk in enumerate(polys):
            if k == 1 and (Pk is polys[0] or disc.radii[1] == 0):
                continue
            if k == 0 and disc.radii and disc.radii[0] == 0:
                continue
            Vp, _ = _place(Pk, rotation, d)
            ax.plot(np.append(Vp[:, 0], Vp[0, 0]), np.append(Vp[:, 1], Vp[0, 1]), color=color, lw=0.7, ls="--")
        polygon = disc.source.polygon
        V, R = _place(polygon, rotation, d)
        radius = tuple(float(r) for r in disc.radii) if disc.radii else float(disc.radius)
    ax.fill(V[:, 0], V[:, 1], color=color, alpha=alpha, label=label, zorder=1)
    ax.plot(np.append(V[:, 0], V[0, 0]), np.append(V[:, 1], V[0, 1]), color=color, lw=1.0 if polygon.n > 64 else 1.2,
            zorder=2)
    cm = np.array([float(com[0]), float(com[1])]) @ R.T + np.array(d, dtype=float)
    ax.plot(cm[0], cm[1], marker="o", color="black", ms=4 if small else 5, zorder=6)
    if not small:
        ax.annotate("CM", cm, textcoords="offset points", xytext=(4, 4), fontsize=7)
    n = polygon.n
    size = float(np.ptp(V[:, 0]) + np.ptp(V[:, 1])) / 2 or 1.0
    centre = V.mean(axis=0)
    if normals and n <= 24:
        scale = 0.12 * size
        for j in range(n):
            a, b = V[j], V[(j + 1) % n]
            t = b - a
            nn = np.array([-t[1], t[0]]) / (np.hypot(*t) or 1)
            ax.annotate("", (a + b) / 2 + nn * scale, (a + b) / 2,
                        arrowprops=dict(arrowstyle="->", color="#999999", lw=0.8))
    if labels:
        fs = 6 if n > 24 else 7
        for i in _labelled(n, named_vertices):
            out = V[i] - centre
            out = out / (np.hypot(*out) or 1)
            ax.annotate(f"v{i}", V[i], textcoords="offset points", xytext=tuple(9 * out), ha="center",
                        va="center", fontsize=fs, color="#333333", zorder=7)
        for j in _labelled(n, named_edges):
            a, b = V[j], V[(j + 1) % n]
            t = b - a
            nn = np.array([-t[1], t[0]]) / (np.hypot(*t) or 1)  # inward (counter-clockwise part)
            ax.annotate(f"e{j}", (a + b) / 2, textcoords="offset points", xytext=tuple(9 * nn), ha="center",
                        va="center", fontsize=fs, color="#777777", style="italic", zorder=7)
        # s = 0 at vertex 0 and the direction of increasing s along edge 0 (Fig. 2(a)).
        a, b = V[0], V[1 % n]
        t = b - a
        step = min(np.hypot(*t), 0.18 * size)
        tip = a + t / (np.hypot(*t) or 1) * step
        ax.plot(*a, marker="s", color="black", ms=5, zorder=8)
        ax.annotate("", tip, a, arrowprops=dict(arrowstyle="-|>", color="black", lw=1.4), zorder=8)
        ax.annotate("s = 0", a, textcoords="offset points", xytext=(-4, -11), ha="right", fontsize=7, zorder=8)
    radii = radius if isinstance(radius, tuple) else (radius, radius)
    for f, rf in zip(fingers, radii):
        x, y = float(f[0]), float(f[1])
        if rf > 0:
            from matplotlib.patches import Circle

            ax.add_patch(Circle((x, y), rf, color="#d95f02", alpha=0.8))
        ax.plot(x, y, marker="^", color="#d95f02", ms=7 if small else 9, mec="black", zorder=8)
    ax.set_aspect("equal")
    ax.margins(0.12)
    if small:  # a panel of the depth figure: the picture, not its coordinates
        ax.set_xticks([])
        ax.set_yticks([])


def _outside_legend(ax, ncol: int = 3) -> None:
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=ncol, fontsize=7,
                  frameon=False)


def _save(fig, plt, path: str) -> str:
    # The legends sit outside the axes: the tight bounding box keeps them (and the titles) whole.
    # It is the figure's one layout pass (spacing is fixed where the axes are made; no
    # tight_layout, which would lay out every text once more).
    fig.savefig(path, dpi=DPI, bbox_inches="tight", pad_inches=0.12)
    plt.close(fig)
    return path


def _piece_width(n: int, stability: str) -> float:
    if stability == "basket":
        return 2.6 if n <= 24 else 1.8
    return 2.4 if n <= 24 else (1.0 if n <= 64 else 0.5)


def plot_layout(scene, path: str, layout=None) -> str:
    """Contact space with sigma contours and the equilibrium stances (paper Figs. 2(b), 3).

    Green: basket pieces; red: unstable; grey: degenerate (baskets drawn on top).  The part is
    drawn beside it with its labelled vertices, ``s = 0`` and the direction of ``s``, and the
    contact ranges of the basket pieces on its boundary.

    Examples
    --------
    >>> import tempfile, os
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]})
    >>> out = plot_layout(s, os.path.join(tempfile.mkdtemp(), "layout.png"))
    >>> os.path.getsize(out) > 0
    True
    """
    from matplotlib.collections import LineCollection, PolyCollection

    from ..api import layout as compute_layout
    from ..api import problem_of

    scene = problem_of(scene)
    plt = _plt()
    L = layout if layout is not None else compute_layout(scene)
    B, B2 = _boundaries(scene)
    n = B.P.n
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 6.2), gridspec_kw={"width_ratios": [1.25, 1], "wspace": 0.42})
    S1, S2, sig = _sigma_field(B, B2=B2)
    _sigma_background(fig, ax, S1, S2, sig, levels=14)
    segs: Dict[str, List] = {"basket": [], "unstable": [], "degenerate": []}
    dots: Dict[str, List] = {"basket": [], "unstable": [], "degenerate": []}
    regions: Dict[str, List] = {"basket": [], "unstable": [], "degenerate": []}
    on_part: List = []  # basket contact ranges on the part: (finger, edge, u0, u1)
    counts: Dict[str, int] = {}
    for p in L.pieces:
        st = str(p.stability)
        counts[st] = counts.get(st, 0) + 1
        (e1, a1), (e2, a2) = p.start
        (f1, b1), (f2, b2) = p.end
        if p.region:
            regions[st].append([(B.s(e1, a), B2.s(e2, b)) for a, b in p.region])
            continue
        a = (B.s(e1, a1), B2.s(e2, a2))
        b = (B.s(f1, b1), B2.s(f2, b2))
        if a == b:
            dots[st].append(a)
        else:
            segs[st].append((a, b))
        if st == "basket":
            on_part.append((0, e1, float(a1), f1, float(b1)))
            on_part.append((1, e2, float(a2), f2, float(b2)))
    for st in ("degenerate", "unstable", "basket"):
        col = COLORS[st]
        lab = f"{st} ({counts[st]:,} piece{'s' if counts[st] != 1 else ''})" if counts.get(st) else None
        if regions[st]:
            ax.add_collection(PolyCollection(regions[st], facecolor=col, alpha=0.45, edgecolor="none",
                                             zorder=ZORDER[st], label=lab))
            lab = None
        if segs[st]:
            alpha = 1.0 if st == "basket" or n <= 24 else 0.55
            ax.add_collection(LineCollection(segs[st], colors=col, linewidths=_piece_width(n, st), alpha=alpha,
                                             zorder=ZORDER[st], label=lab, capstyle="round"))
            lab = None
        if dots[st]:
            xy = np.array(dots[st])
            big = n > 24 and st != "basket"  # many point pieces: small and translucent under the baskets
            ax.scatter(xy[:, 0], xy[:, 1], s=14 if n <= 24 else (3 if big else 6), color=col,
                       alpha=0.5 if big else 1.0, linewidths=0, zorder=ZORDER[st] + 0.5, label=lab)
    named: Tuple[List[int], List[int]] = ([], [])
    if scene.fingers is not None:
        c1, c2 = scene.fingers
        named = ([c1.edge], [c2.edge])
        ax.plot(B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u), marker="*", color="gold", mec="black", ms=14, ls="none",
                label="the scene's fingers", zorder=10)
    _contact_axes(ax, B, "contact space U: σ contours and equilibrium stances", B2, named)
    _outside_legend(ax)
    _draw_part(ax2, scene.polygon, scene.center_of_mass, scene.finger_points or (), normals=True,
               disc=scene.reduction, labels=True, named_vertices=named[0] + named[1],
               named_edges=named[0] + named[1])
    if on_part:
        lines = []
        for finger, e, u0, f, u1 in on_part:
            Bi = B if finger == 0 else B2
            if f != e:  # a piece ending at the next vertex: the edge up to it
                u1 = 1.0
            a, b = Bi.V[e % Bi.P.n], Bi.V[(e + 1) % Bi.P.n]
            lines.append((a + (b - a) * u0, a + (b - a) * u1))
        ax2.add_collection(LineCollection(lines, colors=COLORS["basket"], linewidths=4 if n <= 24 else 2.5,
                                          zorder=5, capstyle="round",
                                          label="contacts of basket stances (either finger)"))
        pts = np.array([p for seg in lines for p in seg])
        ax2.scatter(pts[:, 0], pts[:, 1], s=10 if n <= 24 else 3, color=COLORS["basket"], zorder=5)
    ax2.set_title("the part at its pose (gravity −y)", fontsize=10)
    _outside_legend(ax2, ncol=1)
    return _save(fig, plt, path)


def _boundaries(scene):
    """Float arclength bookkeeping of finger 1's and finger 2's polygons (one object if shared)."""
    P1, P2 = scene.polygons
    B = _Boundary(P1)
    return B, (B if P2 is P1 else _Boundary(P2))


def _segment_samples(tracer, seg, B: _Boundary, k: int = 60, B2: _Boundary = None):
    B2 = B if B2 is None else B2
    if seg.kind == "line":
        a = seg.start
        b = seg.end
        return [(B.s(*a.f1), B2.s(*a.f2)), (B.s(*b.f1), B2.s(*b.f2))]
    arc = tracer.arc(seg.j, seg.k)
    t0, t1 = float(seg.t_start), float(seg.t_end)
    D = float(arc.D)
    N1 = [float(c) for c in arc.N1]
    N2 = [float(c) for c in arc.N2]
    out = []
    for t in np.linspace(t0, t1, k):
        m = 1 + t * t
        out.append((B.s(seg.j, peval(N1, t) / (D * m)), B2.s(seg.k, peval(N2, t) / (D * m))))
    return out


def _pose_of(tracer, pt):
    """World placement (rotation, translation) of the part at a contour point."""
    c, s = float(pt.c), float(pt.s)
    p1 = tracer.P.point(pt.f1[0], pt.f1[1])
    p1 = (float(p1[0]), float(p1[1]))
    x1 = (float(tracer.x1[0]), float(tracer.x1[1]))
    d = (x1[0] - (c * p1[0] - s * p1[1]), x1[1] - (s * p1[0] + c * p1[1]))
    return (c, s), d


def _single_pose(scene, st):
    """World placement of the part at a single-finger stance (finger ``st.finger`` touching)."""
    c, s = float(st.rotation[0]), float(st.rotation[1])
    xi = scene.finger_points[st.finger]
    Pi = scene.polygons[st.finger]
    p = Pi.point(st.feature, st.u) if st.kind == "edge" else Pi.vertex(st.feature)
    p = (float(p[0]), float(p[1]))
    return (c, s), (float(xi[0]) - (c * p[0] - s * p[1]), float(xi[1]) - (s * p[0] + c * p[1]))


def _fmt(x, digits: int = 6) -> str:
    """A float of an exact value for a figure (the exact value is in the reports)."""
    from ..numbers.ball import Ball

    if x is None:
        return "—"
    if isinstance(x, Ball) and x.has_exact:
        x = x.exact()
    try:
        return f"{float(x):.{digits}g}"
    except (OverflowError, TypeError, ValueError):
        return str(x)


def theorem1_stances(res) -> List[Dict[str, Any]]:
    """The four quantities of Theorem 1 (paper section III) of a depth result, for the figures.

    One entry per ``h⁻, h⁺`` (the first two-finger stance each way along the sigma0-contour) and
    ``h₁, h₂`` (the lowest single-finger saddle of finger 1 / 2 swept by the contour), each
    ``{"name", "kind", "stance", "relative_height", "limiting", "single"}``; a quantity with no
    stance has ``stance`` None.

    Examples
    --------
    >>> from exactgrasp import depth, load_scene
    >>> r = depth(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                       "fingers": [["1", "-1"], ["3", "-1"]]}), fast=True)
    >>> [(t["name"], t["stance"] is not None) for t in theorem1_stances(r)]
    [('h⁻', True), ('h⁺', True), ('h₁', True), ('h₂', True)]
    """
    from ..numbers.kernel import to_algebraic

    lim = {id(c.stance) for c in res.limiting}
    h0 = to_algebraic(res.h0)
    out = []
    for label, name in (("-", "h⁻"), ("+", "h⁺")):
        tr = next((t for t in res.traces if t.label == label), None)
        st = tr.stop if tr is not None else None
        out.append({"name": name, "kind": (f"{st.kind} stance" if st is not None else
                                           ("the contour closes" if tr is not None and tr.closed else "no stance")),
                    "stance": st, "single": False, "limiting": st is not None and id(st) in lim,
                    "relative_height": (to_algebraic(st.height) - h0) if st is not None else None})
    for finger, name in ((0, "h₁"), (1, "h₂")):
        best = None
        for st, swept in res.single:
            if st.finger != finger or not (swept and st.free):
                continue
            h = to_algebraic(st.height)
            if h > h0 and (best is None or h < best[0]):
                best = (h, st)
        st = best[1] if best else None
        out.append({"name": name, "kind": (f"single-finger {st.kind} saddle (finger {finger + 1})" if st else
                                           f"no single-finger saddle of finger {finger + 1} swept"),
                    "stance": st, "single": True, "limiting": st is not None and id(st) in lim,
                    "relative_height": (best[0] - h0) if best else None})
    return out


def _stance_panel(ax, scene, res, entry, highlight: bool) -> None:
    x1, x2 = scene.finger_points
    st = entry["stance"]
    if st is None:
        ax.text(0.5, 0.5, f"{entry['name']}: {entry['kind']}", ha="center", va="center", fontsize=8,
                transform=ax.transAxes, wrap=True)
        ax.set_axis_off()
        return
    if entry["single"]:
        rot, d = _single_pose(scene, st)
    else:
        rot, d = _pose_of(res.tracer, st.point)
    _draw_part(ax, scene.polygon, scene.center_of_mass, (), color="#bbbbbb", alpha=0.15, small=True)
    _draw_part(ax, scene.polygon, scene.center_of_mass, (x1, x2), rotation=rot, d=d, disc=scene.reduction,
               small=True, color="#d73027" if highlight else "#4575b4")
    tag = " — limiting" if highlight else ""
    ax.set_title(f"{entry['name']} = {_fmt(entry['relative_height'])}{tag}\n{entry['kind']}", fontsize=8,
                 color="#b2182b" if highlight else "black")
    if highlight:
        for sp in ax.spines.values():
            sp.set_color("#b2182b")
            sp.set_linewidth(2.2)


def _depth_summary(res) -> str:
    bits = []
    if res.escape is not None:
        esc = res.escape
        from ..numbers.kernel import to_algebraic

        h0 = to_algebraic(res.h0)
        lo = _fmt(to_algebraic(esc.lower) - h0) if esc.lower is not None else "0"
        hi = _fmt(to_algebraic(esc.upper) - h0) if esc.upper is not None else "∞"
        if esc.caged:
            bits.append("proved: caged (no escape)")
        elif esc.certified and res.depth is not None:
            bits.append(f"proved depth = {_fmt(res.depth)} in ({lo}, {hi}]")
        else:
            bits.append(f"proof stopped ({esc.budget}): depth in ({lo}, {hi}]")
    bits.append(f"contour search (fast) = {_fmt(res.fast_depth)}")
    if res.first_puncture is not None:
        bits.append(f"first puncture (Theorem 1) = {_fmt(res.first_puncture)}")
    return "   ·   ".join(bits)


def plot_depth(scene, path: str, result=None) -> str:
    """The sigma0-contour with the basket point and numbered stances (Figs. 4(b), 7(b), 9(b)),
    the part at the basket and each stance of Theorem 1 in its own panel (Figs. 5, 6, 8, 10).

    The contour picture is the contour search's (``depth(..., fast=True)`` suffices); when the
    result carries the proved escape (:mod:`exactgrasp.basket.proved`), its critical point is
    marked and its bracket written under the figure.  A grasp that is not a basket is drawn
    too: the fingers' point in contact space and the reason.

    Examples
    --------
    >>> import tempfile, os
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> os.path.getsize(plot_depth(s, os.path.join(tempfile.mkdtemp(), "d.png"))) > 0
    True
    """
    from matplotlib.collections import LineCollection

    from ..api import depth as compute_depth
    from ..api import problem_of

    scene = problem_of(scene)
    dsc = scene.reduction
    plt = _plt()
    res = result if result is not None else compute_depth(scene, fast=True)
    if not res.basket:
        return _not_a_basket(scene, path, res.reason, "depth")
    tracer = res.tracer
    B, B2 = _boundaries(scene)
    entries = theorem1_stances(res)
    shown = {id(e["stance"]) for e in entries if e["stance"] is not None}
    extra = [c for c in res.limiting if id(c.stance) not in shown][:1]
    fig = plt.figure(figsize=(17, 7.4))
    gs = fig.add_gridspec(2, 4, width_ratios=[2.3, 1, 1, 1], wspace=0.28, hspace=0.42, bottom=0.1)
    ax = fig.add_subplot(gs[:, 0])
    S1, S2, sig = _sigma_field(B, B2=B2)
    s0 = float(res.sigma0)
    _sigma_background(fig, ax, S1, S2, sig, levels=12, mark=s0)
    ax.contour(S1, S2, sig, levels=[s0], colors="#6baed6", linewidths=0.9, linestyles="dotted", zorder=2)
    lines = [np.array(_segment_samples(tracer, seg, B, B2=B2)) for tr in res.traces for seg in tr.segments]
    if lines:
        ax.add_collection(LineCollection(lines, colors="#08519c", linewidths=2.2, zorder=4,
                                         label="σ₀-contour traced from the basket"))
    c1, c2 = scene.fingers
    g = (B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u))
    ax.plot(*g, "o", color=COLORS["basket"], ms=11, mec="black", zorder=8, label="1: the basket grasp")
    named: Tuple[List[int], List[int]] = ([c1.edge], [c2.edge])
    _contact_axes(ax, B, "σ₀-contour from the basket (dotted: the whole σ₀ level set)", B2, named)
    _annotate_inside(ax, "1", g)
    num = 2
    for e in entries[:2]:
        st = e["stance"]
        if st is None:
            continue
        xy = (B.s(*st.point.f1), B2.s(*st.point.f2))
        ax.plot(*xy, "o", color=COLORS["unstable"], ms=10, mec="black", zorder=8,
                label="two-finger stances h⁻, h⁺" if num == 2 else None)
        if e["limiting"]:
            ax.plot(*xy, "o", ms=17, mfc="none", mec="#b2182b", mew=2, zorder=8, label="limiting stance")
        _annotate_inside(ax, f"{num} ({e['name']})", xy)
        num += 1
    esc = res.escape
    for crit in (esc.critical if esc is not None else []):
        if all(c is not None for c in crit.contacts):
            (a1, b1), (a2, b2) = crit.contacts
            xy = (B.s(a1, b1), B2.s(a2, b2))
            ax.plot(*xy, "D", color="#762a83", ms=9, mec="black", zorder=9,
                    label=f"proved escape: critical point ({crit.kind})")
    _outside_legend(ax, ncol=2)
    axb = fig.add_subplot(gs[0, 1])
    x1, x2 = scene.finger_points
    _draw_part(axb, scene.polygon, scene.center_of_mass, (x1, x2), disc=dsc, labels=True,
               named_vertices=named[0] + named[1], named_edges=named[0] + named[1], small=True)
    axb.set_title(f"1: basket grasp, h₀ = {_fmt(res.h0, 4)}", fontsize=9)
    slots = [gs[0, 2], gs[0, 3], gs[1, 1], gs[1, 2], gs[1, 3]]
    for slot, e in zip(slots, entries):
        _stance_panel(fig.add_subplot(slot), scene, res, e, e["limiting"])
    for slot, c in zip(slots[len(entries):], extra):
        e = {"name": "limiting", "kind": ("two-finger " if c.source.is_contour else "single-finger ")
             + f"{c.stance.kind} stance on the escape route", "stance": c.stance,
             "single": not c.source.is_contour, "limiting": True, "relative_height": res.fast_depth}
        _stance_panel(fig.add_subplot(slot), scene, res, e, True)
    fig.text(0.5, 0.005, _depth_summary(res), ha="center", va="bottom", fontsize=9)
    return _save(fig, plt, path)


def _not_a_basket(scene, path: str, reason: str, what: str) -> str:
    """The picture of fingers that do not form a basket: where they are, and why not."""
    plt = _plt()
    B, B2 = _boundaries(scene)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5.8), gridspec_kw={"width_ratios": [1.2, 1], "wspace": 0.42})
    S1, S2, sig = _sigma_field(B, B2=B2)
    _sigma_background(fig, ax, S1, S2, sig)
    c1, c2 = scene.fingers
    ax.plot(B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u), marker="*", color="gold", mec="black", ms=14, ls="none",
            label="the scene's fingers", zorder=10)
    _contact_axes(ax, B, f"no {what}: not a basket grasp", B2, ([c1.edge], [c2.edge]))
    _outside_legend(ax)
    _draw_part(ax2, scene.polygon, scene.center_of_mass, scene.finger_points, disc=scene.reduction, labels=True,
               named_vertices=[c1.edge, c2.edge], named_edges=[c1.edge, c2.edge])
    ax2.set_title("the part and its fingers", fontsize=10)
    fig.text(0.5, 0.01, f"not a basket grasp: {reason}", ha="center", fontsize=9, wrap=True)
    return _save(fig, plt, path)


def _torus_components(band: np.ndarray) -> np.ndarray:
    """Connected components of a boolean grid on the torus (the grid's last row/column is its first).

    ``scipy.ndimage.label`` labels the square; components touching across a seam are then
    merged (union-find over the seam pairs), so a flood through the seam is one region.
    """
    from scipy import ndimage

    lab, k = ndimage.label(band)
    parent = list(range(k + 1))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in ((lab[:, 0], lab[:, -1]), (lab[0, :], lab[-1, :])):
        for x, y in zip(a.tolist(), b.tolist()):
            if x and y:
                rx, ry = find(x), find(y)
                if rx != ry:
                    parent[rx] = ry
    roots = np.array([find(i) for i in range(k + 1)])
    return roots[lab]


def plot_drop_off(scene, path: str, result=None) -> str:
    """The flooded region of contact space up to the saddle (Fig. 12), and the part at the
    drop-off pose between the opened fingers (Fig. 11(c)).

    Contact space is a torus: the flood is followed across the seams (``s = 0`` and ``s = L``
    are one line), so a region through a seam is drawn on both sides, which are marked.

    Examples
    --------
    >>> import tempfile, os
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> os.path.getsize(plot_drop_off(s, os.path.join(tempfile.mkdtemp(), "f.png"))) > 0
    True
    """
    from ..api import drop_off, problem_of

    scene = problem_of(scene)
    plt = _plt()
    # The picture is of contact space: the water filling (the proved opening is not drawn here).
    res = result if result is not None else drop_off(scene, fast=True)
    if not res.basket:
        return _not_a_basket(scene, path, res.reason, "drop-off")
    _paper_s1 = res.paper_sigma1 if res.paper_sigma1 is not None else res.sigma1
    B, B2 = _boundaries(scene)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 6.2), gridspec_kw={"width_ratios": [1.25, 1], "wspace": 0.42})
    m = 260
    S1, S2, sig = _sigma_field(B, m, B2)
    s0 = float(res.sigma0)
    _sigma_background(fig, ax, S1, S2, sig, levels=12, mark=s0)
    c1, c2 = scene.fingers
    g = (B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u))
    named: Tuple[List[int], List[int]] = ([c1.edge], [c2.edge])
    if _paper_s1 is not None:
        s1 = float(_paper_s1)
        band = (sig >= s0) & (sig <= s1)
        try:
            lab = _torus_components(band)
            i = int(round(g[1] / B2.L * (m - 1)))
            jx = int(round(g[0] / B.L * (m - 1)))
            near = lab[max(0, i - 3):i + 4, max(0, jx - 3):jx + 4]
            ids = set(near[near > 0].ravel().tolist())
            band = np.isin(lab, list(ids)) if ids else band
        except ImportError:  # pragma: no cover - scipy is a dependency
            pass
        ax.contourf(S1, S2, band.astype(float), levels=[0.5, 1.5], colors=["#9ecae1"], alpha=0.75, zorder=2)
        ax.plot([], [], color="#9ecae1", lw=8, label="flooded: σ₀ ≤ σ ≤ σ₁ (sampled, display only)")
        ax.contour(S1, S2, sig, levels=[s0], colors="#08519c", linewidths=1.2, zorder=3)
        ax.plot([], [], color="#08519c", lw=1.2, label=f"σ₀ = {_fmt(s0)}")
        ax.contour(S1, S2, sig, levels=[s1], colors="#d73027", linewidths=0.9, linestyles="dashed", zorder=3)
        ax.plot([], [], color="#d73027", lw=0.9, ls="--", label=f"σ₁ = {_fmt(s1)}")
        for k, sd in enumerate(res.saddles):
            (e1, u1), (e2, u2) = sd.contacts
            named[0].append(e1)
            named[1].append(e2)
            xy = (B.s(e1, u1), B2.s(e2, u2))
            ax.plot(*xy, "X", color=COLORS["unstable"], ms=12, mec="black", zorder=9,
                    label="saddle (the part slips through)" if k == 0 else None)
    # The torus seams: s = 0 and s = L are the same contact.
    for v in (0.0, B.L):
        ax.axvline(v, color="#444444", lw=2.0, ls=(0, (4, 3)), zorder=6)
    for v in (0.0, B2.L):
        ax.axhline(v, color="#444444", lw=2.0, ls=(0, (4, 3)), zorder=6)
    ax.plot([], [], color="#444444", lw=2.0, ls=(0, (4, 3)), label="torus seams (left = right, bottom = top)")
    ax.plot(*g, "o", color=COLORS["basket"], ms=10, mec="black", zorder=9, label="the basket grasp")
    _contact_axes(ax, B, "drop-off: the flooded basin up to the saddle", B2, named)
    _outside_legend(ax, ncol=2)
    if res.pose is not None:
        (c, s) = res.pose["rotation"]
        c, s = float(c), float(s)
        x1, x2 = scene.finger_points
        w = np.array([float(x1[0]) - float(x2[0]), float(x1[1]) - float(x2[1])])
        mid = np.array([(float(x1[0]) + float(x2[0])) / 2, (float(x1[1]) + float(x2[1])) / 2])
        f1 = mid + w / 2 * float(_paper_s1) / s0
        f2 = mid - w / 2 * float(_paper_s1) / s0
        p1 = res.pose["points_body"][0]
        p1 = np.array([float(p1[0]), float(p1[1])])
        d = f1 - np.array([c * p1[0] - s * p1[1], s * p1[0] + c * p1[1]])
        _draw_part(ax2, scene.polygon, scene.center_of_mass, (), color="#bbbbbb", alpha=0.15)
        _draw_part(ax2, scene.polygon, scene.center_of_mass, (f1, f2), rotation=(c, s), d=d,
                   disc=scene.reduction, labels=True, named_vertices=named[0] + named[1],
                   named_edges=named[0] + named[1])
        ax2.set_title(f"drop-off pose (water filling): σ₁ = {_fmt(_paper_s1)}, margin σ₁ − σ₀ = {_fmt(_paper_s1 - res.sigma0, 4)}",
                      fontsize=10)
    else:
        _draw_part(ax2, scene.polygon, scene.center_of_mass, scene.finger_points, disc=scene.reduction,
                   labels=True)
        ax2.set_title("no drop-off opening: " + "; ".join(res.notes)[:90], fontsize=9)
    return _save(fig, plt, path)
