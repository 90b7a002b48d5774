"""What Blender 4.2-5.x changed, on the Blender the tier runs in: scenes as the
current io_anim_c3d writes them (a layered action with a slot and a
channelbag per armature, fractional key times at the scene rate, a Y-up file
turned Z-up), the labeled output as layered actions read back after a save,
and the add-on installed the 4.2+ way, as an extension. Where a test needs
4.2+ or 4.4+ it says so and is skipped on older Blenders (Debian 12's 3.4)."""

import bpy
import numpy as np
import pytest

from blender_subprocess import addon_zip, run_code
from fixture_scenes import assert_same_points, make_fixtures
from label_checks import exported_share_right, write_raw_take
from mocap_labeler import compat, scene_write
from mocap_labeler.scene_sources import capture_from_source

needs_layered_actions = pytest.mark.skipif(not compat.HAS_SLOTTED_ACTIONS,
                                           reason="layered actions are Blender 4.4+")
needs_extensions = pytest.mark.skipif(bpy.app.version < (4, 2, 0), reason="extensions are Blender 4.2+")

SCENE_FPS = 30
FILE_RATE = 100.0


def y_up_file_points(z_up: np.ndarray) -> np.ndarray:
    """The take as a Y-up file holds it: Blender (x, y, z) is file (x, z, -y)."""
    return np.stack([z_up[..., 0], z_up[..., 2], -z_up[..., 1]], axis=-1)


def import_like_io_anim_c3d(name: str, file_points: np.ndarray, labels: list[str], action=None):
    """An armature the way the current io_anim_c3d builds one, with the API
    itself rather than the add-on's compat layer: one bone per label (rest
    0 -> +Z), the Y-up points turned Z-up, one key per seen sample at the
    fractional scene frame of its time, in the armature's own slot and
    channelbag (of `action`, or of a new action)."""
    scene = bpy.context.scene
    z_up = np.stack([file_points[..., 0], -file_points[..., 2], file_points[..., 1]], axis=-1)
    arm = bpy.data.armatures.new(name)
    ob = bpy.data.objects.new(name, arm)
    scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    for label in labels:
        bone = arm.edit_bones.new(label)
        bone.head, bone.tail = (0, 0, 0), (0, 0, 0.02)
    bpy.ops.object.mode_set(mode="OBJECT")
    anim = ob.animation_data_create()
    action = action or bpy.data.actions.new(name)
    slot = action.slots.new("OBJECT", name)
    anim.action = action
    anim.action_slot = slot
    if len(action.layers) == 0:
        action.layers.new("Layer").strips.new(type="KEYFRAME")
    bag = action.layers[0].strips[0].channelbag(slot, ensure=True)
    frames = 1.0 + np.arange(len(z_up)) * SCENE_FPS / FILE_RATE
    # A +Z bone's location (x, y, z) is armature-space (x, -z, y).
    location = np.stack([z_up[..., 0], z_up[..., 2], -z_up[..., 1]], axis=-1)
    for c, label in enumerate(labels):
        seen = np.isfinite(z_up[:, c]).all(axis=1)
        for axis in range(3):
            path = f'pose.bones["{bpy.utils.escape_identifier(label)}"].location'
            try:
                fc = bag.fcurves.new(path, index=axis, group_name=label)
            except TypeError:  # 4.4/4.5: no group_name yet
                fc = bag.fcurves.new(path, index=axis)
            fc.keyframe_points.add(int(seen.sum()))
            co = np.stack([frames[seen], location[seen, c, axis]], axis=-1).astype(np.float32)
            fc.keyframe_points.foreach_set("co", co.ravel())
            fc.update()
    return ob, frames


def io_anim_c3d_scene(shared_action: bool):
    """Two takes imported into one scene, as armatures 'TakeA' and 'TakeB'."""
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = SCENE_FPS, 1.0
    takes = {}
    action = bpy.data.actions.new("Shared") if shared_action else None
    for name, seed in (("TakeA", 2), ("TakeB", 3)):
        points, labels, _ = make_fixtures.expected_unlabeled(seed=seed)
        ob, frames = import_like_io_anim_c3d(name, y_up_file_points(points), labels, action)
        takes[name] = (ob, points, labels, frames)
    return scene, takes


@needs_layered_actions
@pytest.mark.parametrize("shared_action", [False, True], ids=["action each", "one action, a slot each"])
def test_io_anim_c3d_layered_takes_read_from_their_own_slots(shared_action):
    scene, takes = io_anim_c3d_scene(shared_action)
    for name, (ob, points, labels, frames) in takes.items():
        assert ob.animation_data.action.is_action_layered
        cap, info = capture_from_source(ob, scene)
        assert cap.labels == labels and info.evaluated == []
        assert_same_points(cap.points, points)
        assert np.any(np.abs(frames - np.round(frames)) > 0.1), "the keys must fall between frames"
        np.testing.assert_allclose(info.times, frames, atol=1e-4)
        assert cap.rate == pytest.approx(FILE_RATE, abs=0.01)
        # Z up: the figure stands along +Z (its markers span far more height than depth).
        seen = np.isfinite(cap.points).all(axis=-1)
        spans = np.ptp(cap.points[0][seen[0]], axis=0)
        assert spans[2] > 2 * spans[1]


