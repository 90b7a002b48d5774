"""Labeling accuracy of every method on the lab-labeled takes, by scenario family and template.

    .venv/bin/python bench/accuracy.py [--data DIR] [--methods robust,som,som*] [--seeds 10] [--jobs N]

For each labeled motion take in DIR (default ../shared/data beside the project) it strips the
labels, shuffles each frame's points and cuts trajectories into fragments at every gap
(scenarios.make_raw), after one of these changes (mocaplabel.scenarios):

    clean      the take as recorded
    gaps1 .. gaps20   1, 2, 5, 10 or 20 % of the samples missing, in gaps of 1-10 frames
    cuts150, cuts20   every marker's fragment cut at random inside its visible runs, into pieces
               of geometric length with a mean of 150 (20) frames (cut_runs)
    occlusion  3 % of the samples hidden by occlusions of 10-60 frames at random times, each
               hiding markers together: half of them two or more of one segment's markers, half
               a marker and its 1-4 nearest (occlusions)
    ghosts     3 ghosts per frame on average: 2.5 drifting tracks of 3-30 frames that start
               4-20 cm beside a seen marker and follow it with a random-walking offset
               (drifting_ghosts), 0.5 fixed reflections 0.5-3 m from the body's centre, each
               seen for 60-600 frames (static_reflections)
    noise      2 mm of Gaussian noise on every coordinate
    rot        the whole take turned about the up axis, by an angle uniform in [0, 360) degrees
    halfrate   every other frame (the take at half its rate; the labelers take no rate)
    midstart   the take from a random frame between 1/4 and 1/2 of its length on: the labeler
               starts in mid-motion
    arm        the left arm (humerus_l, radius_l) gone for 2 s, then back; for the lower-body
               sets the left shank and foot (tibia_l, foot_l)
    lost       every marker gone for 0.5 s (the subject out of the volume), then back
    swaps      trajectory swaps, as raw trackers make them where two markers pass close: one a
               second (at least 3), each fragment then carries one marker and then the other
    all        5 % gaps, 2 mm noise, a random turn, the ghosts of "ghosts" and cuts of mean 150
               frames together

Every scenario runs with every template the take has (column "template"):

    own           the take's own labels: its fullest labeled frame (as a lab labeling one frame or
                  a previous labeled trial of the same capture day would give); markers that frame
                  lacks are placed from the static trial, fitted rigidly onto it
    static        the same subject's static trial (the OpenSim takes; the IST gait's static pose)
    other static  another subject's static trial (subject01_walk1 from subject02_static.trc,
                  subject02_running from subject01_static.trc)
    other take    another subject's motion take: the other OpenSim take's "own" template (its
                  fullest labeled frame); MAC Walk1 from Jump2's and the other way round (row
                  "mac_jump2 (25)": the jump in the walk's 25 markers)

so the table tells what the labeling convention and the subject's build cost from what the
labeler costs. A take whose lab labels name a pair of one segment the other way round from the
same subject's static trial (label_convention: by the distances to markers that stay at a fixed
distance over the take, e.g. the elbow for a wrist pair) is said so, with the distances, and
scored in the static trial's naming, which every template then shares (the other take's "own"
template is made from its renamed labels); its rows other than "own" also print the score against
the labels as recorded.

Every cell (take, scenario, template, method) runs --seeds draws (default 10: gaps, ghosts, noise,
angles, cuts and the shuffle drawn anew each time, the same draws for every template and method),
and each row prints the worst draw, since one lucky draw says little. A draw's seed comes from
the scenario's name and the draw's number, so it does not depend on which other scenarios or
takes run. The draws run in --jobs processes (default: one per core). Printed per take, scenario,
template and method: the share of visible marker samples labeled right (worst draw and mean), the
share of frames with every label right, the share of marker samples labeled with a marker of the
right segment ("segment right": tells exchanges inside a segment from worse errors), the share of
ghost points that took a label, for "arm" ("lost") the share of the arm's (all) samples right from
the 5th frame back on, and the seconds of labeling per draw. The most frequent confusions of each
robust row follow (they show what is left, e.g. a pair labeled the other way round).

Methods: "robust" runs every scenario with every template. The SOM rows are limited to keep the
time reasonable: "som" runs the scenarios of SOM_SCENARIOS with the own and static templates only;
"som*" is the SOM given a perfect start (its model is the draw's own first frame, the true
positions, which the paper's method needs and the static trials cannot give; hidden markers come
from the template), run once per scenario of SOM_SCENARIOS and reported under the static template
where there is one, else the own.

The takes: the OpenSim walk and run (opensim/, 41 markers), then the labeled C3D samples in
DIR/c3d_samples (--sets c3d) with the marker sets written by hand from their labels in
bench/markersets (physical markers only: no virtual points or model outputs): the Motion Analysis
full-body walk and jump, the Innovative Sports Training lower-body gait (its static pose is the
"static" template), the Vicon CGM2.4 lower-limb walk and the Eb015 cluster gait; only the MAC walk
and jump have another subject's take and only the IST gait a static trial. Leading and trailing
frames seeing none of a set's markers are trimmed (the SOM cannot start on an empty frame). The
takes are short (133-600 frames): none is subsampled but by "halfrate".
Last, unless --no-synthetic: the synthetic figure (a 5-minute 120 Hz walk with waving arms) in
scenario "all", its own T-pose as the template, robust only: it needs no data folder.

--sets motions: the synthetic figure's motions beyond gait (mocaplabel.motions: floor work, a
forward roll, a cartwheel, a spinning jump, kneeling, a handstand, a fight with 10 m/s hands, leaving
the volume for 1-10 s), 3000 frames at 120 Hz each, every scenario asked for, robust only, in a
subject of its own build (height, limb lengths and marker places drawn per motion); templates:
"T-pose" (that subject's) and "other T-pose" (another build's). Targets: 99.5 % with the own T-pose
in every scenario, 99 % with the other (up to 5 % gaps). The summary adds the slowest take's
frames per second, timed alone. Written to its own section of bench/RESULTS.md.

--param KEY=VALUE (repeatable) sets a parameter of the robust method, e.g. chain_check=false to
see what a stage is worth (docs/labeling.md lists the stages and their switches).

--matrix prints, per method, a take x scenario matrix of the worst draws (markdown) and marks with
x each robust cell that misses its target (TARGETS): with the own template at least 99.9 % of the
marker samples right in every scenario up to 10 % gaps and 99.5 % at 20 % gaps; with another
template (static, other static, other take; the synthetic T-pose) at least 99.5 % in every
scenario, the 10 % and 20 % gap cells reported but not judged; with every template at most 0.5 %
of the ghosts labeled and at least 99 % right from the 5th frame back ("arm", "lost"). The last
lines say how many robust cells meet their target, the worst cell per template kind, the slowest
draw's frames per second (the slowest draws of the ten rows with the fewest frames per CPU second,
relabeled alone in the main process once the workers are done, the fastest of three runs each;
beside the other workers a draw runs slower than it labels) and the wall time. --write-results
also writes the tables into bench/RESULTS.md. Exits 0 and says so when the data folder is absent.
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures
import dataclasses
import multiprocessing
import os
import pathlib
import sys
import time
import zlib

import numpy as np

from mocaplabel import labeling, scenarios, scoring
from mocaplabel.cli import BadInput, parse_params
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture

import label_convention
import results_file

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT.parent / "shared" / "data"

# (motion take, same subject's static trial, other subject's static trial, other subject's take), in opensim/.
TAKES = [
    ("subject01_walk1.trc", "subject01_static.trc", "subject02_static.trc", "subject02_running.trc"),
    ("subject02_running.trc", "subject02_static.trc", "subject01_static.trc", "subject01_walk1.trc"),
]
MARKERSET = "full_body_41.markerset.json"
ARM_SEGMENTS = ["humerus_l", "radius_l"]
LOWER_LIMB = ["tibia_l", "foot_l"]  # "arm" for the lower-body sets: the left shank and foot
SCENARIOS = scenarios.SCENARIOS
SOM_SCENARIOS = ["clean", "gaps5", "cuts150", "ghosts", "noise", "midstart", "arm", "all"]
TEMPLATES = ["own", "static", "other static", "other take"]
SOM_TEMPLATES = ["own", "static"]
MARKERSETS = ROOT / "bench" / "markersets"  # hand-written from the C3D files' labels


@dataclasses.dataclass(frozen=True)
class C3dTake:
    """A labeled C3D sample: its row name, motion take, marker set in bench/markersets, the same
    subject's static trial (or None), the segments gone 2 s in "arm", the names the marker set uses
    ("labels" or "descriptions": the Motion Analysis files label the medial knee and ankle like the
    lateral ones, RKNE twice; their point descriptions tell them apart), another subject's take (or
    None: its fullest labeled frame is the "other take" template) and whether the row runs the
    take's own template."""

    row: str
    motion: str
    markerset: str
    static: str | None
    arm: list
    names: str
    other: str | None
    own: bool = True


