"""Part readers (exactgrasp.io.formats): each format on small files the tests write, exact numbers,
the float policy, curves refused or flattened within a stated, independently checked tolerance,
sidecars and options, stdin, and bad files as one-line errors with exit status 2."""
from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import exactgrasp
from exactgrasp.cli import main
from exactgrasp.errors import InvalidPartFileError, InvalidSceneError, MissingExtraError
from exactgrasp.io.formats import FloatPolicy, parse_part, read_part, read_scene
from exactgrasp.io.formats._exact import arc_points, bezier_points
from exactgrasp.numbers import Rational as Q

ezdxf = pytest.importorskip("ezdxf")
svgelements = pytest.importorskip("svgelements")
shapely_geometry = pytest.importorskip("shapely.geometry")

DIAMOND_FINGERS = [["1", "-1"], ["3", "-1"]]
DIAMOND_DEPTH = "root([-1, 2, 1], [2/5, 3/7])"  # sqrt(2) - 1


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def dxf_bytes(points, close=True, fmt="xy", extra=None) -> bytes:
    doc = ezdxf.new()
    msp = doc.modelspace()
    msp.add_lwpolyline(points, format=fmt, close=close)
    if extra:
        extra(msp)
    buf = io.StringIO()
    doc.write(buf)
    return buf.getvalue().encode()


def svg_bytes(body: str, root: str = "") -> bytes:
    return f'<svg xmlns="http://www.w3.org/2000/svg" {root}>{body}</svg>'.encode()


# --------------------------------------------------------------------------- WKT and GeoJSON
def test_wkt_is_read_exactly_and_the_closing_vertex_dropped():
    p = parse_part(b"POLYGON ((0 0, 2 -2, 4 0, 2.0000000000000000000001 2, 0 0))", "wkt", "d.wkt")
    assert p.mapping["vertices"][3] == ["20000000000000000000001/10000000000000000000000", "2"]
    assert p.floats is None and "closing vertex equal to the first dropped" in p.notes
    s = read_scene("POLYGON ((0 0, 2 -2, 4 0, 2 2, 0 0))", fingers=DIAMOND_FINGERS)
    assert exactgrasp.depth(s).depth.to_text() == DIAMOND_DEPTH


@pytest.mark.parametrize("text, needle", [
    ("POLYGON ((0 0, 4 0, 4 4, 0 4, 0 0), (1 1, 2 1, 2 2, 1 1))", "hole"),
    ("MULTIPOLYGON (((0 0, 1 0, 0 1, 0 0)), ((5 5, 6 5, 5 6, 5 5)))", "2 polygons"),
    ("POINT (1 2)", "not POINT"),
    ("POLYGON ((0 0, 1 0, 0 1", "expected ')'"),
    ("POLYGON EMPTY", "EMPTY"),
    ("LINESTRING (0 0, 1 0, 0 1)", "open"),
    ("POLYGON ((0 0, 1 0, 1e999999 1, 0 0))", "exponent"),
])
def test_bad_wkt_is_one_line(text, needle):
    with pytest.raises(InvalidPartFileError) as e:
        parse_part(text.encode(), "wkt", "x.wkt")
    assert needle in str(e.value) and "\n" not in str(e.value) and str(e.value).startswith("x.wkt: ")
    assert e.value.exit_status == 2


def test_geojson_feature_with_properties_and_z():
    doc = {"type": "FeatureCollection", "features": [{"type": "Feature",
           "properties": {"name": "diamond", "fingers": DIAMOND_FINGERS, "colour": "red"},
           "geometry": {"type": "Polygon", "coordinates": [[[0, 0, 7], [2, -2, 7], [4, 0, 7], [2, 2, 7], [0, 0, 7]]]}}]}
    p = parse_part(json.dumps(doc).encode(), "geojson", "d.geojson")
    assert "Z ordinates dropped" in p.notes and "colour" not in p.mapping
    s = exactgrasp.io.formats.scene_of(p)
    assert s.name == "diamond" and exactgrasp.grasp_status(s).basket
    # JSON number text is read exactly: 0.1 is one tenth.
    p = parse_part(b'{"type": "Polygon", "coordinates": [[[0, 0], [0.1, 0], [0, 0.3]]]}', "geojson")
    assert p.mapping["vertices"][1] == ["1/10", "0"]


