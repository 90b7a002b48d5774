"""Turning a labeling of a raw capture into a labeled capture.

The output has one column per marker of the set, in the set's order, holding
the input point given that label in each frame, then one column per input
column that kept unlabeled points (with the input's name), so nothing measured
is lost.

Residuals are what every C3D reader takes them for, in metres: -1 missing; 0
filled (never measured: interpolated or taken from the labeler's fitted
positions); > 0 measured, the sample's fit error: how far the labeled body
(the subject as the labeled take calibrates it, mocaplabel.subject) puts the
point from where it is, at least 0.01 mm (subject.RESIDUAL_FLOOR) so that a measured sample never
reads as filled. A sample whose segment and neighbours are unseen in its frame
takes its marker's median fit error; the unlabeled columns' samples, which no
body fits, are infinite (a C3D stores the largest residual it can). The label
confidence is the capture's `confidence` (0 where filled or unlabeled).
"""

from __future__ import annotations

import numpy as np

from .capture import Capture
from .subject import fit_residuals, measure_subject

MEASURED = 1.0  # while assembling: a measured sample, its fit error not yet known
FILLED = 0.0
MISSING = -1.0
UNFITTED = np.inf


def labeled_capture(capture: Capture, model, labeling, fill: bool = False) -> Capture:
    """The labeled capture of `capture` under `labeling` (see the module doc).

    capture: the raw capture that was labeled (its columns are the slots).
    model: the SkeletonModel (its marker set names the output columns).
    labeling: a Labeling of capture.points: labels and confidence (F, C).
    fill: fill the marker columns' gaps: interior gaps by linear
        interpolation, the rest from labeling.positions when it has them;
        filled samples get residual 0.
    """
    names = list(model.marker_set.marker_names)
    markers = len(names)
    frames, columns = capture.frames, capture.columns
    labels = np.asarray(labeling.labels)
    confidence = np.asarray(labeling.confidence, dtype=np.float32)
    if labels.shape != (frames, columns) or confidence.shape != (frames, columns):
        raise ValueError(
            f"the labeling is {labels.shape} but the capture has {frames} frames of {columns} columns"
        )
    if labels.size and (labels.max() >= markers or labels.min() < -1):
        raise ValueError("the labeling names markers the model does not have")
    present = capture.present()
    labeled = (labels >= 0) & present

    points = np.full((frames, markers, 3), np.nan, np.float32)
    residuals = np.full((frames, markers), MISSING, np.float32)
    best = np.full((frames, markers), -np.inf, np.float32)
    marker_confidence = np.zeros((frames, markers), np.float32)
    taken = np.zeros((frames, columns), bool)
    # Column by column, a later slot wins a marker only with a higher confidence;
    # the loser stays an unlabeled point.
    rows = np.arange(frames)
    for c in range(columns):
        f = rows[labeled[:, c]]
        m = labels[f, c]
        better = confidence[f, c] > best[f, m]
        f, m = f[better], m[better]
        previous = best[f, m] > -np.inf
        if previous.any():
            loser_cols = _slot_of(taken, labels, f[previous], m[previous], c)
            taken[f[previous], loser_cols] = False
        points[f, m] = capture.points[f, c]
        best[f, m] = confidence[f, c]
        marker_confidence[f, m] = confidence[f, c]
        residuals[f, m] = MEASURED
        taken[f, c] = True

    # Before any fill, `points` holds exactly the measured samples.
    measured = residuals > 0
    subject = measure_subject(model, points, np.where(measured, np.arange(markers), -1))
    residuals[measured] = fit_residuals(names, points, subject)[measured]
    if fill:
        _fill(points, residuals, labeling)

    out_points = [points]
    out_residuals = [residuals]
    out_confidence = [marker_confidence]
    out_names = list(names)
    used = set(names)
    leftover = present & ~taken
    for c in np.flatnonzero(leftover.any(axis=0)):
        column = np.full((frames, 1, 3), np.nan, np.float32)
        column[leftover[:, c], 0] = capture.points[leftover[:, c], c]
        res = np.where(leftover[:, c], UNFITTED, MISSING).astype(np.float32)[:, None]
        out_points.append(column)
        out_residuals.append(res)
        out_confidence.append(np.zeros((frames, 1), np.float32))
        out_names.append(_unique(capture.labels[c], used))
    meta = {**capture.meta, "labeled_markers": markers, "unlabeled_columns": len(out_names) - markers}
    return Capture(
        points=np.concatenate(out_points, axis=1),
        labels=out_names,
        rate=capture.rate,
        first_frame=capture.first_frame,
        residuals=np.concatenate(out_residuals, axis=1),
        up_axis=capture.up_axis,
        meta=meta,
        confidence=np.concatenate(out_confidence, axis=1),
    )


def _slot_of(taken, labels, f, m, before):
    """For each (frame, marker), the earlier column that holds that marker."""
    cols = np.empty(len(f), dtype=np.int64)
    for i, (fi, mi) in enumerate(zip(f, m)):
        candidates = np.flatnonzero(taken[fi, :before] & (labels[fi, :before] == mi))
        cols[i] = candidates[0]
    return cols


def _unique(name: str, used: set) -> str:
    candidate = name if name not in used else f"{name} (unlabeled)"
    k = 2
    while candidate in used:
        candidate = f"{name} (unlabeled {k})"
        k += 1
    used.add(candidate)
    return candidate


def _fill(points: np.ndarray, residuals: np.ndarray, labeling) -> None:
    frames, markers = residuals.shape
    fitted = np.asarray(labeling.positions)
    has_fitted = fitted.shape[0] == frames
    t = np.arange(frames)
    for m in range(markers):
        seen = residuals[:, m] > 0
        gaps = ~seen
        if not gaps.any():
            continue
        if seen.sum() >= 2:
            inside = gaps & (t > t[seen][0]) & (t < t[seen][-1])
            for k in range(3):
                points[inside, m, k] = np.interp(t[inside], t[seen], points[seen, m, k])
            residuals[inside, m] = FILLED
        if has_fitted:
            rest = (residuals[:, m] < 0) & np.isfinite(fitted[:, m]).all(axis=1)
            points[rest, m] = fitted[rest, m]
            residuals[rest, m] = FILLED
