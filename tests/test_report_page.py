"""The report page (``exactgrasp report``): what it holds, that it is self-contained, and that a
real headless browser (Debian's chromium, installed by ``.ci/run``) loads it with no console
message, decodes every image and paints a page that is not blank."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from exactgrasp import depth, drop_off, load_scene
from exactgrasp.cli import main
from exactgrasp.io.page import report_page

EX = Path(__file__).resolve().parent.parent / "examples"
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome")

# Written into a copy of the page only: after the load event it counts the images that decoded
# (complete with a natural size) into the title, which --dump-dom prints.  It logs nothing, so
# every console line the browser reports comes from the page itself.
PROBE = ("<script>window.addEventListener('load', function () { var ok = 0, bad = [];"
         "for (const im of document.images) { if (im.complete && im.naturalWidth > 0) ok++; else bad.push(im.alt); }"
         "document.title = 'probe images ' + ok + '/' + document.images.length + ' bad:' + bad.join('|'); });"
         "</script>")


def _browser():
    path = os.environ.get("EXACTGRASP_BROWSER") or next((shutil.which(b) for b in BROWSERS if shutil.which(b)), None)
    if not path:
        pytest.skip("no chromium/chrome binary found (.ci/run installs Debian's chromium; or set EXACTGRASP_BROWSER)")
    return path


def _chromium(browser, tmp_path, url, *extra, timeout=120):
    """Run headless chromium on ``url`` with no network beyond 127.0.0.1; ``(stdout, console lines)``."""
    profile = tmp_path / "chrome-profile"
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
           f"--user-data-dir={profile}", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--disable-default-apps", "--disable-extensions",
           "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
           "--enable-logging=stderr", "--v=0", "--log-level=0", "--virtual-time-budget=10000", *extra, url]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    console = [ln for ln in p.stderr.splitlines() if ":CONSOLE" in ln]
    return p, console


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    pytest.importorskip("matplotlib")
    d = tmp_path_factory.mktemp("page")
    out = d / "cup.html"
    assert main(["report", str(EX / "cup.json"), "-o", str(out), "--fast"]) == 0
    return out


def test_page_holds_the_certification(page):
    import html

    text = html.unescape(page.read_text(encoding="utf-8"))
    d = json.loads(_depth_json(["--fast"]))
    assert d["depth"]["exact"] in text and d["depth"]["decimal"] in text  # exact value and 30 digits
    assert d["sigma0"]["decimal"] in text and "σ₁ (drop-off opening)" in text
    assert "Every candidate of Theorem 1" in text and text.count('class="lim"') >= 1
    assert "first puncture (Theorem 1, the paper's value)" in text and "contour search (fast_depth)" in text
    assert "not run: the report was made with --fast" in text  # no proof asked: said so, not left blank
    assert text.count("<img ") == 3 and '"vertices"' in text and "exactgrasp report" in text


def _depth_json(extra):
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["depth", str(EX / "cup.json"), "--json", *extra]) == 0
    return buf.getvalue()


def test_page_is_self_contained(page):
    text = page.read_text(encoding="utf-8")
    assert "<script" not in text.lower() and "<link" not in text.lower()
    refs = re.findall(r'(?:src|href)\s*=\s*"([^"]*)"', text)
    assert refs and all(r.startswith("data:image/") for r in refs), [r[:40] for r in refs]
    assert not re.search(r"https?://|url\(", text)


def test_page_of_the_proved_escape_names_bracket_and_critical_point():
    import html

    s = load_scene(EX / "diamond.json")
    text = html.unescape(report_page(s, depth(s), drop_off(s, fast=True)))
    assert "certified bracket (lower, upper]" in text and "critical point" in text
    assert "boxes of the subdivision" in text and "proved depth" in text
    assert "0.414213562373095048801688724210" in text


def test_page_of_a_non_basket_says_why(tmp_path):
    s = load_scene(EX / "not-a-basket.json")
    text = report_page(s, depth(s, fast=True), None)
    assert 'class="verdict no"' in text and "not a basket grasp" in text


def test_browser_loads_the_page_decodes_every_image_and_paints_it(page, tmp_path):
    browser = _browser()
    probe = tmp_path / "probe.html"
    probe.write_text(page.read_text(encoding="utf-8").replace("</body>", PROBE + "</body>"), encoding="utf-8")
    p, console = _chromium(browser, tmp_path, probe.as_uri(), "--dump-dom")
    assert p.returncode == 0, p.stderr[-2000:]
    m = re.search(r"<title>probe images (\d+)/(\d+) bad:([^<]*)</title>", p.stdout)
    assert m, p.stdout[:500]
    ok, total, bad = int(m.group(1)), int(m.group(2)), m.group(3)
    assert total == 3 and ok == total, bad
    assert console == [], console
    # The page itself (no probe): no console message, and a screenshot that is not blank.
    shot = tmp_path / "shot.png"
    p, console = _chromium(browser, tmp_path, page.as_uri(), f"--screenshot={shot}", "--window-size=1280,2400")
    assert p.returncode == 0 and shot.stat().st_size > 0, p.stderr[-2000:]
    assert console == [], console
    import matplotlib.image as mpimg

    img = mpimg.imread(str(shot))[..., :3]
    assert (img.min(axis=-1) < 0.9).mean() > 0.03 and img.std() > 0.05
    verdict = np.array([0xE5, 0xF5, 0xE0]) / 255  # the green verdict box of a basket grasp
    assert (np.abs(img - verdict).max(axis=-1) < 0.02).sum() > 2000


def test_browser_probe_catches_a_broken_image_and_a_console_error(tmp_path):
    browser = _browser()
    bad = tmp_path / "bad.html"
    bad.write_text('<!DOCTYPE html><html><head><title>x</title></head><body>'
                   '<img alt="broken" src="data:image/png;base64,AAAA">'
                   '<script>console.error("from the page")</script>' + PROBE + "</body></html>", encoding="utf-8")
    p, console = _chromium(browser, tmp_path, bad.as_uri(), "--dump-dom")
    assert "probe images 0/1 bad:broken" in p.stdout
    assert any("from the page" in ln for ln in console)


def test_a_proved_report_draws_the_certified_escape():
    # The page's figures with a proved depth (the diamond's proof takes a fraction of a second):
    # the certified escape path is among them; with the contour search only it is not.
    from exactgrasp import depth, load_scene
    from exactgrasp.api import problem_of
    from exactgrasp.cli.report import _figures
    from exactgrasp.io.page import report_page

    s = load_scene(EX / "diamond.json")
    p = problem_of(s)
    figs = _figures(p, None, depth(p), None)
    assert [name for name, _, _ in figs] == ["depth", "escape"]
    assert [name for name, _, _ in _figures(p, None, depth(p, fast=True), None)] == ["depth"]
    text = report_page(s, depth(p), None, figs, command="exactgrasp report diamond.json")
    assert text.count("<img ") == 2 and "The certified escape path" in text
