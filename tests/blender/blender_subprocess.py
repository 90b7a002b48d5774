"""Launching another Blender from a test, with the add-on installed from the
built zip into a user-scripts folder of its own (nothing else set up)."""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import pytest

BLENDER = shutil.which("blender")
BATCH_EXPR = "import mocap_labeler.batch as b; b.main()"


def addon_zip() -> pathlib.Path:
    """The zip the runner built (run_blender_tests.py sets MOCAPLABEL_TEST_ZIP)."""
    path = os.environ.get("MOCAPLABEL_TEST_ZIP")
    if not path or not pathlib.Path(path).is_file():
        pytest.fail("MOCAPLABEL_TEST_ZIP is not set: run the tests through tests/blender/run_blender_tests.py")
    return pathlib.Path(path)


def unzip_addon(user_scripts: pathlib.Path) -> pathlib.Path:
    """A user-scripts folder holding only the unzipped add-on, as a user would have it."""
    addons = user_scripts / "addons"
    addons.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(addon_zip()) as z:
        z.extractall(addons)
    return user_scripts


def run_blender(args: list[str], user_scripts: pathlib.Path, cwd=None, timeout: float = 120):
    """blender -b --factory-startup ARGS with that user folder; CompletedProcess (text)."""
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts))
    env.pop("PYTHONPATH", None)
    env.pop("MOCAPLABEL_TEST_ZIP", None)
    return subprocess.run([BLENDER, "-b", "--factory-startup", *args], env=env, cwd=cwd, timeout=timeout,
                          capture_output=True, text=True)


def run_batch(batch_args: list[str], user_scripts: pathlib.Path, blend: str | None = None, cwd=None):
    """The documented batch form: blender -b --factory-startup [SCENE] --python-expr ... -- ARGS."""
    scene = [str(blend)] if blend else []
    return run_blender([*scene, "--python-expr", BATCH_EXPR, "--", *batch_args], user_scripts, cwd=cwd)


def run_script(code: str, user_scripts: pathlib.Path):
    """Python code run in a fresh Blender; exits 1 when it raises."""
    return run_blender(["--python-exit-code", "1", "--python-expr", code], user_scripts)


def python_tag() -> str:
    return f"cp{sys.version_info[0]}{sys.version_info[1]}"
