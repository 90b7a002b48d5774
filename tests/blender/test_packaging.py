"""The add-on zip: layout, metadata, and that it installs and enables in a
fresh user folder the way a user installs it."""

import json
import sys
import zipfile

import bpy

from blender_subprocess import addon_zip, python_tag, run_script, unzip_addon


def read_zip(name):
    with zipfile.ZipFile(addon_zip()) as z:
        return z.read(name).decode("utf-8")


def test_zip_name_says_version_platform_and_python():
    from mocap_labeler import mocaplabel

    name = addon_zip().name
    assert name.startswith(f"mocap_labeler-{mocaplabel.__version__}-linux-")
    assert name.endswith(f"-{python_tag()}.zip")


def test_zip_holds_one_top_folder_with_the_compiled_module():
    with zipfile.ZipFile(addon_zip()) as z:
        names = z.namelist()
    assert {n.split("/")[0] for n in names} == {"mocap_labeler"}
    assert "mocap_labeler/__init__.py" in names
    assert "mocap_labeler/batch.py" in names
    assert any(n.startswith("mocap_labeler/mocaplabel/_core.cpython-") and n.endswith(".so") for n in names)
    assert not any("__pycache__" in n for n in names)


def test_manifest_and_build_info_describe_this_build():
    manifest = read_zip("mocap_labeler/blender_manifest.toml")
    info = json.loads(read_zip("mocap_labeler/build_info.json"))
    from mocap_labeler import build_check, mocaplabel

    import tomllib

    fields = tomllib.loads(manifest)
    assert fields["schema_version"] == "1.0.0"
    assert fields["id"] == "mocap_labeler" and fields["type"] == "add-on"
    assert fields["version"] == mocaplabel.__version__
    assert fields["blender_version_min"] == "4.2.0"
    assert fields["platforms"] == [build_check.platform_tag()]
    assert fields["license"] and all(lic.startswith("SPDX:") for lic in fields["license"])
    for key in ("name", "tagline", "maintainer"):
        assert isinstance(fields[key], str) and fields[key]
    assert len(fields["tagline"]) <= 64 and fields["tagline"][-1].isalnum()
    assert info["version"] == mocaplabel.__version__
    assert info["python"] == f"{sys.version_info[0]}.{sys.version_info[1]}"
    assert info["platform"] == build_check.platform_tag()
    assert build_check.mismatch(info) is None
    version = tuple(int(n) for n in mocaplabel.__version__.split("."))
    assert f'"version": {version}' in read_zip("mocap_labeler/__init__.py")


def test_build_for_another_python_gets_a_readable_reason():
    from mocap_labeler import build_check

    info = {"version": "9.9.9", "python": "2.7", "platform": build_check.platform_tag()}
    message = build_check.mismatch(info)
    assert "Python 2.7" in message and "this Blender runs Python" in message
    other = dict(info, python=build_check.running_build()["python"], platform="plan9-mips")
    assert "plan9-mips" in build_check.mismatch(other)


def test_zip_installs_and_enables_in_a_fresh_user_folder(tmp_path):
    # As a user would: Preferences > Add-ons > Install (from the zip), then enable.
    code = (
        "import bpy, addon_utils, sys\n"
        f"bpy.ops.preferences.addon_install(filepath={str(addon_zip())!r})\n"
        "addon_utils.enable('mocap_labeler', default_set=True, handle_error=None)\n"
        "assert 'mocap_labeler' in bpy.context.preferences.addons\n"
        "assert hasattr(bpy.types.Scene, 'mocaplabel')\n"
        "assert hasattr(bpy.ops.mocaplabel, 'label')\n"
        "import mocap_labeler\n"
        "print('INSTALLED_AT', mocap_labeler.__file__)\n"
        "addon_utils.disable('mocap_labeler', default_set=True)\n"
        "assert not hasattr(bpy.types.Scene, 'mocaplabel')\n"
    )
    user = tmp_path / "fresh"
    user.mkdir()
    done = run_script(code, user)
    assert done.returncode == 0, done.stderr + done.stdout
    assert f"INSTALLED_AT {user}/addons/mocap_labeler/__init__.py" in done.stdout


def test_mismatched_build_enables_with_a_message_not_a_traceback(tmp_path):
    user = unzip_addon(tmp_path / "user")
    info_path = user / "addons" / "mocap_labeler" / "build_info.json"
    info = json.loads(info_path.read_text())
    info["python"] = "3.99"
    info_path.write_text(json.dumps(info))
    code = (
        "import bpy, addon_utils\n"
        "addon_utils.enable('mocap_labeler', default_set=True, handle_error=None)\n"
        "assert 'mocap_labeler' in bpy.context.preferences.addons\n"
        "assert hasattr(bpy.types, 'MOCAPLABEL_PT_unavailable')\n"
        "assert not hasattr(bpy.types.Scene, 'mocaplabel')\n"
        "import sys\n"
        "assert 'mocap_labeler.mocaplabel._core' not in sys.modules\n"
    )
    done = run_script(code, user)
    assert done.returncode == 0, done.stderr + done.stdout
    assert "built for Python 3.99" in done.stdout
    assert "Traceback" not in done.stderr + done.stdout


def test_running_addon_is_the_installed_zip():
    import mocap_labeler

    assert "mocap_labeler" in bpy.context.preferences.addons
    assert mocap_labeler.load_problem() is None