MAC_WALK = "sample00_Motion_Analysis_Corporation_Walk1.c3d"
MAC_JUMP = "sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d"
C3D_TAKES = [
    # Walk1 and Jump2 are two subjects (shank 44 vs 38.5 cm): the jump's fullest frame labels the walk
    C3dTake("mac_walk1", MAC_WALK, "mac_full_body_25.markerset.json", None, ARM_SEGMENTS, "descriptions", MAC_JUMP),
    C3dTake("mac_jump2", MAC_JUMP, "mac_full_body_29.markerset.json", None, ARM_SEGMENTS, "descriptions", None),
    # the other way round: the jump in the walk's 25 markers, labeled from the walker's frame
    C3dTake("mac_jump2 (25)", MAC_JUMP, "mac_full_body_25.markerset.json", None, ARM_SEGMENTS, "descriptions",
            MAC_WALK, own=False),
    C3dTake("ist_gait", "sample00_Innovative_Sports_Training_Gait_with_EMG.c3d", "ist_lower_body_24.markerset.json",
            "sample00_Innovative_Sports_Training_Static_Pose.c3d", LOWER_LIMB, "labels", None),
    C3dTake("cgm24_walk", "sample00_Vicon_Motion_Systems_pyCGM2_lower_limb_CGM24_Walking01.c3d",
            "cgm24_lower_limb_28.markerset.json", None, LOWER_LIMB, "labels", None),
    C3dTake("eb015_gait", "sample01_Eb015pr.c3d", "eb015_clusters_26.markerset.json", None, LOWER_LIMB, "labels",
            None),
]
SEED = 2026
SYNTHETIC = "synthetic 5 min 120Hz"
MOTION_FRAMES, MOTION_RATE = 3000, 120.0
MOTION_ARM = ["upperarm_l", "forearm_l"]  # the synthetic figure's left arm, gone in "arm"
MOTION_KINDS = ["T-pose", "other T-pose"]
MARKDOWN = False  # --markdown: rows as a markdown table, notes after it
NOTES: list[str] = []
RESULTS: list[dict] = []  # every printed row, for --matrix and the summary
ROBUST_PARAMS: dict[str, str] = {}  # --param: the robust method's parameters (e.g. a stage switched off)

