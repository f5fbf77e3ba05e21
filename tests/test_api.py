"""The front door (exactgrasp.api): one reduction per scene, the field as a value, results that travel."""
from __future__ import annotations

import pathlib
import pickle
import threading

import pytest

import exactgrasp
from exactgrasp import depth, drop_off, grasp_status, layout, load_scene, problem_of
from exactgrasp.testing import assert_agree

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="module")
def hexagon():
    return load_scene(EXAMPLES / "hexagon.json")


@pytest.fixture(scope="module")
def disc():
    return load_scene(EXAMPLES / "disc-notched-block.json")


@pytest.mark.parametrize("mode", ["exact", "auto", "float"])
@pytest.mark.parametrize("name", ["hexagon", "disc"])
def test_results_pickle_and_round_trip(name, mode, request):
    scene = request.getfixturevalue(name)
    # The hexagon's exact depth with its proof (an EscapeProof with its box tree travels too);
    # the other cases the contour search alone (a proof takes seconds).
    proved = name == "hexagon" and mode == "exact"

    def depth_(s, **kw):
        return depth(s, fast=not proved, **kw)

    def drop_off_(s, **kw):  # the water filling: the proved opening's pickling is in test_proved_dropoff
        return drop_off(s, fast=True, **kw)

    for fn in (grasp_status, layout, depth_, drop_off_):
        res = fn(scene, mode=mode)
        back = pickle.loads(pickle.dumps(res))
        assert type(back) is type(res) and back.mode == mode and back.filter == res.filter
        if fn is not layout and fn is not grasp_status:
            # Exact and auto numbers come back equal; float enclosures still enclose the exact value.
            assert_agree(fn(scene), back)
        if fn is depth_ and proved:
            assert back.escape.certified and back.escape.tree.size() == res.escape.tree.size()
        if fn is layout:
            assert [(p.kind, p.features, p.stability) for p in back.pieces] == \
                   [(p.kind, p.features, p.stability) for p in res.pieces]


def test_a_scene_is_reduced_once(disc):
    p = problem_of(disc)
    assert problem_of(disc) is p and exactgrasp.fingers.reduce(p) is p
    assert depth(disc, fast=True).reduction.info is p.reduction is drop_off(disc, fast=True).reduction.info


def test_two_threads_in_two_modes_match_their_solo_runs(hexagon):
    """The number field is a value per context: an exact and a float call running at the same
    time give exactly what each gives alone, and count their own predicates."""
    solo = {m: (depth(hexagon, mode=m, fast=True), drop_off(hexagon, mode=m, fast=True)) for m in ("exact", "float", "auto")}
    out = {}
    barrier = threading.Barrier(3)

    def run(mode):
        barrier.wait()
        for _ in range(3):
            out[mode] = (depth(hexagon, mode=mode, fast=True), drop_off(hexagon, mode=mode, fast=True))

    threads = [threading.Thread(target=run, args=(m,)) for m in solo]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for m, (d, o) in solo.items():
        d2, o2 = out[m]
        assert d2.mode == m and o2.mode == m
        assert d2.filter == d.filter and o2.filter == o.filter
        assert_agree(solo["exact"][0], d2)
        assert_agree(solo["exact"][1], o2)
    assert solo["exact"][0].filter["certified"] == 0 < solo["float"][0].filter["certified"]


def test_engine_functions_take_problems(hexagon):
    from exactgrasp.basket.depth import depth as engine_depth

    r = engine_depth(problem_of(hexagon))
    assert r.depth == depth(hexagon, fast=True).depth and r.mode == "exact" and r.reduction is None


def test_a_stop_request_ends_the_proof_as_a_budget_does(hexagon):
    """``stop`` is polled between the proof's rounds: a stop requested after a few polls leaves
    the certified bracket, ``budget == "stopped"`` and a note saying so; one that never fires
    changes nothing."""
    whole = depth(hexagon, budget_seconds=120)
    assert whole.escape.certified
    polls = []

    def stop():
        polls.append(1)
        return len(polls) > 2

    cut = depth(hexagon, budget_seconds=120, stop=stop)
    assert len(polls) >= 3
    assert cut.depth is None and not cut.escape.certified and cut.escape.budget == "stopped"
    assert any("stop request" in n for n in cut.notes)
    lo = cut.escape.lower
    assert lo is None or lo - cut.escape.U0 <= whole.depth  # still a certified lower bound
    same = depth(hexagon, budget_seconds=120, stop=lambda: False)
    assert same.escape.certified and same.depth == whole.depth and same.escape.boxes == whole.escape.boxes


def test_a_stop_request_ends_the_drop_off_proof_as_a_budget_does():
    """The drop-off proof polls ``stop`` as the depth's does; the notched block (not convex, so
    a box proof) is left with its certified bracket, ``budget == "stopped"``."""
    s = load_scene(EXAMPLES / "notched-block.json")
    polls = []

    def stop():
        polls.append(1)
        return len(polls) > 2

    cut = drop_off(s, budget_seconds=120, stop=stop)
    assert len(polls) >= 3 and cut.sigma1 is None and cut.passage.budget == "stopped"
    assert any("stop request" in n for n in cut.notes)
    whole = drop_off(s, budget_seconds=120, stop=lambda: False)
    assert whole.passage.certified and whole.passage.lower <= whole.sigma1


@pytest.mark.parametrize("kw", [{"budget_seconds": -1.0}, {"budget_seconds": float("nan")}, {"max_boxes": 0},
                                {"max_boxes": 2.5}, {"max_boxes": True}])
def test_budgets_no_proof_can_run_under_are_refused(hexagon, kw):
    from exactgrasp.errors import InvalidOptionError

    for call in (depth, drop_off):
        with pytest.raises(InvalidOptionError) as e:
            call(hexagon, **kw)
        assert isinstance(e.value, ValueError) and e.value.field == next(iter(kw))
