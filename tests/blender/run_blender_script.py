"""Runs one script inside a Blender with the add-on staged (as the headless
tests stage it), so the script can `import mocap_labeler`. Used by
`make fixtures` (Debian's blender: fixtures are saved by the oldest Blender
tested, so every newer one opens them) and `make bench-blender`.

Usage: python tests/blender/run_blender_script.py [--blender VERSION] SCRIPT [script args...]
  --blender 5.0.1   a bpy release of blenders.BPY_RELEASES instead of Debian's blender
The script finds its arguments after '--' in sys.argv.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import blenders  # noqa: E402
from stage_addon import ROOT, stage_addon  # noqa: E402


def pick_blender(version: str | None) -> blenders.Blender:
    if version is None:
        blender = blenders.debian_blender()
        if blender is None:
            raise SystemExit("blender is not installed (make deps installs it)")
        return blender
    python = blenders.release_python(version)
    blender = blenders.bpy_blender(version, python)
    if blender is None:
        raise SystemExit(f"bpy {version} needs Python {python}, which this machine lacks")
    return blender


def main(argv: list[str]) -> int:
    version = None
    if argv[:1] == ["--blender"] and len(argv) > 1:
        version, argv = argv[1], argv[2:]
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    script, extra = pathlib.Path(argv[0]).resolve(), argv[1:]
    blender = pick_blender(version)
    with tempfile.TemporaryDirectory(prefix="mocaplabel-script-") as tmp:
        user_scripts = pathlib.Path(tmp) / "scripts"
        stage_addon(user_scripts / "addons", blender.python_version)
        code = f"import runpy; runpy.run_path({str(script)!r}, run_name='__main__')"
        return subprocess.call(blender.command(code, extra), env=blender.environment(user_scripts), cwd=str(ROOT))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
