"""Read and write speed of every format on the shared captures (skips when absent).

    .venv/bin/python bench/io_speed.py
"""

import os
import pathlib
import sys
import tempfile
import time

from mocaplabel.io import read_capture, write_capture

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = pathlib.Path(os.environ.get("MOCAPLABEL_SHARED_DATA", ROOT.parent / "shared" / "data"))


def best_of(n, fn):
    best = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    if not DATA.is_dir():
        print(f"no shared data at {DATA}: nothing to measure")
        return 0
    files = sorted(DATA.glob("*/*.c3d")) + sorted(DATA.glob("*/*.trc"))
    formats = ("c3d", "trc", "pc2", "exr")
    print(f"{'file':58} {'samples':>8} {'read ms':>8} " + " ".join(f"{'w ' + e:>7} {'r ' + e:>7}" for e in formats))
    with tempfile.TemporaryDirectory() as tmp:
        for path in files:
            cap = read_capture(path)
            read_ms = 1000 * best_of(3, lambda: read_capture(path))
            row = f"{path.name[:58]:58} {cap.frames * cap.columns:8d} {read_ms:8.2f}"
            for ext in ("c3d", "trc", "pc2", "exr"):
                out = os.path.join(tmp, "out." + ext)
                w = best_of(3, lambda: write_capture(out, cap))
                r = best_of(3, lambda: read_capture(out, rate=cap.rate))
                row += f" {1000 * w:7.2f} {1000 * r:7.2f}"
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