def read_as_io_anim_c3d(path, max_residual_mm: float):
    """(Y-up file points (F, C, 3) metres, NaN where dropped; labels): what io_anim_c3d keys from a
    C3D, by its reader (py-c3d) and its Max. Residual rule (kept: 0 <= residual < the limit)."""
    c3d = pytest.importorskip("c3d", reason="py-c3d (io_anim_c3d's reader) is not in this Blender's Python")
    import warnings

    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reader = c3d.Reader(handle)
        labels = [s.strip() for s in reader.point_labels][:reader.point_used]
        data = np.array([points for _, points, _ in reader.read_frames(copy=True)])
    residual = data[..., 3]
    kept = (residual >= 0) & (residual < max_residual_mm)
    return np.where(kept[..., None], data[..., :3] * 0.001, np.nan), labels


@needs_layered_actions
def test_a_labeled_c3d_we_wrote_imports_with_io_anim_c3ds_residual_filter_working(tmp_path):
    # The labeled take with two markers of different segments exchanged for 20 frames: each sample's
    # residual is its fit error, so io_anim_c3d's filter at 5 mm drops the exchanged samples and
    # keeps every sample of the segments the exchange does not touch.
    from mocap_labeler.mocaplabel import Capture, SkeletonModel, assemble, io, markerset_from_dict

    markerset = markerset_from_dict(make_fixtures.markerset_dict())
    model = SkeletonModel(markerset, make_fixtures.rest())
    points = make_fixtures.truth()
    frames, markers = points.shape[:2]
    segments = list(markerset.marker_segments)
    a = 0
    b = next(m for m in range(markers) if segments[m] != segments[a])
    labels = np.tile(np.arange(markers, dtype=np.int32), (frames, 1))
    swapped = np.arange(60, 80)
    labels[swapped, a], labels[swapped, b] = b, a

    class Labeling:
        confidence = np.ones((frames, markers), np.float32)
        positions = np.zeros((0, markers, 3), np.float32)

    Labeling.labels = labels
    raw = Capture(y_up_file_points(points), [f"U{m}" for m in range(markers)], rate=FILE_RATE, up_axis="Y")
    path = tmp_path / "labeled.c3d"
    io.write_capture(str(path), assemble.labeled_capture(raw, model, Labeling))
    file_points, file_labels = read_as_io_anim_c3d(path, max_residual_mm=5.0)
    assert file_labels == list(markerset.marker_names)

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = SCENE_FPS, 1.0
    ob, _ = import_like_io_anim_c3d("Labeled", file_points, file_labels)
    cap, _ = capture_from_source(ob, scene)
    seen = np.isfinite(cap.points).all(axis=-1)
    assert not seen[np.ix_(swapped, [a, b])].any(), "the exchanged samples must be filtered out"
    untouched = [m for m in range(markers) if segments[m] not in (segments[a], segments[b])]
    assert seen[:, untouched].all(), "every right sample of the other segments stays"
    assert_same_points(cap.points[:, untouched], points[:, untouched])


@needs_layered_actions
def test_labeled_output_is_layered_and_reads_back_after_a_save(tmp_path):
    scene, takes = io_anim_c3d_scene(shared_action=False)
    _, points, _, frames = takes["TakeA"]
    names = make_fixtures.marker_names()
    _, _, order = make_fixtures.expected_unlabeled(seed=2)
    labeled = np.full_like(points, np.nan)
    labeled[:, order] = points
    from mocap_labeler.mocaplabel import Capture

    cap = Capture(points=labeled, labels=names, rate=FILE_RATE)
    conf = np.full((cap.frames, cap.columns), 0.75, dtype=np.float32)
    collection = scene_write.write_labeled_empties(scene, cap, conf, frames, "TakeA labeled")
    for ob in collection.objects:
        anim = ob.animation_data
        assert anim.action.is_action_layered and anim.action_slot is not None
        assert anim.action_slot.target_id_type == "OBJECT"
        bag = anim.action.layers[0].strips[0].channelbag(anim.action_slot)
        assert {(fc.data_path, fc.array_index) for fc in bag.fcurves} >= {("location", 0), ("location", 2)}
    path = tmp_path / "labeled.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    bpy.ops.wm.open_mainfile(filepath=str(path))
    back, info = capture_from_source(bpy.data.collections["TakeA labeled"], bpy.context.scene)
    assert [ob["mocap_label"] for ob in info.objects] == names
    assert_same_points(back.points, labeled)


@needs_extensions
def test_zip_installs_as_an_extension_and_labels_in_batch(tmp_path):
    """Blender 4.2+: Install from Disk puts the zip (it holds blender_manifest.toml)
    in the user extension repository as bl_ext.user_default.mocap_labeler; the
    batch command then runs under that name."""
    take, take_path, template = write_raw_take(tmp_path, frames=60, seed=4)
    user = tmp_path / "user"
    user.mkdir()
    install = (
        "import bpy, sys\n"
        f"result = bpy.ops.extensions.package_install_files(filepath={str(addon_zip())!r}, "
        "repo='user_default', enable_on_install=True)\n"
        "assert result == {'FINISHED'}, result\n"
        "assert 'bl_ext.user_default.mocap_labeler' in bpy.context.preferences.addons\n"
        "assert hasattr(bpy.types.Scene, 'mocaplabel') and hasattr(bpy.ops.mocaplabel, 'label')\n"
    )
    done = run_code(install, user)
    assert done.returncode == 0, done.stderr + done.stdout
    out, c3d = tmp_path / "out.blend", tmp_path / "labeled.c3d"
    batch = "import bl_ext.user_default.mocap_labeler.batch as b; b.main()"
    done = run_code(batch, user, ["label", str(take_path), "-o", str(out), "--template", str(template),
                                  "--export", str(c3d)])
    assert done.returncode == 0, done.stderr + done.stdout
    labeled, right = exported_share_right(c3d, take)
    assert labeled.labels == list(take.markerset.marker_names) and right > 0.95
