"""What a person should look at after labeling: warnings when a run as a whole is poor, and per
marker the stretches of frames where its labels are doubtful. Used by the CLI (``mocaplabel:
warning:`` lines), the add-on (a WARNING report, the Results banner and its review list) and the
add-on's batch command.

The thresholds (docs/review.md says why these):
- LOW_LABELED_SHARE: a run labels less than this share of its marker samples (markers x frames);
  a take with 5 % of its samples hidden labels about 95 %, a body the labeler did not find 60 %.
- POOR_FIT: a labeled sample whose fit error (its distances to its segment's other markers against
  the subject's lengths, mocaplabel.subject.fit_residuals) exceeds this is doubtful; right labels on
  the lab takes have fit errors with medians of 0.1-2.4 mm and 1 % beyond 7-21 mm (skin slides),
  two exchanged markers of one segment are off by their segment's size.
- POOR_FIT_SHARE: a run with more than this share of its labeled samples fitting poorly is poor.
- LOW_CONFIDENCE: a label with a confidence below this is doubtful, and a run whose mean is below it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

LOW_LABELED_SHARE = 0.80
POOR_FIT = 0.025  # metres
POOR_FIT_SHARE = 0.05
LOW_CONFIDENCE = 0.5
# Doubtful frames of one marker closer than this are one stretch to look at.
JOIN_FRAMES = 5


@dataclasses.dataclass
class Stretch:
    """Rows [start, end) of the take where marker's labels are doubtful, why, and the markers
    involved (the marker first, then those whose labels changed with it)."""

    marker: str
    start: int
    end: int
    reasons: list[str]
    markers: list[str]


def run_warnings(labeled_share: float, mean_confidence: float, poor_fit_share: float) -> list[str]:
    """The reasons a run is poor (empty when it is not), in the user's words."""
    out = []
    if labeled_share < LOW_LABELED_SHARE:
        out.append(f"only {100 * labeled_share:.0f} % of the marker samples are labeled (below "
                   f"{100 * LOW_LABELED_SHARE:.0f} %): check the template and the start of the take")
    if poor_fit_share > POOR_FIT_SHARE:
        out.append(f"{100 * poor_fit_share:.0f} % of the labeled samples do not fit the subject's segments "
                   f"(off by more than {1000 * POOR_FIT:.0f} mm): labels may be exchanged; see the "
                   f"doubtful stretches")
    if mean_confidence < LOW_CONFIDENCE:
        out.append(f"the labels' mean confidence is {mean_confidence:.2f} (below {LOW_CONFIDENCE:.1f})")
    return out


def fit_errors(labeled, markers: int) -> np.ndarray:
    """(frames, markers) metres: each labeled sample's fit error, NaN where the marker is not labeled
    or was filled. `labeled` is a labeled capture (mocaplabel.assemble: its first `markers` columns'
    residuals are the fit errors, 0 filled, negative missing)."""
    residuals = np.asarray(labeled.residuals[:, :markers], dtype=np.float64)
    return np.where(residuals > 0, residuals, np.nan)


def marker_seen(labels, present, markers: int) -> np.ndarray:
    """(frames, markers) bool: whether some present point of the frame carries the marker's label
    (present None: every labeled cell, as a labeler's output labels only points)."""
    labels = np.asarray(labels)
    labeled = (labels >= 0) & (labels < markers)
    if present is not None:
        labeled &= np.asarray(present, dtype=bool)
    seen = np.zeros((labels.shape[0], markers), dtype=bool)
    seen[np.nonzero(labeled)[0], labels[labeled]] = True
    return seen


def assess(labels, confidence, present, fit_errors) -> list[str]:
    """run_warnings of a labeling: labels, confidence, present (frames, columns) of the raw take,
    fit_errors (frames, markers) metres, NaN where a marker is not labeled."""
    labels = np.asarray(labels)
    seen = marker_seen(labels, present, np.shape(fit_errors)[1])
    labeled = (labels >= 0) & np.asarray(present, dtype=bool)
    mean_confidence = float(np.asarray(confidence)[labeled].mean()) if labeled.any() else 0.0
    share = float(seen.mean()) if seen.size else 0.0
    return run_warnings(share, mean_confidence, poor_fit_share(fit_errors))


def poor_fit_share(fit_errors: np.ndarray) -> float:
    """The share of the labeled samples (finite fit errors) beyond POOR_FIT."""
    errors = np.asarray(fit_errors, dtype=np.float64)
    measured = np.isfinite(errors)
    return float((errors[measured] > POOR_FIT).mean()) if measured.any() else 0.0


def _runs(mask: np.ndarray, join: int) -> list[tuple[int, int]]:
    """[start, end) runs of True, runs closer than `join` frames merged."""
    rows = np.flatnonzero(mask)
    if rows.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(rows) > join)
    starts = np.concatenate([[rows[0]], rows[breaks + 1]])
    ends = np.concatenate([rows[breaks], [rows[-1]]]) + 1
    return list(zip(starts.tolist(), ends.tolist()))


def doubtful_stretches(names, labels, confidence, present, fit_errors) -> list[Stretch]:
    """Per marker, its doubtful stretches, in marker order then by frame.

    names: the markers (labels' indices). labels, confidence, present: (frames, columns) of the
    raw take, each column one trajectory (a label index or -1; whether it holds a point).
    fit_errors: (frames, markers)
    metres, NaN where the marker is not labeled.
    A frame is doubtful for a marker where its label's confidence is below LOW_CONFIDENCE, its
    fit error beyond POOR_FIT, or its label changed along a trajectory (the column held another
    label, or none, in the frame before or after while it kept a point: a swap or a hand-over).
    """
    labels = np.asarray(labels)
    confidence = np.asarray(confidence, dtype=np.float32)
    errors = np.asarray(fit_errors, dtype=np.float64)
    frames, markers = labels.shape[0], len(names)
    low = np.zeros((frames, markers), dtype=bool)
    poor = np.zeros((frames, markers), dtype=bool)
    change = np.zeros((frames, markers), dtype=bool)
    rows, cols = np.nonzero((labels >= 0) & (labels < markers))
    weak = confidence[rows, cols] < LOW_CONFIDENCE
    low[rows[weak], labels[rows, cols][weak]] = True
    with np.errstate(invalid="ignore"):
        poor[:, :errors.shape[1]] = errors > POOR_FIT
    # Along each column: a label that differs from the next frame's while both frames hold a point.
    present = np.asarray(present, dtype=bool)
    before, after = labels[:-1], labels[1:]
    differs = (before != after) & present[:-1] & present[1:] & ((before >= 0) | (after >= 0))
    partners: list[list[tuple[int, int]]] = [[] for _ in range(markers)]  # per marker: (row, other marker)
    for f, c in zip(*np.nonzero(differs)):
        a, b = int(before[f, c]), int(after[f, c])
        for m, row, other in ((a, f, b), (b, f + 1, a)):
            if 0 <= m < markers:
                change[row, m] = True
                if 0 <= other < markers:
                    partners[m].append((row, other))
    out = []
    for m, name in enumerate(names):
        doubtful = low[:, m] | poor[:, m] | change[:, m]
        for start, end in _runs(doubtful, JOIN_FRAMES):
            reasons = [why for why, mask in (("label change", change), ("poor fit", poor),
                                             ("low confidence", low)) if mask[start:end, m].any()]
            others = sorted({o for row, o in partners[m] if start <= row < end and o != m})
            out.append(Stretch(name, start, end, reasons, [name] + [names[o] for o in others]))
    return out
