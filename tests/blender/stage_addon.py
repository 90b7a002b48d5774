"""Stages the add-on as Blender would see it after installation: the add-on
package with the built `mocaplabel` package (compiled module included) inside it.

Used by the headless test runner; build_addon.py produces the same tree as a zip.
"""

from __future__ import annotations

import pathlib
import shutil

ROOT = pathlib.Path(__file__).resolve().parents[2]


def stage_addon(addons_dir: pathlib.Path, build_dir: pathlib.Path) -> pathlib.Path:
    target = addons_dir / "mocap_labeler"
    if target.exists():
        shutil.rmtree(target)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "addon" / "mocap_labeler", target, ignore=ignore)
    package = build_dir / "python" / "mocaplabel"
    if not package.is_dir():
        raise SystemExit(f"{package} is missing: run `make build` first")
    shutil.copytree(package, target / "mocaplabel", ignore=ignore)
    return target
