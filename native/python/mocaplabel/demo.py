"""The demo: label the embedded synthetic figure and print how well each method did.

    python3 -m mocaplabel.demo        (or: make demo)

The takes come from ``synthetic`` (a figure holding a T-pose, then walking and
waving) with the points shuffled as a raw capture delivers them; the scores
come from ``scoring``. Nothing is read from disk.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from . import scenarios, scoring, synthetic
from .labeling import label_points

RATE = 120.0     # frames per second of the demo takes
SECONDS = 4.0    # half a second of T-pose, then walking

# (shown name, labeling.label_points method, parameters) of each labeler the
# demo runs.
METHODS = [
    ("robust", "robust", {}),
    ("som", "som", {}),
    ("som sym", "som", {"symmetric_lengths": True}),  # not the paper's length step: see docs/som.md
]


def _takes():
    """(title, take, truth with any occlusions) of each demo scenario."""
    frames, tpose = int(SECONDS * RATE), int(RATE / 2)
    paper = synthetic.make_take("paper", frames=frames, rate=RATE, tpose_frames=tpose, seed=0)
    full = synthetic.make_take("full", frames=frames, rate=RATE, tpose_frames=tpose, seed=0)
    gaps = scenarios.random_gaps(paper.truth, 0.01, 1, 2, rng=np.random.default_rng(0))
    return [
        (f"paper set ({paper.markerset.marker_count} markers)", paper, paper.truth),
        ("paper set, 1 % short gaps", paper, gaps),
        (f"full body ({full.markerset.marker_count} markers)", full, full.truth),
    ]


def main(argv=None) -> int:
    print(f"Mocap Labeler demo: a synthetic figure in a T-pose, then walking and waving "
          f"({SECONDS:g} s at {RATE:g} Hz, points shuffled)")
    print(f"{'take':<28}{'method':<10}{'markers right':>15}{'frames all right':>18}{'seconds':>9}")
    for title, take, truth in _takes():
        raw = scenarios.make_raw(truth, np.random.default_rng(0))
        present = np.isfinite(raw.points).all(axis=2)
        for shown, method, params in METHODS:
            start = time.perf_counter()
            labeling = label_points(take.model, raw.points, method=method, params=params, up_axis=take.up_axis)
            seconds = time.perf_counter() - start
            s = scoring.score(labeling.labels, raw.truth_labels, present, markers=take.markerset.marker_count)
            print(f"{title:<28}{shown:<10}{100 * s.marker_accuracy:>14.2f}%{100 * s.frame_accuracy:>17.1f}%"
                  f"{seconds:>9.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
