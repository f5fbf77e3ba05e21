"""Scene loading and validation: every bad input gets one clear error."""
from __future__ import annotations

import json

import pytest

from exactgrasp import InvalidSceneError, load_scene
from exactgrasp.numbers import Rational as Q

SQUARE = [["0", "0"], ["2", "0"], ["2", "2"], ["0", "2"]]


def scene(**kw):
    d = {"vertices": SQUARE}
    d.update(kw)
    return d


def err(data) -> InvalidSceneError:
    with pytest.raises(InvalidSceneError) as ei:
        load_scene(data)
    assert isinstance(ei.value, ValueError)
    assert "\n" not in str(ei.value)
    return ei.value


def test_exact_numbers_from_strings_and_json_numbers(tmp_path):
    p = tmp_path / "s.json"
    p.write_text('{"vertices": [[0, 0], [0.1, 0], [0.1, 0.3], [0, 0.3]], "fingers": [[0.05, 0], ["1/10", "1/5"]]}')
    s = load_scene(p)
    assert s.polygon.vertices[1] == (Q(1, 10), Q(0))
    assert s.fingers[0].u == Q(1, 2)
    assert s.fingers[1].edge == 1 and s.fingers[1].u == Q(2, 3)
    assert s.center_of_mass == (Q(1, 20), Q(3, 20))


def test_contact_form_and_vertex_contact():
    s = load_scene(scene(fingers=[{"edge": 0, "u": "1/4"}, ["2", "2"]]))
    assert s.fingers[0].edge == 0 and s.fingers[0].u == Q(1, 4)
    assert s.fingers[1].is_vertex and s.fingers[1].vertex == 2
    s = load_scene(scene(fingers=[{"edge": 0, "u": "1"}, ["0", "1"]]))
    assert s.fingers[0].is_vertex and s.fingers[0].vertex == 1


def test_clockwise_is_reversed_with_note():
    s = load_scene({"vertices": list(reversed(SQUARE))})
    assert s.polygon.area == 4
    assert any("clockwise" in n for n in s.notes)


def test_collinear_vertices_are_merged_with_note():
    s = load_scene({"vertices": [["0", "0"], ["1", "0"], ["2", "0"], ["2", "2"], ["0", "2"]]})
    assert s.polygon.n == 4
    assert any("collinear" in n and "vertex 1" in n for n in s.notes)


def test_centre_of_mass_default_and_given():
    assert load_scene(scene()).center_of_mass == (1, 1)
    assert load_scene(scene(center_of_mass=["1/2", "3/2"])).center_of_mass == (Q(1, 2), Q(3, 2))


