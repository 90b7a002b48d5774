"""Runs one script inside `blender -b --factory-startup` with the add-on staged
(as the headless tests stage it), so the script can `import mocap_labeler`.
Used by `make fixtures` and `make bench-blender`.

Usage: /usr/bin/python3 tests/blender/run_blender_script.py BUILD_DIR SCRIPT [script args...]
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
from stage_addon import ROOT, stage_addon  # noqa: E402


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    build_dir, script, extra = pathlib.Path(argv[0]), pathlib.Path(argv[1]).resolve(), argv[2:]
    blender = shutil.which("blender")
    if not blender:
        print("blender is not installed (make deps installs it)", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="mocaplabel-script-") as tmp:
        user_scripts = pathlib.Path(tmp) / "scripts"
        stage_addon(user_scripts / "addons", build_dir.resolve())
        env = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts))
        env.pop("PYTHONPATH", None)  # the staged add-on, not build/python
        cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(script), "--"] + extra
        return subprocess.call(cmd, env=env, cwd=str(ROOT))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
