"""A torso point must not carry an arm label (skips without ../shared/data).

In the lab's running take from its static trial, 5 % gaps: while the left arm was hidden, the
left acromion's point took the elbow's label (from distances across the shoulder alone), and the
torso's rigid fill then found nothing free where the acromion was: the slide lasted 72 frames and
the second sweep, seeded from those labels, kept it (99.14 % right). The torso's visible markers
put the acromion exactly on that point, and no mate of the elbow confirms it there, so the fill
takes the point back."""

import pathlib
import sys

import numpy as np
import pytest

from mocaplabel import io, labeling, scenarios, scoring
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import label_convention  # noqa: E402  (a bench module: the take's naming, as the bench scores it)

TORSO = ["Sternum", "R.Acromium", "L.Acromium"]
ARM = ["L.Bicep", "L.Elbow", "L.Wrist.Med", "L.Wrist.Lat", "R.Bicep", "R.Elbow", "R.Wrist.Med", "R.Wrist.Lat"]


@pytest.mark.parametrize("draw", [2, 10])  # the bench's gaps draws (2027, k) where the slide showed
def test_an_acromion_point_does_not_keep_the_elbow_label(shared_data, draw):
    folder = shared_data / "opensim"
    markerset = load_markerset(str(folder / "full_body_41.markerset.json"))
    names = list(markerset.marker_names)
    run = io.read_capture(str(folder / "subject02_running.trc"))
    model = model_from_capture(markerset, io.read_capture(str(folder / "subject02_static.trc")))
    truth = scenarios.truth_from_capture(run, markerset)
    # the take names both wrist pairs the other way round from the static trial: scored, as the
    # bench scores it, in the static trial's naming
    pairs = label_convention.named_other_way(truth, model.rest, markerset)
    truth = truth[:, label_convention.renaming(pairs, len(names))]
    rng = np.random.default_rng((2027, draw))
    raw = scenarios.make_raw(scenarios.random_gaps(truth, 0.05, 1, 10, rng=rng), rng)
    lab = labeling.label_points(model, raw.points, fragments=raw.fragments, up_axis=run.up_axis)
    present = np.isfinite(raw.points).all(axis=2)
    torso_points = present & np.isin(raw.truth_labels, [names.index(n) for n in TORSO])
    arm_labels = np.isin(lab.labels, [names.index(n) for n in ARM])
    assert (torso_points & arm_labels).sum() == 0
    acromion = present & (raw.truth_labels == names.index("L.Acromium"))
    right = (lab.labels[acromion] == names.index("L.Acromium")).mean()
    assert right >= 0.99, f"L.Acromium right on {right:.2%} of its samples"
    s = scoring.score(lab.labels, raw.truth_labels, present, len(names))
    assert s.marker_accuracy >= 0.99, s.summary()
