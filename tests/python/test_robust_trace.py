"""The robust pipeline's stage trace (RobustParams.trace_stages): which stage last changed each label."""

import numpy as np
import pytest

from mocaplabel import _core, scenarios, synthetic


def label(model, raw, **params):
    return _core.robust_label(model, raw.points, raw.fragments, _core.RobustParams(**params), up_axis=2)


@pytest.fixture(scope="module")
def damaged():
    take = synthetic.make_take("full", frames=240, seed=3)
    rng = np.random.default_rng(11)
    truth = scenarios.random_gaps(take.truth, 0.05, 1, 10, rng=rng)
    return take, scenarios.make_raw(truth, rng, ghosts=scenarios.make_ghosts(truth, 3.0, rng))


def test_untraced_labeling_carries_no_trace(damaged):
    take, raw = damaged
    lab = label(take.model, raw)
    assert lab.stage_names == []
    assert lab.changed_by.shape == (0, raw.slots)


def test_every_label_is_traced_to_a_stage_and_the_trace_changes_nothing(damaged):
    take, raw = damaged
    plain, traced = label(take.model, raw), label(take.model, raw, trace_stages=True)
    np.testing.assert_array_equal(plain.labels, traced.labels)
    assert traced.changed_by.shape == raw.points.shape[:2]
    assert traced.stage_names[:2] == ["start", "first_sweep"]
    labeled = traced.labels >= 0
    assert (traced.changed_by[labeled] >= 0).all(), "a label no stage wrote"
    # The start labels one frame; the first sweep every other one.
    start = traced.changed_by == traced.stage_names.index("start")
    assert np.unique(np.nonzero(start)[0]).size <= 1
    assert (traced.changed_by == traced.stage_names.index("first_sweep")).sum() > 0.5 * labeled.sum()


@pytest.mark.parametrize("stage, flag", [("second_sweep", "backward_pass"),
                                         ("fragment_vote", "fragment_vote"), ("witness_check", "witness_check")])
def test_a_stage_switched_off_does_not_run(damaged, stage, flag):
    take, raw = damaged
    assert stage in label(take.model, raw, trace_stages=True).stage_names
    assert stage not in label(take.model, raw, trace_stages=True, **{flag: False}).stage_names
