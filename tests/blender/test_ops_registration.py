"""Registration, settings and the operators' polls and messages, without a run."""

import bpy
import pytest

from mocap_labeler import properties, registration


def test_every_class_is_registered_under_blender_names():
    for cls in registration.classes:
        assert cls.__name__.startswith("MOCAPLABEL_")
        assert cls.is_registered, cls.__name__
    for op in ("label", "create_marker_template", "create_rig_from_markers", "import_capture", "export_labeled"):
        assert hasattr(bpy.ops.mocaplabel, op)


def test_operators_have_tooltips():
    for cls in registration.classes:
        if issubclass(cls, bpy.types.Operator):
            assert cls.bl_idname.startswith("mocaplabel.")
            assert len(cls.__doc__ or "") > 30, cls.__name__
            assert bpy.ops.mocaplabel.__getattr__(cls.bl_idname.split(".")[1]).get_rna_type().description


def test_label_undoes_as_one_step():
    assert bpy.types.MOCAPLABEL_OT_label.bl_options == {"REGISTER", "UNDO"}


def test_settings_live_on_the_scene(empty_scene):
    settings = empty_scene.mocaplabel
    assert settings.method == "robust"
    assert settings.source() is None
    settings.method = "som"
    assert empty_scene.mocaplabel.method == "som"


def test_method_parameters_mirror_the_native_structs(empty_scene):
    from mocap_labeler.mocaplabel.labeling import make_params

    settings = empty_scene.mocaplabel
    for method in ("som", "robust"):
        native = properties.native_defaults(method)
        group = getattr(settings, method)
        if native is None:
            assert type(group).fields == ()
            continue
        assert set(type(group).fields) == set(properties.native_fields(native))
        for name in type(group).fields:
            assert getattr(group, name) == pytest.approx(getattr(native, name), rel=1e-6)
        settings.method = method
        # Every value the panel holds is accepted by the native struct under its name.
        make_params(method, settings.method_params())


def test_label_poll_needs_a_source_and_a_template(empty_scene):
    assert not bpy.ops.mocaplabel.label.poll()
    col = bpy.data.collections.new("Take")
    empty_scene.collection.children.link(col)
    settings = empty_scene.mocaplabel
    settings.source_collection = col
    assert not bpy.ops.mocaplabel.label.poll()  # no rig yet
    settings.rig = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    assert bpy.ops.mocaplabel.label.poll()
    settings.template_kind = "FILE"
    assert not bpy.ops.mocaplabel.label.poll()
    settings.markerset_path = "set.json"
    assert bpy.ops.mocaplabel.label.poll()


def test_polls_say_why_an_operator_is_greyed_out(empty_scene):
    from mocap_labeler import ops_label, ops_template

    messages = []
    for cls in (ops_label.MOCAPLABEL_OT_label, ops_template.MOCAPLABEL_OT_create_marker_template,
                ops_template.MOCAPLABEL_OT_create_rig_from_markers):
        cls.poll_message_set = staticmethod(messages.append)  # what Blender would show in the tooltip
        try:
            assert not cls.poll(bpy.context)
        finally:
            del cls.poll_message_set
    assert len(messages) == 3 and all(len(m) > 20 for m in messages), messages
    assert "Source" in messages[0] and "Source" in messages[1] and "Source" in messages[2]


def test_source_picker_offers_only_what_can_hold_markers(empty_scene):
    settings = empty_scene.mocaplabel
    for kind, data, offered in (("EMPTY", None, True), ("ARMATURE", bpy.data.armatures.new("a"), True),
                                ("MESH", bpy.data.meshes.new("m"), True), ("CAMERA", bpy.data.cameras.new("c"), False),
                                ("LIGHT", bpy.data.lights.new("l", "POINT"), False)):
        ob = bpy.data.objects.new(kind, data)
        assert properties._can_be_source(settings, ob) == offered, kind


def test_rig_picker_offers_only_armatures(empty_scene):
    # The pointer's poll filters what the panel's picker lists.
    mesh_obj = bpy.data.objects.new("NotARig", bpy.data.meshes.new("m"))
    arm_obj = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    assert not properties._is_armature(empty_scene.mocaplabel, mesh_obj)
    assert properties._is_armature(empty_scene.mocaplabel, arm_obj)


def test_label_without_template_says_what_is_missing(empty_scene, tmp_path):
    col = bpy.data.collections.new("Take")
    empty_scene.collection.children.link(col)
    settings = empty_scene.mocaplabel
    settings.source_collection = col
    with pytest.raises(RuntimeError, match="(?i)choose a template rig"):
        bpy.ops.mocaplabel.label()
    settings.template_kind = "FILE"
    with pytest.raises(RuntimeError, match="(?i)choose a static capture and its marker set"):
        bpy.ops.mocaplabel.label()
    settings.markerset_path = str(tmp_path / "set.json")
    (tmp_path / "set.json").write_text('{"segments": {"pelvis": null}, "markers": {"A": "pelvis"}}')
    with pytest.raises(RuntimeError, match="no 'rest_positions'"):
        bpy.ops.mocaplabel.label()
    assert len(bpy.data.objects) == 0


def test_export_without_result_says_label_first(empty_scene, tmp_path):
    empty_scene.collection.children.link(bpy.data.collections.new("Other"))
    with pytest.raises(RuntimeError, match="Label a take first"):
        bpy.ops.mocaplabel.export_labeled(filepath=str(tmp_path / "x.trc"))
    assert not (tmp_path / "x.trc").exists()


def test_unregister_and_register_again_keeps_working():
    import addon_utils

    addon_utils.disable("mocap_labeler", default_set=True)
    assert not hasattr(bpy.types.Scene, "mocaplabel")
    assert getattr(bpy.types, "MOCAPLABEL_PT_main", None) is None
    addon_utils.enable("mocap_labeler", default_set=True, handle_error=None)
    assert hasattr(bpy.types.Scene, "mocaplabel")
    assert getattr(bpy.types, "MOCAPLABEL_PT_main", None) is not None


def test_preferences_point_to_the_bundled_docs_and_copy_a_problem_report():
    from mocap_labeler import preferences
    from mocap_labeler.errors import user_message

    assert preferences.os.path.isfile(preferences.os.path.join(preferences.DOCS, "README.md"))
    assert preferences.os.path.isfile(preferences.os.path.join(preferences.DOCS, "corrections.md"))
    user_message(ValueError("the rig has no marker empties"))
    report = preferences.problem_report()
    assert "Mocap Labeler" in report and bpy.app.version_string in report
    assert "last error: The rig has no marker empties" in report
    assert bpy.ops.mocaplabel.copy_problem_report() == {"FINISHED"}
    assert bpy.context.window_manager.clipboard == report or bpy.app.background  # no clipboard headless
