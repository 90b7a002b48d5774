"""Labeling accuracy of every method on the lab-labeled takes, scenario by scenario.

    PYTHONPATH=build/python /usr/bin/python3 bench/accuracy.py [--data DIR] [--methods robust,som]

For each labeled motion take in DIR (default ../shared/data beside the project) it strips the
labels, shuffles each frame's points and cuts trajectories into fragments at every gap
(scenarios.make_raw), after one of these changes:

    clean     the take as recorded
    gaps      5% of the samples missing, in gaps of 1-10 frames
    arm       the left arm (humerus_l, radius_l) gone for 2 s, then back
    ghosts    3 ghost points per frame near the body (short stray fragments)
    noise     2 mm of Gaussian noise on every coordinate
    rot90/180/270  the whole take turned about the up axis
    other     the template is the *other* subject's static trial

The template is the same subject's static trial except in "other". "som*" is the SOM given a
perfect start: its model is the take's own first frame (the true positions), which the paper's
method needs and the static trials cannot give (it starts in the model's pose). Printed per take, scenario
and method: the share of visible marker samples labeled right, the share of frames with every
label right, the share of marker samples labeled with a marker of the right segment ("segment
right": tells exchanges inside a segment from worse errors), the share of ghost points that took a
label, for "arm" the share of the arm's samples right from its 5th frame back on, and the seconds. The most frequent confusions
of each robust run follow (they show what is left, e.g. a pair labeled the other way round).
Exits 0 and says so when the data folder is absent.
"""

from __future__ import annotations

import argparse
import collections
import pathlib
import sys
import time

import numpy as np

from mocaplabel import labeling, scenarios, scoring
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT.parent / "shared" / "data"

# (motion take, same subject's static trial, other subject's static trial), in opensim/.
TAKES = [
    ("subject01_walk1.trc", "subject01_static.trc", "subject02_static.trc"),
    ("subject02_running.trc", "subject02_static.trc", "subject01_static.trc"),
]
MARKERSET = "full_body_41.markerset.json"
ARM_SEGMENTS = ["humerus_l", "radius_l"]
SCENARIOS = ["clean", "gaps", "arm", "ghosts", "noise", "rot90", "rot180", "rot270", "other"]
ARM_SECONDS = 2.0
SEED = 2026


def read(path):
    """A capture via mocaplabel.io; samples exactly at the origin are missing markers (OpenSim
    writes a marker it never saw as zeros: subject02_running's L.Bicep is (0, 0, 0) throughout)."""
    from mocaplabel import io  # the readers: imported late so --help works without them

    capture = io.read_capture(str(path))
    capture.points[(capture.points == 0.0).all(axis=2)] = np.nan
    return capture


