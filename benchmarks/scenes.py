"""Seeded benchmark scenes: convex and star-shaped polygons with a basket grasp, exact.

Families: ``convex`` and ``star`` (mirror-symmetric V, centre of mass on the axis) and
``convex-generic`` and ``star-generic`` (no symmetry: float mode can be measured on them).

Every scene is a plain mapping in the public scene format (exact rational strings), so it
can be fed to :func:`exactgrasp.load_scene` (a fresh :class:`~exactgrasp.Scene` per timed
call), written to JSON, or given to the brute-force reference.

Construction (all arithmetic in :class:`fractions.Fraction`, nothing rounded after the
vertices are fixed):

* **Directions.**  Vertex ``i`` of the upper arc lies on the ray at a strictly increasing
  angle.  The direction is an *exact rational unit vector*, the Pythagorean point
  ``((1 - t^2) / (1 + t^2), 2t / (1 + t^2))`` of the rational ``t`` nearest (denominator
  ``16 n``) to ``tan(phi / 2)`` for a jittered target angle, rotated by 90 degrees so the
  arc runs over the top of the part and ``t`` stays bounded.  ``t`` is strictly increasing,
  hence so is the angle.
* **convex**: arc vertices ``(a x, b y)`` on an ellipse (an affine image of points on the
  unit circle: strictly convex position).  **star**: arc vertices ``r_i (x, y)`` with
  seeded rational radii ``r_i`` in ``[0.55, 1]``: strictly increasing angles around the
  origin make a simple, star-shaped (and generically non-convex) polygon.
* **Centre of mass**: given explicitly at the origin (inside the part; a non-uniform
  mass distribution).  The area centroid would work too, but its denominators grow with
  ``n`` and would give the fingers 50-digit coordinates at ``n = 2048``, turning the
  benchmark into one of bignum arithmetic.
* **Basket.**  The part's bottom is a ``V`` of two long edges: the polygon's vertex 0 is
  ``(0, -h)`` below the origin, joined to the two ends of the arc at ``-90 +- beta``
  degrees (exactly symmetric about ``x = 0``).  Finger 1 goes on the left ``V`` edge
  (edge ``n - 1``), finger 2 on the right one (edge ``0``).  For point fingers on two edges the equilibria form a segment
  ``alpha u1 + beta u2 = gamma`` (paper Lemma II.1: the force balance fixes the
  multipliers, the moment balance is affine in the edge parameters); the generator scans
  ``u1`` over a rational grid, solves ``u2`` exactly, evaluates Lemma II.2's expression
  ``L`` (negative = basket) exactly, and takes the middle of the basket run.  The result is
  re-checked with ``exactgrasp.grasp_status(scene).basket`` and the exact vertex count
  (no collinear vertex merged) by :func:`verified_scene`.

* **Generic families** (``convex-generic``, ``star-generic``; ``GENERIC_FAMILIES``).  The
  symmetric families make many predicates exact ties (two escape barriers of exactly the
  same height), on which ``mode="float"`` declines by design; the generic ones are built the
  same seeded, exact way with every symmetry broken: the V's upper ends are drawn
  independently from short Pythagorean points (``_RIGHT_END_T``, ``_LEFT_END_T``, never
  mirror images), so the two V edges have different slopes; the bottom vertex is off the
  axis (convex: a seeded point of the triangle between the ends and the meeting point of
  the ellipse's tangents there, on a 1/20 grid, strictly convex checked exactly; star: at
  ``(+-k/20, -8/5)``); the centre of mass is a small off-axis rational ``(+-i/40, j/40)``
  (strictly inside, not above the bottom vertex).  The edge-edge equilibria on the V are
  solved exactly as above (:func:`_edge_pair_equilibria` is the general Lemma II.1/II.2
  computation for any two edges and any centre of mass); finger 1 is on the ``u = i/64``
  grid and finger 2 solved from the moment balance; from the middle third of the basket
  run the point with the shortest second finger is taken, so coordinates stay short (V and
  centre of mass: denominators below 10^4 at every n).  ``tests/test_benchmarks_smoke.py``
  checks that float mode gives a result on them.

No ``O(n^2)`` layout is needed to find the grasp, so generating and verifying a 2048-edge
scene takes well under a second.  ``exactgrasp.layout`` on small scenes lists the same edge-edge basket piece
(``tests/test_benchmarks_smoke.py`` checks this for the smallest size).
"""
from __future__ import annotations

