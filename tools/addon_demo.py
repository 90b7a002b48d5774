"""The add-on half of `make demo`: labels the embedded synthetic sample through
the documented batch command, into build/demo/labeled.blend.

    .venv/bin/python tools/addon_demo.py

Writes the unlabeled take (C3D) and its template (marker-set JSON with rest
positions) from mocaplabel.synthetic, installs the add-on zip into
build/demo/scripts/addons (as a user unzips it), then runs the documented batch command

    blender -b --factory-startup --python-expr "import mocap_labeler.batch as b; b.main()" -- \\
        label take.c3d -o labeled.blend --template template.json --export labeled.c3d
"""

from __future__ import annotations

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "blender"))
import blenders  # noqa: E402
from stage_addon import build_zip, install_zip  # noqa: E402


def write_sample(folder: pathlib.Path):
    """The synthetic walk as a raw unlabeled capture (gaps, shuffled fragments);
    returns the file paths and the truth (markers in set order, NaN in gaps)."""
    from mocaplabel import io, scenarios, synthetic

    take = synthetic.make_take("full", frames=300, rate=60.0, seed=0)
    truth = scenarios.random_gaps(take.truth, share=0.03, rng=1)
    raw = scenarios.make_raw(truth, rng=2)
    take_path, template_path = folder / "take.c3d", folder / "template.json"
    io.write_capture(str(take_path), raw.as_capture(take.rate, rng=3))
    synthetic.write_markerset_json(str(template_path), "full")
    return take_path, template_path, truth


def accuracy(export: pathlib.Path, truth) -> str:
    """How many of the truth's samples the exported labeled markers hold in the
    right column (to the C3D's precision), and how many written samples are wrong."""
    import numpy as np
    from mocaplabel import io

    labeled = io.read_capture(str(export))
    seen_truth = np.isfinite(truth).all(axis=2)
    seen = labeled.present()
    close = np.zeros_like(seen)
    both = seen & seen_truth
    close[both] = np.linalg.norm(labeled.points[both] - truth[both], axis=1) < 1e-3
    right = close.sum() / max(seen_truth.sum(), 1)
    wrong = (seen & ~close).sum() / max(seen.sum(), 1)
    return f"labels right for {100 * right:.1f} % of the marker samples; {100 * wrong:.1f} % of written samples wrong"


def main(argv: list[str]) -> int:
    blender = blenders.debian_blender()
    if blender is None:
        print("blender is not installed (make deps installs it)", file=sys.stderr)
        return 1
    demo = ROOT / "build" / "demo"
    demo.mkdir(parents=True, exist_ok=True)
    take_path, template_path, truth = write_sample(demo)
    user_scripts = demo / "scripts"
    install_zip(build_zip(blender.python_version, demo / "dist"), user_scripts / "addons")
    out, export = demo / "labeled.blend", demo / "labeled.c3d"
    done = blender.run(blenders.BATCH_EXPR, user_scripts, args=["label", str(take_path), "-o", str(out), "--template",
                                                       str(template_path), "--export", str(export)])
    for line in done.stdout.splitlines():
        if line.startswith("mocap_labeler:"):
            print(line)
    if done.returncode != 0:
        print(done.stderr, file=sys.stderr, end="")
        return done.returncode
    print(f"Add-on batch run: {accuracy(export, truth)}")
    print(f"Labeled scene: {out}  (open it with: blender {out})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
