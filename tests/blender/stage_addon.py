"""Installs the add-on as a user would: builds the zip with build_addon.py
(from an existing build) and unzips it into an add-ons folder.

Used by the headless test runner and by the tests that launch Blender again
(batch command, fresh installs).
"""

from __future__ import annotations

import pathlib
import shutil
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
import build_addon  # noqa: E402


def build_zip(build_dir: pathlib.Path, dist: pathlib.Path) -> pathlib.Path:
    """The add-on zip of an existing build (no compiling here)."""
    if not (build_dir / "python" / "mocaplabel").is_dir():
        raise SystemExit(f"{build_dir}/python/mocaplabel is missing: run `make build` first")
    return build_addon.build_zip(build_dir, dist, run_build=False)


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


def stage_addon(addons_dir: pathlib.Path, build_dir: pathlib.Path) -> pathlib.Path:
    """Zip an existing build and unzip it into addons_dir (what run_blender_script.py uses)."""
    import tempfile

    with tempfile.TemporaryDirectory(prefix="mocaplabel-zip-") as tmp:
        return install_zip(build_zip(build_dir, pathlib.Path(tmp)), addons_dir)
