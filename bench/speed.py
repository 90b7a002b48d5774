"""Frames per second of the labelers on the synthetic full-body take, in one run.

    .venv/bin/python bench/speed.py [--frames N] [--seed S]

Each implementation is one row of IMPLEMENTATIONS: a name and the labeling
call. Every row labels the same frames (a T-pose second, then walking; the
NumPy reading is slow, so the default take is short) and prints frames per
second and its speed relative to the first row. The robust labeler starts once per take and
then tracks, so a few hundred frames say little about its speed: it is also timed on a long
120 Hz take (--long-frames), in a child process that reports its peak memory beyond the take,
once without and once with the raw take's fragments (trajectory ids, as a raw C3D gives them:
they turn on the swap cuts, the rigid-fragment step and the vote), in wall-clock and CPU time.
Last, a poor fit as a user waits on it: its frames per second, the longest wait between progress
calls and how fast a cancel stops the labeler.
"""

from __future__ import annotations

import argparse
import os
import multiprocessing
import pathlib
import resource
import tempfile
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))  # the NumPy reading of the SOM

import results_file  # noqa: E402
import som_reference  # noqa: E402

from mocaplabel import _core, scenarios, synthetic  # noqa: E402


def som_cpp(model, points, seed):
    _core.som_label(model, points, _core.SomParams(), seed=seed)


def robust(model, points, seed):
    _core.robust_label(model, points, None, _core.RobustParams(), up_axis=2)


def som_numpy(model, points, seed):
    som_reference.label(model, points, seed=seed)


# (name, call(model, points, seed)).
IMPLEMENTATIONS = [
    ("som (C++)", som_cpp),
    ("robust (C++)", robust),
    ("som (NumPy reading)", som_numpy),
]


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize()


def _peak_rss_bytes() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    return 0


def _long_take_child(path: str, fragments_path: str | None, queue) -> None:
    """Runs in a fresh process that only loads the take, so its peak memory is the labeler's."""
    points = np.load(path)
    fragments = np.load(fragments_path) if fragments_path else None
    model = synthetic.skeleton_model("full")
    before = _rss_bytes()
    with open("/proc/self/clear_refs", "w") as f:  # reset the peak-RSS mark (VmHWM)
        f.write("5")
    start, cpu = time.perf_counter(), time.process_time()
    _core.robust_label(model, points, fragments, _core.RobustParams(), up_axis=2)
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    queue.put((points.shape, seconds, cpu, max(0, _peak_rss_bytes() - before), points.nbytes))


def long_take(frames: int, seed: int) -> None:
    """The robust labeler's throughput on a long 120 Hz take, without and with the raw take's
    fragments (trajectory ids: what a raw C3D gives, and what turns on the fragment steps), and
    its extra peak memory. Wall-clock and CPU time both: on a shared machine the CPU time is the
    labeler's own cost (it runs on one thread)."""
    take = synthetic.make_take("full", frames=frames, rate=120.0, seed=seed)
    raw = scenarios.make_raw(take.truth, np.random.default_rng(seed))
    with tempfile.TemporaryDirectory() as folder:
        path, fragments_path = os.path.join(folder, "points.npy"), os.path.join(folder, "fragments.npy")
        np.save(path, raw.points)
        np.save(fragments_path, raw.fragments)
        del take, raw
        ctx = multiprocessing.get_context("spawn")
        for label, frag in (("without fragments", None), ("with fragments", fragments_path)):
            queue = ctx.Queue()
            child = ctx.Process(target=_long_take_child, args=(path, frag, queue))
            child.start()
            shape, seconds, cpu, extra, take_bytes = queue.get()
            child.join()
            fps, cpu_fps = shape[0] / seconds, shape[0] / max(cpu, 1e-9)
            print(f"robust (C++) on a long take {label}: {shape[0]} frames x {shape[1]} points at 120 Hz: "
                  f"{seconds:.2f} s, {fps:.0f} frames/s ({cpu_fps:.0f} per CPU second; a 1-hour 120 Hz take: "
                  f"{432000 / fps:.1f} s); peak memory above the take {extra / 2**20:.0f} MiB = "
                  f"{extra / take_bytes:.2f} x the take's points ({take_bytes / 2**20:.0f} MiB)")


def responsiveness(seed: int) -> None:
    """What a user waiting on a poor fit sees: a 3000-frame 120 Hz cartwheel with 5 % gaps labeled
    from another build's T-pose (the slowest kind of take: many free fragments to judge). Its
    frames per second, the longest wait between two progress calls, and how long a cancel takes
    to stop the labeler when asked at five moments spread over the run."""
    import threading

    from mocaplabel import labeling

    take = synthetic.make_take("full", frames=3000, rate=120.0, seed=1, motion="cartwheel", build=7)
    other = synthetic.make_take("full", frames=1, rate=120.0, seed=1, build=8).model
    raw = scenarios.make_raw(scenarios.random_gaps(take.truth, 0.05, rng=np.random.default_rng(seed)), rng=2)
    stamps = []
    start = time.perf_counter()
    labeling.label_points(other, raw.points, fragments=raw.fragments,
                          progress=lambda done, total: stamps.append(time.perf_counter()))
    seconds = time.perf_counter() - start
    waits = np.diff([start] + stamps)
    latencies = []
    for share in (0.1, 0.3, 0.5, 0.7, 0.9):
        asked = {}

        def progress(done, total):
            return "at" not in asked

        def cancel_later():
            time.sleep(share * seconds)
            asked["at"] = time.perf_counter()

        timer = threading.Thread(target=cancel_later)
        timer.start()
        try:
            labeling.label_points(other, raw.points, fragments=raw.fragments, progress=progress)
        except _core.Cancelled:
            latencies.append(time.perf_counter() - asked["at"])
        timer.join()
    print(f"robust on a poor fit (3000-frame cartwheel, 5 % gaps, another build's template): {seconds:.2f} s, "
          f"{3000 / seconds:.0f} frames/s; longest wait between progress calls {1000 * waits.max():.0f} ms; "
          f"a cancel stops it within {1000 * max(latencies):.0f} ms (worst of {len(latencies)} cancels)")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=180, help="frames of the take (60 of them T-pose)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--long-frames", type=int, default=36000,
                        help="frames of the long take the robust labeler is also timed on (0: skip)")
    parser.add_argument("--write-results", action="store_true", help="also write what it prints into bench/RESULTS.md")
    args = parser.parse_args(argv)
    with results_file.recorded("speed", "Speed and memory (bench/speed.py)", args.write_results, fenced=True):
        return measure(args)


def measure(args) -> int:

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
    if args.long_frames > 0:
        long_take(args.long_frames, args.seed)
    responsiveness(args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