import json
import math
import random
from fractions import Fraction
from pathlib import Path
from typing import Dict, Iterator, List, Sequence, Tuple

SYMMETRIC_FAMILIES = ("convex", "star")
GENERIC_FAMILIES = ("convex-generic", "star-generic")
FAMILIES = SYMMETRIC_FAMILIES + GENERIC_FAMILIES
SIZES = (8, 32, 128, 512, 2048)
GENERATOR_VERSION = 1
EXAMPLES_DIR = Path(__file__).resolve().parent.parent / "examples"

Point = Tuple[Fraction, Fraction]
ORIGIN: Point = (Fraction(0), Fraction(0))


# --------------------------------------------------------------------------- exact helpers
def _text(x: Fraction) -> str:
    x = Fraction(x)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _cross(a: Point, b: Point) -> Fraction:
    return a[0] * b[1] - a[1] * b[0]


def _sub(a: Point, b: Point) -> Point:
    return (a[0] - b[0], a[1] - b[1])


def _rot90(v: Point) -> Point:
    return (-v[1], v[0])


def _pyth(t: Fraction) -> Point:
    """Exact rational point of the unit circle at angle ``2 atan(t)``."""
    d = 1 + t * t
    return ((1 - t * t) / d, 2 * t / d)


def is_strictly_convex(vertices: Sequence[Point]) -> bool:
    n = len(vertices)
    return all(_cross(_sub(vertices[i], vertices[i - 1]), _sub(vertices[(i + 1) % n], vertices[i])) > 0
               for i in range(n))


def has_collinear_triple(vertices: Sequence[Point]) -> bool:
    n = len(vertices)
    return any(_cross(_sub(vertices[i], vertices[i - 1]), _sub(vertices[(i + 1) % n], vertices[i])) == 0
               for i in range(n))


def _inside(vertices: Sequence[Point], p: Point) -> bool:
    """Whether ``p`` is strictly inside the simple polygon (exact even-odd ray cast; ``p``
    on no edge)."""
    inside = False
    n = len(vertices)
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        if _cross(_sub(b, a), _sub(p, a)) == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) \
                and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]):
            return False
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > p[0]:
                inside = not inside
    return inside


def angles_increasing(vertices: Sequence[Point], centre: Point = (Fraction(0), Fraction(0))) -> bool:
    """Exact check that the vertices wind once around ``centre`` with strictly increasing angle.

    Consecutive vertices must make a strict left turn as seen from ``centre`` (each step
    less than 180 degrees) and the steps must add up to exactly one turn; the latter is
    checked with floats, which is safe because the sum is an integer multiple of 2 pi and
    every step is bounded away from both 0 and pi.
    """
    n = len(vertices)
    total = 0.0
    for i in range(n):
        a, b = _sub(vertices[i], centre), _sub(vertices[(i + 1) % n], centre)
        if _cross(a, b) <= 0:
            return False
        total += math.atan2(float(_cross(a, b)), float(a[0] * b[0] + a[1] * b[1]))
    return abs(total - 2 * math.pi) < 1e-6


