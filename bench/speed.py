"""Frames per second of the labelers on the synthetic full-body take, in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/speed.py [--frames N] [--seed S]

Each implementation is one row of IMPLEMENTATIONS: a name and the labeling
call. Every row labels the same frames (a T-pose second, then walking; the
NumPy reading is slow, so the default take is short) and prints frames per
second and its speed relative to the first row.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))  # the NumPy reading of the SOM

import som_reference  # noqa: E402

from mocaplabel import _core, scenarios, synthetic  # noqa: E402


def som_cpp(model, points, seed):
    _core.som_label(model, points, _core.SomParams(), seed=seed)


def som_numpy(model, points, seed):
    som_reference.label(model, points, seed=seed)


# (name, call(model, points, seed)); the robust labeler adds its row here.
IMPLEMENTATIONS = [
    ("som (C++)", som_cpp),
    ("som (NumPy reading)", som_numpy),
]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=180, help="frames of the take (60 of them T-pose)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    take = synthetic.make_take("full", frames=args.frames, seed=args.seed)
    raw = scenarios.make_raw(take.truth, np.random.default_rng(args.seed))
    print(f"synthetic full-body take: {take.markerset.marker_count} markers, {args.frames} frames at "
          f"{take.rate:g} Hz, shuffled points")
    print(f"{'implementation':<24}{'frames':>8}{'seconds':>10}{'frames/s':>12}{'vs first':>10}")
    first = None
    for name, call in IMPLEMENTATIONS:
        start = time.perf_counter()
        call(take.model, raw.points, args.seed)
        seconds = time.perf_counter() - start
        fps = args.frames / seconds
        first = first or fps
        print(f"{name:<24}{args.frames:>8}{seconds:>10.3f}{fps:>12.1f}{fps / first:>10.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
