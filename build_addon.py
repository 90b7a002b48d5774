"""Builds the installable add-on zip.

    /usr/bin/python3 build_addon.py [--build-dir build] [--dist dist] [--no-build]

Runs the CMake build, stages addon/mocap_labeler with the built `mocaplabel`
package (compiled module included) inside it, writes bl_info's version (Blender
3.x-4.1), blender_manifest.toml (4.2+ extensions) and build_info.json (the
Python and platform the compiled module needs, checked by the add-on at load),
and zips it as dist/mocap_labeler-<version>-<platform>-<python tag>.zip with the
mocap_labeler/ folder at the top.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import pathlib
import re
import shutil
import subprocess
import sys
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent
ADDON_SOURCE = ROOT / "addon" / "mocap_labeler"
ADDON_ID = "mocap_labeler"
PYTHON = "/usr/bin/python3"  # the interpreter Debian's Blender runs; the module must match it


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


def cmake_build(build_dir: pathlib.Path, jobs: int) -> None:
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                    f"-DPython3_EXECUTABLE={PYTHON}"], check=True)
    subprocess.run(["cmake", "--build", str(build_dir), "-j", str(jobs)], check=True)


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


def stage(build_dir: pathlib.Path, stage_dir: pathlib.Path) -> tuple[pathlib.Path, dict]:
    """The add-on folder as it is installed; returns it and its build info."""
    package = build_dir / "python" / "mocaplabel"
    if not package.is_dir():
        raise SystemExit(f"{package} is missing: the build did not produce the Python package")
    target = stage_dir / ADDON_ID
    if target.exists():
        shutil.rmtree(target)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ADDON_SOURCE, target, ignore=ignore)
    shutil.copytree(package, target / "mocaplabel", ignore=ignore)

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


def build_zip(build_dir: pathlib.Path, dist: pathlib.Path, run_build: bool = True, jobs: int = 2) -> pathlib.Path:
    if run_build:
        cmake_build(build_dir, jobs)
    folder, info = stage(build_dir, build_dir / "addon_stage")
    zip_path = dist / f"{ADDON_ID}-{info['version']}-{info['platform']}-{info['python_tag']}.zip"
    zip_folder(folder, zip_path)
    return zip_path


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build-dir", default=str(ROOT / "build"))
    parser.add_argument("--dist", default=str(ROOT / "dist"))
    parser.add_argument("--no-build", action="store_true", help="package an existing build as it is")
    parser.add_argument("-j", "--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    zip_path = build_zip(pathlib.Path(args.build_dir).resolve(), pathlib.Path(args.dist).resolve(),
                         run_build=not args.no_build, jobs=args.jobs)
    print(zip_path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