def test_not_json(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text('{"vertices": [[0, 0],\n  [1, 0] [0, 1]]}')
    e = err(p)
    assert "line 2" in str(e) and "column" in str(e)


def test_missing_file():
    e = err("/nonexistent/scene.json")
    assert "no such file" in str(e)


def test_missing_and_extra_keys():
    e = err({"fingers": []})
    assert e.field == "vertices" and "missing" in str(e)
    e = err(scene(finger_radus="0"))
    assert "finger_radius" in str(e) and "did you mean" in str(e)


@pytest.mark.parametrize("bad", ["abc", "1/0", "", "nan", "inf", True, None, [1]])
def test_non_numbers(bad):
    e = err({"vertices": [["0", "0"], [bad, "0"], ["0", "1"]]})
    assert e.field.startswith("vertices[1][0]")


def test_nan_json_literal(tmp_path):
    p = tmp_path / "nan.json"
    p.write_text('{"vertices": [[0, 0], [NaN, 0], [0, 1]]}')
    e = err(p)
    assert "NaN" in str(e)


def test_binary_float_from_python_rejected():
    e = err({"vertices": [[0, 0], [0.5, 0], [0, 1]]})
    assert "binary float" in str(e)


def test_too_few_vertices():
    e = err({"vertices": [["0", "0"], ["1", "0"]]})
    assert "at least 3" in str(e)


def test_repeated_consecutive_vertices():
    e = err({"vertices": [["0", "0"], ["1", "0"], ["1", "0"], ["0", "1"]]})
    assert "same point" in str(e) and e.field == "vertices[2]"


def test_zero_area():
    e = err({"vertices": [["0", "0"], ["1", "1"], ["2", "2"]]})
    assert "zero area" in str(e) or "folds back" in str(e)


def test_fold_back_spike():
    e = err({"vertices": [["0", "0"], ["2", "0"], ["1", "0"], ["1", "1"]]})
    assert "folds back" in str(e)


def test_self_intersection_names_edges():
    e = err({"vertices": [["0", "0"], ["2", "2"], ["2", "0"], ["0", "2"]]})
    assert "not simple" in str(e) and "edge 0-1" in str(e) and "edge 2-3" in str(e)


def test_finger_not_on_boundary_gives_distance():
    e = err(scene(fingers=[["1", "1/2"], ["1", "0"]]))
    assert e.field == "fingers[0]" and "inside" in str(e) and "sqrt(1/4)" in str(e)
    assert e.distance2 == Q(1, 4)
    e = err(scene(fingers=[["1", "0"], ["3", "1"]]))
    assert "outside" in str(e) and e.distance2 == 1


def test_two_fingers_same_point():
    e = err(scene(fingers=[["1", "0"], {"edge": 0, "u": "1/2"}]))
    assert "same point" in str(e)


def test_wrong_number_of_fingers():
    e = err(scene(fingers=[["1", "0"]]))
    assert "two fingers" in str(e)


def test_negative_radius():
    e = err(scene(finger_radius="-1/2"))
    assert ">= 0" in str(e)


def test_radius_pair_shape():
    e = err(scene(finger_radius=["0", "0", "0"]))
    assert "pair" in str(e)


def test_centre_of_mass_outside_hull_rejected():
    e = err(scene(center_of_mass=["3", "1"]))
    assert e.field == "center_of_mass" and "convex hull" in str(e)


def test_centre_of_mass_outside_polygon_inside_hull_allowed():
    cup = [["0", "0"], ["3", "0"], ["3", "3"], ["2", "3"], ["2", "1"], ["1", "1"], ["1", "3"], ["0", "3"]]
    s = load_scene({"vertices": cup, "center_of_mass": ["3/2", "2"]})
    assert not s.polygon.contains(s.center_of_mass)


def test_contact_form_errors():
    assert "out of range" in str(err(scene(fingers=[{"edge": 9, "u": "0"}, ["1", "0"]])))
    assert "[0, 1]" in str(err(scene(fingers=[{"edge": 0, "u": "2"}, ["1", "2"]])))
    assert "missing key" in str(err(scene(fingers=[{"edge": 0}, ["1", "2"]])))


def test_scene_from_json_text_and_roundtrip():
    text = json.dumps(scene(fingers=[["1", "0"], ["2", "1"]]))
    s = load_scene(text)
    again = load_scene(s.to_mapping())
    assert again.polygon == s.polygon and again.fingers == s.fingers


def test_positive_radius_and_centre_form_accepted():
    s = load_scene(scene(fingers=[{"center": ["1", "-1/2"]}, ["2", "1"]], finger_radius="1/2"))
    assert s.finger_radius == (Q(1, 2), Q(1, 2)) and s.finger_centers[0] == (Q(1), Q(-1, 2))
    again = load_scene(s.to_mapping())
    assert again.fingers == s.fingers and again.finger_centers == s.finger_centers


@pytest.mark.parametrize("radius, want", [(["1/2", "1/4"], (Q(1, 2), Q(1, 4))), (["0", "1/2"], (Q(0), Q(1, 2))),
                                          (["1/3", "0"], (Q(1, 3), Q(0)))])
def test_unequal_radii_accepted_and_round_trip(radius, want):
    s = load_scene(scene(fingers=[["1/2", "0"], ["3/2", "0"]], finger_radius=radius))
    assert s.finger_radius == want
    assert s.to_mapping()["finger_radius"] == radius
    assert load_scene(s.to_mapping()).finger_radius == want


def test_unequal_radii_errors_carry_data():
    fingers = [["1/2", "0"], ["1", "0"]]  # 1/2 apart
    e = err(scene(fingers=fingers, finger_radius=["1/4", "-1/8"]))
    assert e.field == "finger_radius[1]" and e.radius == Q(-1, 8) and e.finger == 2
    # The discs overlap when the centres are closer than r1 + r2 (not 2 max(r1, r2)).
    load_scene(scene(fingers=fingers, finger_radius=["1/4", "1/4"]))
    load_scene(scene(fingers=fingers, finger_radius=["1/3", "0"]))
    e = err(scene(fingers=fingers, finger_radius=["1/3", "1/4"]))
    assert "r1 + r2 = 7/12" in str(e) and e.radius == (Q(1, 3), Q(1, 4))
    # One tolerance for both discs: below every positive radius; none without a disc.
    load_scene(scene(fingers=[["1/2", "0"], ["3/2", "0"]], finger_radius=["0", "1/2"], disc_tolerance="1/4"))
    e = err(scene(fingers=[["1/2", "0"], ["3/2", "0"]], finger_radius=["1/2", "1/4"], disc_tolerance="1/4"))
    assert e.field == "disc_tolerance" and "(0, 1/4)" in str(e) and e.tolerance == Q(1, 4)
    e = err(scene(finger_radius=["0", "0"], disc_tolerance="1/100"))
    assert "no disc finger" in str(e)
    # A point finger (r = 0) may sit at a vertex; a disc finger there needs its centre.
    load_scene(scene(fingers=[["0", "0"], ["3/2", "0"]], finger_radius=["0", "1/4"]))
    assert "give the disc centre" in str(err(scene(fingers=[["1/2", "0"], ["2", "0"]], finger_radius=["0", "1/4"])))
