"""What the operator and batch tests check on a labeled scene: the labeled
empties against the fixture's truth, their keys, the animated armature."""

from __future__ import annotations

import bpy
import numpy as np

from mocap_labeler import compat
from mocap_labeler.fcurve_keys import read_keys
from mocap_labeler.rig_template import marker_label


def location_keys(ob):
    """(times (K,), values (K, 3)) of an object's location keys."""
    curves = {fc.array_index: fc for fc in compat.animation_fcurves(ob) if fc.data_path == "location"}
    if len(curves) != 3:
        return np.zeros(0), np.zeros((0, 3))
    times, x = read_keys(curves[0])
    _, y = read_keys(curves[1])
    _, z = read_keys(curves[2])
    return np.asarray(times), np.stack([x, y, z], axis=-1)


def labeled_share_right(collection, truth_points, truth_names, times, tol=1e-4):
    """Share of the truth's (frame, marker) samples that the labeled empty of
    that marker holds at the right time and place, and the share of the
    empties' keys that are wrong (a position that is not its marker's)."""
    index = {name: i for i, name in enumerate(truth_names)}
    right = wrong = 0
    for ob in collection.objects:
        m = index.get(marker_label(ob))
        if m is None:
            continue
        key_t, key_p = location_keys(ob)
        rows = np.rint(np.interp(key_t, times, np.arange(len(times)))).astype(int)
        expected = truth_points[rows, m]
        ok = np.isfinite(expected).all(axis=1) & (np.abs(key_p - expected).max(axis=1, initial=0) < tol)
        right += int(ok.sum())
        wrong += int((~ok).sum())
    seen = int(np.isfinite(truth_points).all(axis=2).sum())
    return right / seen, wrong / max(right + wrong, 1)


def write_raw_take(folder, frames: int, seed: int, gap_share: float = 0.0):
    """The synthetic walk as a raw unlabeled capture (shuffled fragments, gaps where asked) in
    folder/take.c3d and its marker-set template in folder/template.json; (take, take path, template path)."""
    from mocap_labeler.mocaplabel import io, scenarios, synthetic

    take = synthetic.make_take("full", frames=frames, rate=60.0, tpose_frames=20, seed=seed)
    truth = scenarios.random_gaps(take.truth, share=gap_share, rng=1) if gap_share else take.truth
    take_path, template_path = folder / "take.c3d", folder / "template.json"
    io.write_capture(str(take_path), scenarios.make_raw(truth, rng=2).as_capture(60.0, rng=3))
    synthetic.write_markerset_json(str(template_path), "full")
    return take, take_path, template_path


def exported_share_right(path, take):
    """(the labeled file read back, the share of its samples that are their marker's true
    positions to 1 mm): each marker column must hold that marker's trajectory."""
    from mocap_labeler.mocaplabel import io

    labeled = io.read_capture(str(path))
    seen = labeled.present()
    err = np.linalg.norm(labeled.points[seen] - take.truth[seen], axis=1)
    return labeled, float((err < 1e-3).mean())


def object_names():
    return sorted(ob.name for ob in bpy.data.objects)
