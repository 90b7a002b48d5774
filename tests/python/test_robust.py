"""The robust labeler on small synthetic takes: the main cases it must keep handling."""

import numpy as np
import pytest

from mocaplabel import Cancelled, _core, labeling, scenarios, scoring, synthetic

ARM_L = ["upperarm_l", "forearm_l", "hand_l"]


def label(model, raw, fragments=True, **params):
    p = _core.RobustParams()
    for k, v in params.items():
        setattr(p, k, v)
    return _core.robust_label(model, raw.points, raw.fragments if fragments else None, p, up_axis=2)


def score_of(lab, raw, frames=slice(None)):
    present = np.isfinite(raw.points).all(axis=2)
    return scoring.score_window(lab.labels, raw.truth_labels, frames, present, lab.markers)


@pytest.fixture(scope="module")
def walk():
    return synthetic.make_take("full", frames=240, seed=3)


def test_clean_take_is_all_right(walk):
    raw = scenarios.make_raw(walk.truth, np.random.default_rng(0))
    for fragments in (True, False):
        lab = label(walk.model, raw, fragments)
        s = score_of(lab, raw)
        assert s.marker_accuracy == 1.0, s.summary()
        assert s.frame_accuracy == 1.0


def test_start_anywhere_any_heading_no_tpose():
    take = synthetic.make_take("full", frames=200, seed=5, tpose_frames=0, yaw=137.0, offset=(2.5, -3.0, 0.0))
    template = synthetic.skeleton_model("full")  # at the origin, facing +Y
    raw = scenarios.make_raw(take.truth, np.random.default_rng(1))
    s = score_of(label(template, raw, fragments=False), raw)
    assert s.marker_accuracy >= 0.995, s.summary()


@pytest.mark.parametrize("template_scale", [0.85, 1.15])
def test_template_of_another_size(template_scale):
    take = synthetic.make_take("full", frames=200, seed=7, yaw=-60.0)
    raw = scenarios.make_raw(take.truth, np.random.default_rng(2))
    s = score_of(label(synthetic.skeleton_model("full", scale=template_scale), raw), raw)
    assert s.marker_accuracy >= 0.99, s.summary()


@pytest.mark.parametrize("fragments", [True, False])
def test_arm_gone_two_seconds_comes_back_labeled(walk, fragments):
    arm = scenarios.segment_markers(walk.markerset, ARM_L)
    gone, frames = 70, int(2 * walk.rate)
    truth = scenarios.remove_markers(walk.truth, arm, gone, frames)
    raw = scenarios.make_raw(truth, np.random.default_rng(3))
    lab = label(walk.model, raw, fragments)
    back = slice(gone + frames + 4, None)
    after = score_of(lab, raw, back)
    assert after.marker_accuracy >= 0.99, after.summary()
    assert np.all(after.per_marker[arm] >= 0.99), after.per_marker[arm]
    assert score_of(lab, raw).wrong_labels == 0


def test_ghosts_stay_unlabeled(walk):
    rng = np.random.default_rng(4)
    raw = scenarios.make_raw(walk.truth, rng, ghosts=scenarios.make_ghosts(walk.truth, 3, rng))
    s = score_of(label(walk.model, raw), raw)
    assert s.ghost_points > 0
    assert s.ghost_labeled_share <= 0.01, s.summary()
    assert s.marker_accuracy >= 0.995, s.summary()


def test_gaps_and_noise(walk):
    rng = np.random.default_rng(5)
    truth = scenarios.random_gaps(scenarios.add_noise(walk.truth, 0.002, rng), 0.05, rng=rng)
    raw = scenarios.make_raw(truth, rng)
    s = score_of(label(walk.model, raw), raw)
    assert s.marker_accuracy >= 0.995, s.summary()


@pytest.mark.parametrize("seed", [2, 4])
def test_dense_short_gaps_do_not_make_labels_slide(seed):
    # 15 % of the samples hidden in gaps of 1-10 frames, fragments cut at
    # every gap: two mates of a segment are often hidden together, and the
    # one whose point returns first must keep its own label (its track heads
    # there), and a stretch the two sweeps label differently goes to the
    # sweep whose labels fit the segment's shape. Before: 95.4 % and 98.5 %.
    take = synthetic.make_take("full", frames=1200, seed=seed)
    rng = np.random.default_rng(seed)
    raw = scenarios.make_raw(scenarios.random_gaps(take.truth, 0.15, 1, 10, rng=rng), rng)
    s = score_of(label(take.model, raw), raw)
    assert s.marker_accuracy >= 0.99, s.summary()


def test_a_fragment_keeps_one_label(walk):
    rng = np.random.default_rng(6)
    raw = scenarios.make_raw(scenarios.random_gaps(walk.truth, 0.05, rng=rng), rng)
    lab = label(walk.model, raw)
    ok = lab.labels >= 0
    frag, lbl = raw.fragments[ok], lab.labels[ok]
    order = np.lexsort((lbl, frag))
    frag, lbl = frag[order], lbl[order]
    changes = (frag[1:] == frag[:-1]) & (lbl[1:] != lbl[:-1])
    assert not changes.any(), f"{int(changes.sum())} fragments carry more than one label"