# Targets of the robust method, worst draw: markers right by template kind and scenario (None: not
# judged), ghosts labeled at most, share right from the 5th frame back at least.
TARGET_OWN, TARGET_OWN_GAPS20, TARGET_OTHER = 0.999, 0.995, 0.995
TARGET_GHOSTS, TARGET_BACK = 0.005, 0.99
NOT_JUDGED_OTHER = ("gaps10", "gaps20")  # another template: judged up to 5 % gaps
TARGET_MOTION_OTHER = 0.99  # motions beyond gait from another build's T-pose


def target_markers(kind, scenario):
    """The least share of marker samples right a robust cell must reach, None if not judged."""
    if kind == "own":
        return TARGET_OWN_GAPS20 if scenario == "gaps20" else TARGET_OWN
    if kind == "T-pose":  # the synthetic figure's own: every scenario
        return TARGET_OTHER
    if kind == "other T-pose":
        return None if scenario in NOT_JUDGED_OTHER else TARGET_MOTION_OTHER
    return None if scenario in NOT_JUDGED_OTHER else TARGET_OTHER


@dataclasses.dataclass
class Take:
    """One row's take: ``truth`` in marker-set order (in the static trial's naming where the take
    was renamed), its rate and up axis, the template of each kind, the segments of "arm", the
    scenarios it runs and ``renamed`` (the marker index map applied, or None)."""

    row: str
    truth: np.ndarray
    rate: float
    up_axis: str
    markerset: object
    templates: dict
    arm_segments: list
    scenarios: list
    renamed: np.ndarray | None = None


LOADED: list[Take] = []  # the takes, set before the worker processes start (they inherit it)


def read(path, names="labels"):
    """A capture via mocaplabel.io (whose readers already take a sample exactly at the origin as a
    missing marker: OpenSim writes subject02_running's never-seen L.Bicep as (0, 0, 0))."""
    from mocaplabel import io  # the readers: imported late so --help works without them

    capture = io.read_capture(str(path))
    if names == "descriptions":
        capture.labels = list(capture.meta["descriptions"])
    return capture


def seed_of(scenario, draw):
    """A draw's seed: from the scenario's name and the draw's number only."""
    return np.random.default_rng([SEED, zlib.crc32(scenario.encode()), draw])


def make_draw(name, take, rng):
    """The raw take of one draw of scenario ``name`` (mocaplabel.scenarios.scenario_draw)."""
    return scenarios.scenario_draw(name, take.truth, take.rate, take.up_axis, take.markerset, take.arm_segments, rng)


def first_frame_model(markerset, draw, template):
    """The draw's own first frame as the model (a perfect start for the SOM); markers hidden in
    it are taken from the unperturbed truth, then from the template."""
    from mocaplabel import _core

    rest = np.where(np.isfinite(draw.perturbed[0]), draw.perturbed[0], draw.whole[0]).astype(np.float64)
    rest = np.where(np.isfinite(rest), rest, template.rest)
    return _core.SkeletonModel(markerset, rest)