# --------------------------------------------------------------------------- polygons
def _directions(rng: random.Random, m: int, beta: float) -> List[Point]:
    """Exact unit vectors from the lower right (-90 + beta deg) over the top to the lower left."""
    denom = 16 * max(m, 8)
    step = (2 * math.pi - 2 * beta) / (m - 1)
    ts: List[Fraction] = []
    for i in range(m):
        jitter = 0.0 if i in (0, m - 1) else rng.uniform(-0.3, 0.3)
        # phi: world angle from -90 + beta up to 270 - beta (degrees); psi = phi - 90 in (-pi, pi).
        phi = -math.pi / 2 + beta + (i + jitter) * step
        psi = phi - math.pi / 2
        ts.append(Fraction(round(math.tan(psi / 2) * denom), denom))
    ts[-1] = -ts[0]  # exactly symmetric ends: the V is symmetric about x = 0
    if any(b <= a for a, b in zip(ts, ts[1:])):
        raise ValueError("direction parameters are not strictly increasing; use a larger denominator")
    # pyth(t) is at angle psi; rotating by +90 deg gives angle phi = psi + 90.
    return [_rot90(_pyth(t)) for t in ts]


# Parameters t of the V's upper ends in the generic families: Pythagorean points with
# hypotenuse 5, 29 or 73 (right end at -90 + 37..47 degrees) and 5, 29 or 97 (left end at
# 270 - 44..53 degrees), so the V edges have short coordinates at every n.
_RIGHT_END_T = (Fraction(-3), Fraction(-8, 3), Fraction(-5, 2), Fraction(-7, 3))
_LEFT_END_T = (Fraction(2), Fraction(9, 4), Fraction(7, 3), Fraction(5, 2))


def _generic_directions(rng: random.Random, m: int) -> List[Point]:
    """Like :func:`_directions`, but with *different*, short ends and no symmetry.

    The two ends (the upper ends of the V edges) are drawn independently from
    ``_RIGHT_END_T`` and ``_LEFT_END_T`` (never mirror images), so the V edges have short
    coordinates at every ``n`` and different slopes; the arc in between is jittered as in
    :func:`_directions` (denominator ``16 n``).
    """
    denom = 16 * max(m, 8)
    while True:
        t0, t_last = rng.choice(_RIGHT_END_T), rng.choice(_LEFT_END_T)
        if t_last != -t0:
            break
    psi0, psi1 = 2 * math.atan(float(t0)), 2 * math.atan(float(t_last))
    step = (psi1 - psi0) / (m - 1)
    ts: List[Fraction] = [t0]
    for i in range(1, m - 1):
        psi = psi0 + (i + rng.uniform(-0.3, 0.3)) * step
        ts.append(Fraction(round(math.tan(psi / 2) * denom), denom))
    ts.append(t_last)
    if any(b <= a for a, b in zip(ts, ts[1:])):
        raise ValueError("direction parameters are not strictly increasing; use a larger denominator")
    return [_rot90(_pyth(t)) for t in ts]


def _line_meet(p: Point, u: Point, q: Point, v: Point) -> Point:
    """The intersection of the lines ``p + s u`` and ``q + r v`` (not parallel), exactly."""
    s = _cross(_sub(q, p), v) / _cross(u, v)
    return (p[0] + s * u[0], p[1] + s * u[1])


def _height(p: Point) -> int:
    """Bits in the point's coordinates (numerators and denominators)."""
    return sum(x.numerator.bit_length() + x.denominator.bit_length() for x in p)


def _round_to(x: Fraction, den: int) -> Fraction:
    return Fraction(round(x * den), den)


def _polygon(family: str, n: int, rng: random.Random) -> List[Point]:
    if n < 5:
        raise ValueError("n must be at least 5")
    if family in GENERIC_FAMILIES:
        return _generic_polygon(family, n, rng)
    m = n - 1  # arc vertices; vertex 0 is the bottom of the V
    beta = math.radians(45)
    dirs = _directions(rng, m, beta)
    if family == "convex":
        a, b = Fraction(3, 2), Fraction(1)
        arc = [(a * x, b * y) for x, y in dirs]
    elif family == "star":
        arc = [(r * x, r * y) for (x, y), r in
               zip(dirs, (Fraction(rng.randint(55, 100), 100) for _ in range(m)))]
        # Both ends of the V at the full radius so the V edges are long.
        arc[0] = dirs[0]
        arc[-1] = dirs[-1]
    else:
        raise ValueError(f"unknown family {family!r}; expected one of {FAMILIES}")
    # The V's bottom.  Convex: between the ellipse and the meeting point of its tangents at
    # the arc's ends (y = -sqrt 2 for -90 +- 45 deg), so both ends stay strictly convex.
    # Star: a deeper V (any depth keeps the angles increasing around the origin).
    bottom = (Fraction(0), Fraction(-7, 5) if family == "convex" else Fraction(-8, 5))
    return [bottom] + arc


