"""The subject as its labeled take measures it: the calibrated marker distances of every segment.

A template says which markers a segment carries and roughly where; another subject wears them
at other distances (a longer thigh, a head marker placed higher). The labeled take shows the
subject's own: every distance between two markers of one segment, over the frames that label
both, is the subject's calibrated length of it (its median: a stray label cannot move it), and
how much it varies says whether the segment's markers moved together as the labels claim. The
distances between a marker and its parent marker on another segment (the template's tree,
``SkeletonModel.marker_parents``) are reported too: they cross a joint and vary with its angle.

One measure serves every caller: the CLI prints its summary and writes it as JSON
(``label --subject FILE.json``), the add-on shows it in its Results, the Python API returns it.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

# Fewest frames labeling both markers for a distance to be measured.
MIN_FRAMES = 10
# A segment is reported as differing from the subject's size beyond this share (soft tissue and
# marker placement vary by about that much between sessions of one subject).
SEGMENT_DIFFERS = 0.02
# The least fit error of a measured sample, metres: never 0, which means "filled".
RESIDUAL_FLOOR = 1e-5
# Share of the frames a distance's spread covers: the rest are the joint at its extremes (across
# a joint) or a stray label.
SPREAD_SHARE = 0.75


@dataclasses.dataclass(frozen=True)
class Distance:
    """One distance between two markers, on the template and as the take measures it (metres)."""

    marker: str
    to: str
    segment: str  # the marker's segment
    rigid: bool  # both markers on one segment: the distance is the subject's, not the pose's
    template: float
    measured: float  # median over the frames labeling both; NaN when fewer than MIN_FRAMES
    spread: float  # SPREAD_SHARE of those frames within this of `measured`; NaN when unmeasured
    frames: int  # frames labeling both markers

    @property
    def ratio(self) -> float:
        """Measured over template length (NaN when unmeasured or the template length is 0)."""
        return self.measured / self.template if self.template > 0 else math.nan


@dataclasses.dataclass(frozen=True)
class SubjectMeasure:
    """Every distance measured, and the subject's size relative to the template's."""

    distances: list[Distance]

    @property
    def scale(self) -> float:
        """The median ratio of the measured rigid distances: the subject's size over the
        template's (NaN when none was measured)."""
        return _median([d.ratio for d in self.distances if d.rigid])

    def segment_scales(self) -> dict[str, float]:
        """Per segment with a measured rigid distance: its median ratio (its size over the
        template's, which differs from the whole subject's where the build differs)."""
        ratios: dict[str, list[float]] = {}
        for d in self.distances:
            if d.rigid:
                ratios.setdefault(d.segment, []).append(d.ratio)
        scales = {name: _median(r) for name, r in ratios.items()}
        return {name: s for name, s in scales.items() if math.isfinite(s)}

    def summary(self, segments: int = 3) -> str:
        """One line for a person: the subject's scale and the segments furthest from it."""
        if not math.isfinite(self.scale):
            return "subject: not measured (no segment has two markers labeled together long enough)"
        scale = self.scale
        off = {n: s for n, s in self.segment_scales().items() if abs(math.log(s / scale)) > SEGMENT_DIFFERS}
        furthest = sorted(off.items(), key=lambda item: -abs(math.log(item[1] / scale)))[:segments]
        text = f"subject: {scale:.3f} x the template's size"
        if furthest:
            return text + "; segments furthest from it: " + ", ".join(f"{n} {s:.3f}" for n, s in furthest)
        return text + f"; every segment within {100 * SEGMENT_DIFFERS:g} % of it"

    @classmethod
    def from_dict(cls, data: dict) -> "SubjectMeasure":
        """The measure as_dict wrote (null read as NaN)."""
        fields = {f.name for f in dataclasses.fields(Distance)}
        return cls([Distance(**{k: math.nan if v is None else v for k, v in d.items() if k in fields})
                    for d in data.get("distances", [])])

    def as_dict(self) -> dict:
        """The measure as plain JSON-ready data (NaN written as null)."""
        return {
            "scale": _finite_or_none(self.scale),
            "segment_scales": self.segment_scales(),
            "distances": [{k: _finite_or_none(v) for k, v in dataclasses.asdict(d).items()} for d in self.distances],
        }