def swap_at(raw, t, a):
    """The raw take with the trajectory of the point truly marker ``a`` at frame t and that of the
    marker nearest to it exchanging ids from frame t on, as a raw tracker swaps two markers."""
    seen = np.flatnonzero(raw.truth_labels[t] >= 0)
    sa = int(np.flatnonzero(raw.truth_labels[t] == a)[0])
    others = seen[seen != sa]
    sb = int(others[np.argmin(np.linalg.norm(raw.points[t, others] - raw.points[t, sa], axis=1))])
    fa, fb = raw.fragments[t, sa], raw.fragments[t, sb]
    later = raw.fragments[t:]
    is_a, is_b = later == fa, later == fb
    later[is_a], later[is_b] = fb, fa


def test_a_swapped_trajectory_does_not_carry_its_label_across_the_swap(walk):
    raw = scenarios.make_raw(scenarios.add_noise(walk.truth, 0.002, np.random.default_rng(11)),
                             np.random.default_rng(12))
    raw = scenarios.RawTake(raw.points, raw.fragments.copy(), raw.truth_labels, raw.fragment_truth)
    # Late and early swaps leave one side of each fragment short: a vote over whole fragments
    # gives that side the other marker's label.
    swaps = [(200, 5), (215, 20), (30, 33), (120, 12)]
    for t, a in swaps:
        swap_at(raw, t, a)
    lab = label(walk.model, raw)
    present = np.isfinite(raw.points).all(axis=2)
    for t, _ in swaps:
        wrong = present[t:] & (lab.labels[t:] != raw.truth_labels[t:])
        assert not wrong.any(), f"{int(wrong.sum())} samples wrong after the swap at frame {t}"
    wrong = present[:30] & (lab.labels[:30] != raw.truth_labels[:30])
    assert not wrong.any(), f"{int(wrong.sum())} samples wrong before the first swap"


def test_confidence_and_positions(walk):
    raw = scenarios.make_raw(walk.truth[:60], np.random.default_rng(7))
    lab = label(walk.model, raw)
    assert lab.positions.shape == (0, walk.model.marker_set.marker_count, 3)
    conf = lab.confidence
    assert conf.min() >= 0.0 and conf.max() <= 1.0
    assert np.all(conf[lab.labels < 0] == 0.0)
    assert np.all(conf[lab.labels >= 0] > 0.0)
    kept = label(walk.model, raw, keep_positions=True)
    assert kept.positions.shape == (60, walk.model.marker_set.marker_count, 3)
    # A labeled point's marker sits exactly on it.
    f, s = np.nonzero(kept.labels >= 0)
    np.testing.assert_allclose(kept.positions[f, kept.labels[f, s]], raw.points[f, s])


def test_label_points_defaults_to_robust(walk):
    raw = scenarios.make_raw(walk.truth[:90], np.random.default_rng(8))
    assert labeling.DEFAULT_METHOD == "robust"
    lab = labeling.label_points(walk.model, raw.points, fragments=raw.fragments, up_axis="Z",
                                params={"track_gate": "0.05"})
    assert score_of(lab, raw).marker_accuracy == 1.0


