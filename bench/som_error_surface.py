"""The paper's Figure 1 on the synthetic figure: the SOM's error (Eq. 2) over a
grid of (epsilon, sigma, lpm), the best triple, and how well the default and the
best triple label the take.

    .venv/bin/python bench/som_error_surface.py [--markers full] [--rate 60]
        [--symmetric-lengths] [--gaps 0.01]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from mocaplabel import _core, scenarios, scoring, synthetic

EPSILONS = [0.025, 0.049, 0.1, 0.2]
SIGMAS = [0.02, 0.03, 0.05]
LPMS = [0.2, 0.4, 0.8]


def accuracy(take, raw, params, seed):
    lab = _core.som_label(take.model, raw.points, params, seed=seed)
    present = np.isfinite(raw.points).all(axis=2)
    return scoring.score(lab.labels, raw.truth_labels, present).marker_accuracy


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markers", default="paper", choices=synthetic.MARKER_SETS)
    parser.add_argument("--rate", type=float, default=60.0)
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--gaps", type=float, default=0.0, help="share of samples hidden in 1-2 frame gaps")
    parser.add_argument("--symmetric-lengths", action="store_true", help="the option beyond the paper")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    take = synthetic.make_take(args.markers, frames=int(args.seconds * args.rate), rate=args.rate,
                               tpose_frames=int(args.rate / 2), seed=args.seed)
    truth = take.truth
    if args.gaps > 0:
        truth = scenarios.random_gaps(truth, args.gaps, 1, 2, rng=np.random.default_rng(args.seed))
    raw = scenarios.make_raw(truth, np.random.default_rng(args.seed))
    base = _core.SomParams(symmetric_lengths=args.symmetric_lengths)

    start = time.perf_counter()
    errors, best = _core.som_grid_search(take.model, raw.points, EPSILONS, SIGMAS, LPMS,
                                         max_iterations=base.max_iterations, tolerance=base.tolerance,
                                         symmetric_lengths=args.symmetric_lengths, seed=args.seed)
    seconds = time.perf_counter() - start
    print(f"{args.markers} set, {take.frames} frames at {args.rate:g} Hz, gaps {args.gaps:g}, "
          f"symmetric lengths {args.symmetric_lengths}: {errors.size} runs in {seconds:.1f} s")
    for i, eps in enumerate(EPSILONS):
        print(f"epsilon {eps:<6g} rows sigma {SIGMAS}, columns lpm {LPMS}")
        for j in range(len(SIGMAS)):
            print("    " + "  ".join(f"{e:.4f}" for e in errors[i, j]))
    params = _core.SomParams(epsilon=best[0], sigma=best[1], lpm=best[2],
                             symmetric_lengths=args.symmetric_lengths)
    print(f"best (epsilon, sigma, lpm) = {best}: error {errors.min():.4f}, "
          f"markers right {100 * accuracy(take, raw, params, args.seed):.2f} %")
    print(f"paper's defaults {(base.epsilon, base.sigma, base.lpm)}: "
          f"markers right {100 * accuracy(take, raw, base, args.seed):.2f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
