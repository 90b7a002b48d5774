"""Takes per minute of `mocaplabel batch` against the number of workers, and memory per worker.

    .venv/bin/python bench/batch.py [--takes 24] [--frames 3000] [--workers 1,2] [--write-results]

A synthetic archive (the full-body figure walking, 120 Hz, 2 % gaps, shuffled fragments, one C3D
per take) is labeled on a local Dask cluster of each size (mocaplabel.batch.run: one process per
worker, one thread each), from scratch each time (--force). Printed per size: wall time, takes per
minute, the mean labeling seconds per take on a worker, and the workers' peak memory (their
resident set, as label_take reports it). The cluster's start is included: it is part of a run.
"""

from __future__ import annotations

import argparse
import io
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

import results_file
from mocaplabel import scenarios, synthetic
from mocaplabel.batch import run as batch_run
from mocaplabel.batch.label_take import LabelOptions
from mocaplabel.batch.takes import find_takes
from mocaplabel.io import write_capture


def write_archive(folder: pathlib.Path, takes: int, frames: int) -> pathlib.Path:
    for i in range(takes):
        take = synthetic.make_take("full", frames=frames, rate=120.0, seed=i)
        raw = scenarios.make_raw(scenarios.random_gaps(take.truth, 0.02, rng=i), rng=i)
        write_capture(str(folder / f"take{i:03d}.c3d"), raw.as_capture(120.0, rng=3))
    template = folder.parent / "template.json"
    synthetic.write_markerset_json(str(template), "full")
    return template


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--takes", type=int, default=24)
    parser.add_argument("--frames", type=int, default=3000)
    parser.add_argument("--workers", default="1,2")
    parser.add_argument("--write-results", action="store_true")
    args = parser.parse_args(argv)
    with results_file.recorded("batch", "Batch on Dask (bench/batch.py)", args.write_results, fenced=True):
        return measure(args)


def measure(args) -> int:
    with tempfile.TemporaryDirectory() as tmp:
        archive = pathlib.Path(tmp) / "archive"
        archive.mkdir()
        template = write_archive(archive, args.takes, args.frames)
        takes = find_takes([str(archive)], str(pathlib.Path(tmp) / "out"))
        options = LabelOptions(str(template))
        size = sum(os.path.getsize(t.path) for t in takes) / len(takes) / 2**20
        print(f"{len(takes)} synthetic takes of {args.frames} frames at 120 Hz ({size:.1f} MiB each), "
              f"{os.cpu_count()} cores")
        print(f"{'workers':>8}{'wall s':>9}{'takes/min':>11}{'s/take on a worker':>20}{'worker peak MiB':>17}")
        for workers in (int(w) for w in args.workers.split(",")):
            start = time.perf_counter()
            rows = batch_run.run(takes, options, str(pathlib.Path(tmp) / "out"), workers=workers, force=True,
                                 out=io.StringIO())
            wall = time.perf_counter() - start
            assert all(r["status"] == "ok" for r in rows), [r["error"] for r in rows if r["status"] != "ok"]
            per_take = float(np.mean([r["seconds"] for r in rows]))
            peak = max(r["worker_peak_mib"] for r in rows)
            print(f"{workers:>8}{wall:>9.1f}{60 * len(rows) / wall:>11.0f}{per_take:>20.2f}{peak:>17.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
