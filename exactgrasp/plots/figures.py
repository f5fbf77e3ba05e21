"""Figure builders (see the package docstring)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..contact.space import edge_lengths
from ..numbers.upoly import peval

COLORS = {"basket": "#1a9850", "unstable": "#d73027", "degenerate": "#888888"}


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        from ..errors import ExactGraspError

        raise ExactGraspError('plots need matplotlib: pip install "exactgrasp[plot]"') from exc
    return plt


class _Boundary:
    """Float arclength bookkeeping for drawing (never used for decisions)."""

    def __init__(self, polygon) -> None:
        self.P = polygon
        self.len = [float(x) for x in edge_lengths(polygon, 20)]
        self.cum = np.concatenate([[0.0], np.cumsum(self.len)])
        self.L = float(self.cum[-1])

    def s(self, edge: int, u: Any) -> float:
        e = edge % self.P.n
        return float(self.cum[e] + float(u) * self.len[e])

    def point(self, s: np.ndarray) -> np.ndarray:
        s = np.mod(s, self.L)
        e = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, self.P.n - 1)
        u = (s - self.cum[e]) / np.array(self.len)[e]
        V = np.array([[float(x), float(y)] for x, y in self.P.vertices])
        a = V[e]
        b = V[(e + 1) % self.P.n]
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


def _contact_axes(ax, B: _Boundary, title: str, B2: _Boundary = None) -> None:
    B2 = B if B2 is None else B2
    for c in B.cum:
        ax.axvline(c, color="#cccccc", lw=0.6, zorder=0)
    for c in B2.cum:
        ax.axhline(c, color="#cccccc", lw=0.6, zorder=0)
    if B2 is B:  # with two polygons the fingers never share a contact point: no diagonal
        ax.plot([0, B.L], [0, B.L], color="black", lw=1.5, label="diagonal Δ (obstacle)")
    ax.set_xlim(0, B.L)
    ax.set_ylim(0, B2.L)
    ax.set_aspect("equal")
    ax.set_xlabel("s₁ (finger 1 arclength)")
    ax.set_ylabel("s₂ (finger 2 arclength)")
    ax.set_title(title, fontsize=10)
    for set_ticks, Bi in ((ax.set_xticks, B), (ax.set_yticks, B2)):
        ticks = [(Bi.cum[i] + Bi.cum[i + 1]) / 2 for i in range(Bi.P.n)]
        if Bi.P.n <= 24:
            set_ticks(ticks, [f"e{i}" for i in range(Bi.P.n)], fontsize=7)


def _draw_part(ax, polygon, com, fingers=(), rotation=(1.0, 0.0), d=(0.0, 0.0), normals=False,
               color="#4575b4", alpha=0.35, label=None, radius=0.0, disc=None) -> None:
    c, s = float(rotation[0]), float(rotation[1])
    R = np.array([[c, -s], [s, c]])
    if disc is not None:
        # Disc fingers (exactgrasp.fingers.disc): draw the part B, the expanded polygon(s) P_i dashed, the discs.
        polys = disc.polygons or (polygon,)
        for k, Pk in enumerate(polys):
            if k == 1 and (Pk is polys[0] or disc.radii[1] == 0):
                continue
            if k == 0 and disc.radii and disc.radii[0] == 0:
                continue
            Vp = np.array([[float(x), float(y)] for x, y in Pk.vertices]) @ R.T + np.array(d, dtype=float)
            ax.plot(np.append(Vp[:, 0], Vp[0, 0]), np.append(Vp[:, 1], Vp[0, 1]), color=color, lw=0.7, ls="--")
        polygon = disc.source.polygon
        radius = tuple(float(r) for r in disc.radii) if disc.radii else float(disc.radius)
    V = np.array([[float(x), float(y)] for x, y in polygon.vertices]) @ R.T + np.array(d, dtype=float)
    ax.fill(V[:, 0], V[:, 1], color=color, alpha=alpha, label=label)
    ax.plot(np.append(V[:, 0], V[0, 0]), np.append(V[:, 1], V[0, 1]), color=color, lw=1.2)
    cm = np.array([float(com[0]), float(com[1])]) @ R.T + np.array(d, dtype=float)
    ax.plot(cm[0], cm[1], marker="o", color="black", ms=5)
    ax.annotate("CM", cm, textcoords="offset points", xytext=(4, 4), fontsize=7)
    if normals:
        n = polygon.n
        scale = 0.12 * float(np.ptp(V[:, 0]) + np.ptp(V[:, 1])) / 2
        for j in range(n):
            a, b = V[j], V[(j + 1) % n]
            mid = (a + b) / 2
            t = b - a
            nn = np.array([-t[1], t[0]]) / (np.hypot(*t) or 1)
            ax.annotate("", mid + nn * scale, mid, arrowprops=dict(arrowstyle="->", color="#999999", lw=0.8))
            ax.annotate(f"e{j}", mid, textcoords="offset points", xytext=(-4, -10), fontsize=6, color="#555555")
    radii = radius if isinstance(radius, tuple) else (radius, radius)
    for f, rf in zip(fingers, radii):
        x, y = float(f[0]), float(f[1])
        if rf > 0:
            ax.add_patch(__import__("matplotlib.patches", fromlist=["Circle"]).Circle((x, y), rf,
                                                                                  color="#d95f02", alpha=0.8))
        ax.plot(x, y, marker="^", color="#d95f02", ms=9, mec="black")
    ax.set_aspect("equal")


def plot_layout(scene, path: str, layout=None) -> str:
    """Contact space with sigma contours and the equilibrium stances (paper Figs. 2(b), 3).

    Green: basket pieces; red: unstable; grey: degenerate.  The part is drawn
    beside it with its inward normals and centre of mass.

    Examples
    --------
    >>> import tempfile, os
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]})
    >>> out = plot_layout(s, os.path.join(tempfile.mkdtemp(), "layout.png"))
    >>> os.path.getsize(out) > 0
    True
    """
    from ..api import layout as compute_layout
    from ..api import problem_of

    scene = problem_of(scene)
    plt = _plt()
    L = layout if layout is not None else compute_layout(scene)
    B, B2 = _boundaries(scene)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5.6), gridspec_kw={"width_ratios": [1.15, 1]})
    S1, S2, sig = _sigma_field(B, B2=B2)
    ax.contour(S1, S2, sig, levels=14, colors="#b0c4de", linewidths=0.5)
    _contact_axes(ax, B, "contact space U: σ contours and equilibrium stances", B2)
    seen = set()
    for p in L.pieces:
        col = COLORS[p.stability]
        lab = p.stability if p.stability not in seen else None
        seen.add(p.stability)
        if p.region:
            (e1, _), (e2, _) = p.start
            xs = [B.s(e1, a) for a, _ in p.region]
            ys = [B2.s(e2, b) for _, b in p.region]
            ax.fill(xs, ys, color=col, alpha=0.45, label=lab)
            continue
        a = (B.s(*p.start[0]), B2.s(*p.start[1]))
        b = (B.s(*p.end[0]), B2.s(*p.end[1]))
        if a == b:
            ax.plot(*a, marker="o", color=col, ms=4, label=lab)
        else:
            ax.plot([a[0], b[0]], [a[1], b[1]], color=col, lw=2.4, label=lab)
    if scene.fingers is not None:
        c1, c2 = scene.fingers
        ax.plot(B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u), marker="*", color="gold", mec="black", ms=14,
                label="scene's fingers")
    ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
    _draw_part(ax2, scene.polygon, scene.center_of_mass, scene.finger_points or (), normals=True,
               disc=scene.reduction)
    ax2.set_title("the part at its pose (gravity −y)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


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


def plot_depth(scene, path: str, result=None) -> str:
    """The sigma0-contour with the basket point and numbered stances (Figs. 4(b), 7(b), 9(b)),
    and the part at the basket and at each limiting stance (Figs. 5, 6, 8, 10).

    Examples
    --------
    >>> import tempfile, os
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> os.path.getsize(plot_depth(s, os.path.join(tempfile.mkdtemp(), "d.png"))) > 0
    True
    """
    from ..api import depth as compute_depth
    from ..api import problem_of
    from ..errors import NotAGraspError

    scene = problem_of(scene)
    dsc = scene.reduction
    plt = _plt()
    # The figure draws the contour search (the paper's Figure 8): its own value is fast_depth.
    res = result if result is not None else compute_depth(scene, fast=True)
    if not res.basket:
        raise NotAGraspError(f"no depth plot: {res.reason}")
    tracer = res.tracer
    B, B2 = _boundaries(scene)
    lim = res.limiting[:2]
    ties = len(res.limiting) - len(lim)
    ncols = 1 + 1 + max(1, len(lim))
    fig, axes = plt.subplots(1, ncols, figsize=(5.2 * ncols, 5.6))
    ax = axes[0]
    S1, S2, sig = _sigma_field(B, B2=B2)
    ax.contour(S1, S2, sig, levels=12, colors="#dde4ee", linewidths=0.5)
    ax.contour(S1, S2, sig, levels=[float(res.sigma0)], colors="#9ecae1", linewidths=0.8, linestyles="dotted")
    _contact_axes(ax, B, "σ₀-contour traced from the basket (dotted: full σ₀ level set)", B2)
    for tr in res.traces:
        for seg in tr.segments:
            xy = np.array(_segment_samples(tracer, seg, B, B2=B2))
            ax.plot(xy[:, 0], xy[:, 1], color="#08519c", lw=2.2)
    c1, c2 = scene.fingers
    ax.plot(B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u), "o", color=COLORS["basket"], ms=11, mec="black")
    ax.annotate("1", (B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u)), textcoords="offset points", xytext=(6, 6))
    num = 2
    for tr in res.traces:
        if tr.stop is not None:
            pt = tr.stop.point
            xy = (B.s(*pt.f1), B2.s(*pt.f2))
            ax.plot(*xy, "o", color=COLORS["unstable"], ms=10, mec="black")
            ax.annotate(f"{num} ({tr.label})", xy, textcoords="offset points", xytext=(6, 6), fontsize=8)
            num += 1
    x1, x2 = scene.finger_points
    _draw_part(axes[1], scene.polygon, scene.center_of_mass, (x1, x2), disc=dsc)
    axes[1].set_title(f"1: basket grasp, h₀ = {float(res.h0):.4g}", fontsize=10)
    for i, cand in enumerate(lim):
        axp = axes[2 + i]
        if cand.source.is_contour:
            rot, d = _pose_of(tracer, cand.stance.point)
            _draw_part(axp, scene.polygon, scene.center_of_mass, (x1, x2), rotation=rot, d=d, disc=dsc)
            what = f"{cand.stance.kind} stance"
        else:
            st = cand.stance
            c, s = float(st.rotation[0]), float(st.rotation[1])
            xi = (x1, x2)[st.finger]
            Pi = scene.polygons[st.finger]
            p = Pi.point(st.feature, st.u) if st.kind == "edge" else Pi.vertex(st.feature)
            p = (float(p[0]), float(p[1]))
            d = (float(xi[0]) - (c * p[0] - s * p[1]), float(xi[1]) - (s * p[0] + c * p[1]))
            _draw_part(axp, scene.polygon, scene.center_of_mass, (x1, x2), rotation=(c, s), d=d, disc=dsc)
            what = f"single-finger {st.kind} stance (finger {st.finger + 1})"
        _draw_part(axp, scene.polygon, scene.center_of_mass, (), color="#bbbbbb", alpha=0.15)
        more = f" (+{ties} tied)" if ties and i == len(lim) - 1 else ""
        proved = f", proved depth = {float(res.depth):.6g}" if res.escape is not None and res.depth is not None else ""
        axp.set_title(f"limiting: {what}{more}\ncontour search: {float(res.fast_depth):.6g}{proved}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_drop_off(scene, path: str, result=None) -> str:
    """The flooded region of contact space up to the saddle (Fig. 12), and the part at the
    drop-off pose between the opened fingers (Fig. 11(c))."""
    from ..api import drop_off, problem_of
    from ..errors import NotAGraspError

    scene = problem_of(scene)
    plt = _plt()
    res = result if result is not None else drop_off(scene)
    if not res.basket:
        raise NotAGraspError(f"no drop-off plot: {res.reason}")
    B, B2 = _boundaries(scene)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.5, 5.4))
    S1, S2, sig = _sigma_field(B, 260, B2)
    ax.contour(S1, S2, sig, levels=12, colors="#dde4ee", linewidths=0.5)
    s0 = float(res.sigma0)
    if res.sigma1 is not None:
        s1 = float(res.sigma1)
        band = (sig >= s0) & (sig <= s1)
        try:
            from scipy import ndimage

            lab, _ = ndimage.label(band)
            c1, c2 = scene.fingers
            i = int(round(B2.s(c2.edge, c2.u) / B2.L * (sig.shape[0] - 1)))
            jx = int(round(B.s(c1.edge, c1.u) / B.L * (sig.shape[1] - 1)))
            near = lab[max(0, i - 3):i + 4, max(0, jx - 3):jx + 4]
            ids = set(near[near > 0].ravel().tolist())
            band = np.isin(lab, list(ids)) if ids else band
        except ImportError:  # pragma: no cover
            pass
        ax.contourf(S1, S2, band.astype(float), levels=[0.5, 1.5], colors=["#9ecae1"], alpha=0.7)
        ax.contour(S1, S2, sig, levels=[s0], colors="#08519c", linewidths=1.2)
        ax.contour(S1, S2, sig, levels=[s1], colors="#d73027", linewidths=0.8, linestyles="dashed")
        for sd in res.saddles:
            (e1, u1), (e2, u2) = sd.contacts
            ax.plot(B.s(e1, u1), B2.s(e2, u2), "X", color=COLORS["unstable"], ms=11, mec="black")
    _contact_axes(ax, B, "flooded region σ₀ ≤ σ ≤ σ₁ (sampled, display only); X: saddle", B2)
    c1, c2 = scene.fingers
    ax.plot(B.s(c1.edge, c1.u), B2.s(c2.edge, c2.u), "o", color=COLORS["basket"], ms=10, mec="black")
    if res.pose is not None:
        (c, s) = res.pose["rotation"]
        c, s = float(c), float(s)
        x1, x2 = scene.finger_points
        w = np.array([float(x1[0]) - float(x2[0]), float(x1[1]) - float(x2[1])])
        mid = np.array([(float(x1[0]) + float(x2[0])) / 2, (float(x1[1]) + float(x2[1])) / 2])
        f1 = mid + w / 2 * float(res.sigma1) / s0
        f2 = mid - w / 2 * float(res.sigma1) / s0
        p1 = res.pose["points_body"][0]
        p1 = np.array([float(p1[0]), float(p1[1])])
        d = f1 - np.array([c * p1[0] - s * p1[1], s * p1[0] + c * p1[1]])
        _draw_part(ax2, scene.polygon, scene.center_of_mass, (f1, f2), rotation=(c, s), d=d,
                   disc=scene.reduction)
        _draw_part(ax2, scene.polygon, scene.center_of_mass, (), color="#bbbbbb", alpha=0.15)
        ax2.set_title(f"drop-off pose: σ₁ = {float(res.sigma1):.6g}, margin {float(res.margin):.4g}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
