"""Scores a labeling against the truth of a raw take (see ``scenarios.make_raw``).

Both inputs are (frames, slots) int32 arrays over the same padded take:
``labels`` is the labeler's marker index per point (-1 = unlabeled) and
``truth_labels`` the true marker index (-1 = ghost point or empty slot).
Which slots are empty is not in the labels, so pass ``present`` (the
(frames, slots) bool of slots holding a point, e.g.
``np.isfinite(raw.points).all(axis=2)``) to tell ghosts from empty slots; a
labeler's labels on empty slots are ignored either way, and without
``present`` a slot counts as a ghost only when the labeler labeled it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Score:
    """What a labeling got right. Every share is NaN when its denominator is 0.

    marker_points: points of real markers (truth >= 0): the visible marker samples.
    marker_correct: marker points labeled with their own marker.
    marker_unlabeled: marker points left at -1 (counted wrong in marker_accuracy).
    marker_mislabeled: marker points labeled as another marker.
    ghost_points: ghost points (truth -1 on a present slot).
    ghosts_labeled: ghost points that took any marker label.
    wrong_labels: labels that name the wrong marker:
        marker_mislabeled + ghosts_labeled (unlabeled points are not labels).
    frames_scored: frames with at least one marker point.
    frames_all_right: of those, frames where every marker point has its own
        label and no ghost took a label.
    per_marker: (markers,) share of each marker's points labeled right, NaN
        for markers never seen.
    """

    marker_points: int
    marker_correct: int
    marker_unlabeled: int
    marker_mislabeled: int
    ghost_points: int
    ghosts_labeled: int
    frames_scored: int
    frames_all_right: int
    per_marker: np.ndarray

    @property
    def wrong_labels(self) -> int:
        return self.marker_mislabeled + self.ghosts_labeled

    @property
    def marker_accuracy(self) -> float:
        """marker_correct / marker_points."""
        return _share(self.marker_correct, self.marker_points)

    @property
    def frame_accuracy(self) -> float:
        """frames_all_right / frames_scored."""
        return _share(self.frames_all_right, self.frames_scored)

    @property
    def ghost_labeled_share(self) -> float:
        """ghosts_labeled / ghost_points."""
        return _share(self.ghosts_labeled, self.ghost_points)

    def summary(self) -> str:
        return (f"markers right {self.marker_accuracy:.4f} ({self.marker_correct}/{self.marker_points}), "
                f"frames all right {self.frame_accuracy:.4f} ({self.frames_all_right}/{self.frames_scored}), "
                f"ghosts labeled {self.ghosts_labeled}/{self.ghost_points}, wrong labels {self.wrong_labels}, "
                f"unlabeled markers {self.marker_unlabeled}")


def _share(part: int, whole: int) -> float:
    return part / whole if whole else float("nan")


def score(labels, truth_labels, present=None, markers: int | None = None) -> Score:
    """Scores labels against truth over the whole take.

    labels, truth_labels: (frames, slots) integer arrays, -1 = none.
    present: optional (frames, slots) bool, True where a slot holds a point.
    markers: size of ``per_marker`` (default: 1 + the largest index seen).
    """
    labels = np.asarray(labels)
    truth = np.asarray(truth_labels)
    if labels.ndim != 2 or labels.shape != truth.shape:
        raise ValueError(f"labels {labels.shape} and truth_labels {truth.shape} must be the same (frames, slots)")
    if not (np.issubdtype(labels.dtype, np.integer) and np.issubdtype(truth.dtype, np.integer)):
        raise ValueError("labels and truth_labels must be integer arrays")
    if present is None:
        present = (truth >= 0) | (labels >= 0)
    else:
        present = np.asarray(present, dtype=bool)
        if present.shape != truth.shape:
            raise ValueError(f"present {present.shape} must match labels {labels.shape}")
        if (truth[~present] >= 0).any():
            raise ValueError("truth_labels has a marker on a slot that present marks empty")
    is_marker = truth >= 0
    is_ghost = present & ~is_marker
    right = is_marker & (labels == truth)
    unlabeled = is_marker & (labels < 0)
    mislabeled = is_marker & (labels >= 0) & (labels != truth)
    ghost_labeled = is_ghost & (labels >= 0)

    frame_has_marker = is_marker.any(axis=1)
    frame_wrong = (mislabeled | unlabeled | ghost_labeled).any(axis=1)
    n_markers = markers if markers is not None else int(max(truth.max(initial=-1), labels.max(initial=-1)) + 1)
    seen = np.bincount(truth[is_marker], minlength=n_markers)[:n_markers]
    got = np.bincount(truth[right], minlength=n_markers)[:n_markers]
    with np.errstate(invalid="ignore", divide="ignore"):
        per_marker = np.where(seen > 0, got / np.maximum(seen, 1), np.nan)
    return Score(
        marker_points=int(is_marker.sum()),
        marker_correct=int(right.sum()),
        marker_unlabeled=int(unlabeled.sum()),
        marker_mislabeled=int(mislabeled.sum()),
        ghost_points=int(is_ghost.sum()),
        ghosts_labeled=int(ghost_labeled.sum()),
        frames_scored=int(frame_has_marker.sum()),
        frames_all_right=int((frame_has_marker & ~frame_wrong).sum()),
        per_marker=per_marker,
    )


def score_window(labels, truth_labels, frames: slice, present=None, markers: int | None = None) -> Score:
    """``score`` over a range of frames only, e.g. ``slice(return_frame + 4, None)`` for
    "after the arm comes back, from its 5th frame on"."""
    if not isinstance(frames, slice):
        raise ValueError("frames must be a slice")
    labels = np.asarray(labels)
    truth = np.asarray(truth_labels)
    if markers is None:     # from the whole take, so per_marker keeps its length in every window
        markers = int(max(truth.max(initial=-1), labels.max(initial=-1)) + 1)
    if present is not None:
        present = np.asarray(present)[frames]
    return score(labels[frames], truth[frames], present, markers)


def next_correction(labels, truth_labels, present=None) -> tuple[int, int, int] | None:
    """The correction an animator makes next, told the truth: at the first frame where the marker
    with the most wrong samples is wrong, (frame, slot, true marker or -1) of the cell that
    involves it (its own point where that is there, else the point wrongly labeled with it).
    None when every present point is right. The benchmarks and tests of corrections use it."""
    labels, truth = np.asarray(labels), np.asarray(truth_labels)
    present = np.ones(labels.shape, dtype=bool) if present is None else np.asarray(present)
    wrong = present & (labels != truth)
    if not wrong.any():
        return None
    counts = np.zeros(max(int(truth.max()), int(labels.max())) + 1, dtype=np.int64)
    np.add.at(counts, truth[wrong & (truth >= 0)], 1)
    np.add.at(counts, labels[wrong & (labels >= 0)], 1)
    worst = int(np.argmax(counts))
    involved = wrong & ((truth == worst) | (labels == worst))
    frame = int(np.flatnonzero(involved.any(axis=1))[0])
    slots = np.flatnonzero(involved[frame])
    own = slots[truth[frame, slots] == worst]
    slot = int(own[0] if own.size else slots[0])
    return frame, slot, int(truth[frame, slot])
