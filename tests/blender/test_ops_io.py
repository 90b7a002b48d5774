"""File > Import of an unlabeled capture and File > Export of the labeled
markers, through the native readers and writers."""

import bpy
import numpy as np
import pytest

from label_checks import location_keys


@pytest.fixture
def y_up_take(tmp_path):
    """A synthetic raw take written as a Y-up TRC at 50 Hz (the OpenSim habit),
    with its truth in the file's axes and a template in Blender's."""
    from mocap_labeler.mocaplabel import Capture, io, scenarios, synthetic

    take = synthetic.make_take("full", frames=80, rate=50.0, tpose_frames=15, seed=7)
    gapped = scenarios.random_gaps(take.truth, share=0.03, rng=4)
    raw = scenarios.make_raw(gapped, rng=5).as_capture(50.0, rng=6)
    to_y_up = lambda p: np.stack([p[..., 0], p[..., 2], -p[..., 1]], axis=-1)  # noqa: E731
    path = tmp_path / "walk.trc"
    io.write_capture(str(path), Capture(to_y_up(raw.points), raw.labels, raw.rate, up_axis="Y"))
    template = tmp_path / "template.json"
    synthetic.write_markerset_json(str(template), "full")
    return {"path": path, "raw": raw, "truth_y_up": to_y_up(gapped), "markers": take.markerset.marker_names,
            "template": template}


def test_import_makes_one_keyed_empty_per_trajectory(empty_scene, y_up_take):
    raw = y_up_take["raw"]
    assert bpy.ops.mocaplabel.import_capture(filepath=str(y_up_take["path"])) == {"FINISHED"}
    settings = empty_scene.mocaplabel
    collection = settings.source_collection
    assert collection is not None and collection.name == "walk"
    assert len(collection.objects) == raw.columns
    assert empty_scene.render.fps == 50 and empty_scene.frame_end >= empty_scene.frame_start + 79
    seen = raw.present()
    for ob in collection.objects:
        c = raw.labels.index(ob.name)
        key_t, key_p = location_keys(ob)
        assert np.array_equal(key_t, empty_scene.frame_start + np.flatnonzero(seen[:, c]))
        # Back in Blender's axes (Z up), millimetre precision of the text file.
        assert np.abs(key_p - raw.points[seen[:, c], c]).max() < 1e-3


def test_import_as_point_cache_reads_back_the_same_take(empty_scene, y_up_take):
    from mocap_labeler import pipeline

    raw = y_up_take["raw"]
    path = str(y_up_take["path"])
    assert bpy.ops.mocaplabel.import_capture(filepath=path, import_as="POINT_CACHE") == {"FINISHED"}
    ob = empty_scene.mocaplabel.source_object
    assert ob is not None and ob.type == "MESH" and len(ob.data.vertices) == raw.columns
    assert ob.modifiers[0].type == "MESH_CACHE"
    take = pipeline.take_from_source(empty_scene, ob)
    assert take.capture.rate == pytest.approx(50.0)
    assert np.allclose(take.times, empty_scene.frame_start + np.arange(raw.frames))
    seen = raw.present()
    assert np.array_equal(take.capture.present(), seen)
    assert np.abs(take.capture.points[seen] - raw.points[seen]).max() < 1e-3
    # Labeling works on it like on empties.
    settings = empty_scene.mocaplabel
    settings.template_kind = "FILE"
    settings.template_path = str(y_up_take["template"])
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}


def test_import_of_a_missing_file_is_reported(empty_scene, tmp_path):
    with pytest.raises(RuntimeError, match="nothing.c3d"):
        bpy.ops.mocaplabel.import_capture(filepath=str(tmp_path / "nothing.c3d"))
    assert len(bpy.data.objects) == 0


def test_import_label_export_round_trip_in_the_files_axes(empty_scene, y_up_take, tmp_path):
    from mocap_labeler.mocaplabel import io

    bpy.ops.mocaplabel.import_capture(filepath=str(y_up_take["path"]))
    settings = empty_scene.mocaplabel
    settings.template_kind = "FILE"
    settings.template_path = str(y_up_take["template"])
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    out = tmp_path / "labeled.c3d"
    assert bpy.ops.mocaplabel.export_labeled(filepath=str(out), file_format="C3D") == {"FINISHED"}
    labeled = io.read_capture(str(out))
    assert labeled.labels == list(y_up_take["markers"])
    assert labeled.frames == 80 and labeled.rate == pytest.approx(50.0)
    assert labeled.up_axis == "Y"
    truth = y_up_take["truth_y_up"]
    seen = labeled.present()
    assert seen.mean() > 0.9
    err = np.linalg.norm(labeled.points[seen] - truth[seen], axis=1)
    assert (err < 2e-3).mean() > 0.95, f"{(err < 2e-3).mean():.1%} of the exported samples are their marker's"
    # Every written sample reads as measured, with its fit error: the right ones (this figure is
    # rigid) within a few millimetres; every gap as missing. The confidence the Label run keyed
    # travels beside them (in the file's analog channels).
    assert (labeled.residuals[seen] > 0).all() and (labeled.residuals[~seen] < 0).all()
    right = seen & (np.linalg.norm(labeled.points - truth, axis=-1) < 2e-3)
    assert (labeled.residuals[right] < 0.005).mean() > 0.99
    assert labeled.confidence is not None
    assert (labeled.confidence[seen] > 0).mean() > 0.9 and (labeled.confidence[~seen] == 0).all()


def test_export_switches_extension_with_the_format():
    op_type = bpy.types.MOCAPLABEL_OT_export_labeled
    assert op_type.filename_ext == ".c3d"
    assert "TRC" in [item.identifier for item in
                     bpy.ops.mocaplabel.export_labeled.get_rna_type().properties["file_format"].enum_items]