@pytest.mark.parametrize("doc, needle", [
    ('{"type": "Point", "coordinates": [0, 0]}', "not Point"),
    ('{"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [0, 1]]]}', "not a number"),
    ('{"type": "FeatureCollection", "features": []}', "0 features"),
    ('{"type": "Polygon", "coordinates": [[[0, 0], [1, NaN], [0, 1]]]}', "NaN"),
    ('{"type": "Polygon", ', "not valid JSON"),
])
def test_bad_geojson_is_one_line(doc, needle):
    with pytest.raises(InvalidPartFileError) as e:
        parse_part(doc.encode(), "geojson", "g.geojson")
    assert needle in str(e.value) and "\n" not in str(e.value)


# --------------------------------------------------------------------------- numpy, shapely, load_scene
def test_load_scene_takes_numpy_arrays_and_closed_rings():
    ring = np.array([[0, 0], [2, -2], [4, 0], [2, 2], [0, 0]])
    s = exactgrasp.load_scene({"vertices": ring, "fingers": np.array([[1, -1], [3, -1]])})
    assert s.polygon.n == 4 and "closing vertex equal to the first dropped" in s.notes
    assert exactgrasp.grasp_status(s).basket
    with pytest.raises(InvalidSceneError, match="binary floats are not exact.*read_scene"):
        exactgrasp.load_scene({"vertices": ring.astype(float)})


def test_float_policy_shortest_repr_and_rounding():
    arr = np.array([[0.0, 0.0], [0.1, 0.0], [0.0, 0.30000000000000004]])
    p = read_part(arr)
    assert p.mapping["vertices"][1] == ["1/10", "0"]
    assert Fraction(p.mapping["vertices"][2][1]) == Fraction("0.30000000000000004")
    assert p.floats == "shortest-repr" and any("shortest decimal repr" in n for n in p.notes)
    p = read_part(arr, floats=2)
    assert p.mapping["vertices"][2] == ["0", "3/10"] and p.floats == "round-2"
    assert FloatPolicy(digits=0).convert(2.5) == 2 and FloatPolicy(digits=1).convert(0.25) == Q(1, 5)  # half-even
    assert read_part(np.array([[0, 0], [3, 0], [0, 3]])).floats is None  # integers are exact


def test_shapely_polygon_ring_and_holes():
    poly = shapely_geometry.Polygon([(0, 0), (2, -2), (4, 0), (2, 2)])
    s = read_scene(poly, fingers=DIAMOND_FINGERS)
    assert exactgrasp.depth(s).depth.to_text() == DIAMOND_DEPTH
    s = read_scene(shapely_geometry.LinearRing([(0, 0), (0.5, 0), (0, 0.5)]))
    assert s.polygon.vertices[1] == (Q(1, 2), Q(0))
    holed = shapely_geometry.box(0, 0, 4, 4).difference(shapely_geometry.box(1, 1, 2, 2))
    with pytest.raises(InvalidPartFileError, match="hole"):
        read_part(holed)
    with pytest.raises(InvalidPartFileError, match="not Point"):
        read_part(shapely_geometry.Point(0, 0))


# --------------------------------------------------------------------------- DXF
def test_dxf_lwpolyline_and_polyline(tmp_path):
    p = parse_part(dxf_bytes([(0, 0), (2, -2), (4, 0), (2, 2)]), "dxf", "d.dxf")
    assert p.mapping["vertices"] == [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]] and p.floats == "shortest-repr"
    doc = ezdxf.new()
    doc.modelspace().add_polyline2d([(0, 0), (0.1, 0), (0, 0.3)], close=True)
    path = tmp_path / "tri.dxf"
    doc.saveas(path)
    assert read_part(str(path)).mapping["vertices"] == [["0", "0"], ["1/10", "0"], ["0", "3/10"]]
    # A mirrored OCS (extrusion 0, 0, -1) is mirrored back.
    doc = ezdxf.new()
    doc.modelspace().add_lwpolyline([(0, 0), (1, 0), (0, 1)], close=True, dxfattribs={"extrusion": (0, 0, -1)})
    buf = io.StringIO()
    doc.write(buf)
    p = parse_part(buf.getvalue().encode(), "dxf", "m.dxf")
    assert p.mapping["vertices"] == [["0", "0"], ["-1", "0"], ["0", "1"]]


