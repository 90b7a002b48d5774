"""Launching another Blender from a test: a fresh process of the Blender the
tests run in (Debian's `blender -b`, or Python with bpy), with the add-on
installed from the built zip into a user-scripts folder of its own."""

from __future__ import annotations

import os
import pathlib
import sys
import zipfile

import blenders
import pytest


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


def run_code(code: str, user_scripts: pathlib.Path, args: list[str] = (), blend=None, cwd=None,
             timeout: float = 300):
    """`code` in a fresh Blender with that user folder (after opening `blend`);
    CompletedProcess (text); the exit status is 1 when the code raises."""
    return blenders.current().run(code, user_scripts, args=list(args), blend=blend, cwd=cwd, timeout=timeout)


def run_batch(batch_args: list[str], user_scripts: pathlib.Path, blend: str | None = None, cwd=None):
    """The documented batch form: blender -b --factory-startup [SCENE] --python-expr ... -- ARGS
    (with bpy: the same code, its arguments after '--')."""
    return run_code(blenders.BATCH_EXPR, user_scripts, batch_args, blend=blend, cwd=cwd)


def run_script(code: str, user_scripts: pathlib.Path):
    """Python code run in a fresh Blender; exits 1 when it raises."""
    return run_code(code, user_scripts)


def python_tag() -> str:
    return f"cp{sys.version_info[0]}{sys.version_info[1]}"
