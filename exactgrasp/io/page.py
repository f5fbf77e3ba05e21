"""The certification report page: one self-contained HTML file per part (``exactgrasp report``).

The page holds the part, the verdict, the depth and the drop-off opening with their exact
values and decimals, the limiting stance, every candidate of Theorem 1 (paper section III),
the summary of the proved escape (:mod:`exactgrasp.basket.proved`) beside the contour
search's value, the figures, the scene and the command that made it.  It needs nothing but
itself: the figures are inline (``data:`` PNG or SVG), there is no script, no style sheet or
font from elsewhere, and no link out.  Every number is taken from the JSON reports of
:mod:`exactgrasp.io.report` (the same exact text and 30-digit decimals as ``--json``).

The figures are made by the caller (:mod:`exactgrasp.plots` sits beside this package, not
under it): :func:`report_page` takes them as bytes.
"""
from __future__ import annotations

import base64
import html
import json
from typing import Any, List, Mapping, Optional, Sequence, Tuple

from .. import __version__
from .report import REPORT_FORMAT, depth_json, dropoff_json, scene_summary

_CSS = """
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2em auto; max-width: 1200px;
       padding: 0 1em; color: #1a1a1a; background: #fff; }
h1 { font-size: 1.6em; margin-bottom: .2em; } h2 { font-size: 1.25em; margin-top: 1.8em;
     border-bottom: 1px solid #ddd; padding-bottom: .2em; }
.verdict { font-size: 1.15em; padding: .6em 1em; border-radius: 6px; margin: 1em 0; }
.yes { background: #e5f5e0; border: 1px solid #1a9850; } .no { background: #fde0dd; border: 1px solid #d73027; }
table { border-collapse: collapse; margin: .5em 0; } td, th { border: 1px solid #ddd; padding: .25em .6em;
        text-align: left; vertical-align: top; } th { background: #f4f4f4; }
code, pre { font: 13px/1.35 ui-monospace, "DejaVu Sans Mono", monospace; } code.exact { word-break: break-all; }
pre { background: #f7f7f7; border: 1px solid #e5e5e5; padding: .8em; overflow-x: auto; max-height: 28em; }
figure { margin: 1em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { color: #555; font-size: .9em; } .muted { color: #666; } tr.lim td { background: #fff3e0; }
"""


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _num(x: Optional[Mapping[str, Any]], why: str = "not determined") -> str:
    """A number of the JSON convention as HTML: its decimal, and the exact value below it."""
    if x is None:
        return f'— <span class="muted">({_e(why)})</span>'
    dec = x.get("decimal")
    exact = x.get("exact")
    if exact is None and "interval" in x:
        lo, hi = x["interval"]
        return f'{_e(dec)} <span class="muted">(float mode: certified enclosure [{_e(lo)}, {_e(hi)}])</span>'
    if exact is None:
        return f'{_e(dec)} <span class="muted">(not exact: {_e(x.get("reason", "no exact text"))})</span>'
    if exact == dec:
        return f"<code>{_e(exact)}</code>"
    return f'{_e(dec)}<br><code class="exact">= {_e(exact)}</code>'


def _where(c: Optional[Mapping[str, Any]]) -> str:
    if c is None:
        return "—"
    at = f"vertex {c['vertex']}" if "vertex" in c else f"edge {c['edge']}, u = {c['u']['exact']}"
    return _e(f"{at} (s = {c['s']['decimal'] if isinstance(c['s'], dict) else c['s']})")


def _features(feats: Sequence[Sequence[Any]]) -> str:
    return _e(" / ".join(f"{k} {i}" for k, i in feats))


def _rows(rows: Sequence[Tuple[str, str]]) -> str:
    return "<table>" + "".join(f"<tr><th>{_e(k)}</th><td>{v}</td></tr>" for k, v in rows) + "</table>"


def _figure(name: str, data: bytes, caption: str) -> str:
    if data[:4] == b"\x89PNG":
        mime = "image/png"
    elif data.lstrip()[:5] in (b"<?xml", b"<svg ") or b"<svg" in data[:512]:
        mime = "image/svg+xml"
    else:
        raise ValueError(f"figure {name!r} is neither PNG nor SVG")
    src = f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"
    return (f'<figure id="fig-{_e(name)}"><img src="{src}" alt="{_e(caption)}">'
            f"<figcaption>{_e(caption)}</figcaption></figure>")


