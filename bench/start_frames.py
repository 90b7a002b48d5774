"""How well one frame is labeled with nothing to track: the robust start's one-frame fit, measured
alone.

    .venv/bin/python bench/start_frames.py [--frames 30] [--sets opensim,c3d,motions] [--param KEY=VALUE]

Every take of bench/accuracy.py's sets (the lab takes and the synthetic motions) with every
template it has: `--frames` frames spread evenly over the take, each one's marker points (the
lab's labels, no damage) in a shuffled order, labeled as a take of that one frame. Per row it
prints the share of the frames' markers labeled right, then the share over every row. A take's
start picks the best of many such fits and tracks from it, so this is not the bench's accuracy;
it is the quickest measure of the fit a start and every re-acquisition rest on (about a minute
where the accuracy bench takes ten), and where it fails it fails on whole frames: a body facing
the wrong way, a limb shifted along its chain.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys

import numpy as np

from mocaplabel import labeling, scoring
from mocaplabel.cli import BadInput, parse_params

import accuracy

SETS = ["opensim", "c3d", "motions"]


def rows(sets):
    """(take, template kind) pairs of the sets asked for, in bench/accuracy.py's order."""
    takes = []
    with contextlib.redirect_stdout(io.StringIO()):  # the loaders print the takes' naming notes
        if "opensim" in sets:
            takes += accuracy.opensim_takes(accuracy.DEFAULT_DATA / "opensim", ["clean"])
        if "c3d" in sets:
            takes += accuracy.c3d_takes(accuracy.DEFAULT_DATA / "c3d_samples", ["clean"])
    if "motions" in sets:
        takes += accuracy.motion_takes(["clean"])
    return [(take, kind) for take in takes for kind in take.templates]


def frames_right(take, kind, frames, params):
    """(markers labeled right, markers seen) over `frames` frames of the take labeled one by one."""
    truth = take.truth
    right = seen = 0
    for f in np.linspace(0, truth.shape[0] - 1, frames).round().astype(int):
        present = np.isfinite(truth[f]).all(axis=1)
        if present.sum() < 3:
            continue
        order = np.random.default_rng(int(f)).permutation(truth.shape[1])  # slot i holds marker order[i]
        points = np.ascontiguousarray(truth[f:f + 1, order], dtype=np.float32)
        labels = labeling.label_points(take.templates[kind], points, up_axis=take.up_axis, params=params).labels
        in_slot = present[order][None]
        s = scoring.score(labels, np.where(in_slot, order, -1), in_slot, truth.shape[1])
        right, seen = right + s.marker_correct, seen + s.marker_points
    return right, seen


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30, help="frames per take (default 30)")
    parser.add_argument("--sets", default=",".join(SETS), help="opensim, c3d, motions")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="a parameter of the robust method (repeatable)")
    args = parser.parse_args(argv)
    sets = [s.strip() for s in args.sets.split(",") if s.strip()]
    unknown = [s for s in sets if s not in SETS]
    if unknown:
        parser.error(f"unknown set(s) {', '.join(unknown)}; known: {', '.join(SETS)}")
    if args.frames < 1:
        parser.error("--frames must be at least 1")
    params = None
    if args.param:
        try:
            params = parse_params(args.param)
            labeling.make_params("robust", params)
        except (BadInput, ValueError, TypeError) as e:
            parser.error(str(e))
    total_right = total_seen = 0
    for take, kind in rows(sets):
        right, seen = frames_right(take, kind, args.frames, params)
        total_right, total_seen = total_right + right, total_seen + seen
        print(f"{take.row:<24} {kind:<13} {100 * right / max(seen, 1):6.2f} % of {seen} markers")
    print(f"all rows: {100 * total_right / max(total_seen, 1):.2f} % of {total_seen} markers right")
    return 0


if __name__ == "__main__":
    sys.exit(main())