def _generic_polygon(family: str, n: int, rng: random.Random) -> List[Point]:
    """The generic (symmetry-free) variants: different V ends, bottom vertex off the axis."""
    m = n - 1
    dirs = _generic_directions(rng, m)
    if family == "convex-generic":
        a, b = Fraction(3, 2), Fraction(1)
        arc = [(a * x, b * y) for x, y in dirs]
        # Bottom: on the segment from the chord's midpoint M to the meeting point T of the
        # ellipse's tangents at the two ends (direction (-a y, b x) at (a x, b y)), at a seeded
        # fraction s of the way, rounded to a 1/20 grid.  Strictly inside the triangle
        # (ends, T) keeps all three corners strictly convex (checked exactly by the caller);
        # T is off the axis because the ends are not mirror images.
        (x0, y0), (x1, y1) = dirs[0], dirs[-1]
        T = _line_meet(arc[0], (-a * y0, b * x0), arc[-1], (-a * y1, b * x1))
        M = ((arc[0][0] + arc[-1][0]) / 2, (arc[0][1] + arc[-1][1]) / 2)
        s = Fraction(rng.randint(70, 85), 100)
        bottom = (_round_to(M[0] + s * (T[0] - M[0]), 20), _round_to(M[1] + s * (T[1] - M[1]), 20))
    elif family == "star-generic":
        arc = [(r * x, r * y) for (x, y), r in
               zip(dirs, (Fraction(rng.randint(55, 100), 100) for _ in range(m)))]
        arc[0] = dirs[0]
        arc[-1] = dirs[-1]
        # A deeper V whose bottom is offset sideways by a seeded +-(1/20 .. 1/5).
        bottom = (Fraction(rng.choice((-1, 1)) * rng.randint(1, 4), 20), Fraction(-8, 5))
    else:
        raise ValueError(f"unknown family {family!r}; expected one of {FAMILIES}")
    if bottom[0] == 0:
        bottom = (Fraction(1, 40), bottom[1])
    return [bottom] + arc


def _generic_com(rng: random.Random, bottom: Point) -> Point:
    """A centre of mass off the axis (and not above the V's bottom): small rational offsets."""
    while True:
        com = (Fraction(rng.choice((-1, 1)) * rng.randint(1, 6), 40), Fraction(rng.randint(-4, 4), 40))
        if com[0] != 0 and com[0] != bottom[0]:
            return com


