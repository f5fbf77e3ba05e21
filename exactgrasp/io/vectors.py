"""Exact test vectors for other implementations (``exactgrasp vectors OUT_DIR``).

:func:`write_vectors` writes one JSON file per scene -- the bundled examples
(``exactgrasp/examples/*.json``, shipped as package data) and basket scenes
drawn from :func:`exactgrasp.testing.basket_scenes` with fixed seeds (these need hypothesis,
the extra ``vectors``; without it the command says so in one line) -- plus
``index.json`` and a ``README.md`` that documents the format.  The output is
deterministic: the same library and hypothesis versions write the same bytes.

Examples
--------
>>> import tempfile, os
>>> from exactgrasp.io.vectors import write_vectors
>>> with tempfile.TemporaryDirectory() as d:                      # doctest: +SKIP
...     paths = write_vectors(d, seeds=range(2))
...     sorted(os.path.basename(p) for p in paths)[-2:]
['index.json', 'README.md']
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Tuple

FORMAT = "exactgrasp-vectors/1"

NUMBER_CONVENTION = (
    "Every number in 'layout', 'depth' and 'drop_off' is an object {\"exact\": text, \"decimal\": text, "
    "\"float\": double}; only \"exact\" is the value.  The exact text is \"p/q\" (or an integer) for a rational, "
    "and \"root([c0, c1, ..., cn], [lo, hi])\" for an irrational real algebraic number: c0..cn are the integer "
    "coefficients, lowest degree first, of its minimal polynomial (irreducible, primitive, cn > 0) and "
    "[lo, hi] is a closed rational interval holding exactly one real root of it.  \"decimal\" is the value "
    "correctly rounded to 30 significant digits, \"float\" the nearest double (null beyond its range).  The "
    "certificate and the scene use the exact text alone."
)


def bundled_examples() -> List[Path]:
    """The example scenes shipped with the package (``exactgrasp/examples/*.json``), sorted.

    Examples
    --------
    >>> [p.name for p in bundled_examples()][:2]
    ['cup.json', 'diamond.json']
    """
    from importlib.resources import files

    ex = files("exactgrasp") / "examples"
    return sorted(Path(str(p)) for p in ex.iterdir() if p.name.endswith(".json"))


_repo_examples = bundled_examples


def generated_scene(seed: int) -> Optional[Dict[str, Any]]:
    """The basket scene that :func:`exactgrasp.testing.basket_scenes` draws first with seed ``seed``.

    Deterministic: hypothesis runs with ``@seed(seed)``, ``derandomize=True``,
    no example database and only the generate phase.  Returns ``None`` when
    no basket scene can be drawn.
    """
    from .formats._extras import require

    hyp = require("hypothesis", "vectors", "drawing the generated scenes of 'exactgrasp vectors' "
                  "(or pass --seeds 0 for the bundled examples alone)")
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as hseed
    from hypothesis.errors import Unsatisfiable

    del hyp

    from ..testing import basket_scenes

    found: List[Dict[str, Any]] = []

    @hseed(seed)
    @settings(max_examples=1, derandomize=True, database=None, deadline=None, phases=[Phase.generate],
              suppress_health_check=list(HealthCheck), print_blob=False)
    @given(basket_scenes())
    def collect(data):
        if not found:
            found.append(data)

    try:
        collect()
    except Unsatisfiable:
        return None
    return found[0] if found else None


def vector(scene, name: str, source: str) -> Dict[str, Any]:
    """All exact results for one scene, in the vector format (see the README)."""
    import dataclasses

    from ..api import depth, drop_off, grasp_status, layout, problem_of
    from .certificate import depth_certificate, problem_mapping
    from .report import depth_json, dropoff_json, grasp_json, layout_json

    # Disc fingers: the vector is of the exact point-finger problem on P (the grasp status stays
    # the one decided on the part); its results say nothing about the reduction.
    problem = dataclasses.replace(problem_of(scene), reduction=None)
    status = grasp_status(problem)
    lay = layout(problem)
    # No time budget: a proof stops only at its box budget, so every machine writes the same
    # vector (a bracket, not a value, if that budget is reached).
    res = depth(problem, budget_seconds=float("inf"))
    # The vectors hold the paper's section V value (the water filling), as written before the proof.
    dres = drop_off(problem, fast=True)
    report = depth_json(res)
    if report.get("escape"):
        report["escape"].pop("seconds", None)
    return {
        "format": FORMAT,
        "name": name,
        "source": source,
        "scene": problem_mapping(problem),
        "layout": layout_json(lay, grasp_json(status)),
        "depth": report,
        "drop_off": dropoff_json(dres),
        "certificate": depth_certificate(problem, res, dres),
    }


def _summary(v: Dict[str, Any], fname: str) -> Dict[str, Any]:
    from ..verify import verify

    cert = v["certificate"]
    d = v["drop_off"]
    report = verify(json.loads(json.dumps(cert)))
    return {
        "file": fname, "name": v["name"], "source": v["source"],
        "vertices": len(v["scene"]["vertices"]),
        "basket": bool(cert.get("basket")),
        "depth": cert.get("depth"),
        "first_puncture": cert.get("first_puncture"),
        "sigma0_squared": cert.get("sigma0_squared"),
        "sigma1_squared": (cert.get("drop_off") or {}).get("sigma1_squared"),
        "margin": (d.get("margin") or {}).get("exact") if d.get("basket") else None,
        "verified": report.ok,
        "verdict": report.verdict,
        "verify_failure": report.failure,
    }


def _dump(path: Path, obj: Any) -> None:
    text = json.dumps(obj, indent=1, ensure_ascii=True) + "\n"
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)


def _sources(seeds: Iterable[int], examples: bool = True) -> Iterable[Tuple[str, str, Any]]:
    for path in (_repo_examples() if examples else ()):
        yield f"example-{path.stem}", f"examples/{path.name}", path
    for s in seeds:
        yield f"generated-{int(s):03d}", f"exactgrasp.testing.basket_scenes(), hypothesis seed {int(s)}", int(s)


def write_vectors(out_dir, seeds: Iterable[int] = range(20), examples: bool = True) -> List[str]:
    """Write the exact test vectors into ``out_dir`` (created if needed).

    Parameters
    ----------
    out_dir : path
    seeds : iterable of int
        Hypothesis seeds of the generated basket scenes (one scene each;
        a scene equal to an earlier one is skipped).
    examples : bool
        Also the bundled examples (default).

    Returns
    -------
    list of str
        The paths written: one ``<name>.json`` per scene, then
        ``index.json`` and ``README.md``.
    """
    from ..errors import ExactGraspError
    from ..scene import load_scene

    seeds = list(seeds)
    if seeds:  # before any file is written: a missing hypothesis is one line, not half a folder
        from .formats._extras import require

        require("hypothesis", "vectors", "drawing the generated scenes of 'exactgrasp vectors' "
                "(or pass --seeds 0 for the bundled examples alone)")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: List[str] = []
    entries: List[Dict[str, Any]] = []
    skipped: List[Dict[str, Any]] = []
    seen = set()
    for name, source, origin in _sources(seeds, examples):
        if isinstance(origin, int):
            data = generated_scene(origin)
            if data is None:
                skipped.append({"name": name, "source": source, "reason": "no basket scene drawn"})
                continue
            scene = load_scene(data)
        else:
            scene = load_scene(origin)
        key = json.dumps(scene.to_mapping() | {"name": ""}, sort_keys=True)
        if key in seen:
            skipped.append({"name": name, "source": source, "reason": "same scene as an earlier vector"})
            continue
        seen.add(key)
        try:
            v = vector(scene, name, source)
        except ExactGraspError as exc:
            skipped.append({"name": name, "source": source,
                            "reason": f"{type(exc).__name__}: {exc}"})
            continue
        fname = f"{name}.json"
        _dump(out / fname, v)
        written.append(str(out / fname))
        entries.append(_summary(v, fname))
    index = {"format": FORMAT, "number_convention": NUMBER_CONVENTION,
             "certificate_format": "exactgrasp-certificate/1", "vectors": entries, "skipped": skipped}
    _dump(out / "index.json", index)
    written.append(str(out / "index.json"))
    with open(out / "README.md", "w", encoding="utf-8", newline="\n") as fh:
        fh.write(README)
    written.append(str(out / "README.md"))
    return written


README = """\
# exactgrasp exact test vectors (`exactgrasp-vectors/1`)

Exact results of exactgrasp for a set of scenes, meant to test other
implementations of the paper *Geometric Characterization of Two-Finger Basket
Grasps of 2-D Objects: Contact Space Formulation* (layout of the two-finger
equilibria, basket depth, critical drop-off opening).

## Files

* `example-<name>.json`: the example scenes shipped with exactgrasp (`exactgrasp/examples/`,
  the repository's `examples/`).
* `generated-<seed>.json`: basket scenes drawn by the hypothesis strategy
  `exactgrasp.testing.basket_scenes()` with `@seed(<seed>)`,
  `derandomize=True`, no example database, generate phase only (the first
  scene drawn).  A scene equal to an earlier one is skipped.
* `index.json`: `{"format", "number_convention", "certificate_format",
  "vectors": [...], "skipped": [...]}`; each vector entry repeats the file
  name, source, vertex count, whether the fingers form a basket and the exact
  texts of `depth`, `first_puncture`, `sigma0_squared`, `sigma1_squared`
  and `margin`, and whether the certificate passes the independent checker
  (`verified`; `verify_failure` names the first claim that does not hold --
  such a vector records a known discrepancy of exactgrasp, do not use it as
  ground truth); `skipped` lists scenes left out, with the reason.

The files are deterministic: rerunning `exactgrasp vectors OUT_DIR` with the
same versions of exactgrasp and hypothesis writes the same bytes.

## One vector

```
{
 "format": "exactgrasp-vectors/1",
 "name": "...", "source": "...",
 "scene": {...},        # the input, validated (counter-clockwise, collinear vertices merged)
 "layout": {...},       # exactgrasp layout --json
 "depth": {...},        # exactgrasp depth --json
 "drop_off": {...},     # exactgrasp drop-off --json
 "certificate": {...}   # exactgrasp-certificate/1, checkable by `exactgrasp verify`
}
```

* `scene`: `vertices` (exact strings, counter-clockwise), `center_of_mass`,
  `fingers` as contacts `{"edge": j, "u": t}` meaning the boundary point
  `P[j] + t (P[j+1] - P[j])` with `0 <= t < 1` (`t == 0` is vertex `j`).
  Body frame = world frame at the grasp pose; gravity is `-y`.
* `layout`: every two-finger equilibrium stance piece of the part at the
  grasp pose: `kind`, `features`, `from`/`to` contact pairs, `stability`
  (`basket` = local minimum of the centre-of-mass height), `multipliers` on
  the non-unit inward normals `rot90(P[j+1] - P[j])`; `grasp` is the status
  of the scene's own fingers.
* `depth`: `h0` (centre-of-mass height at the grasp), `sigma0`, `depth` (the
  escape depth, relative to `h0`), `first_puncture` (Theorem 1's value), the
  `limiting` stance(s), the contour walked in both directions (`contour`),
  all exit `stances` of the basket, every `single_finger` saddle considered
  and the escape `path` (barriers crossed, baskets between them, final exit).
* `drop_off`: `sigma0`, `sigma1` (critical finger opening), `margin =
  sigma1 - sigma0`, the `saddles` (frictionless antipodal grasps where the
  part slips between the opening fingers) with `sigma_squared` and the
  contacts, and the part's `pose` there.
* `certificate`: every claim behind the depth and drop-off with its exact
  numbers; see `exactgrasp/io/certificate.py` and `exactgrasp/verify.py`
  for the format and the checks.

## Number convention

""" + NUMBER_CONVENTION + """

Example: `root([-2, 0, 1], [7/5, 10/7])` is the square root of 2.  Contact
parameters, rotations `(cos, sin)` of the part relative to the grasp pose,
multipliers and heights are exact; angles in `degrees` and arclengths `s`
have `"exact": null` (an angle is transcendental, an arclength a sum of
square roots) with a 30-digit `decimal` and a `reason`, for display only.
"""
