"""labeled_capture: marker columns in set order, leftovers kept, fills flagged."""

from types import SimpleNamespace

import numpy as np
import pytest

import mocaplabel
from mocaplabel.assemble import FILLED, MISSING, labeled_capture
from mocaplabel.subject import RESIDUAL_FLOOR

LEG = mocaplabel.MarkerSet("leg", ["pelvis", "thigh"], [-1, 0], ["P1", "P2", "T1"], [0, 0, 1])
MODEL = mocaplabel.SkeletonModel(LEG, np.array([[0, 0, 1.0], [0.2, 0, 1.0], [0, 0, 0.6]]))


def raw_capture():
    # 4 frames, 3 columns of fragments; column 2 holds a ghost in frame 3.
    pts = np.full((4, 3, 3), np.nan, np.float32)
    for f in range(4):
        pts[f, 0] = [0.2, 0, 1.0 + f * 0.01]      # P2
        pts[f, 1] = [0.0, 0, 0.6 + f * 0.01]      # T1
    pts[0, 2] = pts[1, 2] = [0, 0, 1.0]           # P1 seen in frames 0, 1 only
    pts[3, 2] = [5, 5, 5]                          # a ghost
    return mocaplabel.Capture(pts, ["*7", "*3", "*9"], rate=100.0, meta={"units": "mm"})


def labeling(frames=4, positions=None):
    labels = np.array([[1, 2, 0], [1, 2, 0], [1, 2, -1], [1, 2, -1]], np.int32)
    conf = np.where(labels >= 0, 0.8, 0.0).astype(np.float32)
    return SimpleNamespace(labels=labels, confidence=conf,
                           positions=positions if positions is not None else np.zeros((0, 3, 3), np.float32))


def test_marker_columns_follow_the_set_and_unlabeled_points_are_kept():
    cap = raw_capture()
    out = labeled_capture(cap, MODEL, labeling())
    assert out.labels == ["P1", "P2", "T1", "*9"]
    np.testing.assert_array_equal(out.points[:, 1], cap.points[:, 0])
    np.testing.assert_array_equal(out.points[:, 2], cap.points[:, 1])
    np.testing.assert_array_equal(out.present()[:, 0], [True, True, False, False])
    # The ghost stays, in a column named after its input column, only where unlabeled.
    np.testing.assert_array_equal(out.present()[:, 3], [False, False, False, True])
    np.testing.assert_array_equal(out.points[3, 3], [5, 5, 5])
    # The confidence is its own array; residuals say measured (> 0), missing (-1), or
    # an unlabeled point no body fits (infinite).
    assert out.confidence[0, 1] == pytest.approx(0.8) and out.confidence[3, 3] == 0
    assert out.residuals[0, 1] >= RESIDUAL_FLOOR and out.residuals[2, 0] == MISSING
    assert out.residuals[3, 3] == np.inf
    # Nothing measured is lost.
    assert out.present().sum() == cap.present().sum()


def test_fill_interpolates_inside_and_uses_fitted_positions_outside():
    cap = raw_capture()
    cap.points[2, 0] = np.nan  # a gap inside P2
    fitted = np.full((4, 3, 3), 0.5, np.float32)
    out = labeled_capture(cap, MODEL, labeling(positions=fitted), fill=True)
    np.testing.assert_allclose(out.points[2, 1], (cap.points[1, 0] + cap.points[3, 0]) / 2, atol=1e-6)
    assert out.residuals[2, 1] == FILLED
    np.testing.assert_array_equal(out.points[3, 0], [0.5, 0.5, 0.5])  # P1 after its end
    assert out.residuals[3, 0] == FILLED
    assert (out.residuals[cap.present()[:, 0], 1] > 0).all()  # measured ones stay measured


def test_the_residual_is_the_fit_error_a_wrong_label_shows_large():
    # 40 frames of a pelvis moving rigidly: P1 and P2 0.2 m apart, noise 1 mm; in frame 20 the
    # label P2 sits on a point 5 cm off where P2 is.
    rng = np.random.default_rng(3)
    frames = 40
    pts = np.full((frames, 3, 3), np.nan, np.float32)
    for f in range(frames):
        shift = np.array([0.01 * f, 0, 0])
        pts[f, 0] = [0.2, 0, 1.0] + shift + rng.normal(0, 0.001, 3)   # P2
        pts[f, 1] = [0.0, 0, 0.6] + shift + rng.normal(0, 0.001, 3)   # T1
        pts[f, 2] = [0.0, 0, 1.0] + shift + rng.normal(0, 0.001, 3)   # P1
    pts[20, 0] += [0.05, 0, 0]
    cap = mocaplabel.Capture(pts, ["a", "b", "c"], rate=100.0)
    labels = np.tile(np.array([1, 2, 0], np.int32), (frames, 1))
    lab = SimpleNamespace(labels=labels, confidence=np.full((frames, 3), 0.9, np.float32),
                          positions=np.zeros((0, 3, 3), np.float32))
    out = labeled_capture(cap, MODEL, lab)
    right = np.delete(out.residuals[:, 1], 20)
    assert right.max() < 0.005 and (right >= RESIDUAL_FLOOR).all()
    assert out.residuals[20, 1] > 0.04
    # T1 has no partner on its segment: its error is across the hip, still a distance in metres.
    assert np.isfinite(out.residuals[:, 2]).all() and (out.residuals[:, 2] > 0).all()


def test_two_points_with_one_label_keep_the_surer_one():
    cap = raw_capture()
    lab = labeling()
    lab.labels[0] = [1, 1, 0]
    lab.confidence[0] = [0.4, 0.9, 0.8]
    out = labeled_capture(cap, MODEL, lab)
    np.testing.assert_array_equal(out.points[0, 1], cap.points[0, 1])
    assert "*7" in out.labels  # the loser is an unlabeled point, not dropped
    assert out.present().sum() == cap.present().sum()


def test_shape_mismatch_is_a_value_error():
    with pytest.raises(ValueError, match="labeling"):
        short = SimpleNamespace(labels=np.zeros((2, 3), np.int32), confidence=np.zeros((2, 3), np.float32),
                                positions=np.zeros((0, 3, 3), np.float32))
        labeled_capture(raw_capture(), MODEL, short)