def _edge_pair_equilibria(V: Sequence[Point], com: Point, j: int, k: int, grid: int = 64):
    """Exact edge-edge equilibria ``(u1, u2, L)`` on edges ``j`` (finger 1) and ``k`` (finger 2).

    Force balance ``lam1 n_j + lam2 n_k = (0, 1)`` with the non-unit inward normals, moment
    balance ``alpha u1 + beta u2 = gamma`` (paper Lemma II.1); ``L`` is Lemma II.2's value
    (negative: basket).  ``u1`` is scanned over ``i / grid``.
    """
    n = len(V)
    Pj, Pk = V[j], V[k]
    Vj, Vk = _sub(V[(j + 1) % n], Pj), _sub(V[(k + 1) % n], Pk)
    nj, nk = _rot90(Vj), _rot90(Vk)
    dn = _cross(nj, nk)
    up = (Fraction(0), Fraction(1))
    lam1, lam2 = _cross(up, nk) / dn, _cross(nj, up) / dn
    if lam1 <= 0 or lam2 <= 0:
        return []
    alpha = lam1 * (Vj[0] ** 2 + Vj[1] ** 2)
    beta = lam2 * (Vk[0] ** 2 + Vk[1] ** 2)
    gamma = -(lam1 * _cross(_sub(Pj, com), nj) + lam2 * _cross(_sub(Pk, com), nk))
    out = []
    for i in range(1, grid):
        u1 = Fraction(i, grid)
        u2 = (gamma - alpha * u1) / beta
        if not 0 < u2 < 1:
            continue
        c1 = (Pj[0] + u1 * Vj[0], Pj[1] + u1 * Vj[1])
        c2 = (Pk[0] + u2 * Vk[0], Pk[1] + u2 * Vk[1])
        d = _sub(c2, c1)
        rho1 = _cross(d, nk) / dn
        rho2 = -_cross(nj, d) / dn
        p_y = c1[1] + rho1 * nj[1]
        L = (-lam1 * rho1 * (nj[0] ** 2 + nj[1] ** 2) - lam2 * rho2 * (nk[0] ** 2 + nk[1] ** 2)
             + (com[1] - p_y))
        out.append((u1, u2, c1, c2, L))
    return out


