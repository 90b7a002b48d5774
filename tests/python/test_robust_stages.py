"""Every switchable stage of the robust pipeline earns its place: on a draw of the bench's scenarios
(mocaplabel.scenarios.scenario_draw) it labels more markers right than the pipeline without it.
The draws are the OpenSim walk and run (../shared/data: skipped without it) from the same or the
other subject's static trial, and the Motion Analysis jump (its elbows and wrists are one-marker
segments) from its own first frame; bench/stages.py measures what each stage is worth over the
whole bench, this file keeps each one from silently becoming dead weight."""

import zlib

import numpy as np
import pytest

from mocaplabel import io, labeling, scenarios, scoring
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture

from conftest import ROOT, SHARED_DATA

MARKERSET = "full_body_41.markerset.json"
TAKES = {"walk": ("subject01_walk1.trc", {"static": "subject01_static.trc", "other static": "subject02_static.trc"}),
         "run": ("subject02_running.trc", {"static": "subject02_static.trc", "other static": "subject01_static.trc"})}
MAC_JUMP = ("c3d_samples/sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d", "mac_full_body_29.markerset.json")
ARM = ["humerus_l", "radius_l"]

# (switch, take, template, scenario, seed, points of markers right the stage adds at least)
CASES = [
    ("backward_pass", "walk", "other static", "gaps10", 1, 5.0),
    ("refine_geometry", "run", "other static", "gaps10", 0, 3.0),
    ("rigid_fragments", "walk", "other static", "gaps10", 2, 5.0),
    ("mirror_check", "walk", "other static", "lost", 0, 5.0),
    ("shape_merge", "run", "other static", "all", 0, 4.0),
    # the bench's draw 1 of the run with every damage at once: a pair the shape checks leave exchanged
    ("pair_check", "run", "other static", "all", [2026, zlib.crc32(b"all"), 1], 3.0),
    ("shift_check", "walk", "other static", "all", 0, 0.2),
    ("fragment_vote", "run", "other static", "all", 0, 5.0),
    ("witness_check", "run", "other static", "gaps5", 2, 3.0),
    ("cut_swaps", "run", "static", "swaps", 0, 1.0),
    # the bench's draw 2 of the jump with 10 % gaps: an elbow and a wrist back on each other's points
    ("chain_check", "jump", "own", "gaps10", [2026, zlib.crc32(b"gaps10"), 2], 2.0),
]


@pytest.fixture(scope="module")
def takes():
    """{name: (capture, markerset, truth, {template kind: model})}."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"no shared data at {SHARED_DATA}")
    folder = SHARED_DATA / "opensim"
    markerset = load_markerset(str(folder / MARKERSET))
    loaded = {}
    for name, (motion, statics) in TAKES.items():
        capture = io.read_capture(str(folder / motion))
        models = {kind: model_from_capture(markerset, io.read_capture(str(folder / f))) for kind, f in statics.items()}
        loaded[name] = (capture, markerset, scenarios.truth_from_capture(capture, markerset), models)
    loaded["jump"] = mac_jump()
    return loaded


def mac_jump():
    """The jump in the 29 markers its labels name by point description (they name the medial knee
    like the lateral one), its frames from the first to the last seeing a marker, and its first
    frame (every marker seen) as the template, as bench/accuracy.py's "own" template gives it."""
    path, markerset_file = MAC_JUMP
    capture = io.read_capture(str(SHARED_DATA / path))
    capture.labels = list(capture.meta["descriptions"])
    markerset = load_markerset(str(ROOT / "bench" / "markersets" / markerset_file))
    truth = scenarios.truth_from_capture(capture, markerset)
    seen = np.flatnonzero(np.isfinite(truth).all(axis=2).any(axis=1))
    truth = truth[seen[0]:seen[-1] + 1]
    assert np.isfinite(truth[0]).all()
    from mocaplabel import _core

    return capture, markerset, truth, {"own": _core.SkeletonModel(markerset, truth[0].astype(np.float64))}


def markers_right(markerset, capture, model, draw, params):
    lab = labeling.label_points(model, draw.raw.points, fragments=draw.raw.fragments, up_axis=capture.up_axis,
                                params=params)
    return scoring.score(lab.labels, draw.raw.truth_labels, draw.present, markerset.marker_count).marker_accuracy


@pytest.mark.parametrize("switch, take, template, scenario, seed, gain", CASES,
                         ids=[f"{c[0]}-{c[1]}-{c[2].replace(' ', '_')}-{c[3]}" for c in CASES])
def test_the_stage_labels_more_right_than_the_pipeline_without_it(takes, switch, take, template, scenario, seed,
                                                                  gain):
    capture, markerset, truth, models = takes[take]
    draw = scenarios.scenario_draw(scenario, truth, capture.rate, capture.up_axis, markerset, ARM,
                                   rng=np.random.default_rng(seed))
    with_stage = markers_right(markerset, capture, models[template], draw, {})
    without = markers_right(markerset, capture, models[template], draw, {switch: False})
    assert with_stage - without >= gain / 100, f"with {switch}: {with_stage:.2%}, without: {without:.2%}"


def test_every_stage_switch_has_a_case():
    """A new stage switch gets its case here, or the stage goes."""
    assert {c[0] for c in CASES} == set(labeling.stage_switches())


def test_a_start_judged_by_how_its_labels_hold_beats_the_cheapest_one_frame_fit(takes):
    """judged_starts: the cheapest single-frame fits are tracked a stretch either way and the start
    is the one that holds; on this draw of the jump with every damage at once the cheapest fit in
    its own frame starts the body wrong."""
    capture, markerset, truth, models = takes["jump"]
    draw = scenarios.scenario_draw("all", truth, capture.rate, capture.up_axis, markerset, ARM,
                                   rng=np.random.default_rng(1))
    judged = markers_right(markerset, capture, models["own"], draw, {})
    cheapest = markers_right(markerset, capture, models["own"], draw, {"judged_starts": 1})
    assert judged - cheapest >= 0.1, f"judged: {judged:.2%}, cheapest one-frame fit: {cheapest:.2%}"
