"""Making a template from labeled markers: a rig from the markers, then the
markers parented to it, then labeling with the result."""

import json

import bpy
import pytest

from fixture_scenes import make_fixtures, open_fixture
from label_checks import object_names


@pytest.fixture
def rigless(tmp_path):
    scene = open_fixture("05_rigless")
    markerset = tmp_path / "set.json"
    markerset.write_text(json.dumps(make_fixtures.markerset_dict()))
    settings = scene.mocaplabel
    settings.source_kind = "COLLECTION"
    settings.source_collection = bpy.data.collections["Static"]
    settings.markerset_path = str(markerset)
    scene.frame_set(1)
    return scene


def test_rig_from_markers_then_marker_template_then_label(rigless):
    settings = rigless.mocaplabel
    assert bpy.ops.mocaplabel.create_rig_from_markers() == {"FINISHED"}
    rig = settings.rig
    assert rig is not None and rig.type == "ARMATURE"
    assert sorted(b.name for b in rig.data.bones) == sorted(make_fixtures.segment_names())

    assert bpy.ops.mocaplabel.create_marker_template() == {"FINISHED"}
    from mocap_labeler import rig_template

    assert sorted(rig_template.marker_label(ob) for ob in rig_template.marker_empties(rig)) == \
        sorted(make_fixtures.marker_names())

    settings.source_collection = bpy.data.collections["Unlabeled"]
    assert bpy.ops.mocaplabel.label() == {"FINISHED"}
    assert len(settings.results) == len(make_fixtures.marker_names())
    assert min(r.labeled_share for r in settings.results) > 50.0


def test_template_tools_need_their_inputs(rigless):
    settings = rigless.mocaplabel
    assert not bpy.ops.mocaplabel.create_marker_template.poll()  # no rig yet
    settings.markerset_path = ""
    assert not bpy.ops.mocaplabel.create_rig_from_markers.poll()


def test_rig_from_markers_names_markers_the_source_lacks(rigless, tmp_path):
    data = make_fixtures.markerset_dict()
    data["markers"]["EXTRA"] = "pelvis"
    path = tmp_path / "bigger.json"
    path.write_text(json.dumps(data))
    rigless.mocaplabel.markerset_path = str(path)
    before = object_names()
    with pytest.raises(RuntimeError, match="EXTRA"):
        bpy.ops.mocaplabel.create_rig_from_markers()
    assert object_names() == before
