"""Checks, before anything imports the compiled module, that this copy of the
add-on was built for the running Blender: the same Python (major.minor, as the
compiled module's file name encodes it) and the same platform.

build_addon.py writes ``build_info.json`` next to this file. Without the check a
mismatch surfaces as an ImportError traceback about ``_core``; with it the user
reads which build they have and which one they need. No bpy here, so the
check runs (and is tested) anywhere.
"""

from __future__ import annotations

import json
import os
import pathlib
import platform
import sys
import sysconfig

BUILD_INFO = "build_info.json"


def platform_tag() -> str:
    """Blender's extension platform names: linux-x64, windows-x64, macos-arm64 ..."""
    system = {"linux": "linux", "darwin": "macos", "win32": "windows"}.get(sys.platform, sys.platform)
    machine = platform.machine().lower()
    arch = {"x86_64": "x64", "amd64": "x64", "aarch64": "arm64", "arm64": "arm64"}.get(machine, machine)
    return f"{system}-{arch}"


def python_tag() -> str:
    """cp311 for CPython 3.11: the part of the module's ABI that must match."""
    return f"cp{sys.version_info[0]}{sys.version_info[1]}"


def running_build() -> dict:
    """What this interpreter needs, in build_info.json's terms."""
    return {
        "python": f"{sys.version_info[0]}.{sys.version_info[1]}",
        "python_tag": python_tag(),
        "ext_suffix": sysconfig.get_config_var("EXT_SUFFIX") or "",
        "platform": platform_tag(),
    }


def read_build_info(folder: str | os.PathLike) -> dict | None:
    """The build info of an add-on folder; None when it has none (a source checkout)."""
    path = pathlib.Path(folder) / BUILD_INFO
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        return {"unreadable": f"{path}: {e}"}


def mismatch(info: dict | None, running: dict | None = None) -> str | None:
    """A sentence for the user when the build cannot load here, else None."""
    if info is None:
        return None
    if "unreadable" in info:
        return f"Mocap Labeler's build information is damaged ({info['unreadable']}); reinstall the add-on."
    running = running or running_build()
    problems = []
    if info.get("python") != running["python"]:
        problems.append(f"Python {info.get('python')} (this Blender runs Python {running['python']})")
    if info.get("platform") != running["platform"]:
        problems.append(f"{info.get('platform')} (this computer is {running['platform']})")
    if not problems:
        return None
    version = info.get("version", "?")
    return (
        f"This Mocap Labeler {version} was built for {' and '.join(problems)}. "
        f"Install the build made for {running['platform']} and Python {running['python']} "
        f"(file name ending in -{running['platform']}-{running['python_tag']}.zip)."
    )
