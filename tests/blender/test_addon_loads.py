import bpy


def test_addon_is_enabled_and_vendors_the_native_module():
    assert "mocap_labeler" in bpy.context.preferences.addons
    from mocap_labeler import mocaplabel

    assert mocaplabel._core.__version__ == mocaplabel.__version__
