"""Interpreters and virtual environments the build and the Blender tests use.

The compiled module must match the Python of the Blender that loads it, so
the project is built once per Python version a Blender needs (3.11 for
Debian 12's Blender and bpy 4.5/5.0, 3.13 for Debian 13's Blender and newer
bpy). An interpreter of that version is looked for on PATH, in /usr/bin and
under pyenv; a virtual environment of it is made once and reused.
No bpy here: this runs outside Blender.
"""

from __future__ import annotations

import glob
import os
import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
PROJECT_VENV = ROOT / ".venv"  # the one `make build` makes: the user's CLI and the Python tests
PROJECT_PYTHON = "3.11"  # the Python of .venv: Blender 4.2-5.0's, and Debian 12's
NATIVE_BUILD = ROOT / "build" / "native"  # .venv's CMake build, with the C++ unit tests
BUILD_REQUIREMENTS = ("scikit-build-core>=0.10", "pybind11>=2.13")


def version_of(python: str | os.PathLike) -> str | None:
    """'3.11' for a working interpreter, None when it does not run (a pyenv shim
    of a version that is not selected exits 127)."""
    try:
        done = subprocess.run([str(python), "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                              capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def find_python(version: str) -> str | None:
    """An interpreter of `version` ('3.13') that can make virtual environments, or None."""
    pyenv_root = os.environ.get("PYENV_ROOT", os.path.expanduser("~/.pyenv"))
    candidates = [shutil.which(f"python{version}"), f"/usr/bin/python{version}"]
    candidates += sorted(glob.glob(f"{pyenv_root}/versions/{version}.*/bin/python{version}"), reverse=True)
    for candidate in candidates:
        if candidate and os.access(candidate, os.X_OK) and version_of(candidate) == version:
            done = subprocess.run([candidate, "-c", "import venv, ensurepip"], capture_output=True)
            if done.returncode == 0:
                return candidate
    return None


def venv_python(venv: pathlib.Path) -> pathlib.Path:
    return venv / "bin" / "python"


READY_MARKER = ".mocaplabel-ready"


def venv_ready(venv: pathlib.Path) -> bool:
    """Whether `venv` was made to the end (its marker file is written last)."""
    return (venv / READY_MARKER).is_file() and venv_python(venv).exists()


def ensure_venv(venv: pathlib.Path, python: str, requirements: tuple[str, ...] = ()) -> pathlib.Path:
    """The interpreter of `venv`, made from `python` with `requirements` installed
    on first use. A venv is only taken as made once its marker file exists, so a
    run cut off half-way is redone, not trusted."""
    marker = venv / READY_MARKER
    wanted = "\n".join(requirements)
    if marker.is_file() and marker.read_text() == wanted and venv_python(venv).exists():
        return venv_python(venv)
    if venv.exists():
        shutil.rmtree(venv)
    venv.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run([python, "-m", "venv", str(venv)], check=True)
    if requirements:
        pip_install(venv_python(venv), list(requirements))
    marker.write_text(wanted)
    return venv_python(venv)


def pip_install(python: pathlib.Path, args: list[str]) -> None:
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check", *args], check=True)


def install_project(python: pathlib.Path, extras: str = "", cmake_defines: dict[str, str] | None = None,
                    build_dir: pathlib.Path | None = None) -> None:
    """Builds the project for `python` and installs it into its environment.

    No build isolation: the build tools are in the environment already, and the
    CMake build folder (build/<wheel tag> unless `build_dir`) is kept, so a
    rebuild is incremental."""
    pip_install(python, list(BUILD_REQUIREMENTS))
    settings = [f"-Ccmake.define.{key}={value}" for key, value in (cmake_defines or {}).items()]
    if build_dir is not None:
        settings.append(f"-Cbuild-dir={build_dir}")
    env = dict(os.environ)
    env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check",
                    "--no-build-isolation", *settings, f"{ROOT}{extras}"], check=True, env=env, cwd=ROOT)


def project_env(version: str, build: bool = True) -> pathlib.Path:
    """The interpreter of an environment holding the project built for Python
    `version`: the project's .venv when it is of that version (`make build`
    builds it), else build/venv-cpXY, made and (with `build`) built here.
    SystemExit when there is no such environment and none can be made."""
    if venv_python(PROJECT_VENV).exists() and version_of(venv_python(PROJECT_VENV)) == version:
        return venv_python(PROJECT_VENV)
    venv = ROOT / "build" / f"venv-cp{version.replace('.', '')}"
    if not build:
        if not venv_python(venv).exists():
            raise SystemExit(f"the project is not built for Python {version}: run build_addon.py --python {version}")
        return venv_python(venv)
    python = find_python(version)
    if python is None:
        raise SystemExit(f"no Python {version} with venv on this machine to build the module for")
    env_python = ensure_venv(venv, python)
    install_project(env_python)
    return env_python


def installed_package(python: pathlib.Path) -> pathlib.Path:
    """The folder of the `mocaplabel` package installed in `python`'s environment."""
    done = subprocess.run([str(python), "-c", "import mocaplabel, os; print(os.path.dirname(mocaplabel.__file__))"],
                          capture_output=True, text=True, cwd="/")
    if done.returncode != 0:
        raise SystemExit(f"mocaplabel is not installed for {python}: run `make build` ({done.stderr.strip()})")
    return pathlib.Path(done.stdout.strip())


def build_project_venv() -> None:
    """What `make build` does: .venv on Python 3.11 with the project and its
    test extras installed, the C++ unit tests built beside it in build/native."""
    python = find_python(PROJECT_PYTHON)
    if python is None:
        raise SystemExit(f"Python {PROJECT_PYTHON} with venv is needed (pyenv or Debian's python{PROJECT_PYTHON})")
    env_python = ensure_venv(PROJECT_VENV, python)
    install_project(env_python, "[test,batch]", {"MOCAPLABEL_BUILD_TESTS": "ON"}, build_dir=NATIVE_BUILD)


if __name__ == "__main__":
    if sys.argv[1:] == ["build"]:
        build_project_venv()
    elif len(sys.argv) == 3 and sys.argv[1] == "find":
        print(find_python(sys.argv[2]) or "")
    else:
        raise SystemExit("usage: python_envs.py build | find 3.X")