def rigid_onto(src, dst, points):
    """``points`` moved by the rigid fit (Kabsch) of ``src`` onto ``dst`` (row vectors)."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    u, _, vt = np.linalg.svd((src - cs).T @ (dst - cd))
    d = np.sign(np.linalg.det(u @ vt))
    rot = u @ np.diag([1.0, 1.0, d]) @ vt  # row vectors: x @ rot
    return (points - cs) @ rot + cd


def on_own_segment(markerset, marker, guess, rest, have, src):
    """``guess`` (a marker the frame ``rest`` lacks, moved there by a whole-body fit) moved to
    the nearest place that keeps its distances in ``src`` to the frame's markers of its own
    segment and to the nearest marker of the parent segment (the joint): a whole-body fit
    carries the marker with the trunk, and a limb in another pose than ``src``'s would leave it
    off its segment (subject02_running's L.Bicep 0.40 m from its elbow)."""
    seg = np.asarray(markerset.marker_segments)
    own = [k for k in np.flatnonzero((seg == seg[marker]) & have) if k != marker]
    parent = markerset.segment_parents[seg[marker]]
    joint = [k for k in np.flatnonzero((seg == parent) & have)] if parent >= 0 else []
    if joint:
        own.append(min(joint, key=lambda k: np.linalg.norm(src[k] - src[marker])))
    if not own:
        return guess
    anchors = rest[own]
    lengths = np.linalg.norm(src[own] - src[marker], axis=1)
    x = np.array(guess, dtype=np.float64)
    for _ in range(50):  # Gauss-Newton on the distances, from the guess: the nearest solution
        d = x - anchors
        norm = np.maximum(np.linalg.norm(d, axis=1), 1e-9)
        jac, res = d / norm[:, None], norm - lengths
        step = np.linalg.lstsq(jac, -res, rcond=None)[0]
        x += step
        if np.linalg.norm(step) < 1e-7:
            break
    return x


def own_labels_model(markerset, truth, static):
    """Template "own": the take's fullest labeled frame (the first of the fullest); a marker it
    lacks (subject02_running never sees L.Bicep) comes from the static template, moved onto the
    frame by the rigid fit (Kabsch) of the markers both have, then onto its own segment
    (on_own_segment). Without a static template (static None) the marker comes from the nearest
    frame that sees it, fitted the same way."""
    from mocaplabel import _core

    seen = np.isfinite(truth).all(axis=2)
    frame = int(np.argmax(seen.sum(axis=1)))
    rest = truth[frame].astype(np.float64)
    have = seen[frame]
    if not have.all() and static is not None:
        src = np.asarray(static.rest, dtype=np.float64)
        guess = rigid_onto(src[have], rest[have], src[~have])
        for m, g in zip(np.flatnonzero(~have), guess):
            rest[m] = on_own_segment(markerset, m, g, rest, have, src)
    elif not have.all():
        order = np.argsort(np.abs(np.arange(truth.shape[0]) - frame), kind="stable")
        for m in np.flatnonzero(~have):
            f = next((int(f) for f in order if seen[f, m]), None)
            if f is None:
                raise ValueError(f"the take never sees {markerset.marker_names[m]}: no own template")
            both = have & seen[f]
            src = truth[f].astype(np.float64)
            guess = rigid_onto(src[both], rest[both], src[[m]])[0]
            rest[m] = on_own_segment(markerset, m, guess, rest, both, src)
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


def label_and_score(method, model, take, draw, recorded=None):
    """Labels one draw's raw take with one method and template; its scores as a dict (None for a
    method not built into this module). ``recorded`` (marker index map, or None) turns the
    reference back into the take's labels as recorded, for the score against those."""
    raw, present, names = draw.raw, draw.present, take.markerset.marker_names
    start, cpu = time.perf_counter(), time.process_time()
    try:
        use = first_frame_model(take.markerset, draw, model) if method == "som*" else model
        lab = labeling.label_points(use, raw.points, method=method.rstrip("*"), fragments=raw.fragments,
                                    up_axis=take.up_axis, params=ROBUST_PARAMS if method == "robust" else None)
    except (AttributeError, NotImplementedError):  # a method not built into this module
        return None
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    s = scoring.score(lab.labels, raw.truth_labels, present, len(names))
    present_wrong = present & (lab.labels != raw.truth_labels)
    result = {"markers": s.marker_accuracy, "frames": s.frame_accuracy,
              "segment": segment_right(lab.labels, raw, take.markerset),
              "ghosts": s.ghost_labeled_share if s.ghost_points else None,
              "arm": arm_after(lab.labels, raw, *draw.window) if draw.window else None, "seconds": seconds,
              "cpu seconds": cpu,
              "frames_labeled": raw.points.shape[0],
              "confused": collections.Counter(zip(raw.truth_labels[present_wrong].tolist(),
                                                  lab.labels[present_wrong].tolist()))}
    if recorded is not None:
        as_recorded = np.where(raw.truth_labels >= 0, recorded[np.maximum(raw.truth_labels, 0)], -1)
        r = scoring.score(lab.labels, as_recorded, present, len(names))
        result["recorded"] = (r.marker_accuracy, r.frame_accuracy)
    return result


def runs_of(take, scenario, kinds, methods):
    """The (template kind, method) pairs one scenario of a take runs, in print order."""
    have = [k for k in kinds if k in take.templates]
    pairs = [(k, "robust") for k in have if "robust" in methods]
    if scenario in SOM_SCENARIOS:
        som_kinds = [k for k in have if k in SOM_TEMPLATES]
        pairs += [(k, "som") for k in som_kinds if "som" in methods]
        if som_kinds and "som*" in methods:  # it starts from the draw's frame: once per scenario
            pairs.append(("static" if "static" in som_kinds else som_kinds[0], "som*"))
    order = {k: i for i, k in enumerate(list(TEMPLATES) + [k for k in take.templates if k not in TEMPLATES])}
    return sorted(pairs, key=lambda p: order[p[0]])


def run_draw(index, scenario, draw_number, kinds, methods):
    """One draw of one scenario of take LOADED[index], labeled with every template and method
    asked for: a list of (kind, method, scores). Runs in a worker process."""
    take = LOADED[index]
    draw = make_draw(scenario, take, seed_of(scenario, draw_number))
    out = []
    for kind, method in runs_of(take, scenario, kinds, methods):
        # the own template carries the renamed labels: its runs say nothing of the recorded ones
        recorded = take.renamed if kind != "own" else None
        scores = label_and_score(method, take.templates[kind], take, draw, recorded)
        if scores is not None:
            scores["draw"] = draw_number
        out.append((kind, method, scores))
    return out


def print_row(take, name, kind, method, results):
    """One table row over the draws: the worst draw's shares (lowest right, highest ghosts
    labeled), the mean share of markers right and the mean seconds; then the confusions summed
    over the draws and, for a renamed take, the worst score against the labels as recorded."""
    row, names = take.row, list(take.markerset.marker_names)
    if not results or results[0] is None:
        print(f"{row:<22}{name:<10}{kind:<13}{method:<8}  n/a (not built into this module)")
        return
    worst = lambda key: min(r[key] for r in results)
    ghosts = [r["ghosts"] for r in results if r["ghosts"] is not None]
    arms = [r["arm"] for r in results if r["arm"] is not None]
    ghost = f"{max(ghosts):.4f}" if ghosts else "-"
    after = f"{min(arms):.4f}" if arms else "-"
    mean = float(np.mean([r["markers"] for r in results]))
    seconds = float(np.mean([r["seconds"] for r in results]))
    recorded = min(r["recorded"] for r in results) if "recorded" in results[0] else None
    cpu_fps = lambda r: r["frames_labeled"] / max(r["cpu seconds"], 1e-9)
    slowest = min(results, key=cpu_fps)
    RESULTS.append({"row": row, "scenario": name, "template": kind, "method": method, "markers": worst("markers"),
                    "ghosts": max(ghosts) if ghosts else None, "back": min(arms) if arms else None,
                    "fps": min(r["frames_labeled"] / r["seconds"] for r in results),
                    "cpu fps": cpu_fps(slowest),
                    "slowest draw": slowest["draw"]})
    if MARKDOWN:
        pct = lambda x: f"{100 * x:.2f} %"
        as_recorded = f"as recorded {pct(recorded[0])}" if recorded else ""
        print(f"| {row} | {name} | {kind} | {method} | {pct(worst('markers'))} | {pct(mean)} | {pct(worst('frames'))} "
              f"| {pct(worst('segment'))} | {pct(max(ghosts)) if ghosts else '-'} | {pct(min(arms)) if arms else '-'} "
              f"| {as_recorded} |")
        return
    print(f"{row:<22}{name:<10}{kind:<13}{method:<8}{worst('markers'):>14.4f}{mean:>9.4f}{worst('frames'):>13.4f}"
          f"{worst('segment'):>14.4f}{ghost:>15}{after:>14}{seconds:>9.2f}")
    confused = sum((r["confused"] for r in results), collections.Counter())
    if method == "robust" and confused:
        name_of = lambda i: names[i] if i >= 0 else "-"
        top = ", ".join(f"{name_of(t)}->{name_of(got)} {n}" for (t, got), n in confused.most_common(4))
        print(f"{'':<53}most confused: {top}")
    if recorded:
        print(f"{'':<53}against the labels as recorded: {recorded[0]:.4f} markers, {recorded[1]:.4f} frames")


def reference_naming(row, truth, static, static_name, markerset):
    """The marker index map that renames the take's labels into its static trial's naming, or
    None when they agree: pairs the lab named the other way round in the take than in the same
    subject's static trial (label_convention) are printed with their evidence and scored in the
    static's naming; each row then also prints its score against the labels as recorded."""
    pairs = label_convention.named_other_way(truth, static.rest, markerset)
    if not pairs:
        return None
    names = list(markerset.marker_names)
    said = (label_convention.describe(pairs, names, row, static_name) +
            f"\n  -> {row} is scored in {static_name}'s naming; 'as recorded' gives the score against its own labels")
    if MARKDOWN:
        NOTES.append(said)  # a line inside a markdown table would end it
    else:
        print(said)
    return label_convention.renaming(pairs, len(names))


def opensim_takes(folder, scenario_names):
    """The OpenSim TRC takes, each in its static trial's naming, with its subject's static trial,
    the other subject's and the other subject's take (its "own" template)."""
    markerset = load_markerset(str(folder / MARKERSET))
    loaded = {}
    for motion, same, _other_static, _other_take in TAKES:
        capture = read(folder / motion)
        truth = scenarios.truth_from_capture(capture, markerset)
        static = model_from_capture(markerset, read(folder / same))
        renamed = reference_naming(motion[:-4], truth, static, same, markerset)
        if renamed is not None:
            truth = truth[:, renamed]
        loaded[motion] = (capture, truth, static, renamed, own_labels_model(markerset, truth, static))
    takes = []
    for motion, _same, other_static, other_take in TAKES:
        capture, truth, static, renamed, own = loaded[motion]
        templates = {"own": own, "static": static,
                     "other static": model_from_capture(markerset, read(folder / other_static)),
                     "other take": loaded[other_take][4]}
        takes.append(Take(motion[:-4], truth, capture.rate, capture.up_axis, markerset, templates, ARM_SEGMENTS,
                          scenario_names, renamed))
    return takes


def trimmed(capture, markerset):
    """The capture without the leading and trailing frames that see none of the set's markers
    (the IST gait starts with an empty frame, which the SOM cannot start from)."""
    seen = np.isfinite(scenarios.truth_from_capture(capture, markerset)).all(axis=2).any(axis=1)
    first, last = int(np.argmax(seen)), len(seen) - int(np.argmax(seen[::-1]))
    capture.points = capture.points[first:last]
    if capture.residuals is not None:
        capture.residuals = capture.residuals[first:last]
    return capture


def c3d_takes(folder, scenario_names):
    """The labeled C3D samples with the hand-written marker sets of bench/markersets: the take's
    own labels, the static trial where the subject has one, the other subject's take where there
    is one."""
    takes = []
    for c in C3D_TAKES:
        if not (folder / c.motion).is_file():
            print(f"{c.row:<22}missing {c.motion}: skipped")
            continue
        markerset = load_markerset(str(MARKERSETS / c.markerset))
        capture = trimmed(read(folder / c.motion, c.names), markerset)
        truth = scenarios.truth_from_capture(capture, markerset)
        templates, renamed, static = {}, None, None
        if c.static is not None:
            static = model_from_capture(markerset, read(folder / c.static, c.names))
            renamed = reference_naming(c.row, truth, static, c.static, markerset)
            if renamed is not None:
                truth = truth[:, renamed]
        if c.own:
            templates["own"] = own_labels_model(markerset, truth, static)
        if static is not None:
            templates["static"] = static
        if c.other is not None:
            other_truth = scenarios.truth_from_capture(trimmed(read(folder / c.other, c.names), markerset), markerset)
            templates["other take"] = own_labels_model(markerset, other_truth, None)
        takes.append(Take(c.row, truth, capture.rate, capture.up_axis, markerset, templates, c.arm,
                          scenario_names, renamed))
    return takes


def synthetic_take():
    """The synthetic figure's 5-minute 120 Hz walk, its T-pose as the template, in scenario "all"."""
    from mocaplabel import synthetic

    take = synthetic.make_take("full", frames=36000, rate=120.0, seed=4)
    return Take(SYNTHETIC, take.truth, 120.0, "Z", take.markerset, {"T-pose": take.model}, ARM_SEGMENTS, ["all"])


def motion_takes(scenario_names):
    """One row per motion of mocaplabel.motions, each in a build of its own (seeded by the motion's
    name), with that build's T-pose and another's as templates."""
    from mocaplabel import motions, synthetic

    takes = []
    for motion in motions.MOTIONS:
        build = zlib.crc32(motion.encode())
        take = synthetic.make_take("full", frames=MOTION_FRAMES, rate=MOTION_RATE, seed=SEED, motion=motion,
                                   build=build)
        other = synthetic.make_take("full", frames=1, rate=MOTION_RATE, seed=SEED, build=build + 1).model
        takes.append(Take(f"motion {motion}", take.truth, MOTION_RATE, "Z", take.markerset,
                          {"T-pose": take.model, "other T-pose": other}, MOTION_ARM, list(scenario_names)))
    return takes


def parse_list(text, known, what):
    """A comma-separated option as a list, each entry checked against ``known``."""
    items = [t.strip().replace("-", " ").replace("_", " ") if what == "template" else t.strip()
             for t in text.split(",") if t.strip()]
    unknown = [t for t in items if t not in known]
    if unknown:
        raise SystemExit(f"accuracy.py: unknown {what}(s) {', '.join(unknown)} (known: {', '.join(known)})")
    return items


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=DEFAULT_DATA)
    parser.add_argument("--methods", default="robust,som,som*",
                        help="robust, som, som* (the SOM started from the take's frame)")
    parser.add_argument("--scenarios", default=",".join(SCENARIOS), help=f"default: {','.join(SCENARIOS)}")
    parser.add_argument("--templates", default=",".join(TEMPLATES),
                        help="own (the take's labels), static (the subject's static trial), other static "
                             "(another subject's), other take (another subject's take); 'other-static' works too")
    parser.add_argument("--sets", default="opensim,c3d",
                        help="opensim (the TRC takes), c3d (the C3D samples), motions (the synthetic figure's "
                             "motions beyond gait)")
    parser.add_argument("--no-synthetic", action="store_true", help="skip the synthetic take in scenario 'all'")
    parser.add_argument("--markdown", action="store_true", help="print the table as markdown (for the README)")
    parser.add_argument("--matrix", action="store_true",
                        help="also print, per method, a take x scenario matrix of the worst draws (markdown), "
                             "marking the robust cells that miss their target")
    parser.add_argument("--seeds", type=int, default=10,
                        help="draws per cell (default 10; each row prints the worst; 1 = the first draw only)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="worker processes (default: one per core; 1 runs in this process)")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="a parameter of the robust method (repeatable), e.g. chain_check=false to measure "
                             "what a stage is worth")
    parser.add_argument("--write-results", action="store_true",
                        help="also write the tables (markdown, with the matrix) into bench/RESULTS.md")
    args = parser.parse_args(argv)
    if args.seeds < 1 or args.jobs < 1:
        parser.error("--seeds and --jobs must be at least 1")
    if args.write_results and args.param:
        parser.error("--write-results records the defaults: drop --param")
    try:  # unknown keys and bad values fail here, not in every worker
        ROBUST_PARAMS.clear()
        ROBUST_PARAMS.update(parse_params(args.param))
        labeling.make_params("robust", ROBUST_PARAMS)
    except (BadInput, ValueError) as e:
        parser.error(str(e))
    if args.write_results:
        args.markdown = args.matrix = True
    section = ("motions", "Motions beyond gait (bench/accuracy.py --sets motions)") \
        if args.sets == "motions" else ("accuracy", "Accuracy (bench/accuracy.py)")
    with results_file.recorded(*section, args.write_results):
        return measure(args)


