"""The mirror (chirality) check end to end: templates of another build, where the distances of a
pair of markers can say the wrong thing but the signs of the tetrahedra they span stay."""

import numpy as np
from mocaplabel import _core, scenarios, scoring, synthetic


def label(model, raw, **params):
    p = _core.RobustParams()
    for k, v in params.items():
        setattr(p, k, v)
    return _core.robust_label(model, raw.points, raw.fragments, p, up_axis=2)


def another_build(seed):
    """A take and a template of another subject: 10 % larger, each marker 1 cm off (seeded)."""
    take = synthetic.make_take("full", frames=200, seed=seed + 10, yaw=40.0 * seed)
    rng = np.random.default_rng(seed)
    raw = scenarios.make_raw(take.truth, rng)
    rest = np.asarray(synthetic.skeleton_model("full", scale=1.1).rest)
    template = _core.SkeletonModel(take.markerset, rest + rng.normal(0.0, 0.01, size=rest.shape))
    return raw, template


def right_share(lab, raw):
    present = np.isfinite(raw.points).all(axis=2)
    return scoring.score(lab.labels, raw.truth_labels, present, lab.markers).marker_accuracy


def test_templates_of_another_build():
    # All 10 are right. The mirror check's worth is a bench draw in test_robust_stages.py; on these
    # takes it does not decide (with markers 2 cm off, 4 of 10 are right with it and 7 without it:
    # docs/labeling.md, nearly flat segments).
    right = 0
    for seed in range(10):
        raw, template = another_build(seed)
        right += right_share(label(template, raw), raw) == 1.0
    assert right == 10