def _candidates_table(d: Mapping[str, Any]) -> str:
    lim = d.get("fast", {}).get("depth")
    head = "<tr><th>relative height</th><th>kind</th><th>features</th><th>source</th><th>finger 1</th>" \
           "<th>finger 2</th></tr>"
    body = []
    key = _height_key
    for c in sorted(d.get("stances", []), key=lambda c: key(c["relative_height"])):
        mark = ' class="lim"' if lim is not None and c["relative_height"] == lim else ""
        f1 = _where(c.get("finger1")) if "finger1" in c else _e(f"finger {c.get('finger')}: {c.get('features')}")
        f2 = _where(c.get("finger2")) if "finger2" in c else "—"
        body.append(f"<tr{mark}><td>{_num(c['relative_height'])}</td><td>{_e(c['kind'])}</td>"
                    f"<td>{_features(c['features'])}</td><td>{_e(c.get('source', ''))}</td><td>{f1}</td>"
                    f"<td>{f2}</td></tr>")
    if not body:
        return '<p class="muted">— (no stance entered the minimum)</p>'
    return f"<table>{head}{''.join(body)}</table>"


def _height_key(x: Mapping[str, Any]):
    from decimal import Decimal, InvalidOperation

    try:
        return Decimal(x["decimal"])
    except (InvalidOperation, KeyError, TypeError):
        return Decimal("-Infinity")


def _escape_section(d: Mapping[str, Any]) -> str:
    esc = d.get("escape")
    fast = d.get("fast", {})
    rows: List[Tuple[str, str]] = []
    if esc is None:
        rows.append(("proved escape", '— <span class="muted">(not run: the report was made with --fast)</span>'))
    else:
        if esc["caged"]:
            rows.append(("proved", "caged: no collision-free motion frees the part; the depth is infinite"))
        elif esc["certified"]:
            rows.append(("proved depth", _num(esc["depth"])))
        else:
            rows.append(("proved depth", _num(None, f"the proof stopped at its {esc.get('budget')} budget; "
                                                   "the certified bracket holds it")))
        rows.append(("certified bracket (lower, upper]",
                     f"({_num(esc['lower'], 'no lower bound above the grasp')}, "
                     f"{_num(esc['upper'], 'no escape route certified')}]"))
        rows.append(("candidates in the bracket", _e(f"{esc['candidates']} critical values above the grasp")))
        rows.append(("boxes", _e(f"{esc['boxes']:,} boxes of the subdivision, {esc['seconds']} s")))
        crit = esc.get("critical") or []
        if crit:
            cells = []
            for c in crit:
                cells.append(f"{_e(c['kind'])} at relative height {_num(c['relative_height'])}; "
                             f"finger 1 {_where(c.get('finger1'))}, finger 2 {_where(c.get('finger2'))}, "
                             f"rotation {_num(c['rotation']['degrees'])}°")
            rows.append(("critical point", "<br>".join(cells)))
        else:
            rows.append(("critical point", _num(None, "none named")))
        for note in esc.get("notes", []):
            rows.append(("note", _e(note)))
    rows.append(("first puncture (Theorem 1, the paper's value)", _num(d.get("first_puncture"))))
    cert = fast.get("escape_certified")
    how = {True: "its escape route certified (an upper bound; the lower side is not certified)",
           False: "not a certified bound (escape not certified)",
           None: "escape not checked; not a certified bound"}[cert]
    rows.append(("contour search (fast_depth)", f"{_num(fast.get('depth'))}<br><span class=\"muted\">{_e(how)}"
                                                 "</span>"))
    if fast.get("depth_upper_bound") is not None:
        rows.append(("contour search's certified route", _num(fast["depth_upper_bound"])))
    return _rows(rows)