def measure(args) -> int:
    global MARKDOWN
    MARKDOWN = args.markdown
    wall = time.perf_counter()
    methods = parse_list(args.methods, ["robust", "som", "som*"], "method")
    kinds = parse_list(args.templates, TEMPLATES, "template")
    scenario_names = parse_list(args.scenarios, SCENARIOS, "scenario")
    sets = parse_list(args.sets, ["opensim", "c3d", "motions"], "set")
    opensim, c3d = args.data / "opensim", args.data / "c3d_samples"
    have_opensim = "opensim" in sets and (opensim / MARKERSET).is_file()
    have_c3d = "c3d" in sets and c3d.is_dir()
    if not have_opensim and not have_c3d and "motions" not in sets:
        print(f"no labeled takes at {args.data}: nothing to measure")
    LOADED.clear()
    if have_opensim:
        LOADED.extend(opensim_takes(opensim, scenario_names))
    if have_c3d:
        LOADED.extend(c3d_takes(c3d, scenario_names))
    if "motions" in sets:
        LOADED.extend(motion_takes(scenario_names))
    if not args.no_synthetic and "robust" in methods and "all" in scenario_names:
        LOADED.append(synthetic_take())
    cells = [(i, name) for i, take in enumerate(LOADED) for name in take.scenarios
             if runs_of(take, name, kinds_for(take, kinds), methods)]
    if not cells:
        return 0
    print(f"worst of {args.seeds} draws per row (gaps, ghosts, noise, angles, cuts and the shuffle drawn anew); "
          f"'mean': markers right over the draws")
    if MARKDOWN:
        print("\n| take | scenario | template | method | markers right | mean | frames right | segment right "
              "| ghosts labeled | back from 5th | |\n|---|---|---|---|---|---|---|---|---|---|---|")
    else:
        print(f"{'take':<22}{'scenario':<10}{'template':<13}{'method':<8}{'markers right':>14}{'mean':>9}"
              f"{'frames right':>13}{'segment right':>14}{'ghosts labeled':>15}{'back from 5th':>14}{'seconds':>9}")
    run_cells(cells, kinds, methods, args.seeds, args.jobs)
    for note in NOTES:
        print(f"\n{note}")
    if args.matrix:
        print_matrix()
    if "robust" in methods:
        print_summary()
    print(f"\nwall time {time.perf_counter() - wall:.0f} s ({len(cells)} take x scenario cells, "
          f"{args.seeds} draw{'s' * (args.seeds != 1)} each, {args.jobs} process{'es' * (args.jobs != 1)})")
    return 0


