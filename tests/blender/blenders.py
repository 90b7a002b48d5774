"""The Blenders the add-on is tested on, and how to start each one.

Two kinds: Debian's `blender` executable (`blender -b`), and `bpy`, Blender as
a Python module from the Package Index, in a virtual environment of its own
(each bpy release is built for one Python and pins its own numpy). The bpy
environments are kept under the user's cache folder, so each wheel is
downloaded and installed once per machine.

A Blender serialises to JSON (MOCAPLABEL_TEST_BLENDER) so that a test running
inside one can start a fresh process of the same Blender. No bpy here.
"""

from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import shutil
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools"))
import python_envs  # noqa: E402

# bpy releases tested, each with the one Python its wheels are built for: the
# 4.5 LTS, 5.0, and the newest release (Python 3.13, where the machine has it).
BPY_RELEASES = (("4.5.18", "3.11"), ("5.0.1", "3.11"), ("5.3.1", "3.13"))
ENV_VAR = "MOCAPLABEL_TEST_BLENDER"
# The documented batch command, as code for Blender.command (its arguments follow '--').
BATCH_EXPR = "import mocap_labeler.batch as b; b.main()"


def cache_dir() -> pathlib.Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache")
    return pathlib.Path(base) / "mocaplabel"


@dataclasses.dataclass(frozen=True)
class Blender:
    """How to run Python code in one Blender."""
    label: str  # "Debian's blender" or "bpy 5.0.1"
    python_version: str  # "3.11": the compiled module must be built for it
    executable: str  # the `blender` program, or the Python of a bpy environment
    is_module: bool  # bpy: `python -c` with `import bpy`, no `blender` program

    def command(self, code: str, args: list[str] = (), blend: str | None = None) -> list[str]:
        """The command line that opens `blend` (if given), runs `code` and exits
        non-zero when it raises; `args` are what the code finds after '--' in sys.argv."""
        if not self.is_module:
            scene = [str(blend)] if blend else []
            return [self.executable, "-b", "--factory-startup", *scene, "--python-exit-code", "1",
                    "--python-expr", code, "--", *args]
        opening = f"bpy.ops.wm.open_mainfile(filepath={str(blend)!r})\n" if blend else ""
        return [self.executable, "-c", f"import bpy\n{opening}{code}", "--", *map(str, args)]

    def environment(self, user_scripts: pathlib.Path) -> dict[str, str]:
        """The process environment: the add-on from `user_scripts`, the factory
        settings (an empty user config beside it, and an extension repository
        folder for 4.2+), nothing from build/."""
        user_scripts = pathlib.Path(user_scripts)
        config = user_scripts.parent / f"{user_scripts.name}-config"
        extensions = user_scripts.parent / f"{user_scripts.name}-extensions"
        for folder in (config, extensions):
            folder.mkdir(parents=True, exist_ok=True)
        env = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts), BLENDER_USER_CONFIG=str(config),
                   BLENDER_USER_EXTENSIONS=str(extensions))
        env[ENV_VAR] = self.to_json()
        env.pop("PYTHONPATH", None)
        return env

    def run(self, code: str, user_scripts: pathlib.Path, args: list[str] = (), blend=None, cwd=None,
            timeout: float = 300) -> subprocess.CompletedProcess:
        return subprocess.run(self.command(code, list(args), blend), env=self.environment(user_scripts),
                              cwd=cwd, timeout=timeout, capture_output=True, text=True)

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self))

    @staticmethod
    def from_json(text: str) -> "Blender":
        return Blender(**json.loads(text))


# Starting Debian's Blender in the background takes a few seconds; far longer means it hangs.
PROBE_SECONDS = 120


def debian_blender() -> Blender | None:
    """Debian's `blender` (3.4 on Debian 12, 4.x on 13), running the system Python."""
    path = shutil.which("blender")
    if not path:
        return None
    try:
        done = subprocess.run([path, "-b", "--factory-startup", "--python-expr",
                               "import sys; print('PYTHON=%d.%d' % sys.version_info[:2])"],
                              capture_output=True, text=True, timeout=PROBE_SECONDS)
    except subprocess.TimeoutExpired:
        raise SystemExit(f"{path} did not start within {PROBE_SECONDS} s (it starts in seconds on an idle "
                         f"machine: is this one overloaded?)") from None
    lines = [line for line in done.stdout.splitlines() if line.startswith("PYTHON=")]
    if not lines:
        raise SystemExit(f"{path} does not run: {done.stderr.strip()[-500:]}")
    return Blender("Debian's blender", lines[0].split("=", 1)[1], path, is_module=False)


def bpy_blender(version: str, python_version: str) -> Blender | None:
    """bpy `version` in its cached environment (made on first use), or None
    when this machine has no Python `python_version` to run it."""
    python = python_envs.find_python(python_version)
    if python is None:
        return None
    venv = cache_dir() / f"bpy-{version}-cp{python_version.replace('.', '')}"
    if not python_envs.venv_ready(venv):
        print(f"bpy {version}: first use on this machine, installing it into {venv}", flush=True)
    # py-c3d: the reader io_anim_c3d bundles, for the tests that import a file we wrote as it does.
    env_python = python_envs.ensure_venv(venv, python, (f"bpy=={version}", "pytest", "c3d"))
    return Blender(f"bpy {version}", python_version, str(env_python), is_module=True)


def release_python(version: str) -> str:
    """The Python a bpy release of BPY_RELEASES runs; SystemExit naming the releases for another."""
    for release, python in BPY_RELEASES:
        if release == version:
            return python
    raise SystemExit(f"bpy {version} is not one of {', '.join(r for r, _ in BPY_RELEASES)}")


def current() -> Blender:
    """The Blender this test process was started in (set by run_blender_tests.py)."""
    text = os.environ.get(ENV_VAR)
    if not text:
        raise RuntimeError(f"{ENV_VAR} is not set: run the tests through tests/blender/run_blender_tests.py")
    return Blender.from_json(text)