def _on_arc_hausdorff_ok(vertices, p0, p1, bulge, tol):
    """Independent check in floats: dense samples of the true arc are within tol of the chords."""
    (x0, y0), (x1, y1) = map(lambda p: (float(p[0]), float(p[1])), (p0, p1))
    theta = 4 * math.atan(bulge)
    chord = math.hypot(x1 - x0, y1 - y0)
    r = chord / (2 * abs(math.sin(theta / 2)))
    mx, my = (x0 + x1) / 2, (y0 + y1) / 2
    k = (1 - bulge * bulge) / (4 * bulge)
    cx, cy = mx - k * (y1 - y0), my + k * (x1 - x0)
    poly = [(x0, y0)] + [(float(x), float(y)) for x, y in vertices] + [(x1, y1)]

    def dseg(px, py, a, b):
        vx, vy = b[0] - a[0], b[1] - a[1]
        t = max(0.0, min(1.0, ((px - a[0]) * vx + (py - a[1]) * vy) / (vx * vx + vy * vy)))
        return math.hypot(px - a[0] - t * vx, py - a[1] - t * vy)

    a0 = math.atan2(y0 - cy, x0 - cx)
    worst = 0.0
    for i in range(601):
        a = a0 + theta * i / 600
        px, py = cx + r * math.cos(a), cy + r * math.sin(a)
        worst = max(worst, min(dseg(px, py, poly[j], poly[j + 1]) for j in range(len(poly) - 1)))
    return worst <= tol * (1 + 1e-9) + 1e-12


@given(b=st.fractions(min_value=Fraction(-3), max_value=Fraction(3), max_denominator=50).filter(lambda b: b != 0),
       tol=st.sampled_from([Fraction(1, 10), Fraction(1, 100), Fraction(1, 1000)]))
@example(b=Fraction(1), tol=Fraction(1, 10))      # half circle
@example(b=Fraction(-3), tol=Fraction(1, 1000))   # more than half, clockwise
@settings(max_examples=15, deadline=None)
def test_arc_flattening_exact_points_within_tolerance(b, tol):
    p0, p1 = (Q(1), Q(-2)), (Q(5), Q(1))
    b, tol = Q(b.numerator, b.denominator), Q(tol.numerator, tol.denominator)
    pts = arc_points(p0, p1, b, tol)
    # Every vertex is exactly on the circle through p0 and p1 with that bulge.
    k = (1 - b * b) / (4 * b)
    c = ((p0[0] + p1[0]) / 2 - k * (p1[1] - p0[1]), (p0[1] + p1[1]) / 2 + k * (p1[0] - p0[0]))
    r2 = (p0[0] - c[0]) ** 2 + (p0[1] - c[1]) ** 2
    assert all((x - c[0]) ** 2 + (y - c[1]) ** 2 == r2 for x, y in pts)
    assert _on_arc_hausdorff_ok(pts, p0, p1, float(b), float(tol))


def test_dxf_bulge_refused_or_flattened(capsys, tmp_path):
    pts = [(0, 0, 0, 0, 0), (4, 0, 0, 0, 0.5), (4, 3, 0, 0, 0), (0, 3, 0, 0, 0)]
    data = dxf_bytes(pts, fmt="xyseb")
    with pytest.raises(InvalidPartFileError, match=r"vertex 1 starts an arc \(bulge 0.5\).*--flatten TOL"):
        parse_part(data, "dxf", "a.dxf")
    p = parse_part(data, "dxf", "a.dxf", flatten="1/100")
    verts = [(Q(x), Q(y)) for x, y in ((Fraction(a), Fraction(b)) for a, b in p.mapping["vertices"])]
    assert verts[:2] == [(0, 0), (4, 0)] and verts[-2:] == [(4, 3), (0, 3)] and len(verts) > 6
    assert _on_arc_hausdorff_ok(verts[2:-2], (4, 0), (4, 3), 0.5, 0.01)
    assert any("within 1/100" in n for n in p.notes)
    path = tmp_path / "arc.dxf"
    path.write_bytes(data)
    rc, _, err = run(capsys, "check", str(path))
    assert rc == 2 and err.count("\n") == 1 and "--flatten" in err
    rc, out, _ = run(capsys, "check", str(path), "--flatten", "0.01", "--json")
    assert rc == 0 and json.loads(out)["vertices"] == len(verts)


@pytest.mark.parametrize("make, needle", [
    (lambda: dxf_bytes([(0, 0), (1, 0), (0, 1)], close=False), "no closed LWPOLYLINE"),
    (lambda: dxf_bytes([(0, 0), (1, 0), (0, 1)], extra=lambda m: m.add_lwpolyline([(5, 5), (6, 5), (5, 6)],
                                                                                  close=True)), "2 closed polylines"),
    (lambda: dxf_bytes([(0, 0), (1, 0), (0, 1)], extra=lambda m: m.add_line((0, 0), (1, 1)))[:200], "DXF: "),
    (lambda: b"this is not a dxf", "not a readable DXF"),
    (lambda: dxf_bytes([(0, 0), (1, 0), (2, 0)]), "folds back"),
])
def test_bad_dxf_is_one_line(make, needle):
    with pytest.raises((InvalidPartFileError, InvalidSceneError)) as e:
        exactgrasp.io.formats.scene_of(parse_part(make(), "dxf", "bad.dxf"))
    assert needle in str(e.value) and "\n" not in str(e.value) and e.value.exit_status == 2