def kinds_for(take, kinds):
    """The template kinds asked for, and the synthetic takes' T-poses."""
    return kinds + (["T-pose"] if take.row == SYNTHETIC else MOTION_KINDS if take.row.startswith("motion ") else [])


def run_cells(cells, kinds, methods, seeds, jobs):
    """Every draw of every (take, scenario) cell, in ``jobs`` processes (forked: they inherit
    LOADED), printed cell by cell in order as the draws come in."""
    work = [(i, name, d, kinds_for(LOADED[i], kinds), methods) for i, name in cells for d in range(seeds)]
    pool = None
    if jobs == 1:
        outcomes = (run_draw(*w) for w in work)
    else:
        pool = concurrent.futures.ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("fork"))
        futures = [None] * len(work)
        # the long synthetic draws first, so that none of them finishes last alone; the rest in print order
        for k in sorted(range(len(work)), key=lambda k: LOADED[work[k][0]].row != SYNTHETIC):
            futures[k] = pool.submit(run_draw, *work[k])
        outcomes = (f.result() for f in futures)
    try:
        for i, name in cells:
            results = collections.defaultdict(list)
            for _ in range(seeds):
                for kind, method, scores in next(outcomes):
                    results[kind, method].append(scores)
            for (kind, method), rows in results.items():
                print_row(LOADED[i], name, kind, method, rows)
            sys.stdout.flush()
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)


