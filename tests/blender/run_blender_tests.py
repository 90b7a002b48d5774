"""Runs the headless Blender tests: pytest inside one `blender -b` process, with
the add-on installed from its zip (as a user would) into a temporary
user-scripts folder and enabled by conftest.

Usage: /usr/bin/python3 tests/blender/run_blender_tests.py [BUILD_DIR] [pytest args...]

The tests find the zip in $MOCAPLABEL_TEST_ZIP and a scratch folder in
$MOCAPLABEL_TEST_TMP (both removed afterwards).
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from stage_addon import ROOT, build_zip, install_zip  # noqa: E402


def main(argv: list[str]) -> int:
    build_dir = pathlib.Path(argv[0]) if argv else ROOT / "build"
    extra = argv[1:]
    blender = shutil.which("blender")
    if not blender:
        print("blender is not installed (make deps installs it)", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="mocaplabel-blender-") as tmp:
        zip_path = build_zip(build_dir.resolve(), pathlib.Path(tmp) / "dist")
        user_scripts = pathlib.Path(tmp) / "scripts"
        install_zip(zip_path, user_scripts / "addons")
        env = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts), MOCAPLABEL_TEST_TMP=tmp,
                   MOCAPLABEL_TEST_ZIP=str(zip_path))
        # The installed add-on, not build/python, must be what the tests import.
        env.pop("PYTHONPATH", None)
        args = ["-q", "-p", "no:cacheprovider", str(HERE)] + extra
        expr = f"import sys, pytest; sys.exit(pytest.main({args!r}))"
        cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr", expr]
        return subprocess.call(cmd, env=env, cwd=str(ROOT))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
