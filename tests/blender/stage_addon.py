"""Installs the add-on as a user would: builds the zip with build_addon.py
(for the Python of the Blender that will load it) and unzips it into an
add-ons folder.

Used by the headless test runner and by the tests that launch Blender again
(batch command, fresh installs).
"""

from __future__ import annotations

import pathlib
import shutil
import sys
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
import build_addon  # noqa: E402


def build_zip(python_version: str, dist: pathlib.Path) -> pathlib.Path:
    """The add-on zip for Blenders running Python `python_version`; the
    project's .venv is used as `make build` left it, another Python's build
    environment is brought up to date first."""
    return build_addon.build_zip(python_version, dist)


def install_zip(zip_path: pathlib.Path, addons_dir: pathlib.Path) -> pathlib.Path:
    """Unzips the add-on into addons_dir (replacing an older copy)."""
    target = addons_dir / "mocap_labeler"
    if target.exists():
        shutil.rmtree(target)
    addons_dir.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(zip_path) as z:
        z.extractall(addons_dir)
    if not (target / "__init__.py").is_file():
        raise SystemExit(f"{zip_path} does not hold a mocap_labeler/ folder at its top")
    return target


def stage_addon(addons_dir: pathlib.Path, python_version: str) -> pathlib.Path:
    """Zip the build for `python_version` and unzip it into addons_dir."""
    with tempfile.TemporaryDirectory(prefix="mocaplabel-zip-") as tmp:
        return install_zip(build_zip(python_version, pathlib.Path(tmp)), addons_dir)
