"""Binding a certificate to the user's scene (``verify(cert, problem)``, ``exactgrasp verify --scene``).

A certificate proves its claims about the scene it states; a user holding a scene must also know
that the certificate is about *that* scene.  Every way of swapping in another problem (another
part, a rotated vertex list of the same part, another centre of mass, a finger moved, the disc
reduction of another radius) is tried here, on certificates that verify on their own.
"""
from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from exactgrasp import drop_off, load_scene, problem_of
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Rational as Q
from exactgrasp.verify import verify

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"


def _cert(scene):
    # The contour search's certificate (format /1-/2, seconds): the binding is checked before any
    # claim of the result, so the result's kind does not matter here.
    from exactgrasp import depth

    return json.loads(json.dumps(depth_certificate(scene, depth(scene, fast=True), drop_off(scene, fast=True))))


@pytest.fixture(scope="module")
def hexagon():
    s = load_scene(EXAMPLES / "hexagon.json")
    return s, _cert(s)


def test_the_own_scene_binds(hexagon):
    s, cert = hexagon
    rep = verify(cert, problem_of(s))
    assert rep.ok, rep.failure
    assert "scene: the part is the given problem's (the same vertex cycle)" in rep.checked
    assert "scene: finger 2 is where the given problem puts it" in rep.checked


def test_another_part_is_rejected(hexagon):
    _, cert = hexagon
    other = problem_of(load_scene(EXAMPLES / "diamond.json"))
    rep = verify(cert, other)
    assert not rep.ok and rep.failure.startswith("scene: the part is the given problem's"), rep.failure
    assert verify(cert).ok   # on its own the certificate is fine: only the binding fails


def test_a_rotated_vertex_list_is_the_same_part(hexagon):
    s, cert = hexagon
    p = problem_of(s)
    V = p.polygons[0].vertices
    P = Polygon.from_vertices(V[2:] + V[:2])
    same = SimpleNamespace(polygons=(P, P), center_of_mass=p.center_of_mass, finger_points=p.finger_points)
    assert verify(cert, same).ok
    # ... but the mirror image (the reversed cycle, made counter-clockwise again by reflection) is not.
    M = Polygon.from_vertices([(-x, y) for x, y in reversed(V)])
    mirror = SimpleNamespace(polygons=(M, M), center_of_mass=p.center_of_mass, finger_points=p.finger_points)
    assert not verify(cert, mirror).ok


def test_another_centre_of_mass_or_finger_is_rejected(hexagon):
    s, cert = hexagon
    p = problem_of(s)
    b = p.center_of_mass
    moved_b = SimpleNamespace(polygons=p.polygons, center_of_mass=(b[0] + Q(1, 10**30), b[1]),
                              finger_points=p.finger_points)
    assert verify(cert, moved_b).failure.startswith("scene: the centre of mass is the given problem's")
    x1, x2 = p.finger_points
    swapped = SimpleNamespace(polygons=p.polygons, center_of_mass=b, finger_points=(x2, x1))
    assert verify(cert, swapped).failure.startswith("scene: finger 1 is where the given problem puts it")


def test_a_forged_scene_block_is_caught_by_the_binding(hexagon):
    # A forger edits the certificate's own scene (and nothing else): on its own the certificate is
    # then rejected by its claims, or -- for a change the claims cannot see -- by the binding.
    s, cert = hexagon
    forged = copy.deepcopy(cert)
    forged["scene"]["name"] = "not the hexagon"
    assert verify(forged, problem_of(s)).ok        # the name is not part of the problem
    forged["scene"]["center_of_mass"] = ["0", "0"]
    assert not verify(forged, problem_of(s)).ok


def test_disc_fingers_bind_through_the_front_door_reduction():
    data = json.loads((EXAMPLES / "disc-notched-block.json").read_text())
    s = load_scene(data)
    cert = _cert(s)
    assert verify(cert, problem_of(s)).ok
    data["disc_tolerance"] = "1/1000"   # another certified polygon of the same discs
    assert not verify(cert, problem_of(load_scene(data))).ok


def test_cli_scene_option(tmp_path, hexagon):
    _, cert = hexagon
    f = tmp_path / "h.cert.json"
    f.write_text(json.dumps(cert))
    run = [sys.executable, "-m", "exactgrasp", "verify", str(f)]
    ok = subprocess.run(run + ["--scene", str(EXAMPLES / "hexagon.json"), "--json"], capture_output=True, text=True)
    assert ok.returncode == 5, ok.stdout + ok.stderr   # partial: the contour search's certificate
    assert "scene: the part is the given problem's (the same vertex cycle)" in json.loads(ok.stdout)["checked"]
    bad = subprocess.run(run + ["--scene", str(EXAMPLES / "cup.json"), "--json"], capture_output=True, text=True)
    assert bad.returncode == 1
    rep = json.loads(bad.stdout)
    assert rep["ok"] is False and rep["failure"].startswith("scene: the part is the given problem's")