def make_scenario(name, truth, capture, markerset, rng):
    """(perturbed truth, ghosts, arm window or None) for one scenario."""
    up = capture.up_axis
    if name == "gaps":
        return scenarios.random_gaps(truth, 0.05, 1, 10, rng=rng), None, None
    if name == "arm":
        n = int(round(ARM_SECONDS * capture.rate))
        start = max(0, (truth.shape[0] - n) // 3)
        arm = scenarios.segment_markers(markerset, ARM_SEGMENTS)
        return scenarios.remove_markers(truth, arm, start, n), None, (arm, start + n)
    if name == "ghosts":
        return truth, scenarios.make_ghosts(truth, 3.0, rng), None
    if name == "noise":
        return scenarios.add_noise(truth, 0.002, rng), None, None
    if name.startswith("rot"):
        return scenarios.rotate_about_up(truth, float(name[3:]), up), None, None
    return truth, None, None


def first_frame_model(markerset, perturbed, truth, template):
    """The take's own first frame as the model (a perfect start for the SOM); markers hidden in
    it are taken from the unperturbed truth, then from the template."""
    from mocaplabel import _core

    rest = np.where(np.isfinite(perturbed[0]), perturbed[0], truth[0]).astype(np.float64)
    rest = np.where(np.isfinite(rest), rest, template.rest)
    return _core.SkeletonModel(markerset, rest)


def arm_after(labels, raw, arm, back):
    """Share of the arm markers' samples labeled right from the arm's 5th frame back on."""
    window = slice(back + 4, None)
    truth = raw.truth_labels[window]
    mine = np.isin(truth, arm)
    if not mine.any():
        return float("nan")
    return float((labels[window][mine] == truth[mine]).mean())


def segment_right(labels, raw, markerset):
    """Share of marker samples labeled with some marker of their own segment."""
    seg = np.asarray(markerset.marker_segments)
    truth = raw.truth_labels
    mine = truth >= 0
    ok = (labels[mine] >= 0) & (seg[np.maximum(labels[mine], 0)] == seg[truth[mine]])
    return float(ok.mean()) if mine.any() else float("nan")


def confusions(labels, raw, names, top=4):
    present = np.isfinite(raw.points).all(axis=2)
    wrong = present & (labels != raw.truth_labels)
    pairs = collections.Counter(zip(raw.truth_labels[wrong].tolist(), labels[wrong].tolist()))
    name = lambda i: names[i] if i >= 0 else "-"
    return ", ".join(f"{name(t)}->{name(l)} {n}" for (t, l), n in pairs.most_common(top))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=DEFAULT_DATA)
    parser.add_argument("--methods", default="robust,som,som*")
    parser.add_argument("--scenarios", default=",".join(SCENARIOS))
    args = parser.parse_args(argv)
    folder = args.data / "opensim"
    if not (folder / MARKERSET).is_file():
        print(f"no labeled takes at {folder}: nothing to measure")
        return 0
    markerset = load_markerset(str(folder / MARKERSET))
    names = list(markerset.marker_names)
    methods = [m for m in args.methods.split(",") if m]
    print(f"{'take':<22}{'scenario':<9}{'method':<8}{'markers right':>14}{'frames right':>13}"
          f"{'segment right':>14}{'ghosts labeled':>15}{'arm from 5th':>13}{'seconds':>9}")
    for motion, same, other in TAKES:
        capture = read(folder / motion)
        truth = scenarios.truth_from_capture(capture, markerset)
        templates = {"same": model_from_capture(markerset, read(folder / same)),
                     "other": model_from_capture(markerset, read(folder / other))}
        for k, name in enumerate(s for s in args.scenarios.split(",") if s):
            rng = np.random.default_rng(SEED + k)
            perturbed, ghosts, arm = make_scenario(name, truth, capture, markerset, rng)
            raw = scenarios.make_raw(perturbed, rng, ghosts=ghosts)
            present = np.isfinite(raw.points).all(axis=2)
            model = templates["other" if name == "other" else "same"]
            for method in methods:
                start = time.perf_counter()
                try:
                    use = first_frame_model(markerset, perturbed, truth, model) if method == "som*" else model
                    lab = labeling.label_points(use, raw.points, method=method.rstrip("*"), fragments=raw.fragments,
                                                up_axis=capture.up_axis)
                except (AttributeError, NotImplementedError) as e:  # a method not built into this module
                    print(f"{motion[:-4]:<22}{name:<9}{method:<8}  n/a ({e})")
                    continue
                seconds = time.perf_counter() - start
                s = scoring.score(lab.labels, raw.truth_labels, present, len(names))
                ghost = f"{s.ghost_labeled_share:.4f}" if s.ghost_points else "-"
                after = f"{arm_after(lab.labels, raw, *arm):.4f}" if arm else "-"
                print(f"{motion[:-4]:<22}{name:<9}{method:<8}{s.marker_accuracy:>14.4f}{s.frame_accuracy:>13.4f}"
                      f"{segment_right(lab.labels, raw, markerset):>14.4f}{ghost:>15}{after:>13}{seconds:>9.2f}")
                if method == "robust" and s.marker_correct < s.marker_points:
                    print(f"{'':<39}most confused: {confusions(lab.labels, raw, names)}")
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