def report_page(scene, depth_result=None, dropoff_result=None, figures: Sequence[Tuple[str, bytes, str]] = (),
                command: str = "", title: Optional[str] = None) -> str:
    """The certification report of one part as a self-contained HTML page.

    Parameters
    ----------
    scene : Scene
        The part as loaded (:func:`exactgrasp.load_scene`).
    depth_result, dropoff_result : DepthResult, DropOffResult or None
        What :func:`exactgrasp.depth` and :func:`exactgrasp.drop_off` returned.
    figures : sequence of (name, bytes, caption)
        PNG or SVG images (:mod:`exactgrasp.plots` writes them into a ``BytesIO``).
    command : str
        The command line that made the page (shown on it).

    Returns
    -------
    str
        The page (UTF-8 text; no script and no reference outside itself).

    Examples
    --------
    >>> from exactgrasp import depth, drop_off, load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> page = report_page(s, depth(s, fast=True), drop_off(s, fast=True), command="exactgrasp report d.json")
    >>> "basket grasp" in page and "0.414213562373095048801688724210" in page and "http" not in page
    True
    """
    summary = scene_summary(scene)
    d = depth_json(depth_result) if depth_result is not None else None
    f = dropoff_json(dropoff_result) if dropoff_result is not None else None
    name = title or getattr(scene, "name", None) or "part"
    parts: List[str] = [f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
                        f"<meta name=\"generator\" content=\"exactgrasp {_e(__version__)}\">"
                        f"<title>exactgrasp report: {_e(name)}</title><style>{_CSS}</style></head><body>",
                        f"<h1>Basket-grasp certification: {_e(name)}</h1>",
                        f'<p class="muted">exactgrasp {_e(__version__)}, {_e(REPORT_FORMAT)}; every number is exact '
                        "(the decimal is rounded to 30 significant digits, the exact value below it).</p>"]
    basket = bool(d and d.get("basket"))
    if d is None:
        verdict = "no fingers: the part alone (no grasp to certify)"
    elif basket:
        if d.get("caged"):
            verdict = "a basket grasp: caged (no escape, proved)"
        elif d.get("depth") is not None:
            verdict = f"a basket grasp of depth {d['depth']['decimal']}"
        else:
            verdict = "a basket grasp; depth not determined (see the escape summary)"
    else:
        verdict = f"not a basket grasp: {d['reason']}"
    parts.append(f'<div class="verdict {"yes" if basket else "no"}" id="verdict">{_e(verdict)}</div>')
    # The part.
    parts.append("<h2>The part</h2>")
    rows = [("vertices", _e(f"{summary['vertices']} ({summary['orientation']}, "
                            f"{'convex' if summary['convex'] else 'non-convex'})")),
            ("area", _num(summary["area"])),
            ("centre of mass", "(" + ", ".join(_num(v) for v in summary["center_of_mass"]) + ")"),
            ("perimeter", _num(summary["perimeter"]))]
    for i, fg in enumerate(summary.get("fingers", []), start=1):
        rows.append((f"finger {i}", _where(fg)))
    if "sigma0" in summary:
        rows.append(("σ₀ (finger distance)", _num(summary["sigma0"])))
    for note in summary["notes"]:
        rows.append(("note", _e(note)))
    parts.append(_rows(rows))
    if basket:
        parts.append("<h2>Depth and drop-off</h2>")
        rows = [("h₀ (centre-of-mass height at the grasp)", _num(d["h0"])),
                ("depth (the least rise of the centre of mass that frees the part)",
                 _num(d["depth"], "caged" if d.get("caged") else "not determined: see the escape summary"))]
        if f is not None and f.get("basket"):
            rows.append(("σ₁ (drop-off opening)", _num(f.get("sigma1"), "; ".join(f.get("notes", [])) or "none")))
            rows.append(("safety margin σ₁ − σ₀", _num(f.get("margin"), "no drop-off opening")))
            for sd in f.get("saddles", []):
                rows.append(("drop-off saddle", f"{_e(sd['kind'])} ({_features(sd['features'])}): finger 1 "
                                                f"{_where(sd['finger1'])}, finger 2 {_where(sd['finger2'])}"))
        parts.append(_rows(rows))
        lim = d.get("limiting")
        parts.append("<h2>The limiting stance</h2>")
        if lim is None:
            parts.append('<p>— <span class="muted">(no limiting stance: see the escape summary)</span></p>')
        else:
            rows = [("kind", _e(lim["kind"])), ("features", _features(lim["features"])),
                    ("source", _e(lim.get("source", ""))), ("relative height", _num(lim["relative_height"])),
                    ("rotation of the part", _num(lim["rotation"]["degrees"]) + "°")]
            if "finger1" in lim:
                rows += [("finger 1", _where(lim["finger1"])), ("finger 2", _where(lim["finger2"]))]
            parts.append(_rows(rows))
        parts.append("<h2>Every candidate of Theorem 1</h2>")
        parts.append('<p class="muted">The exits of the basket found by the contour search (two-finger stances '
                     "along the σ₀-contour and single-finger saddles), lowest first; the limiting one is "
                     "highlighted.</p>")
        parts.append(_candidates_table(d))
        parts.append("<h2>The proved escape</h2>")
        parts.append(_escape_section(d))
        for note in d.get("notes", []):
            parts.append(f'<p class="muted">note: {_e(note)}</p>')
    if figures:
        parts.append("<h2>Figures</h2>")
        for fname, data, caption in figures:
            parts.append(_figure(fname, data, caption))
    parts.append("<h2>The scene</h2>")
    parts.append(f"<pre id=\"scene\">{_e(json.dumps(scene.to_mapping(), indent=1))}</pre>")
    if command:
        parts.append("<h2>The command</h2>")
        parts.append(f"<pre id=\"command\">{_e(command)}</pre>")
    parts.append("</body></html>\n")
    return "\n".join(parts)
