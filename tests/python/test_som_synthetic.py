"""The paper's claim on the synthetic figure: from a T-pose start the SOM labels
every point of the ~20-marker set. Measured findings (see the som section of
README.md): it holds at 120 Hz; at 60 Hz the feet outrun the map (about 96 %),
and an occluded marker whose children stay visible pins them to its stale
neuron, which the paper's length step has no way to undo. The symmetric length
step (an option, not the paper's) removes that cause: then short occlusions
while walking are labeled completely on both marker sets."""

import numpy as np
import pytest

from mocaplabel import _core, scenarios, scoring, synthetic

RATE = 120.0


def labeled_share(take, truth, seed, **params):
    rng = np.random.default_rng(seed)
    raw = scenarios.make_raw(truth, rng)
    lab = _core.som_label(take.model, raw.points, _core.SomParams(**params), seed=seed)
    present = np.isfinite(raw.points).all(axis=2)
    return scoring.score(lab.labels, raw.truth_labels, present).marker_accuracy


@pytest.mark.parametrize("seed", [0, 3])
def test_paper_set_from_a_tpose_is_labeled_completely(seed):
    take = synthetic.make_take("paper", frames=int(4 * RATE), rate=RATE, tpose_frames=int(RATE / 2), seed=seed)
    assert labeled_share(take, take.truth, seed) == 1.0


def test_paper_set_short_occlusions_during_the_tpose_are_labeled_completely():
    # Occlusions while the figure holds still: the neuron of a hidden marker
    # waits where the marker was and takes it back when it reappears.
    take = synthetic.make_take("paper", frames=int(3 * RATE), rate=RATE, tpose_frames=int(2 * RATE), seed=1)
    rng = np.random.default_rng(1)
    truth = take.truth.copy()
    gaps = scenarios.random_gaps(take.truth[1:int(2 * RATE) - 5], 0.03, 1, 5, rng=rng)
    truth[1:int(2 * RATE) - 5] = gaps
    assert np.isnan(truth).any()
    assert labeled_share(take, truth, 1) == 1.0


@pytest.mark.xfail(strict=True, reason="the paper's SOM cannot always recover an occluded marker on a moving "
                   "limb: the length step pins its visible children to its stale neuron (see docs/som.md)")
def test_paper_set_short_occlusions_while_walking_are_labeled_completely():
    # 1 % of the samples hidden in gaps of 1-2 frames (8-17 ms); measured 98.6 %
    # (98-100 % over other seeds): a hidden ankle drags heel and toe along.
    take = synthetic.make_take("paper", frames=int(5 * RATE), rate=RATE, tpose_frames=int(RATE / 2), seed=0)
    truth = scenarios.random_gaps(take.truth, 0.01, 1, 2, rng=np.random.default_rng(0))
    assert labeled_share(take, truth, 0) == 1.0


@pytest.mark.parametrize("markers", ["paper", "full"])
def test_symmetric_length_step_labels_short_occlusions_while_walking(markers):
    # The same occlusions as above: with the hidden marker's neuron dragged along
    # by its children, nothing is lost (the cause of the failure above).
    take = synthetic.make_take(markers, frames=int(5 * RATE), rate=RATE, tpose_frames=int(RATE / 2), seed=0)
    truth = scenarios.random_gaps(take.truth, 0.01, 1, 2, rng=np.random.default_rng(0))
    assert labeled_share(take, truth, 0, symmetric_lengths=True) == 1.0