def make_scene(family: str, n: int, seed: int = 0) -> Dict:
    """A seeded scene mapping: ``family`` polygon with ``n`` edges and a basket grasp on its V."""
    rng = random.Random(f"{family}-{n}-{seed}-v{GENERATOR_VERSION}")
    for _attempt in range(20):
        V = _polygon(family, n, rng)
        if has_collinear_triple(V) or not angles_increasing(V):
            continue
        if family == "convex" and not is_strictly_convex(V):
            raise AssertionError("convex generator produced a non-convex polygon")
        if family == "convex-generic" and not is_strictly_convex(V):
            continue  # the rounded bottom fell outside the tangent triangle: draw again
        com = _generic_com(rng, V[0]) if family in GENERIC_FAMILIES else ORIGIN
        if family in GENERIC_FAMILIES and not _inside(V, com):
            continue
        eq = _edge_pair_equilibria(V, com, n - 1, 0)
        baskets = [e for e in eq if e[4] < 0]
        if not baskets:
            continue
        if family in GENERIC_FAMILIES:
            # Any interior point of the basket run is a basket; from its middle third take the
            # one whose second finger has the shortest coordinates (u2 is solved, not chosen).
            k = len(baskets)
            middle = baskets[k // 3: max(k // 3 + 1, (2 * k) // 3)]
            u1, u2, c1, c2, L = min(middle, key=lambda e: (_height(e[3]), abs(e[0] - middle[len(middle) // 2][0])))
        else:
            u1, u2, c1, c2, L = baskets[len(baskets) // 2]
        return {
            "name": f"{family}-{n}",
            "description": f"seeded {family} polygon, {n} edges, basket grasp on its bottom V "
                           f"(seed {seed}, generator v{GENERATOR_VERSION})",
            "family": family,
            "n": n,
            "seed": seed,
            "vertices": [[_text(x), _text(y)] for x, y in V],
            "center_of_mass": [_text(com[0]), _text(com[1])],
            "fingers": [[_text(c1[0]), _text(c1[1])], [_text(c2[0]), _text(c2[1])]],
            "lemma_value": _text(L),
        }
    raise RuntimeError(f"no basket scene found for {family} n={n} seed={seed}")


SCENE_KEYS = ("vertices", "center_of_mass", "fingers", "finger_radius", "name")


def scene_input(mapping: Dict) -> Dict:
    """The mapping restricted to the keys that :func:`exactgrasp.load_scene` accepts."""
    return {k: v for k, v in mapping.items() if k in SCENE_KEYS}


def verified_scene(family: str, n: int, seed: int = 0) -> Dict:
    """:func:`make_scene`, checked with exactgrasp: exact vertex count and a basket grasp."""
    import exactgrasp

    m = make_scene(family, n, seed)
    s = exactgrasp.load_scene(scene_input(m))
    if s.polygon.n != n:
        raise AssertionError(f"{m['name']}: exactgrasp sees {s.polygon.n} edges, expected {n}")
    if family.startswith("convex") and not s.polygon.is_convex:
        raise AssertionError(f"{m['name']}: not convex")
    st = exactgrasp.grasp_status(s)
    if not st.basket:
        raise AssertionError(f"{m['name']}: fingers are not a basket grasp: {st.reason}")
    return m


#: The Crown: a 7-vertex crown (three points, two notches) on a tapered base, held in a
#: basket grasp by two point fingers on its slanted sides.  Issue 19 times the paper's lab
#: code on a 7-vertex Crown; that scene is not in the repository, so this one stands in for
#: it (same size and kind of part: its figures are an external reference, not a like-for-like
#: comparison).
CROWN_VERTICES: List[Point] = [(Fraction(-1, 2), Fraction(-2)), (Fraction(1, 2), Fraction(-2)), (Fraction(3), Fraction(4)),
                               (Fraction(3, 2), Fraction(5, 2)), (Fraction(1, 4), Fraction(4)),
                               (Fraction(-3, 2), Fraction(5, 2)), (Fraction(-3), Fraction(4))]


def crown_scene() -> Dict:
    """The Crown (:data:`CROWN_VERTICES`): area centroid as centre of mass, fingers on the two
    slanted sides (finger 1 on edge 6, finger 2 on edge 1) at an interior point of the
    edge-edge basket run (the one of its middle third with the shortest coordinates)."""
    V = CROWN_VERTICES
    n = len(V)
    area2 = sum(_cross(V[i], V[(i + 1) % n]) for i in range(n))
    cx = sum((V[i][0] + V[(i + 1) % n][0]) * _cross(V[i], V[(i + 1) % n]) for i in range(n)) / (3 * area2)
    cy = sum((V[i][1] + V[(i + 1) % n][1]) * _cross(V[i], V[(i + 1) % n]) for i in range(n)) / (3 * area2)
    com = (cx, cy)
    baskets = [e for e in _edge_pair_equilibria(V, com, n - 1, 1) if e[4] < 0]
    k = len(baskets)
    middle = baskets[k // 3: max(k // 3 + 1, (2 * k) // 3)]
    u1, u2, c1, c2, L = min(middle, key=lambda e: (_height(e[2]) + _height(e[3]), e[0]))
    return {"name": "crown", "family": "example", "n": n,
            "description": "the Crown: 7 vertices, three points and two notches on a tapered base, basket "
                           "grasp on its slanted sides",
            "vertices": [[_text(x), _text(y)] for x, y in V],
            "center_of_mass": [_text(com[0]), _text(com[1])],
            "fingers": [[_text(c1[0]), _text(c1[1])], [_text(c2[0]), _text(c2[1])]],
            "lemma_value": _text(L)}


def example_scenes(directory: Path = EXAMPLES_DIR) -> Iterator[Dict]:
    """The bundled examples that are basket grasps (family ``example``)."""
    import exactgrasp

    for path in sorted(Path(directory).glob("*.json")):
        m = json.loads(path.read_text())
        s = exactgrasp.load_scene(scene_input(m))
        if not s.has_fingers or not exactgrasp.grasp_status(s).basket:
            continue
        m = dict(m)
        m.setdefault("name", path.stem)
        m["family"] = "example"
        m["n"] = s.polygon.n
        yield m


if __name__ == "__main__":  # pragma: no cover - manual inspection
    import sys

    fam = sys.argv[1] if len(sys.argv) > 1 else "convex"
    size = int(sys.argv[2]) if len(sys.argv) > 2 else 8
    print(json.dumps(verified_scene(fam, size), indent=1))
