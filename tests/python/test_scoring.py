import numpy as np
import pytest

from mocaplabel import scenarios, scoring, synthetic

# Three frames, four slots: markers 0..2, a ghost (-1 on a present slot) and empty slots.
TRUTH = np.array([
    [0, 1, 2, -1],
    [2, 0, -1, -1],
    [1, -1, 0, 2],
], dtype=np.int32)
PRESENT = np.array([
    [True, True, True, True],
    [True, True, True, False],
    [True, False, True, True],
])


def test_perfect_labeling():
    s = scoring.score(np.where(PRESENT, TRUTH, -1), TRUTH, PRESENT)
    assert (s.marker_points, s.marker_correct, s.ghost_points) == (8, 8, 2)
    assert s.marker_accuracy == 1.0 and s.frame_accuracy == 1.0 and s.ghost_labeled_share == 0.0
    assert s.wrong_labels == 0
    np.testing.assert_array_equal(s.per_marker, [1.0, 1.0, 1.0])


def test_one_wrong_label():
    labels = TRUTH.copy()
    labels[1, 0] = 1            # marker 2 called 1
    s = scoring.score(labels, TRUTH, PRESENT)
    assert s.marker_correct == 7 and s.marker_mislabeled == 1 and s.wrong_labels == 1
    assert s.marker_accuracy == 7 / 8
    assert s.frames_all_right == 2 and s.frame_accuracy == 2 / 3
    np.testing.assert_allclose(s.per_marker, [1.0, 1.0, 2 / 3])


def test_ghost_that_takes_a_label_is_wrong_but_keeps_marker_accuracy():
    labels = TRUTH.copy()
    labels[0, 3] = 1            # the ghost of frame 0 called marker 1
    s = scoring.score(labels, TRUTH, PRESENT)
    assert s.marker_accuracy == 1.0
    assert s.ghosts_labeled == 1 and s.ghost_labeled_share == 0.5 and s.wrong_labels == 1
    assert s.frames_all_right == 2


def test_unlabeled_marker_counts_wrong_but_is_not_a_wrong_label():
    labels = TRUTH.copy()
    labels[2, 0] = -1
    s = scoring.score(labels, TRUTH, PRESENT)
    assert s.marker_unlabeled == 1 and s.marker_accuracy == 7 / 8 and s.wrong_labels == 0
    assert s.frames_all_right == 2


def test_labels_on_empty_slots_are_ignored():
    labels = TRUTH.copy()
    labels[1, 3] = 0            # an empty slot
    s = scoring.score(labels, TRUTH, PRESENT)
    assert s.wrong_labels == 0 and s.ghost_points == 2


def test_window_and_per_marker_length():
    labels = TRUTH.copy()
    labels[0, 0] = 2
    whole = scoring.score(labels, TRUTH, PRESENT)
    later = scoring.score_window(labels, TRUTH, slice(1, None), PRESENT)
    assert whole.marker_accuracy == 7 / 8 and later.marker_accuracy == 1.0
    assert later.frames_scored == 2 and later.per_marker.shape == (3,)
    only_first = scoring.score_window(labels, TRUTH, slice(0, 1), PRESENT, markers=5)
    assert np.isnan(only_first.per_marker[3:]).all() and only_first.per_marker[0] == 0.0


def test_frames_without_markers_are_not_scored():
    truth = np.array([[-1, -1], [0, -1]], np.int32)
    s = scoring.score(np.array([[-1, -1], [0, -1]]), truth, np.array([[True, False], [True, False]]))
    assert s.frames_scored == 1 and s.ghost_points == 1 and s.frame_accuracy == 1.0
    empty = scoring.score(np.full((2, 2), -1), np.full((2, 2), -1))
    assert np.isnan(empty.marker_accuracy) and np.isnan(empty.frame_accuracy)


def test_truth_of_a_raw_take_scores_perfectly_and_a_shuffle_does_not():
    take = synthetic.make_take("paper", frames=120, seed=1)
    rng = np.random.default_rng(2)
    raw = scenarios.make_raw(take.truth, rng, ghosts=2)
    present = np.isfinite(raw.points).all(axis=2)
    assert scoring.score(raw.truth_labels, raw.truth_labels, present).frame_accuracy == 1.0
    swapped = raw.truth_labels.copy()
    swapped[swapped == 0], swapped[swapped == 1] = -7, 0
    swapped[swapped == -7] = 1
    s = scoring.score(swapped, raw.truth_labels, present, markers=20)
    assert s.per_marker[0] == 0.0 and s.per_marker[1] == 0.0 and s.per_marker[2] == 1.0
    assert s.frame_accuracy == 0.0 and s.wrong_labels == 2 * 120


def test_bad_inputs_raise_value_error():
    with pytest.raises(ValueError, match="same"):
        scoring.score(np.zeros((2, 3), np.int32), np.zeros((2, 2), np.int32))
    with pytest.raises(ValueError, match="integer"):
        scoring.score(np.zeros((2, 2)), np.zeros((2, 2), np.int32))
    with pytest.raises(ValueError, match="present marks empty"):
        scoring.score(TRUTH, TRUTH, np.zeros_like(PRESENT))
