"""The committed blend_fixtures/*.blend are what make_fixtures.py builds (so
nobody hand-edits them): rebuild each into a temporary folder and compare the
scene data that matters (objects, parenting, transforms, bones, modifiers,
every key) and the point-cache files."""

import os
import pathlib
import tempfile

import bpy
import numpy as np
import pytest

from conftest import FIXTURES, fixture_files
from fixture_scenes import make_fixtures
from mocap_labeler import compat
from mocap_labeler.fcurve_keys import read_keys


def scene_digest() -> dict:
    scene = bpy.context.scene
    digest = {"timing": (scene.render.fps, scene.render.fps_base, scene.frame_start, scene.frame_end)}
    for col in bpy.data.collections:
        digest[f"collection {col.name}"] = sorted(ob.name for ob in col.objects)
    for ob in bpy.data.objects:
        entry = {
            "type": ob.type,
            "parent": (ob.parent.name if ob.parent else None, ob.parent_type, ob.parent_bone),
            "basis": np.array(ob.matrix_basis),
            "parent_inverse": np.array(ob.matrix_parent_inverse),
        }
        for fc in compat.animation_fcurves(ob):
            t, v = read_keys(fc)
            entry[f"keys {fc.data_path}[{fc.array_index}]"] = np.stack([t, v])
        if ob.type == "ARMATURE":
            for b in ob.data.bones:
                entry[f"bone {b.name}"] = (b.parent.name if b.parent else None, np.array(b.matrix_local), b.length)
        if ob.type == "MESH":
            entry["vertices"] = len(ob.data.vertices)
            for m in ob.modifiers:
                entry[f"modifier {m.name}"] = (m.type, getattr(m, "filepath", None), getattr(m, "cache_format", None),
                                               getattr(m, "frame_scale", None), getattr(m, "frame_start", None))
        digest[f"object {ob.name}"] = entry
    return digest


def assert_digests_equal(a, b, where=""):
    assert type(a) is type(b), where
    if isinstance(a, dict):
        assert sorted(a) == sorted(b), f"{where}: {sorted(set(a) ^ set(b))}"
        for k in a:
            assert_digests_equal(a[k], b[k], f"{where}/{k}")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_digests_equal(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert a.shape == b.shape, where
        np.testing.assert_allclose(a, b, atol=1e-6, err_msg=where)
    elif isinstance(a, float):
        assert a == pytest.approx(b, abs=1e-6), where
    else:
        assert a == b, where


def test_every_fixture_the_script_makes_is_committed():
    assert [p.stem for p in fixture_files()] == sorted(make_fixtures.FIXTURES)


@pytest.mark.parametrize("name", sorted(make_fixtures.FIXTURES))
def test_committed_fixture_matches_the_script(name):
    tmp = pathlib.Path(tempfile.mkdtemp(dir=os.environ.get("MOCAPLABEL_TEST_TMP")))
    make_fixtures.build(name, tmp)
    fresh = scene_digest()
    bpy.ops.wm.open_mainfile(filepath=str(FIXTURES / f"{name}.blend"), load_ui=False)
    assert_digests_equal(scene_digest(), fresh, name)
    for extra in tmp.glob("*"):
        if extra.suffix != ".blend":
            committed = FIXTURES / extra.name
            assert committed.exists(), f"{extra.name} is made by the script but not committed"
            assert committed.read_bytes() == extra.read_bytes(), f"{extra.name} differs from what the script writes"