def cell_text(r, method):
    """A matrix cell: markers right, (g) ghosts labeled, (b) right from the 5th frame back, x on a
    robust cell that misses its target."""
    cell = f"{100 * r['markers']:.2f}"
    if r["ghosts"] is not None:
        cell += f" (g {100 * r['ghosts']:.2f})"
    if r["back"] is not None:
        cell += f" (b {100 * r['back']:.1f})"
    return cell + (" x" if method == "robust" and misses(r) else "")


def misses(r):
    """Whether a robust row misses its target."""
    least = target_markers(r["template"], r["scenario"])
    return ((least is not None and not r["markers"] >= least) or
            (r["ghosts"] is not None and r["ghosts"] > TARGET_GHOSTS) or
            (r["back"] is not None and not r["back"] >= TARGET_BACK))


def print_matrix():
    """Per method, one markdown line per take and template, one column per scenario: the worst
    draw's markers right, with the ghosts labeled (g) and the share right from the 5th frame back
    (b) where the scenario has them; a robust cell that misses its target is marked x."""
    for method in dict.fromkeys(r["method"] for r in RESULTS):
        rows = [r for r in RESULTS if r["method"] == method]
        columns = [s for s in SCENARIOS if any(r["scenario"] == s for r in rows)]
        print(f"\n{method}, worst of the draws, markers right in %:\n")
        print("| take | template | " + " | ".join(columns) + " |")
        print("|---|---|" + "---|" * len(columns))
        for key in dict.fromkeys((r["row"], r["template"]) for r in rows):
            cells = []
            for scenario in columns:
                r = next((r for r in rows if (r["row"], r["template"]) == key and r["scenario"] == scenario), None)
                cells.append("" if r is None else cell_text(r, method))
            print(f"| {key[0]} | {key[1]} | " + " | ".join(cells) + " |")
        if method == "robust":
            print(f"\nx: misses its target: markers right >= {100 * TARGET_OWN:g} % with the own template "
                  f"({100 * TARGET_OWN_GAPS20:g} % at gaps20), >= {100 * TARGET_OTHER:g} % with another "
                  f"({', '.join(NOT_JUDGED_OTHER)} not judged); the synthetic figure's own T-pose >= "
                  f"{100 * TARGET_OTHER:g} % in every scenario, another build's >= {100 * TARGET_MOTION_OTHER:g} % "
                  f"(not judged at 10 and 20 % gaps); ghosts labeled <= {100 * TARGET_GHOSTS:g} %; "
                  f"back from 5th >= {100 * TARGET_BACK:g} %.")


