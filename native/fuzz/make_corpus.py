"""Writes the fuzzers' seed corpus with the project's own writers.

    .venv/bin/python native/fuzz/make_corpus.py

Small files only: a few frames, missing samples, odd names, many labels, and
C3D variants with the processor byte and the scale sign switched so the DEC,
MIPS and integer paths start covered.
"""

import os
import struct
import sys

import numpy as np

from mocaplabel import Capture
from mocaplabel.io import write_capture

HERE = os.path.dirname(os.path.abspath(__file__))


def capture(frames, columns, seed, units="mm", up="Z"):
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-2, 2, (frames, columns, 3)).astype(np.float32)
    pts[rng.random((frames, columns)) < 0.25] = np.nan
    res = np.where(np.isfinite(pts[..., 0]), rng.uniform(0, 1, (frames, columns)), -1).astype(np.float32)
    names = [f"M{k}" if k % 3 else f"*{k} odd name" for k in range(columns)]
    return Capture(pts, names, rate=100.0 + seed, first_frame=1 + seed, residuals=res, up_axis=up,
                   meta={"units": units})


def main():
    caps = {
        "tiny": capture(2, 1, 0),
        "small": capture(5, 4, 1, units="m", up="Y"),
        "gaps": capture(12, 6, 2),
        "wide": capture(2, 260, 3),
    }
    for kind in ("c3d", "trc"):
        os.makedirs(os.path.join(HERE, "corpus", kind), exist_ok=True)
    for name, cap in caps.items():
        for kind in ("c3d", "trc"):
            write_capture(os.path.join(HERE, "corpus", kind, f"{name}.{kind}"), cap)
    # Processor and number-format variants of one C3D.
    base = open(os.path.join(HERE, "corpus", "c3d", "small.c3d"), "rb").read()
    for proc in (85, 86):
        data = bytearray(base)
        data[512 + 3] = proc
        open(os.path.join(HERE, "corpus", "c3d", f"small_proc{proc}.c3d"), "wb").write(data)
    data = bytearray(base)
    data[12:16] = struct.pack("<f", 0.1)  # positive header scale: integer data
    open(os.path.join(HERE, "corpus", "c3d", "small_int_header.c3d"), "wb").write(data)
    print("corpus written", file=sys.stderr)


if __name__ == "__main__":
    main()
