"""How many corrections a failing take needs: the labeler's accuracy against the number of
corrections on the bench's worst cells.

    .venv/bin/python bench/corrections.py [--data DIR] [--seeds 3] [--scenarios arm,gaps5,...]
                                          [--most 5] [--jobs N] [--write-results]

Every draw of the lab takes (bench/accuracy.py's takes: the OpenSim takes and the C3D samples, with
their scenarios and templates) that the robust
labeler labels below 99.5 % right is corrected as an animator would: find the marker with the most
wrong samples, go to the first frame where it is wrong and say what that point truly is (the cell
of that frame which involves the marker: its own point, or the point wrongly labeled with it, told
its true marker or "no marker" for a ghost), then label the take again with every correction so
far (labeling.label_points(corrections=...)), up to --most corrections. Printed per failing draw:
the share of visible marker samples right after 0, 1, 2, ... corrections; last, how many failing
draws reach 99.5 % with at most 1, 2, 3 corrections.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import multiprocessing
import os
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import accuracy  # noqa: E402 (the bench's takes and draws)
import results_file  # noqa: E402
from mocaplabel import labeling, scoring  # noqa: E402

TARGET = 0.995
DEFAULT_SCENARIOS = "clean,gaps5,ghosts,midstart,arm,swaps,all"


def correct_draw(index, scenario, draw_number, kind, most):
    """One draw labeled, then corrected until right or ``most`` corrections: the accuracies."""
    take = accuracy.LOADED[index]
    draw = accuracy.make_draw(scenario, take, accuracy.seed_of(scenario, draw_number))
    raw, present, names = draw.raw, draw.present, take.markerset.marker_names
    fixes, shares = [], []
    while True:
        lab = labeling.label_points(take.templates[kind], raw.points, fragments=raw.fragments,
                                    up_axis=take.up_axis, corrections=fixes)
        labels = np.asarray(lab.labels)
        shares.append(scoring.score(labels, raw.truth_labels, present, len(names)).marker_accuracy)
        if shares[-1] >= TARGET or len(fixes) >= most:
            return shares
        fix = scoring.next_correction(labels, raw.truth_labels, present)
        if fix is None:
            return shares
        frame, slot, marker = fix
        fixes.append((frame, slot, names[marker] if marker >= 0 else None))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path, default=accuracy.DEFAULT_DATA)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--scenarios", default=DEFAULT_SCENARIOS)
    parser.add_argument("--templates", default=",".join(accuracy.TEMPLATES))
    parser.add_argument("--most", type=int, default=5, help="corrections at most per draw (default 5)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--write-results", action="store_true", help="also write the table into bench/RESULTS.md")
    args = parser.parse_args(argv)
    with results_file.recorded("corrections", "Corrections (bench/corrections.py)", args.write_results):
        return measure(args)


def measure(args) -> int:
    wall = time.perf_counter()
    names = accuracy.parse_list(args.scenarios, accuracy.SCENARIOS, "scenario")
    kinds = accuracy.parse_list(args.templates, accuracy.TEMPLATES, "template")
    opensim, c3d = args.data / "opensim", args.data / "c3d_samples"
    if not (opensim / accuracy.MARKERSET).is_file():
        print(f"no labeled takes at {args.data}: nothing to measure")
        return 0
    accuracy.LOADED.clear()
    accuracy.LOADED.extend(accuracy.opensim_takes(opensim, names))
    if c3d.is_dir():
        accuracy.LOADED.extend(accuracy.c3d_takes(c3d, names))
    work = [(i, name, d, kind, args.most) for i, take in enumerate(accuracy.LOADED) for name in names
            for kind in kinds if kind in take.templates for d in range(args.seeds)]
    with concurrent.futures.ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("fork")) as pool:
        results = list(pool.map(correct_draw, *zip(*work)))
    print(f"draws below {100 * TARGET:.1f} % right, corrected one at a time (each at the first frame of the "
          f"worst marker's errors): markers right after 0, 1, 2, ... corrections\n")
    print("| take | scenario | template | draw | after 0, 1, 2, ... corrections |\n|---|---|---|---|---|")
    failing = [(w, r) for w, r in zip(work, results) if r[0] < TARGET]
    for (i, name, d, kind, _), shares in failing:
        steps = " → ".join(f"{100 * s:.2f}" for s in shares)
        print(f"| {accuracy.LOADED[i].row} | {name} | {kind} | {d} | {steps} |")
    print()
    for k in (1, 2, 3, args.most):
        reached = sum(1 for _, r in failing if any(s >= TARGET for s in r[:k + 1]))
        print(f"with at most {k} correction{'s' * (k != 1)}: {reached} of {len(failing)} failing draws reach "
              f"{100 * TARGET:.1f} %")
    print(f"\n{len(work)} draws, {len(failing)} below target; wall time {time.perf_counter() - wall:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
