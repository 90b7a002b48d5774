"""The subject's distances as a labeled take measures them (mocaplabel.subject)."""

import json
import math

import numpy as np
import pytest

from mocaplabel import labeling, scenarios, synthetic
from mocaplabel.subject import MIN_FRAMES, measure_subject


def truth_labels(take):
    """Every point labeled with its own marker: slots are the markers."""
    frames, markers = take.truth.shape[:2]
    return np.broadcast_to(np.arange(markers, dtype=np.int32), (frames, markers)).copy()


def test_a_larger_subject_measures_larger_than_the_template():
    take = synthetic.make_take("full", frames=200, seed=3, scale=1.12)
    template = synthetic.skeleton_model("full")
    measure = measure_subject(template, take.truth, truth_labels(take))
    assert measure.scale == pytest.approx(1.12, rel=1e-3)
    scales = measure.segment_scales()
    assert scales and all(s == pytest.approx(1.12, rel=1e-3) for s in scales.values())
    assert measure.summary() == "subject: 1.120 x the template's size; every segment within 2 % of it"
    rigid = [d for d in measure.distances if d.rigid]
    assert rigid and all(d.spread < 1e-4 and d.frames == 200 for d in rigid)
    # the distances to a parent marker on another segment cross a joint: they vary with the pose
    across = [d for d in measure.distances if not d.rigid]
    assert across and max(d.spread for d in across) > 1e-3


def test_one_segment_of_another_build_stands_out():
    take = synthetic.make_take("full", frames=200, seed=1)
    rest = np.asarray(take.model.rest).copy()
    names = list(take.markerset.marker_names)
    segments = list(take.markerset.segment_names)
    segment_of = list(take.markerset.marker_segments)
    # the template's right thigh markers placed 20 % further from their centre
    thigh = [m for m in range(len(names)) if segments[segment_of[m]] == "thigh_r"]
    assert len(thigh) >= 2
    centre = rest[thigh].mean(axis=0)
    rest[thigh] = centre + 1.2 * (rest[thigh] - centre)
    from mocaplabel import _core

    template = _core.SkeletonModel(take.markerset, rest)
    measure = measure_subject(template, take.truth, truth_labels(take))
    scales = measure.segment_scales()
    assert scales["thigh_r"] == pytest.approx(1 / 1.2, rel=1e-3)
    assert measure.scale == pytest.approx(1.0, rel=1e-3)
    assert "thigh_r 0.833" in measure.summary()


def test_stray_labels_do_not_move_a_measured_length():
    take = synthetic.make_take("full", frames=300, seed=2)
    labels = truth_labels(take)
    rng = np.random.default_rng(0)
    # a fifth of the frames swap two markers' labels (a pair labeled the other way round)
    a, b = 0, 1
    swapped = rng.random(labels.shape[0]) < 0.2
    labels[swapped, a], labels[swapped, b] = b, a
    clean = measure_subject(take.model, take.truth, truth_labels(take))
    damaged = measure_subject(take.model, take.truth, labels)
    for good, bad in zip(clean.distances, damaged.distances):
        if good.rigid:
            assert bad.measured == pytest.approx(good.measured, abs=0.01)


def test_a_marker_labeled_too_rarely_is_not_measured():
    take = synthetic.make_take("full", frames=100, seed=0)
    labels = truth_labels(take)
    labels[MIN_FRAMES - 1:, 0] = -1  # marker 0 labeled in MIN_FRAMES - 1 frames only
    measure = measure_subject(take.model, take.truth, labels)
    name = take.markerset.marker_names[0]
    with_it = [d for d in measure.distances if name in (d.marker, d.to)]
    assert with_it and all(math.isnan(d.measured) and d.frames == MIN_FRAMES - 1 for d in with_it)
    data = json.loads(json.dumps(measure.as_dict(), allow_nan=False))  # NaN is written as null
    assert any(d["measured"] is None for d in data["distances"])


def test_nothing_labeled_says_so():
    take = synthetic.make_take("full", frames=30, seed=0)
    measure = measure_subject(take.model, take.truth, np.full(take.truth.shape[:2], -1, np.int32))
    assert math.isnan(measure.scale) and measure.segment_scales() == {}
    assert "not measured" in measure.summary()
    assert measure.as_dict()["scale"] is None


@pytest.mark.parametrize("points_shape, labels_shape, message", [
    ((10, 5, 2), (10, 5), "points must be"),
    ((10, 5, 3), (10, 4), "points must be"),
])
def test_mismatched_arrays_are_refused(points_shape, labels_shape, message):
    model = synthetic.skeleton_model("full")
    with pytest.raises(ValueError, match=message):
        measure_subject(model, np.zeros(points_shape), np.zeros(labels_shape, np.int32))


def test_labels_beyond_the_marker_set_are_refused():
    model = synthetic.skeleton_model("full")
    n = model.marker_set.marker_count
    with pytest.raises(ValueError, match=f"below {n}"):
        measure_subject(model, np.zeros((2, 3, 3)), np.full((2, 3), n, np.int32))


def test_the_robust_labeling_of_a_raw_take_measures_the_subject():
    """What the CLI and the add-on report: the labeler's own labels, on shuffled fragments with
    gaps, a subject 10 % larger than the template."""
    take = synthetic.make_take("full", frames=240, seed=4, scale=1.1, tpose_frames=0)
    raw = scenarios.make_raw(scenarios.random_gaps(take.truth, share=0.05, rng=1), rng=2)
    template = synthetic.skeleton_model("full")
    lab = labeling.label_points(template, raw.points, fragments=raw.fragments)
    measure = measure_subject(template, raw.points, lab.labels)
    assert measure.scale == pytest.approx(1.1, abs=0.01)
