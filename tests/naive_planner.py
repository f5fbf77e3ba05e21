"""A deliberately naive float grasp planner: the "other implementation" of the conformance tests.

It is what a quick implementation of the paper in doubles looks like, and it is wrong in the
ways exactgrasp's degenerate suite is built to catch: every test is "equal up to 1e-9"
(an absolute tolerance, whatever the scale), a tie of Lemma II.2 counts as a basket, fingers
on parallel horizontal edges are taken as a basket ("it rests flat"), a finger at a vertex is
taken to be on the edge that starts there, and the drop-off opening is the minimum width of
the convex hull (right for convex parts only).  It does not compute the depth (reported as
absent, so conform counts it as skipped).

Usage (the conformance schema on standard output)::

    python tests/naive_planner.py SCENE.json
"""
from __future__ import annotations

import json
import math
import sys

EPS = 1e-9


def _num(x):
    if isinstance(x, str) and "/" in x:
        p, q = x.split("/")
        return float(p) / float(q)
    return float(x)


def _area_centroid(V):
    a = cx = cy = 0.0
    n = len(V)
    for i in range(n):
        (x0, y0), (x1, y1) = V[i], V[(i + 1) % n]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    return a / 2, (cx / (3 * a), cy / (3 * a))


def _contact(V, p):
    n = len(V)
    for i in range(n):
        (x0, y0), (x1, y1) = V[i], V[(i + 1) % n]
        dx, dy = x1 - x0, y1 - y0
        L2 = dx * dx + dy * dy
        t = ((p[0] - x0) * dx + (p[1] - y0) * dy) / L2
        if -EPS <= t < 1 - EPS:
            qx, qy = x0 + t * dx, y0 + t * dy
            if math.hypot(qx - p[0], qy - p[1]) < EPS:
                return (-dy, dx)  # inward normal of a counter-clockwise edge
    raise SystemExit("finger not on the boundary")


def _hull(P):
    P = sorted(set(P))
    lower, upper = [], []
    for p in P:
        while len(lower) >= 2 and _cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(P):
        while len(upper) >= 2 and _cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _min_width(V):
    H = _hull(V)
    best = math.inf
    for i in range(len(H)):
        a, b = H[i], H[(i + 1) % len(H)]
        L = math.hypot(b[0] - a[0], b[1] - a[1])
        best = min(best, max(abs(_cross(a, b, p)) / L for p in H))
    return best


def plan(scene):
    V = [(_num(x), _num(y)) for x, y in scene["vertices"]]
    area, centroid = _area_centroid(V)
    if area < 0:
        V.reverse()
    com = tuple(map(_num, scene["center_of_mass"])) if "center_of_mass" in scene else centroid
    c1, c2 = [(_num(x), _num(y)) for x, y in scene["fingers"]]
    n1, n2 = _contact(V, c1), _contact(V, c2)
    det = n1[0] * n2[1] - n1[1] * n2[0]
    out = {"sigma1": _min_width(V)}
    if abs(det) < EPS:
        # parallel normals: "resting flat" when both push straight up
        out["basket"] = abs(n1[0]) < EPS and abs(n2[0]) < EPS and n1[1] > 0 and n2[1] > 0
        return out
    l1 = (0 * n2[1] - 1 * n2[0]) / det
    l2 = (n1[0] * 1 - n1[1] * 0) / det
    d = (c2[0] - c1[0], c2[1] - c1[1])
    rho1 = (d[0] * n2[1] - d[1] * n2[0]) / det
    rho2 = -(n1[0] * d[1] - n1[1] * d[0]) / det
    px, py = c1[0] + rho1 * n1[0], c1[1] + rho1 * n1[1]
    if l1 < -EPS or l2 < -EPS or abs(px - com[0]) > EPS:
        out["basket"] = False
        return out
    lemma = -l1 * rho1 * (n1[0] ** 2 + n1[1] ** 2) - l2 * rho2 * (n2[0] ** 2 + n2[1] ** 2) + (com[1] - py)
    out["basket"] = lemma < EPS  # "zero up to rounding" counted as stable
    return out


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as fh:
        print(json.dumps(plan(json.load(fh))))
