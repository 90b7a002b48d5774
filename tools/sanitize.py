"""The checks of `make sanitize`, on a build made with CMake's MOCAPLABEL_SANITIZE=ON
(AddressSanitizer and UndefinedBehaviorSanitizer, no recovery, index checks on):

1. ctest: the C++ tests (LeakSanitizer on as well);
2. the Python tests against the sanitized module, ASan's runtime preloaded into
   the uninstrumented Python;
3. the command line over raw takes made from every labeled take in ../shared/data
   (gaps, ghosts, fragments cut inside visible runs, takes of 500+ frames), each
   in a fresh process of BUILD/bin/mocaplabel.

Any sanitizer report fails the run: the runtimes exit with status 86, and stderr
is searched for a report too. Also writes BUILD/bin/mocaplabel, the CLI under
the sanitizers (for anyone to run on a take of theirs).

Usage: .venv/bin/python tools/sanitize.py BUILD_DIR
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" / "data"
REPORT_EXIT = 86
REPORT_MARKS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "index check failed")
# Python allocates for the life of the process: leak checks only where the program is ours.
ASAN_OPTIONS = f"exitcode={REPORT_EXIT}:detect_leaks=0:strict_string_checks=1:detect_stack_use_after_return=1"
UBSAN_OPTIONS = f"exitcode={REPORT_EXIT}:halt_on_error=1:print_stacktrace=1"


def compiler_library(name: str) -> str:
    path = subprocess.run([os.environ.get("CXX", "g++"), f"-print-file-name={name}"], capture_output=True,
                          text=True, check=True).stdout.strip()
    if not os.path.isfile(path):
        raise SystemExit(f"the compiler's {name} is missing ({path})")
    return os.path.realpath(path)


def preload() -> str:
    """The ASan runtime, which must come first in an uninstrumented Python, and the C++
    runtime beside it: ASan resolves the real __cxa_throw at start-up, before Python would
    load libstdc++ with the module, and without it the first C++ exception stops the process."""
    return f"{compiler_library('libasan.so')} {compiler_library('libstdc++.so')}"


def python_environment(build: pathlib.Path) -> dict[str, str]:
    """The environment in which Python imports the sanitized module."""
    return dict(os.environ, LD_PRELOAD=preload(), ASAN_OPTIONS=ASAN_OPTIONS, UBSAN_OPTIONS=UBSAN_OPTIONS,
                PYTHONPATH=str(build / "python"))


def write_launcher(build: pathlib.Path) -> pathlib.Path:
    """BUILD/bin/mocaplabel: the command line on the sanitized module; exit status 86 on a report."""
    env = python_environment(build)
    launcher = build / "bin" / "mocaplabel"
    launcher.parent.mkdir(parents=True, exist_ok=True)
    lines = ["#!/bin/sh",
             "# mocaplabel under AddressSanitizer and UndefinedBehaviorSanitizer (written by tools/sanitize.py);",
             f"# a sanitizer report ends it with exit status {REPORT_EXIT}.",
             *(f"export {key}='{env[key]}'" for key in ("LD_PRELOAD", "ASAN_OPTIONS", "UBSAN_OPTIONS", "PYTHONPATH")),
             f"exec '{sys.executable}' -m mocaplabel \"$@\"", ""]
    launcher.write_text("\n".join(lines))
    launcher.chmod(0o755)
    return launcher


def reported(done: subprocess.CompletedProcess) -> bool:
    return done.returncode == REPORT_EXIT or any(mark in (done.stderr or "") for mark in REPORT_MARKS)


def run_ctest(build: pathlib.Path) -> bool:
    env = dict(os.environ, ASAN_OPTIONS=ASAN_OPTIONS.replace("detect_leaks=0", "detect_leaks=1"),
               UBSAN_OPTIONS=UBSAN_OPTIONS)
    return subprocess.call(["ctest", "--output-on-failure", "--no-tests=error", "-j", "2"], cwd=build, env=env) == 0


def run_pytest(build: pathlib.Path) -> bool:
    # Not the tests that read our files with ezc3d: its own extension frees with free() what it
    # allocated with new[], which the preloaded ASan runtime reports as theirs, not ours. Not the
    # Dask batch either: its scheduler and workers are other processes (the labeling they run is
    # the same native code the other tests cover here).
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-k", "not ezc3d",
           "--ignore", str(ROOT / "tests" / "python" / "test_batch.py"), str(ROOT / "tests" / "python")]
    return subprocess.call(cmd, cwd=ROOT, env=python_environment(build)) == 0


def raw_cases(folder: pathlib.Path) -> list[tuple[str, pathlib.Path, list[str]]]:
    """(name, raw take file, template arguments) for every labeled take in ../shared/data,
    two draws each of gaps, ghosts and cut fragments; the walk also tiled to 600 frames."""
    from mocaplabel import io, load_markerset, scenarios

    opensim, c3d, sets = SHARED / "opensim", SHARED / "c3d_samples", ROOT / "bench" / "markersets"
    full_body = opensim / "full_body_41.markerset.json"
    takes = [  # (name, take, template file, marker set, tiles)
        ("walk1", opensim / "subject01_walk1.trc", opensim / "subject01_static.trc", full_body, 1),
        ("walk1 other subject", opensim / "subject01_walk1.trc", opensim / "subject02_static.trc", full_body, 1),
        ("walk1 x4", opensim / "subject01_walk1.trc", opensim / "subject01_static.trc", full_body, 4),
        ("running", opensim / "subject02_running.trc", opensim / "subject02_static.trc", full_body, 1),
        ("running other subject", opensim / "subject02_running.trc", opensim / "subject01_static.trc", full_body, 1),
        ("ist gait", c3d / "sample00_Innovative_Sports_Training_Gait_with_EMG.c3d",
         c3d / "sample00_Innovative_Sports_Training_Static_Pose.c3d", sets / "ist_lower_body_24.markerset.json", 1),
        ("cgm24 walk", c3d / "sample00_Vicon_Motion_Systems_pyCGM2_lower_limb_CGM24_Walking01.c3d", None,
         sets / "cgm24_lower_limb_28.markerset.json", 1),
        ("eb015 gait", c3d / "sample01_Eb015pr.c3d", None, sets / "eb015_clusters_26.markerset.json", 1),
        ("mac walk1", c3d / "sample00_Motion_Analysis_Corporation_Walk1.c3d", None,
         sets / "mac_full_body_25.markerset.json", 1),
        ("mac jump2", c3d / "sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d", None,
         sets / "mac_full_body_29.markerset.json", 1),
    ]
    cases = []
    for name, take, template, markerset_path, tiles in takes:
        if not take.is_file():
            continue
        capture = io.read_capture(str(take))
        markerset = load_markerset(str(markerset_path))
        truth = np.tile(scenarios.truth_from_capture(capture, markerset), (tiles, 1, 1))
        template_args = ["--template", str(template or take), "--markerset", str(markerset_path)]
        for draw in (1, 2):
            rng = np.random.default_rng(draw)
            damaged = scenarios.random_gaps(truth, share=0.05, rng=rng)
            raw = scenarios.cut_fragments(scenarios.make_raw(damaged, rng, ghosts=3.0), cuts=20, rng=rng)
            # The second draw as TRC where the take is Y-up: a TRC says nothing of its up axis and
            # is read Y-up, as OpenSim writes it.
            ext = "trc" if draw == 2 and capture.up_axis == "Y" else "c3d"
            path = folder / f"{name.replace(' ', '_')}-{draw}.{ext}"
            io.write_capture(str(path), raw.as_capture(capture.rate, up_axis=capture.up_axis, rng=rng))
            cases.append((f"{name} draw {draw} ({raw.frames} frames, {raw.n_fragments} fragments)", path,
                          template_args))
    return cases


def run_cli(launcher: pathlib.Path, build: pathlib.Path) -> bool:
    if not SHARED.is_dir():
        print(f"no shared data at {SHARED}: the CLI cases are skipped")
        return True
    folder = build / "raw-cases"
    folder.mkdir(exist_ok=True)
    ok = True
    for name, path, template_args in raw_cases(folder):
        started = time.monotonic()
        done = subprocess.run([str(launcher), "label", str(path), "-o", str(path.with_suffix(".labeled" + path.suffix)),
                               *template_args], capture_output=True, text=True, timeout=600)
        seconds = time.monotonic() - started
        summary = (done.stdout.strip().splitlines() or [""])[-1]
        if reported(done) or done.returncode != 0:
            ok = False
            print(f"FAILED {name}: exit {done.returncode} after {seconds:.1f} s\n{done.stderr[-4000:]}")
        else:
            print(f"ok     {name}: {summary} ({seconds:.1f} s)")
    return ok


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    build = pathlib.Path(argv[0]).resolve()
    launcher = write_launcher(build)
    results = {"ctest": run_ctest(build), "pytest": run_pytest(build), "cli": run_cli(launcher, build)}
    for stage, ok in results.items():
        print(f"sanitize {stage}: {'passed' if ok else 'FAILED'}")
    return 0 if all(results.values()) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
