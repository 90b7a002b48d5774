"""Runs the headless Blender tests on every Blender this machine can have:
Debian's `blender` (`blender -b`) and the bpy releases of blenders.BPY_RELEASES,
each in its own cached virtual environment. In each, pytest runs inside one
Blender process with the add-on installed from the zip built for that
Blender's Python (as a user would install it) into a temporary user-scripts
folder, enabled by conftest.

Usage: python tests/blender/run_blender_tests.py [--blender LABEL]... [pytest args...]
  --blender debian | 4.5.18 | 5.0.1 | ...   run only these (repeatable)

Prints one line per Blender, `Blender X.Y.Z: N passed, M failed`, and exits 1
when any test failed or a Blender that must be here is missing. A bpy release
whose Python this machine lacks is reported and left out.
The tests find the zip in $MOCAPLABEL_TEST_ZIP, a scratch folder in
$MOCAPLABEL_TEST_TMP and the Blender itself in $MOCAPLABEL_TEST_BLENDER.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import blenders  # noqa: E402
from stage_addon import ROOT, build_zip, install_zip  # noqa: E402

VERSION_EXPR = "import bpy; print('BLENDER_VERSION=' + '.'.join(map(str, bpy.app.version)))"


def wanted_blenders(only: list[str]) -> tuple[list[blenders.Blender], list[str]]:
    """The Blenders to test, and the reasons of those that cannot run here."""
    found, problems = [], []
    if not only or "debian" in only:
        debian = blenders.debian_blender()
        if debian is None:
            problems.append("Debian's blender is not installed (make deps installs it)")
        else:
            found.append(debian)
    versions = [v for v in only if v != "debian"] if only else [v for v, _ in blenders.BPY_RELEASES]
    for version in versions:
        python = blenders.release_python(version)
        blender = blenders.bpy_blender(version, python)
        if blender is not None:
            found.append(blender)
        elif python == blenders.python_envs.PROJECT_PYTHON:
            # The project's Python is on every machine of the project; newer ones may be missing.
            problems.append(f"bpy {version}: no Python {python} on this machine")
        else:
            print(f"bpy {version}: no Python {python} on this machine, left out")
    return found, problems


def blender_version(blender: blenders.Blender, user_scripts: pathlib.Path) -> str:
    done = blender.run(VERSION_EXPR, user_scripts, timeout=300)
    for line in done.stdout.splitlines():
        if line.startswith("BLENDER_VERSION="):
            return line.split("=", 1)[1]
    raise SystemExit(f"{blender.label} does not start: {(done.stderr or done.stdout).strip()[-800:]}")


def counts(junit: pathlib.Path) -> tuple[int, int]:
    """(passed, failed) from pytest's JUnit report; errors count as failures."""
    suite = ET.parse(junit).getroot()
    suite = suite if suite.tag == "testsuite" else suite.find("testsuite")
    total, failed = int(suite.get("tests", 0)), int(suite.get("failures", 0)) + int(suite.get("errors", 0))
    skipped = int(suite.get("skipped", 0))
    return total - failed - skipped, failed


def run_one(blender: blenders.Blender, pytest_args: list[str], zips: dict[str, pathlib.Path]) -> tuple[str, int, int]:
    """Runs the tier in one Blender; (version, passed, failed)."""
    with tempfile.TemporaryDirectory(prefix="mocaplabel-blender-") as tmp:
        tmp = pathlib.Path(tmp)
        if blender.python_version not in zips:
            zips[blender.python_version] = build_zip(blender.python_version, ROOT / "build" / "dist-test")
        zip_path = zips[blender.python_version]
        user_scripts = tmp / "scripts"
        install_zip(zip_path, user_scripts / "addons")
        version = blender_version(blender, user_scripts)
        junit = tmp / "junit.xml"
        args = ["-q", "-p", "no:cacheprovider", f"--junitxml={junit}", str(HERE), *pytest_args]
        code = f"import sys, pytest; sys.exit(pytest.main({args!r}))"
        env = blender.environment(user_scripts)
        env.update(MOCAPLABEL_TEST_TMP=str(tmp), MOCAPLABEL_TEST_ZIP=str(zip_path))
        started = time.monotonic()
        returncode = subprocess.call(blender.command(code), env=env, cwd=str(ROOT))
        seconds = time.monotonic() - started
        if not junit.is_file():  # Blender itself died: nothing was reported
            print(f"{blender.label} ended with exit code {returncode} before pytest reported")
            return version, 0, 1
        passed, failed = counts(junit)
        if returncode != 0 and failed == 0:
            failed = 1  # pytest's own error (a collection problem, a crash at exit)
        print(f"{blender.label}: {seconds:.0f} s")
        return version, passed, failed


def main(argv: list[str]) -> int:
    only, pytest_args = [], []
    it = iter(argv)
    for arg in it:
        if arg == "--blender":
            only.append(next(it, ""))
        else:
            pytest_args.append(arg)
    found, problems = wanted_blenders(only)
    zips: dict[str, pathlib.Path] = {}
    lines = []
    for blender in found:
        version, passed, failed = run_one(blender, pytest_args, zips)
        lines.append((f"Blender {version}: {passed} passed, {failed} failed", failed == 0 and passed > 0))
        print(lines[-1][0], flush=True)
    print()
    for line, _ in lines:
        print(line)
    for problem in problems:
        print(problem)
    return 0 if lines and all(ok for _, ok in lines) and not problems else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
