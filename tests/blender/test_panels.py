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

    def operator(self, idname, text=None, **_kw):
        category, name = idname.split(".")
        assert getattr(getattr(bpy.ops, category), name).get_rna_type(), idname
        self.log.append(("operator", idname))
        if text:
            self.log.append(("button", text))
        return SimpleNamespace()  # takes the operator's properties (index = ...)

    def label(self, text="", **_kw):
        self.log.append(("label", text))

    alert = False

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
        return
    shown = [name for kind, name in log if kind == "prop"]
    assert sorted(shown) == sorted(fields + ["seed"]) and shown[-1] == "seed"
    titles = [text for kind, text in log if kind == "label"]
    assert "Tuning" in titles
    if method == "robust":  # its stage switches under their own heading, after the tuning
        from mocap_labeler.mocaplabel.labeling import stage_switches

        assert "Stages" in titles and "Reporting" in titles
        first_stage = shown.index(stage_switches()[0])
        assert all(shown.index(f) < first_stage for f in fields if f not in stage_switches()
                   and f not in ("keep_positions", "trace_stages"))


def test_parameter_tooltips_are_whole():
    from mocap_labeler import properties

    for method in ("robust", "som"):
        native = properties.native_defaults(method)
        group = getattr(properties, f"MOCAPLABEL_PG_{method}_params")
        for row in properties.native_table(native):
            description = group.bl_rna.properties[row["name"]].description
            assert row["help"][1:].rstrip(".") in description and row["range"] in description, row["name"]
            assert not description.endswith(".."), row["name"]


def test_results_panel_shows_the_last_run(empty_scene):
    settings = empty_scene.mocaplabel
    assert not panels.MOCAPLABEL_PT_results.poll(bpy.context)
    item = settings.results.add()
    item.name, item.labeled_share, item.mean_confidence = "LASI", 97.5, 0.8
    settings.result_summary = "1 markers over 10 frames"
    assert panels.MOCAPLABEL_PT_results.poll(bpy.context)
    log = draw(panels.MOCAPLABEL_PT_results, bpy.context)
    assert ("label", "1 markers over 10 frames") in log and ("label", "Every marker labeled well") in log
    assert not any("Subject" in text for _kind, text in log)  # no run measured a subject yet
    assert not any(text == "Poor result" for _kind, text in log)
    # the whole list in Properties > Scene, where names are not cut
    assert panels.MOCAPLABEL_PT_results_properties.poll(bpy.context)
    wide = draw(panels.MOCAPLABEL_PT_results_properties, bpy.context)
    assert ("list", "results") in wide
    item.fit_error, item.mean_confidence = 3.25, 0.8125
    row = []
    panels.MOCAPLABEL_UL_marker_results.draw_item(None, bpy.context, RecordingLayout(row), settings, item, 0,
                                                  settings, "results_index", 0)
    assert ("label", "LASI") in row and ("label", "97.5 %") in row and ("label", "0.812") in row
    assert ("label", "3.2 mm") in row


def test_a_poor_run_is_marked_and_its_stretches_listed(empty_scene):
    settings = empty_scene.mocaplabel
    item = settings.results.add()
    item.name, item.labeled_share, item.mean_confidence, item.doubtful = "LASI", 64.0, 0.9, 1
    stretch = settings.stretches.add()
    stretch.marker, stretch.frame_start, stretch.frame_end = "LASI", 12, 30
    stretch.reasons, stretch.markers = "label change, poor fit", "LASI, RASI"
    settings.result_summary = "1 markers over 100 frames: 64.0 % labeled"
    settings.result_warnings = "only 64 % of the marker samples are labeled (below 80 %): check the template"
    log = draw(panels.MOCAPLABEL_PT_results, bpy.context)
    assert ("label", "Poor result") in log and ("label", "1 of 1 markers to check") in log
    assert any(kind == "label" and text.startswith("only 64 %") for kind, text in log)
    settings.results_index = 0
    wide = draw(panels.MOCAPLABEL_PT_results_properties, bpy.context)
    assert ("label", "12-30: label change, poor fit (with RASI)") in wide
    assert ("operator", "mocaplabel.jump_to_stretch") in wide


def test_corrections_panel_lists_each_with_a_remove_button(empty_scene):
    settings = empty_scene.mocaplabel
    settings.result_summary = "a run"
    log = draw(panels.MOCAPLABEL_PT_corrections, bpy.context)
    for op in ("assign_label", "swap_labels", "unlabel"):
        assert ("operator", f"mocaplabel.{op}") in log
    assert ("label", "No corrections yet") in log
    settings.corrections_source = "Take"
    for frame, column, label in ((10.0, "C_3", "LASI"), (12.0, "C_4", "")):
        c = settings.corrections.add()
        c.frame, c.column, c.label = frame, column, label
    log = draw(panels.MOCAPLABEL_PT_corrections, bpy.context)
    assert ("label", "10: C_3 is LASI") in log and ("label", "12: C_4 is no marker") in log
    assert log.count(("operator", "mocaplabel.remove_correction")) == 2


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
    assert ("prop", "markerset_path") in log  # the tools' marker set: not among the rig template's settings
    main = draw(panels.MOCAPLABEL_PT_main, bpy.context)
    assert empty_scene.mocaplabel.template_kind == "RIG" and ("prop", "markerset_path") not in main
    assert ("operator", "mocaplabel.create_marker_template") in log
    assert ("operator", "mocaplabel.create_rig_from_markers") in log