def measure_subject(model, points: np.ndarray, labels: np.ndarray) -> SubjectMeasure:
    """The subject's distances as a labeling of `points` shows them.

    model: the SkeletonModel labeled against (its marker set and rest positions).
    points: (frames, slots, 3) metres, NaN for empty slots.
    labels: (frames, slots) marker index per point, -1 for none (Labeling.labels).
    """
    points = np.asarray(points, dtype=np.float64)
    labels = np.asarray(labels)
    if points.ndim != 3 or points.shape[2] != 3 or labels.shape != points.shape[:2]:
        raise ValueError(f"points must be (frames, slots, 3) and labels (frames, slots): got {points.shape} and "
                         f"{labels.shape}")
    markers = model.marker_set
    n = markers.marker_count
    if labels.size and (labels.max() >= n or labels.min() < -1):
        raise ValueError(f"labels must be marker indices below {n} or -1")
    at = np.full((points.shape[0], n, 3), np.nan)
    frame, slot = np.nonzero(labels >= 0)
    at[frame, labels[frame, slot]] = points[frame, slot]
    rest = np.asarray(model.rest, dtype=np.float64)
    segment_of = list(markers.marker_segments)
    names, segment_names = list(markers.marker_names), list(markers.segment_names)
    pairs = [(a, b) for a in range(n) for b in range(a + 1, n) if segment_of[a] == segment_of[b]]
    pairs += [(m, p) for m, p in enumerate(model.marker_parents) if p >= 0 and segment_of[m] != segment_of[p]]
    distances = []
    for a, b in pairs:
        d = np.linalg.norm(at[:, a] - at[:, b], axis=1)
        d = d[np.isfinite(d)]
        measured = spread = math.nan
        if d.size >= MIN_FRAMES:
            measured = float(np.median(d))
            spread = float(np.quantile(np.abs(d - measured), SPREAD_SHARE))
        distances.append(Distance(
            marker=names[a], to=names[b], segment=segment_names[segment_of[a]], rigid=segment_of[a] == segment_of[b],
            template=float(np.linalg.norm(rest[a] - rest[b])), measured=measured, spread=spread, frames=int(d.size)))
    return SubjectMeasure(distances)


def fit_residuals(names, marker_points: np.ndarray, measure: SubjectMeasure) -> np.ndarray:
    """How far each sample is from where the calibrated subject puts it: a fit error, metres.

    names: the marker of each column of marker_points (frames, columns, 3) metres, NaN where a
        marker is not seen. measure: the subject (measure_subject of the labeled take).
    For a sample, the median over the other markers of its segment seen in that frame of how far
    its distance to each is from the subject's calibrated length (a rigid segment's markers keep
    their distances, so a right label is off by the noise and the skin's slide, a wrong one by the
    segments' difference; the median keeps one wrong neighbour of three or more from making a
    right label look wrong); where none is seen, the same over its neighbours across a joint (the
    template's tree), which vary with the joint's angle; where neither, its marker's median fit
    error (the take's when the marker has none); at least RESIDUAL_FLOOR, so that a measured sample
    never reads as filled. NaN where the sample is missing.
    """
    points = np.asarray(marker_points, dtype=np.float64)
    frames, columns = points.shape[:2]
    index = {name: i for i, name in enumerate(names)}
    # Per column, the deviations from each partner: [rigid partners, partners across a joint].
    deviations = [([], []) for _ in range(columns)]
    for d in measure.distances:
        if not math.isfinite(d.measured) or d.marker not in index or d.to not in index:
            continue
        a, b = index[d.marker], index[d.to]
        off = np.abs(np.linalg.norm(points[:, a] - points[:, b], axis=1) - d.measured)
        for m in (a, b):
            deviations[m][0 if d.rigid else 1].append(off)
    errors = np.full((frames, columns), np.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a frame with no partner seen: NaN
        for m, kinds in enumerate(deviations):
            for kind in reversed(kinds):  # the rigid partners' where they are seen
                if kind:
                    median = np.nanmedian(np.array(kind), axis=0)
                    errors[:, m] = np.where(np.isfinite(median), median, errors[:, m])
    seen = np.isfinite(points).all(axis=2)
    unknown = seen & ~np.isfinite(errors)
    if unknown.any():
        known = np.where(seen & np.isfinite(errors), errors, np.nan)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a marker never fitted: its median is NaN
            per_marker = np.nanmedian(known, axis=0)
        overall = np.nanmedian(known) if np.isfinite(known).any() else RESIDUAL_FLOOR
        errors = np.where(unknown, np.where(np.isfinite(per_marker), per_marker, overall)[None, :], errors)
    return np.where(seen, np.maximum(errors, RESIDUAL_FLOOR), np.nan)


def _median(values) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.median(finite)) if finite else math.nan


def _finite_or_none(value):
    return None if isinstance(value, float) and not math.isfinite(value) else value
