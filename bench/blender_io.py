"""Scene I/O speed: a 10-minute 120 Hz take of 41 markers as empties (72,000
frames), read with the bulk reader and written back as labeled empties,
beside the frame_set approach (timed on a subset and extrapolated); also an
armature written to follow a synthetic walk of the same length.

Run inside Blender with the add-on staged: `make bench-blender`
(= tests/blender/run_blender_script.py build bench/blender_io.py [-- FRAMES]).
"""

from __future__ import annotations

import sys
import time

import bpy
import numpy as np

from mocap_labeler import compat, scene_sources, scene_write
from mocap_labeler.fcurve_keys import write_keys
from mocap_labeler.mocaplabel import Capture, synthetic

MARKERS = 41
RATE = 120.0
FPS = 120
FRAME_SET_SAMPLE = 600  # frames timed for the frame_set approach


def synthetic_points(frames: int, seed: int = 0) -> np.ndarray:
    """Smooth trajectories with about 2 % of samples cut out in short gaps."""
    rng = np.random.default_rng(seed)
    t = np.arange(frames, dtype=np.float64)[:, None] / RATE
    base = rng.uniform(-1, 1, size=(MARKERS, 3))
    freq = rng.uniform(0.2, 2.0, size=(MARKERS, 3))
    pts = base[None] + 0.3 * np.sin(2 * np.pi * freq[None] * t[..., None] + base[None])
    pts = pts.astype(np.float32)
    for c in range(MARKERS):
        for start in rng.integers(0, frames - 30, size=max(1, frames // 1500)):
            pts[start:start + int(rng.integers(5, 30)), c] = np.nan
    return pts


def build_take(scene, points: np.ndarray, times: np.ndarray):
    col = bpy.data.collections.new("Take")
    scene.collection.children.link(col)
    for c in range(points.shape[1]):
        ob = bpy.data.objects.new(f"M{c:02d}", None)
        col.objects.link(ob)
        seen = np.isfinite(points[:, c]).all(axis=1)
        writer = compat.ChannelWriter(ob, f"M{c:02d}Action")
        for axis in range(3):
            write_keys(writer.new_fcurve("location", axis), times[seen], points[seen, c, axis])
    return col


def frame_set_read(scene, objects, times, count):
    """The naive reader: frame_set per frame, then every object's matrix_world."""
    out = np.empty((count, len(objects), 3), dtype=np.float32)
    for r in range(count):
        scene.frame_set(int(times[r]))
        for c, ob in enumerate(objects):
            out[r, c] = ob.matrix_world.translation
    return out


def main(argv):
    frames = int(argv[0]) if argv else int(10 * 60 * RATE)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = FPS, 1.0
    times = 1.0 + np.arange(frames, dtype=np.float64) * FPS / RATE
    scene.frame_start, scene.frame_end = 1, int(times[-1])
    points = synthetic_points(frames)
    print(f"take: {frames} frames x {MARKERS} markers at {RATE:g} Hz on a {FPS} fps scene, "
          f"{np.isnan(points[..., 0]).mean() * 100:.1f} % missing")

    t0 = time.perf_counter()
    col = build_take(scene, points, times)
    t_build = time.perf_counter() - t0
    print(f"build take (foreach_set):        {t_build:7.2f} s")

    t0 = time.perf_counter()
    cap, info = scene_sources.capture_from_source(col, scene)
    t_read = time.perf_counter() - t0
    ok = np.array_equal(np.isnan(cap.points), np.isnan(points)) and np.allclose(
        np.nan_to_num(cap.points), np.nan_to_num(points), atol=1e-6)
    print(f"read (bulk keys):                {t_read:7.2f} s   exact: {ok}")

    labeled = Capture(points=cap.points, labels=[f"L{c:02d}" for c in range(MARKERS)], rate=cap.rate)
    confidence = np.ones((cap.frames, cap.columns), dtype=np.float32)
    t0 = time.perf_counter()
    scene_write.write_labeled_empties(scene, labeled, confidence, info.times, "Labeled")
    t_write = time.perf_counter() - t0
    print(f"write labeled empties (bulk):    {t_write:7.2f} s")
    print(f"read + write:                    {t_read + t_write:7.2f} s   (target < 10 s)")

    walk = synthetic.make_take("full", frames=frames, rate=RATE, tpose_frames=int(RATE))
    t0 = time.perf_counter()
    scene_write.write_armature_animation(scene, None, walk.model, walk.as_capture(), info.times, "Bench rig")
    t_rig = time.perf_counter() - t0
    print(f"write armature (synthetic walk, {walk.truth.shape[1]} markers, "
          f"{len(walk.markerset.segment_names)} bones): {t_rig:5.2f} s")

    sample = min(FRAME_SET_SAMPLE, frames)
    scene.frame_set(int(info.times[-1]))  # the first evaluation of the scene is not per-frame cost
    t0 = time.perf_counter()
    frame_set_read(scene, list(col.objects), info.times, sample)
    t_fs = time.perf_counter() - t0
    print(f"frame_set read, {sample} frames:       {t_fs:7.2f} s   "
          f"-> extrapolated to {frames} frames: {t_fs * frames / sample:7.1f} s (measured on a subset)")
    return 0 if ok else 1


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    sys.exit(main(args))
