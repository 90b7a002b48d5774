"""Headless Blender test fixtures: runs inside `blender -b` (see run_blender_tests.py)."""

import pathlib

import pytest

bpy = pytest.importorskip("bpy")
import addon_utils  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "blend_fixtures"
SHARED_DATA = ROOT.parent / "shared" / "data"


@pytest.fixture(scope="session", autouse=True)
def enabled_addon():
    """The staged add-on, enabled once for the whole run."""
    addon_utils.enable("mocap_labeler", default_set=True, handle_error=None)
    yield
    addon_utils.disable("mocap_labeler", default_set=True)


@pytest.fixture
def empty_scene():
    """A fresh empty file for each test that asks; the add-on stays enabled."""
    bpy.ops.wm.read_homefile(use_empty=True)
    return bpy.context.scene


def fixture_files():
    """blend_fixtures/NN_name.blend, ordered simple to complex."""
    return sorted(FIXTURES.glob("[0-9][0-9]_*.blend"))
