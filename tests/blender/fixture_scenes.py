"""Helpers shared by the scene-layer tests: open a committed fixture, compare
arrays with their missing pattern, snapshot animation to prove it unchanged."""

from __future__ import annotations

import sys

import bpy
import numpy as np

from conftest import FIXTURES

if str(FIXTURES) not in sys.path:
    sys.path.insert(0, str(FIXTURES))

import make_fixtures  # noqa: E402,F401  (re-exported for the tests)


def open_fixture(name: str):
    bpy.ops.wm.open_mainfile(filepath=str(FIXTURES / f"{name}.blend"), load_ui=False)
    return bpy.context.scene


def assert_same_points(actual: np.ndarray, expected: np.ndarray, tol: float = 1e-5) -> None:
    assert actual.shape == expected.shape
    seen_a = np.isfinite(actual).all(axis=-1)
    seen_e = np.isfinite(expected).all(axis=-1)
    assert np.array_equal(seen_a, seen_e), f"{(seen_a != seen_e).sum()} samples differ in presence"
    err = np.abs(actual[seen_e] - expected[seen_e]).max() if seen_e.any() else 0.0
    assert err < tol, f"max error {err}"


def animation_snapshot() -> dict:
    """Every object's transform, parenting and keys: equal snapshots mean nothing was touched."""
    from mocap_labeler import compat
    from mocap_labeler.fcurve_keys import read_keys

    snap = {}
    for ob in bpy.data.objects:
        keys = {}
        for fc in compat.animation_fcurves(ob):
            t, v = read_keys(fc)
            keys[(fc.data_path, fc.array_index)] = (t.tolist(), v.tolist())
        snap[ob.name] = (tuple(ob.location), tuple(ob.rotation_euler), ob.parent.name if ob.parent else None,
                         ob.parent_bone, len(ob.constraints), keys)
    return snap
