"""The robust labeler learns the subject's own limb lengths from the take when the template is
another build: a one-marker forearm 30 % shorter in the template, beside a torso marker the
template places elsewhere (so its point is free), as with the MAC walker labeled from the jumper.
Without fragments (no trajectories to measure) nothing changes."""

import numpy as np
import pytest

from mocaplabel import _core, scenarios, scoring, synthetic
from mocaplabel.markerset import markerset_from_dict

# Upper arm and forearm with one marker each (the elbow, the wrist) and no hand, as in the MAC
# full-body set; the wrist is then found only by its distance to the elbow.
DROPPED = {"RFRA", "RWRB", "RSHO", "RUPA", "RFIN", "RHND", "LFRA", "LWRB", "LSHO", "LUPA", "LFIN", "LHND"}
WRISTS = (("RWRA", "RELB"), ("LWRA", "LELB"))


def other_build(take, forearm=0.7, back_offset=(0.06, 0.02, 0.13)):
    """(model, kept marker columns): the take's own T-pose with both forearms shortened to
    ``forearm`` times the subject's and the back marker moved up behind the shoulder."""
    d = synthetic.marker_set_dict("full")
    names = list(d["markers"])
    keep = [i for i, n in enumerate(names) if n not in DROPPED]
    kept = [names[i] for i in keep]
    d["markers"] = {n: d["markers"][n] for n in kept}
    rest = np.asarray(take.model.rest)[keep].copy()
    for wrist, elbow in WRISTS:
        w, e = kept.index(wrist), kept.index(elbow)
        rest[w] = rest[e] + forearm * (rest[w] - rest[e])
    rest[kept.index("RBAK")] += np.asarray(back_offset)
    return _core.SkeletonModel(markerset_from_dict(d), rest), keep, kept


@pytest.mark.parametrize("seed", [0, 1])
def test_a_one_marker_forearm_of_another_build_is_learned(seed):
    take = synthetic.make_take("full", frames=240, seed=seed, tpose_frames=0, yaw=40.0 * seed)
    model, keep, kept = other_build(take)
    raw = scenarios.make_raw(take.truth[:, keep], np.random.default_rng(seed))
    present = np.isfinite(raw.points).all(axis=2)
    wrists = [kept.index(w) for w, _ in WRISTS]

    def wrist_share(rigid_fragments):
        p = _core.RobustParams()
        p.rigid_fragments = rigid_fragments
        lab = _core.robust_label(model, raw.points, raw.fragments, p, up_axis=2)
        return scoring.score(lab.labels, raw.truth_labels, present, len(kept)), lab

    before, _ = wrist_share(False)
    after, lab = wrist_share(True)
    # Without the measurement the template's forearm decides: the wrists stay unlabeled or take
    # the free back point; with it both wrists are right throughout.
    assert np.all(before.per_marker[wrists] < 0.5), before.per_marker[wrists]
    assert np.all(after.per_marker[wrists] >= 0.99), after.per_marker[wrists]
    # No wrist label lands on the back point, and the back marker, placed elsewhere on the
    # template, is found on the point that moves rigidly with the torso: the whole take is right.
    back = raw.truth_labels == kept.index("RBAK")
    assert not np.isin(lab.labels[back], wrists).any()
    assert after.per_marker[kept.index("RBAK")] >= 0.99, after.per_marker
    assert after.marker_accuracy >= 0.995, after.summary()


def test_without_fragments_nothing_is_adopted():
    take = synthetic.make_take("full", frames=120, seed=2, tpose_frames=0)
    model, keep, kept = other_build(take)
    raw = scenarios.make_raw(take.truth[:, keep], np.random.default_rng(2))
    labels = []
    for flag in (False, True):
        p = _core.RobustParams()
        p.rigid_fragments = flag
        labels.append(_core.robust_label(model, raw.points, None, p, up_axis=2).labels)
    np.testing.assert_array_equal(labels[0], labels[1])