def test_progress_reports_and_cancels(walk):
    raw = scenarios.make_raw(walk.truth[:120], np.random.default_rng(9))
    calls = []
    label_with = lambda cb: _core.robust_label(walk.model, raw.points, raw.fragments, _core.RobustParams(),
                                               up_axis=2, progress=cb)
    label_with(lambda done, total: calls.append((done, total)))
    assert calls and calls[-1][0] == calls[-1][1]
    assert all(b >= a for (a, _), (b, _) in zip(calls, calls[1:]))
    with pytest.raises(Cancelled):
        label_with(lambda done, total: done < total // 3)


def test_bad_inputs_raise_value_error(walk):
    model, p = walk.model, _core.RobustParams()
    pts = np.zeros((4, 5, 3), np.float32)
    with pytest.raises(ValueError, match="points"):
        _core.robust_label(model, np.zeros((4, 5, 2), np.float32), None, p)
    with pytest.raises(ValueError, match="fragments"):
        _core.robust_label(model, pts, np.zeros((4, 6), np.int32), p)
    with pytest.raises(ValueError, match="up_axis"):
        _core.robust_label(model, pts, None, p, up_axis=3)
    bad = _core.RobustParams()
    bad.track_gate = -1.0
    with pytest.raises(ValueError, match="track_gate"):
        _core.robust_label(model, pts, None, bad)
    with pytest.raises(ValueError, match="unknown parameter"):
        labeling.make_params("robust", {"no_such_knob": 1})


def test_a_take_without_points_is_refused_by_name(walk):
    # As the SOM does: nothing to label is the caller's mistake, not a labeling of 0 points.
    model, p = walk.model, _core.RobustParams()
    with pytest.raises(ValueError, match="the take has no frames"):
        _core.robust_label(model, np.zeros((0, 4, 3), np.float32), None, p)
    with pytest.raises(ValueError, match="every sample is missing"):
        _core.robust_label(model, np.full((5, 3, 3), np.nan, np.float32), None, p)
    one = np.full((5, 3, 3), np.nan, np.float32)
    one[2, 1] = walk.truth[2, 0]
    assert _core.robust_label(model, one, None, p).labels.shape == (5, 3)


def test_finds_the_body_again_after_most_markers_were_gone(walk):
    keep = [0, 1, 2, 20, 30]  # a handful of markers stay through the blackout
    gone = [m for m in range(walk.truth.shape[1]) if m not in keep]
    truth = scenarios.remove_markers(walk.truth, gone, 100, 40)
    raw = scenarios.make_raw(truth, np.random.default_rng(10))
    for fragments in (True, False):
        lab = label(walk.model, raw, fragments)
        after = score_of(lab, raw, slice(145, None))
        assert after.marker_accuracy >= 0.99, after.summary()
        assert score_of(lab, raw).wrong_labels == 0


@pytest.mark.parametrize("ghost_frames", [(100, 108), (96, 112)], ids=["inside-gap", "around-gap"])
def test_ghost_beside_a_hidden_marker_does_not_fill_its_gap(walk, ghost_frames):
    # A pelvis marker is hidden for 8 frames while a ghost rides along 5 cm
    # from it, off the plane of the pelvis markers, so its distances to them
    # are nearly the marker's: nearer than the old fixed fill gate (0.05 x
    # height, about 9 cm), far beyond what the rigid fit of the three visible
    # pelvis markers misses.
    # Either the ghost lives only inside the gap, or it was there before the
    # marker went and stays after it comes back (two points at once). (A
    # ghost riding this rigidly for 20 frames or more is taken by
    # rigid_fragments, which adopts fragments that keep their distances.)
    names = walk.markerset.marker_names
    marker, a, b = (names.index(n) for n in ("LPSI", "RPSI", "LASI"))
    truth = walk.truth.copy()
    truth[100:108, marker] = np.nan
    lo, hi = ghost_frames
    x = walk.truth[lo:hi]
    normal = np.cross(x[:, a] - x[:, marker], x[:, b] - x[:, marker])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    ghost = np.full((len(truth), 1, 3), np.nan, dtype=np.float32)
    ghost[lo:hi, 0] = x[:, marker] + 0.05 * normal
    raw = scenarios.make_raw(truth, np.random.default_rng(12), ghosts=ghost)
    s = score_of(label(walk.model, raw), raw)
    assert s.ghost_points == hi - lo
    assert s.ghosts_labeled == 0, s.summary()
    assert s.marker_accuracy == 1.0, s.summary()


def test_every_marker_gone_mid_take_and_at_its_end(walk):
    """The subject out of the volume for 0.5 s, then back, and gone again for the last 0.6 s, with
    a template from a mid-stride frame: each stretch between the losses finds the body from its own
    start, and no sweep starts inside a loss (a sweep seeded there re-initialised the hands from one
    frame and put their labels round: 98.7 %)."""
    every = list(range(walk.truth.shape[1]))
    truth = scenarios.remove_markers(walk.truth, every, 120, 30)      # 60 Hz: 0.5 s
    truth = scenarios.remove_markers(truth, every, truth.shape[0] - 36, 36)
    model = _core.SkeletonModel(walk.markerset, walk.truth[90].astype(np.float64))
    for seed in (0, 1):
        raw = scenarios.make_raw(truth, np.random.default_rng(seed))
        s = score_of(label(model, raw), raw)
        assert s.marker_accuracy >= 0.995, s.summary()


def test_ghost_after_ghost_where_a_marker_never_seen_would_be(walk):
    # Two upper-arm markers the take never shows (worn in the template only;
    # too few left for a rigid fill), and a chain of short ghosts where one
    # of them would be, each 6 frames with 3 frames between. A find from
    # distances alone must last confirm_frames frames, and a run taken back
    # must not give a marker with no track one: else the next ghost, beside
    # the last one's heading, is found as "seen a moment ago" and kept
    # (before: all 72 of the chain). A reflection between
    # the knees in the first frames makes frame 0 as full as a ghost's frame,
    # so the start (one candidate: the first fullest frame) is not on a ghost.
    names = walk.markerset.marker_names
    marker = names.index("LUPA")
    truth = walk.truth.copy()
    truth[:, [marker, names.index("LSHO")]] = np.nan
    ghost = np.full((len(truth), 2, 3), np.nan, dtype=np.float32)
    for lo in range(130, 230, 9):
        ghost[lo:lo + 6, 0] = walk.truth[lo:lo + 6, marker] + np.float32(0.01)
    knees = [names.index("LKNE"), names.index("RKNE")]
    ghost[:10, 1] = walk.truth[:10, knees].mean(axis=1)
    raw = scenarios.make_raw(truth, np.random.default_rng(13), ghosts=ghost)
    s = score_of(label(walk.model, raw, init_candidates=1), raw)
    assert s.ghost_points == int(np.isfinite(ghost).all(axis=2).sum())
    assert s.ghosts_labeled == 0, s.summary()
    assert s.marker_accuracy == 1.0, s.summary()
