"""Every perturbation at once on the OpenSim takes: not a row of bench/accuracy.py, where each
scenario comes alone, but what a real unlabeled capture looks like.

    .venv/bin/python bench/all_at_once.py [--data DIR] [--draws N]

Each draw strips, shuffles and fragments the take after 5 % gaps of 1-10 frames, 2 mm of noise,
a random turn about the up axis and 3 ghost points per frame together, and labels it with the
robust method from the subject's own static trial and from the other subject's. Prints per draw
the share of visible marker samples labeled right and the share of ghost points that took a
label (the issue's targets: 99.5 % and 1 %). Skips when the data folder is absent.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import accuracy  # noqa: E402  (the takes, the reader, the naming check)

from mocaplabel import labeling, scenarios, scoring  # noqa: E402
from mocaplabel.markerset import load_markerset  # noqa: E402
from mocaplabel.template import model_from_capture  # noqa: E402

SEED = 777  # its own seeds: the accuracy bench's draws stay as they are


def perturbed_raw(truth, up_axis, rng):
    take = scenarios.random_gaps(truth, 0.05, 1, 10, rng=rng)
    take = scenarios.add_noise(take, 0.002, rng)
    take = scenarios.rotate_about_up(take, float(rng.uniform(0.0, 360.0)), up_axis)
    return scenarios.make_raw(take, rng, ghosts=scenarios.make_ghosts(take, 3.0, rng))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=accuracy.DEFAULT_DATA)
    parser.add_argument("--draws", type=int, default=3)
    args = parser.parse_args(argv)
    folder = args.data / "opensim"
    if not folder.is_dir():
        print(f"no {folder}: skipped")
        return 0
    markerset = load_markerset(str(folder / accuracy.MARKERSET))
    names = list(markerset.marker_names)
    print("take                template  per draw: markers right / ghosts labeled")
    for motion, same, other in accuracy.TAKES:
        capture = accuracy.read(folder / motion)
        truth = scenarios.truth_from_capture(capture, markerset)
        static = model_from_capture(markerset, accuracy.read(folder / same))
        with contextlib.redirect_stdout(io.StringIO()):  # the evidence is the accuracy bench's to print
            renamed = accuracy.reference_naming(motion[:-4], truth, static, same, markerset)
        if renamed is not None:
            truth = truth[:, renamed]
        templates = {"static": static, "other": model_from_capture(markerset, accuracy.read(folder / other))}
        for kind, template in templates.items():
            cells = []
            for draw in range(args.draws):
                raw = perturbed_raw(truth, capture.up_axis, np.random.default_rng((SEED, draw)))
                result = labeling.label_points(template, raw.points, fragments=raw.fragments,
                                               up_axis=capture.up_axis)
                present = np.isfinite(raw.points).all(axis=2)
                s = scoring.score(result.labels, raw.truth_labels, present, len(names))
                ghosts = s.ghost_labeled_share if s.ghost_points else 0.0
                cells.append(f"{100 * s.marker_accuracy:6.2f} / {100 * ghosts:4.2f} %")
            print(f"{motion[:-4]:<20}{kind:<10}" + "   ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
