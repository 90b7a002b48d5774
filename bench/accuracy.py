"""Labeling accuracy of every method on the lab-labeled takes, scenario by scenario.

    .venv/bin/python bench/accuracy.py [--data DIR] [--methods robust,som]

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
    lost      every marker gone for 0.5 s (the subject out of the volume, the cameras blocked), then
              back: the labeler must find the body again by itself
    swaps     trajectory swaps, as raw trackers make them where two markers pass close: one a second
              (at least 3), each fragment then carries one marker and then the other

Each scenario runs with two templates (column "template"):

    static    the same subject's static trial (in scenario "other": the other subject's)
    own       the take's own labels: one labeled frame of the take itself (the fullest, as a lab
              labeling one frame or a previous labeled trial of the same session would give);
              markers that frame lacks are placed from the static trial, fitted rigidly onto it

so the table tells what the labeling convention costs from what the labeler costs. A take whose
lab labels name a pair of one segment the other way round from the same subject's static trial
(label_convention: by the distances to markers that stay at a fixed distance over the take, e.g.
the elbow for a wrist pair) is said so, with the distances, and scored in the static trial's
naming; its static-template rows also print the score against the labels as recorded. "som*" is the SOM given a
perfect start: its model is the take's own first frame (the true positions), which the paper's
method needs and the static trials cannot give (it starts in the model's pose). Every scenario runs --seeds draws
(default
5: gaps, ghosts, noise and the shuffle drawn anew each time; draw 0 is the bench's historical one)
and each row prints the worst draw, since one lucky draw says little. Printed per take, scenario
and method: the share of visible marker samples labeled right, the share of frames with every
label right, the share of marker samples labeled with a marker of the right segment ("segment
right": tells exchanges inside a segment from worse errors), the share of ghost points that took a
label, for "arm" ("lost") the share of the arm's (all) samples right from the 5th frame back on, and the seconds.
The most frequent confusions
of each robust run follow (they show what is left, e.g. a pair labeled the other way round).
Then the labeled C3D samples in DIR/c3d_samples (--sets c3d), with the marker sets written by hand
from their labels in bench/markersets (physical markers only: no virtual points or model outputs):
the Motion Analysis full-body walk and jump, the Innovative Sports Training lower-body gait (its
static pose is the "static" template), the Vicon CGM2.4 lower-limb walk and the Eb015 cluster
gait. They run the same scenarios; "other" only for the MAC walk, whose template is then the other
subject's jump (its fullest labeled frame; template column "take"), and the other way round (row
"mac_jump2 (25)": the jump in the walk's 25 markers from the walker's frame); for the lower-body sets "arm" is
the left shank and foot (tibia_l, foot_l) gone for 2 s. Without a static trial only "own" runs.
Leading and trailing frames seeing none of a set's markers are trimmed (the SOM cannot start on an
empty frame). The takes are short (134-493 frames): none is subsampled.
Last, unless --no-synthetic: the synthetic figure "everything at once" (a 5-minute 120 Hz walk
with waving arms, 5 % gaps, 2 mm noise and 3 ghosts per frame, its own T-pose as the template),
robust only: it needs no data folder. Exits 0 and says so when the data folder is absent.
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

import label_convention
import results_file

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT.parent / "shared" / "data"

# (motion take, same subject's static trial, other subject's static trial), in opensim/.
TAKES = [
    ("subject01_walk1.trc", "subject01_static.trc", "subject02_static.trc"),
    ("subject02_running.trc", "subject02_static.trc", "subject01_static.trc"),
]
MARKERSET = "full_body_41.markerset.json"
ARM_SEGMENTS = ["humerus_l", "radius_l"]
# "swaps", "lost" last: a new scenario must not change the draws of the others (their seeds follow the order)
SCENARIOS = ["clean", "gaps", "arm", "ghosts", "noise", "rot90", "rot180", "rot270", "other", "swaps", "lost"]
MARKERSETS = ROOT / "bench" / "markersets"  # hand-written from the C3D files' labels

# The labeled C3D samples in c3d_samples/: (row name, motion take, marker set in bench/markersets,
# same subject's static trial or None, segments gone 2 s in scenario "arm", names the marker set
# uses: "labels" or "descriptions" (the Motion Analysis files label the medial knee and ankle like
# the lateral ones, RKNE twice; their point descriptions tell them apart), another subject's take
# or None: its fullest labeled frame is the template of scenario "other" (template column "take"),
# the scenarios to run or None for all).
LOWER_LIMB = ["tibia_l", "foot_l"]  # "arm" for the lower-body sets: the left shank and foot
C3D_TAKES = [
    # Walk1 and Jump2 are two subjects (shank 44 vs 38.5 cm): the jump's first frame labels the walk
    ("mac_walk1", "sample00_Motion_Analysis_Corporation_Walk1.c3d", "mac_full_body_25.markerset.json",
     None, ARM_SEGMENTS, "descriptions", "sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d", None),
    ("mac_jump2", "sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d", "mac_full_body_29.markerset.json",
     None, ARM_SEGMENTS, "descriptions", None, None),
    # the other way round: the jump in the walk's 25 markers, labeled from the walker's frame
    ("mac_jump2 (25)", "sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d", "mac_full_body_25.markerset.json",
     None, ARM_SEGMENTS, "descriptions", "sample00_Motion_Analysis_Corporation_Walk1.c3d", ["other"]),
    ("ist_gait", "sample00_Innovative_Sports_Training_Gait_with_EMG.c3d", "ist_lower_body_24.markerset.json",
     "sample00_Innovative_Sports_Training_Static_Pose.c3d", LOWER_LIMB, "labels", None, None),
    ("cgm24_walk", "sample00_Vicon_Motion_Systems_pyCGM2_lower_limb_CGM24_Walking01.c3d",
     "cgm24_lower_limb_28.markerset.json", None, LOWER_LIMB, "labels", None, None),
    ("eb015_gait", "sample01_Eb015pr.c3d", "eb015_clusters_26.markerset.json", None, LOWER_LIMB, "labels", None, None),
]
ARM_SECONDS = 2.0
MARKDOWN = False  # --markdown: rows as a markdown table, notes after it
NOTES: list[str] = []
RESULTS: list[dict] = []  # every printed row, for --matrix
TARGET_MARKERS, TARGET_GHOSTS, TARGET_BACK = 0.995, 0.01, 0.99  # the targets for the robust method
LOST_SECONDS = 0.5
SEED = 2026


def read(path, names="labels"):
    """A capture via mocaplabel.io (whose readers already take a sample exactly at the origin as a
    missing marker: OpenSim writes subject02_running's never-seen L.Bicep as (0, 0, 0))."""
    from mocaplabel import io  # the readers: imported late so --help works without them

    capture = io.read_capture(str(path))
    if names == "descriptions":
        capture.labels = list(capture.meta["descriptions"])
    return capture


def make_scenario(name, truth, capture, markerset, rng, arm_segments=ARM_SEGMENTS):
    """(perturbed truth, ghosts, arm window or None) for one scenario."""
    up = capture.up_axis
    if name == "gaps":
        return scenarios.random_gaps(truth, 0.05, 1, 10, rng=rng), None, None
    if name == "arm":
        n = int(round(ARM_SECONDS * capture.rate))
        start = max(0, (truth.shape[0] - n) // 3)
        arm = scenarios.segment_markers(markerset, arm_segments)
        return scenarios.remove_markers(truth, arm, start, n), None, (arm, start + n)
    if name == "lost":
        n = int(round(LOST_SECONDS * capture.rate))
        start = max(0, (truth.shape[0] - n) // 3)
        every = list(range(truth.shape[1]))
        return scenarios.remove_markers(truth, every, start, n), None, (every, start + n)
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


def rigid_onto(src, dst, points):
    """``points`` moved by the rigid fit (Kabsch) of ``src`` onto ``dst`` (row vectors)."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    u, _, vt = np.linalg.svd((src - cs).T @ (dst - cd))
    d = np.sign(np.linalg.det(u @ vt))
    rot = u @ np.diag([1.0, 1.0, d]) @ vt  # row vectors: x @ rot
    return (points - cs) @ rot + cd


def own_labels_model(markerset, truth, static):
    """Template "own": the take's fullest labeled frame (the first of the fullest); a marker it
    lacks (subject02_running never sees L.Bicep) comes from the static template, moved onto the
    frame by the rigid fit (Kabsch) of the markers both have. Without a static template (static
    None) the marker comes from the nearest frame that sees it, fitted the same way."""
    from mocaplabel import _core

    seen = np.isfinite(truth).all(axis=2)
    frame = int(np.argmax(seen.sum(axis=1)))
    rest = truth[frame].astype(np.float64)
    have = seen[frame]
    if not have.all() and static is not None:
        src = np.asarray(static.rest, dtype=np.float64)
        rest[~have] = rigid_onto(src[have], rest[have], src[~have])
    elif not have.all():
        order = np.argsort(np.abs(np.arange(truth.shape[0]) - frame), kind="stable")
        for m in np.flatnonzero(~have):
            f = next((int(f) for f in order if seen[f, m]), None)
            if f is None:
                raise ValueError(f"the take never sees {markerset.marker_names[m]}: no own template")
            both = have & seen[f]
            rest[m] = rigid_onto(truth[f][both].astype(np.float64), rest[both], truth[f][[m]].astype(np.float64))[0]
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
    return ", ".join(f"{name(t)}->{name(got)} {n}" for (t, got), n in pairs.most_common(top))


def label_and_score(kind, method, model, markerset, perturbed, truth, raw, present, arm, capture, names,
                    recorded=None):
    """Labels one scenario's raw take with one method and template; its scores as a dict (None for a
    method not built into this module). ``recorded`` (marker index map, or None) turns the
    reference back into the take's labels as recorded, for the score against those."""
    start = time.perf_counter()
    try:
        use = first_frame_model(markerset, perturbed, truth, model) if method == "som*" else model
        lab = labeling.label_points(use, raw.points, method=method.rstrip("*"), fragments=raw.fragments,
                                    up_axis=capture.up_axis)
    except (AttributeError, NotImplementedError):  # a method not built into this module
        return None
    seconds = time.perf_counter() - start
    s = scoring.score(lab.labels, raw.truth_labels, present, len(names))
    present_wrong = present & (lab.labels != raw.truth_labels)
    result = {"markers": s.marker_accuracy, "frames": s.frame_accuracy,
              "segment": segment_right(lab.labels, raw, markerset),
              "ghosts": s.ghost_labeled_share if s.ghost_points else None,
              "arm": arm_after(lab.labels, raw, *arm) if arm else None, "seconds": seconds,
              "confused": collections.Counter(zip(raw.truth_labels[present_wrong].tolist(),
                                                  lab.labels[present_wrong].tolist()))}
    if recorded is not None:
        as_recorded = np.where(raw.truth_labels >= 0, recorded[np.maximum(raw.truth_labels, 0)], -1)
        r = scoring.score(lab.labels, as_recorded, present, len(names))
        result["recorded"] = (r.marker_accuracy, r.frame_accuracy)
    return result


def print_row(row, name, kind, method, results, names):
    """One table row over the seeds: the worst seed's shares (lowest right, highest ghosts
    labeled), the mean share of markers right and the mean seconds; then the confusions summed
    over the seeds and, for a renamed take, the worst score against the labels as recorded."""
    if not results or results[0] is None:
        print(f"{row:<22}{name:<9}{kind:<9}{method:<8}  n/a (not built into this module)")
        return
    worst = lambda key: min(r[key] for r in results)
    ghosts = [r["ghosts"] for r in results if r["ghosts"] is not None]
    arms = [r["arm"] for r in results if r["arm"] is not None]
    ghost = f"{max(ghosts):.4f}" if ghosts else "-"
    after = f"{min(arms):.4f}" if arms else "-"
    mean = float(np.mean([r["markers"] for r in results]))
    seconds = float(np.mean([r["seconds"] for r in results]))
    recorded = min(r["recorded"] for r in results) if "recorded" in results[0] else None
    RESULTS.append({"row": row, "scenario": name, "template": kind, "method": method, "markers": worst("markers"),
                    "ghosts": max(ghosts) if ghosts else None, "back": min(arms) if arms else None})
    if MARKDOWN:
        pct = lambda x: f"{100 * x:.2f} %"
        as_recorded = f"as recorded {pct(recorded[0])}" if recorded else ""
        print(f"| {row} | {name} | {kind} | {method} | {pct(worst('markers'))} | {pct(mean)} | {pct(worst('frames'))} "
              f"| {pct(worst('segment'))} | {pct(max(ghosts)) if ghosts else '-'} | {pct(min(arms)) if arms else '-'} "
              f"| {as_recorded} |")
        return
    print(f"{row:<22}{name:<9}{kind:<9}{method:<8}{worst('markers'):>14.4f}{mean:>9.4f}{worst('frames'):>13.4f}"
          f"{worst('segment'):>14.4f}{ghost:>15}{after:>14}{seconds:>9.2f}")
    confused = sum((r["confused"] for r in results), collections.Counter())
    if method == "robust" and confused:
        name_of = lambda i: names[i] if i >= 0 else "-"
        top = ", ".join(f"{name_of(t)}->{name_of(got)} {n}" for (t, got), n in confused.most_common(4))
        print(f"{'':<48}most confused: {top}")
    if recorded:
        print(f"{'':<48}against the labels as recorded: {recorded[0]:.4f} markers, {recorded[1]:.4f} frames")


def synthetic_everything(seeds):
    """The robust labeler on the synthetic figure with every perturbation at once (at most three
    draws: each is a 5-minute take with thousands of gaps and ghosts)."""
    from mocaplabel import synthetic

    take = synthetic.make_take("full", frames=36000, rate=120.0, seed=4)
    names = list(take.markerset.marker_names)
    results = []
    for seed in range(min(seeds, 3)):
        rng = np.random.default_rng(SEED if seed == 0 else (SEED, seed))
        truth = scenarios.random_gaps(scenarios.add_noise(take.truth, 0.002, rng), 0.05, 1, 10, rng=rng)
        raw = scenarios.make_raw(truth, rng, ghosts=scenarios.make_ghosts(truth, 3.0, rng))
        present = np.isfinite(raw.points).all(axis=2)
        results.append(label_and_score("T-pose", "robust", take.model, take.markerset, truth, truth, raw, present,
                                       None, _Z_UP, names))
    print_row("synthetic 5 min 120Hz", "all", "T-pose", "robust", results, names)


class _Z_UP:  # stands in for a capture where only the up axis is read
    up_axis = "Z"


def run_take(row, capture, truth, markerset, templates, scenario_names, kinds, methods, seeds,
             arm_segments=ARM_SEGMENTS, renamed=None):
    """Every scenario of one take with the templates asked for (templates: "same", "other", "own";
    "other" only where the take has another subject's static trial); ``renamed``: the marker index
    map that puts the take's labels into its static trial's naming (see reference_naming), already
    applied to ``truth`` (the take in marker-set order); kept to score against the labels as recorded."""
    names = list(markerset.marker_names)
    for name in scenario_names:
        k = SCENARIOS.index(name)  # a scenario's draws do not depend on which others run
        static = templates.get("other" if name == "other" else "same")
        kind = templates.get("other_kind", "static") if name == "other" else "static"
        runs = [(kind, static)] if "static" in kinds and static is not None else []
        if "own" in kinds and name != "other":  # "other" is about the static trials only
            runs.append(("own", templates["own"]))
        results = collections.defaultdict(list)
        for seed in range(seeds):
            # seed 0 is the bench's historical draw; the others vary gaps, ghosts, noise and shuffle
            rng = np.random.default_rng(SEED + k if seed == 0 else (SEED + k, seed))
            perturbed, ghosts, arm = make_scenario(name, truth, capture, markerset, rng, arm_segments)
            raw = scenarios.make_raw(perturbed, rng, ghosts=ghosts)
            if name == "swaps":
                raw = scenarios.swap_fragments(raw, max(3, round(truth.shape[0] / capture.rate)), rng)
            present = np.isfinite(raw.points).all(axis=2)
            for kind, model in runs:
                for method in methods:
                    if kind == "own" and method == "som*" and runs[0][0] == "static":
                        continue  # som* starts from the take's frame anyway: once per scenario
                    # the own template carries the renamed labels: its runs say nothing of the recorded ones
                    results[kind, method].append(
                        label_and_score(kind, method, model, markerset, perturbed, truth, raw, present, arm,
                                        capture, names, renamed if kind != "own" else None))
        for (kind, method), rows in results.items():
            print_row(row, name, kind, method, rows, names)
        sys.stdout.flush()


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


def opensim_takes(folder, scenario_names, kinds, methods, seeds):
    """The OpenSim TRC takes: each with its subject's static trial and the other subject's."""
    markerset = load_markerset(str(folder / MARKERSET))
    for motion, same, other in TAKES:
        capture = read(folder / motion)
        truth = scenarios.truth_from_capture(capture, markerset)
        templates = {"same": model_from_capture(markerset, read(folder / same)),
                     "other": model_from_capture(markerset, read(folder / other))}
        renamed = reference_naming(motion[:-4], truth, templates["same"], same, markerset)
        if renamed is not None:
            truth = truth[:, renamed]
        templates["own"] = own_labels_model(markerset, truth, templates["same"])
        run_take(motion[:-4], capture, truth, markerset, templates, scenario_names, kinds, methods, seeds,
                 renamed=renamed)


def trimmed(capture, markerset):
    """The capture without the leading and trailing frames that see none of the set's markers
    (the IST gait starts with an empty frame, which the SOM cannot start from)."""
    seen = np.isfinite(scenarios.truth_from_capture(capture, markerset)).all(axis=2).any(axis=1)
    first, last = int(np.argmax(seen)), len(seen) - int(np.argmax(seen[::-1]))
    capture.points = capture.points[first:last]
    if capture.residuals is not None:
        capture.residuals = capture.residuals[first:last]
    return capture


def c3d_takes(folder, scenario_names, kinds, methods, seeds):
    """The labeled C3D samples with the hand-written marker sets of bench/markersets: the static
    trial where the subject has one, else only the take's own labels as the template."""
    for row, motion, set_file, static, arm_segments, names, other, only in C3D_TAKES:
        if not (folder / motion).is_file():
            print(f"{row:<22}missing {motion}: skipped")
            continue
        markerset = load_markerset(str(MARKERSETS / set_file))
        capture = trimmed(read(folder / motion, names), markerset)
        truth = scenarios.truth_from_capture(capture, markerset)
        templates, renamed = {}, None
        if static is not None:
            templates["same"] = model_from_capture(markerset, read(folder / static, names))
            renamed = reference_naming(row, truth, templates["same"], static, markerset)
            if renamed is not None:
                truth = truth[:, renamed]
        templates["own"] = own_labels_model(markerset, truth, templates.get("same"))
        if other is not None:
            other_truth = scenarios.truth_from_capture(trimmed(read(folder / other, names), markerset), markerset)
            templates["other"] = own_labels_model(markerset, other_truth, None)
            templates["other_kind"] = "take"
        wanted = [s for s in scenario_names if (s != "other" or other) and (only is None or s in only)]
        run_take(row, capture, truth, markerset, templates, wanted, kinds, methods, seeds, arm_segments, renamed)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=DEFAULT_DATA)
    parser.add_argument("--methods", default="robust,som,som*")
    parser.add_argument("--scenarios", default=",".join(SCENARIOS))
    parser.add_argument("--templates", default="static,own", help="static (the static trials), own (the take's labels)")
    parser.add_argument("--sets", default="opensim,c3d", help="opensim (the TRC takes), c3d (the C3D samples)")
    parser.add_argument("--no-synthetic", action="store_true", help="skip the synthetic everything-at-once take")
    parser.add_argument("--markdown", action="store_true", help="print the table as markdown (for the README)")
    parser.add_argument("--matrix", action="store_true",
                        help="also print, per method, a take x scenario matrix of the worst draws (markdown)")
    parser.add_argument("--seeds", type=int, default=5,
                        help="draws per scenario (default 5; each row prints the worst; 1 = the first draw only)")
    parser.add_argument("--write-results", action="store_true",
                        help="also write the tables (markdown, with the matrix) into bench/RESULTS.md")
    args = parser.parse_args(argv)
    if args.write_results:
        args.markdown = args.matrix = True
    with results_file.recorded("accuracy", "Accuracy (bench/accuracy.py)", args.write_results):
        return measure(args)


def measure(args) -> int:
    global MARKDOWN
    MARKDOWN = args.markdown
    methods = [m for m in args.methods.split(",") if m]
    kinds = [t for t in args.templates.split(",") if t]
    scenario_names = [s for s in args.scenarios.split(",") if s]
    sets = [s for s in args.sets.split(",") if s]
    opensim, c3d = args.data / "opensim", args.data / "c3d_samples"
    have_opensim = "opensim" in sets and (opensim / MARKERSET).is_file()
    have_c3d = "c3d" in sets and c3d.is_dir()
    if not have_opensim and not have_c3d:
        print(f"no labeled takes at {args.data}: nothing to measure")
    else:
        print(f"worst of {args.seeds} draws per row (gaps, ghosts, noise and the shuffle drawn anew); "
              f"'mean': markers right over the draws")
    if MARKDOWN and (have_opensim or have_c3d):
        print("\n| take | scenario | template | method | markers right | mean | frames right | segment right "
              "| ghosts labeled | back from 5th | |\n|---|---|---|---|---|---|---|---|---|---|---|")
    elif have_opensim or have_c3d:
        print(f"{'take':<22}{'scenario':<9}{'template':<9}{'method':<8}{'markers right':>14}{'mean':>9}"
              f"{'frames right':>13}{'segment right':>14}{'ghosts labeled':>15}{'back from 5th':>14}{'seconds':>9}")
    if have_opensim:
        opensim_takes(opensim, scenario_names, kinds, methods, args.seeds)
    if have_c3d:
        c3d_takes(c3d, scenario_names, kinds, methods, args.seeds)
    if not args.no_synthetic and "robust" in methods:
        synthetic_everything(args.seeds)
    for note in NOTES:
        print(f"\n{note}")
    if args.matrix:
        print_matrix()
    return 0


def print_matrix():
    """Per method, one markdown line per take and template, one column per scenario: the worst
    draw's markers right, with the ghosts labeled (g) and the share right from the 5th frame back
    (b) where the scenario has them; a cell that misses a target of the issue is marked x."""
    for method in dict.fromkeys(r["method"] for r in RESULTS):
        rows = [r for r in RESULTS if r["method"] == method]
        columns = [s for s in SCENARIOS + ["all"] if any(r["scenario"] == s for r in rows)]
        print(f"\n{method}, worst of the draws:\n\n| take | template | " + " | ".join(columns) + " |")
        print("|---|---|" + "---|" * len(columns))
        for key in dict.fromkeys((r["row"], r["template"]) for r in rows):
            cells = []
            for scenario in columns:
                r = next((r for r in rows if (r["row"], r["template"]) == key and r["scenario"] == scenario), None)
                if r is None:
                    cells.append("")
                    continue
                cell = f"{100 * r['markers']:.2f}"
                miss = r["markers"] < TARGET_MARKERS
                if r["ghosts"] is not None:
                    cell += f" (g {100 * r['ghosts']:.2f})"
                    miss |= r["ghosts"] > TARGET_GHOSTS
                if r["back"] is not None:
                    cell += f" (b {100 * r['back']:.1f})"
                    miss |= r["back"] < TARGET_BACK
                cells.append(cell + (" x" if miss and method == "robust" else ""))
            print(f"| {key[0]} | {key[1]} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    sys.exit(main())
