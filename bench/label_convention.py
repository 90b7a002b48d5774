"""Does a labeled take name its markers the way its template does?

The bench scores a labeler against a lab's labels. When the lab named two markers of one segment
the other way round in the take than in the template it gives (a wrist's medial and lateral
marker, say), a labeler that follows the template's geometry is "wrong" on both in every frame,
and no labeler can do better: the score then measures the naming, not the labeling. This module
finds such pairs from the geometry alone, so the bench can say so and score against the template's
naming (and still print the score against the labels as recorded).

The evidence is distances that stay fixed on the subject: for two markers a, b of one segment, the
markers m that keep a nearly constant distance to both over the take (a mate on the same segment,
or a marker at the joint, such as the elbow for the wrist pair). The take's median distances
d(a, m), d(b, m) are compared with the template's, as labeled and exchanged. Only a template of
the same subject (its static trial) can give these distances: another subject's build differs.
"""

from __future__ import annotations

import dataclasses

import numpy as np

STABLE_SPREAD = 0.08   # a mate's distance varies by less than this share of itself (5-95 %) over the take
MIN_FRAMES = 20        # frames seeing a, b and the mate together
CLEARLY_BETTER = 0.5   # exchanged at most half the distance error of labeled...
MIN_GAIN = 0.005       # ...and at least 5 mm better per mate (a few times the markers' noise)
MIN_DISTINCT = 0.005   # the template must tell a from b by at least 5 mm to some mate


@dataclasses.dataclass
class NamedOtherWay:
    """Markers ``a`` and ``b`` (indices) named the other way round in the take; ``mates``: the
    stable mates with (take d(a,m), take d(b,m), template d(a,m), template d(b,m)) in metres."""

    a: int
    b: int
    mates: dict[int, tuple[float, float, float, float]]
    error_as_labeled: float
    error_exchanged: float


def _distances(truth, i, j):
    """Per-frame distances of markers i and j, NaN where either is hidden."""
    return np.linalg.norm(truth[:, i] - truth[:, j], axis=1)


def _stable_median(d):
    """Median of a distance series if it is nearly constant over enough frames, else None."""
    d = d[np.isfinite(d)]
    if d.size < MIN_FRAMES:
        return None
    median = float(np.median(d))
    low, high = np.percentile(d, [5, 95])
    return median if median > 0 and (high - low) <= STABLE_SPREAD * median else None


def _candidate_mates(markerset, a):
    """Markers on a's segment, its parent and its children (the ones a joint keeps close)."""
    seg = markerset.marker_segments
    parents = markerset.segment_parents
    near = {seg[a], parents[seg[a]]} | {s for s, p in enumerate(parents) if p == seg[a]}
    return [m for m, s in enumerate(seg) if s in near]


def named_other_way(truth, template_rest, markerset) -> list[NamedOtherWay]:
    """Pairs of one segment's markers that the take (``truth``, (frames, markers, 3) metres in
    marker-set order) names the other way round from the same subject's template
    (``template_rest``, (markers, 3) metres)."""
    rest = np.asarray(template_rest, dtype=np.float64)
    found = []
    seg = markerset.marker_segments
    for a in range(len(seg)):
        for b in range(a + 1, len(seg)):
            if seg[a] != seg[b] or not (np.isfinite(rest[a]).all() and np.isfinite(rest[b]).all()):
                continue
            mates = {}
            for m in _candidate_mates(markerset, a):
                if m in (a, b) or not np.isfinite(rest[m]).all():
                    continue
                da, db = _stable_median(_distances(truth, a, m)), _stable_median(_distances(truth, b, m))
                if da is None or db is None:
                    continue
                ta, tb = float(np.linalg.norm(rest[a] - rest[m])), float(np.linalg.norm(rest[b] - rest[m]))
                mates[m] = (da, db, ta, tb)
            if not mates or max(abs(ta - tb) for _, _, ta, tb in mates.values()) < MIN_DISTINCT:
                continue
            as_labeled = sum(abs(da - ta) + abs(db - tb) for da, db, ta, tb in mates.values())
            exchanged = sum(abs(da - tb) + abs(db - ta) for da, db, ta, tb in mates.values())
            if exchanged <= CLEARLY_BETTER * as_labeled and as_labeled - exchanged >= MIN_GAIN * len(mates):
                found.append(NamedOtherWay(a, b, mates, as_labeled, exchanged))
    return found


def renaming(pairs, markers: int) -> np.ndarray:
    """Marker index map that exchanges each pair (identity elsewhere)."""
    order = np.arange(markers)
    for p in pairs:
        order[p.a], order[p.b] = p.b, p.a
    return order


def describe(pairs, names, take: str, template: str) -> str:
    """One line per pair: what was found and the distances that show it."""
    lines = []
    for p in pairs:
        mates = "; ".join(f"to {names[m]}: {da:.3f}/{db:.3f} m in the take, {ta:.3f}/{tb:.3f} in the template"
                          for m, (da, db, ta, tb) in p.mates.items())
        lines.append(f"{take} names {names[p.a]}/{names[p.b]} the other way round from {template} ({mates}; "
                     f"distance error {p.error_as_labeled * 1000:.0f} mm as labeled, "
                     f"{p.error_exchanged * 1000:.0f} mm exchanged)")
    return "\n".join(lines)
