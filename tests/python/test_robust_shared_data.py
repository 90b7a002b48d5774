"""The robust labeler on the lab-labeled OpenSim walk (skips without ../shared/data)."""

import numpy as np

from mocaplabel import io, labeling, scenarios, scoring
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture


def test_walk_from_its_static_trial_is_all_right(shared_data):
    folder = shared_data / "opensim"
    markerset = load_markerset(str(folder / "full_body_41.markerset.json"))
    walk = io.read_capture(str(folder / "subject01_walk1.trc"))
    model = model_from_capture(markerset, io.read_capture(str(folder / "subject01_static.trc")))
    rng = np.random.default_rng(11)
    truth = scenarios.random_gaps(scenarios.rotate_about_up(scenarios.truth_from_capture(walk, markerset), 120.0,
                                                            walk.up_axis), 0.05, rng=rng)
    raw = scenarios.make_raw(truth, rng)
    lab = labeling.label_points(model, raw.points, fragments=raw.fragments, up_axis=walk.up_axis)
    s = scoring.score(lab.labels, raw.truth_labels, np.isfinite(raw.points).all(axis=2), markerset.marker_count)
    assert s.marker_accuracy >= 0.995, s.summary()
