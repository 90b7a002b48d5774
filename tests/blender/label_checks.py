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


def object_names():
    return sorted(ob.name for ob in bpy.data.objects)
