"""The sidebar panels draw (background mode has no regions, so each draw()
runs against a recording layout that checks every property and operator
it is handed exists)."""

from types import SimpleNamespace

import bpy
import pytest

from mocap_labeler import panels


class RecordingLayout:
    def __init__(self, log):
        self.log = log
        self.use_property_split = False
        self.use_property_decorate = True

    def column(self, **_kw):
        return RecordingLayout(self.log)

    row = box = column

    def prop(self, data, name, **_kw):
        assert name in data.bl_rna.properties, f"{type(data).__name__} has no property '{name}'"
        self.log.append(("prop", name))

    def operator(self, idname, **_kw):
        category, name = idname.split(".")
        assert getattr(getattr(bpy.ops, category), name).get_rna_type(), idname
        self.log.append(("operator", idname))

    def label(self, text="", **_kw):
        self.log.append(("label", text))

    def template_list(self, list_type, _list_id, data, propname, active_data, active_propname, **_kw):
        assert getattr(bpy.types, list_type, None) is not None, list_type
        assert propname in data.bl_rna.properties and active_propname in active_data.bl_rna.properties
        self.log.append(("list", propname))


def draw(panel_class, context):
    log = []
    panel_class.draw(SimpleNamespace(layout=RecordingLayout(log)), context)
    return log


@pytest.mark.parametrize("source_kind, template_kind", [("COLLECTION", "RIG"), ("OBJECT", "FILE")])
def test_main_panel_draws_every_choice(empty_scene, source_kind, template_kind):
    settings = empty_scene.mocaplabel
    settings.source_kind, settings.template_kind = source_kind, template_kind
    log = draw(panels.MOCAPLABEL_PT_main, bpy.context)
    assert ("operator", "mocaplabel.label") in log
    assert ("prop", "rig" if template_kind == "RIG" else "template_path") in log
    assert ("prop", "source_collection" if source_kind == "COLLECTION" else "source_object") in log


@pytest.mark.parametrize("method", ["robust", "som"])
def test_parameter_panel_lists_the_native_parameters(empty_scene, method):
    from mocap_labeler import properties

    empty_scene.mocaplabel.method = method
    log = draw(panels.MOCAPLABEL_PT_parameters, bpy.context)
    fields = properties.native_fields(properties.native_defaults(method))
    if not fields:
        assert ("label", "This build has no such method") in log
    else:
        assert [name for kind, name in log if kind == "prop"] == fields + ["seed"]


def test_results_panel_shows_the_last_run(empty_scene):
    settings = empty_scene.mocaplabel
    assert not panels.MOCAPLABEL_PT_results.poll(bpy.context)
    item = settings.results.add()
    item.name, item.labeled_share, item.mean_confidence = "LASI", 97.5, 0.8
    settings.result_summary = "1 markers over 10 frames"
    assert panels.MOCAPLABEL_PT_results.poll(bpy.context)
    log = draw(panels.MOCAPLABEL_PT_results, bpy.context)
    assert ("list", "results") in log and ("label", "1 markers over 10 frames") in log
    row = []
    panels.MOCAPLABEL_UL_marker_results.draw_item(None, bpy.context, RecordingLayout(row), settings, item, 0,
                                                  settings, "results_index", 0)
    assert ("label", "97.5 %") in row and ("label", "0.80") in row
    assert not any("Subject" in text for _kind, text in log)  # no run measured a subject yet


def test_results_panel_shows_the_subject_and_on_demand_each_segment(empty_scene):
    settings = empty_scene.mocaplabel
    settings.result_summary = "2 markers over 10 frames"
    settings.result_subject = "subject: 1.080 x the template's size; segments furthest from it: head 1.200"
    settings.result_segment_scales = '{"pelvis": 1.08, "head": 1.2}'
    log = draw(panels.MOCAPLABEL_PT_results, bpy.context)
    assert ("label", "Subject: 1.080 x the template's size") in log and ("prop", "show_segment_scales") in log
    assert ("label", "head") not in log
    settings.show_segment_scales = True
    log = draw(panels.MOCAPLABEL_PT_results, bpy.context)
    assert ("label", "head") in log and ("label", "1.200 x") in log and ("label", "1.080 x") in log


def test_template_tools_panel_offers_both_tools(empty_scene):
    log = draw(panels.MOCAPLABEL_PT_template_tools, bpy.context)
    assert ("operator", "mocaplabel.create_marker_template") in log
    assert ("operator", "mocaplabel.create_rig_from_markers") in log
