"""Builds the installable add-on zip for one Python version.

    python3 build_addon.py [--python 3.11]... [--dist dist] [--no-build]

Blender loads the compiled module only when it was built for Blender's own
Python: 3.11 for Blender 4.2-5.0 and Debian 12's 3.4, 3.13 for Blender 5.1+
and Debian 13's. This builds the project for that version (in .venv, or in
build/venv-cpXY; see tools/python_envs.py), stages addon/mocap_labeler with the
installed `mocaplabel` package (compiled module included) inside it, writes
bl_info's version (Blender 3.x-4.1), blender_manifest.toml (4.2+ extensions)
and build_info.json (the Python and platform the compiled module needs,
checked by the add-on at load), and zips it as
dist/mocap_labeler-<version>-<platform>-<python tag>.zip with the
mocap_labeler/ folder at the top.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import pathlib
import re
import shutil
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT / "tools"))
import python_envs  # noqa: E402

ADDON_SOURCE = ROOT / "addon" / "mocap_labeler"
ADDON_ID = "mocap_labeler"
BLENDER_PYTHONS = ("3.11", "3.13")  # Blender 4.2-5.0 and Debian 12's 3.4; Blender 5.1+ and Debian 13's 4.x


def load_build_check():
    """The add-on's own build_check (no bpy), so build and check agree on names."""
    spec = importlib.util.spec_from_file_location("build_check", ADDON_SOURCE / "build_check.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def project_version() -> str:
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    match = re.search(r"project\(\s*mocaplabel\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise SystemExit("CMakeLists.txt does not state the project VERSION")
    return match.group(1)


def module_python(package: pathlib.Path) -> tuple[str, str, str]:
    """(python "3.11", tag "cp311", suffix) of the compiled module in the package."""
    found = sorted(package.glob("_core.*"))
    found = [p for p in found if p.suffix in (".so", ".pyd")]
    if len(found) != 1:
        raise SystemExit(f"expected one compiled _core module in {package}, found {[p.name for p in found]}")
    suffix = found[0].name[len("_core"):]
    match = re.match(r"\.cp(?:ython-)?(\d)(\d+)", suffix)
    if not match:
        raise SystemExit(f"cannot tell the Python version of {found[0].name}")
    major, minor = match.groups()
    return f"{major}.{minor}", f"cp{major}{minor}", suffix


def manifest(version: str, platform: str) -> str:
    """blender_manifest.toml of the 4.2+ extension platform (schema 1.0.0)."""
    return "\n".join([
        'schema_version = "1.0.0"',
        "",
        f'id = "{ADDON_ID}"',
        f'version = "{version}"',
        'name = "Mocap Labeler"',
        # At most 64 characters, no closing punctuation (the extension platform's rules).
        'tagline = "Label optical mocap markers and fit a skeleton to them"',
        'maintainer = "Mocap Labeler developers"',
        'type = "add-on"',
        'tags = ["Animation", "Import-Export"]',
        'blender_version_min = "4.2.0"',
        'license = ["SPDX:GPL-3.0-or-later"]',
        f'platforms = ["{platform}"]',
        "",
        "[permissions]",
        'files = "Import and export motion-capture files"',
        "",
    ])


def set_bl_info_version(init_py: pathlib.Path, version: str) -> None:
    numbers = ", ".join(str(int(n)) for n in version.split("."))
    text = init_py.read_text(encoding="utf-8")
    text, count = re.subn(r'("version":\s*)\([^)]*\)', rf"\g<1>({numbers})", text, count=1)
    if count != 1:
        raise SystemExit(f"{init_py} has no bl_info version to set")
    init_py.write_text(text, encoding="utf-8")


def stage(package: pathlib.Path, stage_dir: pathlib.Path) -> tuple[pathlib.Path, dict]:
    """The add-on folder as it is installed, around the built `mocaplabel`
    package folder; returns it and its build info."""
    target = stage_dir / ADDON_ID
    if target.exists():
        shutil.rmtree(target)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ADDON_SOURCE, target, ignore=ignore)
    shutil.copytree(package, target / "mocaplabel", ignore=ignore)
    # The documentation travels with the add-on (Preferences > Documentation opens it).
    (target / "docs").mkdir()
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        shutil.copy2(doc, target / "docs" / doc.name)

    version = project_version()
    python, tag, suffix = module_python(target / "mocaplabel")
    platform = load_build_check().platform_tag()
    info = {"version": version, "python": python, "python_tag": tag, "ext_suffix": suffix,
            "platform": platform}
    (target / "build_info.json").write_text(json.dumps(info, indent=2) + "\n", encoding="utf-8")
    (target / "blender_manifest.toml").write_text(manifest(version, platform), encoding="utf-8")
    set_bl_info_version(target / "__init__.py", version)
    return target, info


def zip_folder(folder: pathlib.Path, zip_path: pathlib.Path) -> None:
    """Zips folder so that its own name is the zip's only top-level entry."""
    zip_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = zip_path.with_suffix(".zip.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for path in sorted(folder.rglob("*")):
            if path.is_file():
                z.write(path, pathlib.Path(folder.name) / path.relative_to(folder))
    tmp.replace(zip_path)


def build_zip(python_version: str, dist: pathlib.Path, run_build: bool = True) -> pathlib.Path:
    """The add-on zip for Blenders running Python `python_version` ('3.11')."""
    python = python_envs.project_env(python_version, build=run_build)
    tag = f"cp{python_version.replace('.', '')}"
    folder, info = stage(python_envs.installed_package(python), ROOT / "build" / f"addon-stage-{tag}")
    zip_path = dist / f"{ADDON_ID}-{info['version']}-{info['platform']}-{info['python_tag']}.zip"
    zip_folder(folder, zip_path)
    return zip_path


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--python", action="append", help="the Python version of the Blenders to build for "
                        f"(repeatable; default: each of {', '.join(BLENDER_PYTHONS)} this machine has)")
    parser.add_argument("--dist", default=str(ROOT / "dist"))
    parser.add_argument("--no-build", action="store_true", help="package an existing build as it is")
    args = parser.parse_args(argv)
    versions = args.python or [v for v in BLENDER_PYTHONS if python_envs.find_python(v)]
    for version in versions:
        print(build_zip(version, pathlib.Path(args.dist).resolve(), run_build=not args.no_build))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