def print_summary():
    """How many judged robust cells meet their target (the 10 and 20 % gap cells of a template
    other than the own are reported only), and the worst cell (fewest markers right among the
    judged ones) per template kind."""
    rows = [r for r in RESULTS if r["method"] == "robust"]
    if not rows:
        return
    judged = [r for r in rows if target_markers(r["template"], r["scenario"]) is not None
              or r["ghosts"] is not None or r["back"] is not None]
    met = sum(not misses(r) for r in judged)
    worst = []
    for kind in dict.fromkeys(TEMPLATES + [r["template"] for r in rows]):
        mine = [r for r in rows if r["template"] == kind and target_markers(kind, r["scenario"]) is not None]
        if mine:
            r = min(mine, key=lambda r: r["markers"])
            worst.append(f"{kind}: {r['row']} {r['scenario']} {100 * r['markers']:.2f} %")
    print(f"\nrobust: {met} of {len(judged)} judged cells meet their target ({len(rows) - len(judged)} reported "
          f"only); worst cell per template (fewest markers right): " + "; ".join(worst))
    slowest, fps = slowest_alone(rows)
    print(f"slowest draw: {slowest['row']} {slowest['scenario']} {slowest['template']}, {fps:,.0f} frames/s "
          f"(timed alone; {slowest['fps']:,.0f} among the bench's other processes)")


# Draws re-timed alone at the end: beside the other workers (on cores that may share their caches
# and clock) a draw runs slower than it labels, and bench/speed.py, whose frames/s the slowest take
# is held to, times its takes alone. The rows re-timed are those whose slowest draw used the most
# CPU per frame (the workers' wall clock also counts their waits for a core, which ranks the rows by
# luck); each is timed RETIMED_RUNS times and the fastest kept, as timeit does: one run alone carries
# this host's slow spells and the first call's warm-up.
RETIMED = 10
RETIMED_RUNS = 3


def slowest_alone(rows):
    """The row whose slowest draw labels fewest frames per second when relabeled alone in this
    process (the slowest draws of the RETIMED rows with the fewest frames per CPU second, the
    fastest of RETIMED_RUNS runs each), and that figure."""
    timed = []
    for r in sorted(rows, key=lambda r: r["cpu fps"])[:RETIMED]:
        take = next(t for t in LOADED if t.row == r["row"])
        draw = make_draw(r["scenario"], take, seed_of(r["scenario"], r["slowest draw"]))
        runs = [label_and_score(r["method"], take.templates[r["template"]], take, draw) for _ in range(RETIMED_RUNS)]
        timed.append((max(s["frames_labeled"] / s["seconds"] for s in runs), r))
    fps, row = min(timed, key=lambda t: t[0])
    return row, fps


if __name__ == "__main__":
    sys.exit(main())
