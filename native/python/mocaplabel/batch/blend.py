"""A labeled .blend of a take, made by the Blender add-on's own batch command on the worker
(docs/blender.md#batch-no-ui): Blender is MOCAPLABEL_BLENDER or `blender` on the PATH, and the
add-on is found the way Blender finds it (BLENDER_USER_SCRIPTS or the user's add-ons)."""

from __future__ import annotations

import os
import shutil
import subprocess

BATCH_EXPR = "import mocap_labeler.batch as b; b.main()"
TIMEOUT = 3600  # seconds a take's Blender run may take


def find_blender() -> str | None:
    return os.environ.get("MOCAPLABEL_BLENDER") or shutil.which("blender")


def write_blend(take, options) -> str:
    """The .blend's path beside the take's output, or why none was written when there is no Blender
    here. Raises RuntimeError with Blender's own reason when its run fails."""
    blender = find_blender()
    if blender is None:
        return "skipped: no Blender on this worker (set MOCAPLABEL_BLENDER or put blender on the PATH)"
    out = os.path.splitext(take.output)[0] + ".blend"
    args = ["label", take.path, "-o", out, "--template", options.template, "--method", options.method,
            "--seed", str(options.seed)]
    if options.markerset:
        args += ["--markerset", options.markerset]
    for key, value in options.params:
        args += ["--param", f"{key}={value}"]
    if take.corrections:
        args += ["--corrections", take.corrections]
    done = subprocess.run([blender, "-b", "--factory-startup", "--python-expr", BATCH_EXPR, "--", *args],
                          capture_output=True, text=True, timeout=TIMEOUT)
    if done.returncode != 0 or not os.path.isfile(out):
        reason = [line for line in done.stderr.splitlines() if "mocap_labeler:" in line] or done.stderr.splitlines()
        raise RuntimeError(f"Blender could not write {out}: {(reason or ['exit ' + str(done.returncode)])[-1]}")
    return out