# --------------------------------------------------------------------------- SVG
def test_svg_path_polygon_rect_user_units_and_transforms():
    data = svg_bytes('<g transform="translate(1,2)"><path d="M0 0 L4 0 L0.1 3 Z" transform="scale(2)"/></g>',
                     root='width="100mm" height="100mm" viewBox="0 0 100 100"')
    p = parse_part(data, "svg", "t.svg")
    # user units (no mm -> px scaling), transforms applied exactly, y negated
    assert p.mapping["vertices"] == [["1", "-2"], ["9", "-2"], ["6/5", "-8"]]
    p = parse_part(svg_bytes('<polygon points="0,0 4,0 0,3"/>'), "svg")
    assert p.mapping["vertices"] == [["0", "0"], ["4", "0"], ["0", "-3"]]
    p = parse_part(svg_bytes('<rect x="1" y="1" width="2" height="3"/>'), "svg")
    assert sorted(map(tuple, p.mapping["vertices"])) == [("1", "-1"), ("1", "-4"), ("3", "-1"), ("3", "-4")]


def test_svg_curves_refused_or_flattened_on_the_curve():
    data = svg_bytes('<path d="M0 0 L4 0 C4 2 2 4 0 4 Z"/>')
    with pytest.raises(InvalidPartFileError, match="CubicBezier curve.*--flatten"):
        parse_part(data, "svg")
    p = parse_part(data, "svg", flatten="0.001")
    verts = [(Fraction(x), -Fraction(y)) for x, y in p.mapping["vertices"]]  # back to SVG's y down
    assert len(verts) > 10 and verts[:2] == [(0, 0), (4, 0)]

    def bez(t):
        c = [(4, 0), (4, 2), (2, 4), (0, 4)]
        w = [(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t ** 3]
        return (sum(wi * ci[0] for wi, ci in zip(w, c)), sum(wi * ci[1] for wi, ci in zip(w, c)))

    # The vertices are exact curve points at dyadic parameters.
    on_curve = {bez(Fraction(k, 1 << 10)) for k in range(0, (1 << 10) + 1)}
    assert all(v in on_curve for v in verts[2:])
    # Independent check: curve samples lie within the tolerance of the polygon's chords.
    chords = list(zip(verts[1:], verts[2:] + verts[:1]))
    for i in range(401):
        x, y = (float(c) for c in bez(Fraction(i, 400)))
        d = min(_dist((x, y), a, b) for a, b in chords)
        assert d <= 0.001 + 1e-12
    # A circle (four circular arcs; the bulge tan(sweep/4) is a converted float) is flattened within
    # the tolerance; --round keeps the numbers short.
    for rnd in (None, 6):
        p = parse_part(svg_bytes('<circle cx="0" cy="0" r="2"/>'), "svg", FloatPolicy(rnd), flatten="1/50")
        verts = [(Fraction(x), Fraction(y)) for x, y in p.mapping["vertices"]]
        assert all(abs(float(x * x + y * y) - 4) < 1e-9 for x, y in verts) and len(verts) >= 16
        chords = list(zip(verts, verts[1:] + verts[:1]))
        for i in range(720):
            q = (2 * math.cos(i * math.pi / 360), 2 * math.sin(i * math.pi / 360))
            assert min(_dist(q, a, b) for a, b in chords) <= 0.02 + 1e-9

    with pytest.raises(InvalidPartFileError, match="elliptical arc"):
        parse_part(svg_bytes('<ellipse cx="0" cy="0" rx="2" ry="1"/>'), "svg", flatten="1/50")


def _dist(p, a, b):
    ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    vx, vy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((p[0] - ax) * vx + (p[1] - ay) * vy) / (vx * vx + vy * vy)))
    return math.hypot(p[0] - ax - t * vx, p[1] - ay - t * vy)


@pytest.mark.parametrize("data, needle", [
    (svg_bytes('<path d="M0 0 L1 0 L0 1 Z"/><path d="M5 5 L6 5 L5 6 Z"/>'), "2 closed outlines"),
    (svg_bytes('<line x1="0" y1="0" x2="1" y2="1"/>'), "no closed path"),
    (b"<svg><path d=", "SVG"),
    (b"\xff\xfe not text", "not UTF-8"),
])
def test_bad_svg_is_one_line(data, needle):
    with pytest.raises(InvalidPartFileError) as e:
        parse_part(data, "svg", "bad.svg")
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_bezier_points_doc():
    assert bezier_points([(Q(0), Q(0)), (Q(1), Q(0)), (Q(2), Q(0))], Q(1, 10)) == []  # straight already


# --------------------------------------------------------------------------- sidecar, options, stdin, extras
def test_sidecar_and_options_on_the_command_line(capsys, tmp_path):
    (tmp_path / "part.dxf").write_bytes(dxf_bytes([(0, 0), (2, -2), (4, 0), (2, 2)]))
    (tmp_path / "part.json").write_text(json.dumps({"fingers": DIAMOND_FINGERS}))
    rc, out, _ = run(capsys, "depth", str(tmp_path / "part.dxf"), "--json")
    assert rc == 0 and json.loads(out)["depth"]["exact"] == DIAMOND_DEPTH
    # Options win over the sidecar: these fingers are not an equilibrium.
    rc, out, _ = run(capsys, "depth", str(tmp_path / "part.dxf"), "--json", "--finger", "1,-1", "--finger", "3.5,-0.5")
    assert rc == 0 and json.loads(out)["basket"] is False
    rc, _, err = run(capsys, "depth", str(tmp_path / "part.dxf"), "--finger", "1,-1")
    assert rc == 2 and "twice" in err
    (tmp_path / "part.json").write_text('{"fingerz": []}')
    rc, _, err = run(capsys, "check", str(tmp_path / "part.dxf"))
    assert rc == 2 and "unknown sidecar key 'fingerz'" in err and err.count("\n") == 1


@pytest.mark.parametrize("payload", [
    b'{"type": "Polygon", "coordinates": [[[0, 0], [2, -2], [4, 0], [2, 2]]]}',
    b'{"vertices": [[0, 0], [2, -2], [4, 0], [2, 2]]}',
])
def test_stdin_formats(capsys, monkeypatch, payload):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(payload)))
    rc, out, _ = run(capsys, "depth", "-", "--json", "--finger", "1,-1", "--finger", "3,-1")
    assert rc == 0 and json.loads(out)["depth"]["exact"] == DIAMOND_DEPTH


def test_stdin():
    proc = subprocess.run([sys.executable, "-m", "exactgrasp", "depth", "-", "--json", "--finger", "1,-1",
                           "--finger", "3,-1"], input=b"POLYGON ((0 0, 2 -2, 4 0, 2 2, 0 0))", capture_output=True,
                          timeout=60, env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["depth"]["exact"] == DIAMOND_DEPTH
    proc = subprocess.run([sys.executable, "-m", "exactgrasp", "check", "-"], input=b"hello", capture_output=True,
                          timeout=60, env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert proc.returncode == 2 and proc.stderr.decode().count("\n") == 1 and b"--format" in proc.stderr


def test_missing_extra_is_one_line_naming_it(capsys, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ezdxf", None)  # import ezdxf now raises ImportError
    path = tmp_path / "p.dxf"
    path.write_bytes(b"0\nEOF\n")
    with pytest.raises(MissingExtraError) as e:
        read_part(str(path))
    assert e.value.extra == "formats" and e.value.exit_status == 2
    rc, _, err = run(capsys, "check", str(path))
    assert rc == 2 and 'pip install "exactgrasp[formats]"' in err and err.count("\n") == 1


def test_geojson_in_a_json_file(capsys, tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({"type": "Polygon", "coordinates": [[[0, 0], [2, -2], [4, 0], [2, 2], [0, 0]]]}))
    rc, out, _ = run(capsys, "depth", str(path), "--json", "--finger", "1,-1", "--finger", "3,-1")
    assert rc == 0 and json.loads(out)["depth"]["exact"] == DIAMOND_DEPTH
    rc, out, _ = run(capsys, "check", str(path), "--json")
    assert rc == 0 and json.loads(out)["vertices"] == 4


def test_unknown_content_and_missing_file(capsys, tmp_path):
    rc, _, err = run(capsys, "check", str(tmp_path / "nope.dxf"))
    assert rc == 2 and "no such file" in err
    (tmp_path / "x.txt").write_text("hello")
    rc, _, err = run(capsys, "check", str(tmp_path / "x.txt"))
    assert rc == 2 and "cannot tell the format" in err
