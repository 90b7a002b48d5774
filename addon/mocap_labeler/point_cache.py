"""PC2 and MDD files as Blender's Mesh Cache modifier reads them, memory-mapped.

PC2: 32-byte little-endian header ('POINTCACHE2\\0', version, points, start
frame, sample rate, samples), then float32 xyz per point per sample.
MDD: big-endian: int32 samples, int32 points, float32 time per sample, then
float32 xyz per point per sample.
A point that is NaN (any coordinate) is absent at that sample.
"""

from __future__ import annotations

import os
import struct

import numpy as np

PC2_SIGNATURE = b"POINTCACHE2\0"
PC2_HEADER = struct.Struct("<12siiffi")


def read_pc2(path: str) -> np.ndarray:
    """(samples, points, 3) float32 view of a PC2 file (memory-mapped, read-only)."""
    size = _size(path)
    with open(path, "rb") as f:
        head = f.read(PC2_HEADER.size)
    if len(head) < PC2_HEADER.size or head[:12] != PC2_SIGNATURE:
        raise ValueError(f"{path} is not a PC2 point cache (bad signature)")
    _sig, _version, points, _start, _rate, samples = PC2_HEADER.unpack(head)
    if points < 0 or samples < 0 or size < PC2_HEADER.size + 12 * points * samples:
        raise ValueError(f"{path} is truncated: the header promises {samples} samples of {points} points")
    if points == 0 or samples == 0:
        return np.zeros((samples, points, 3), dtype=np.float32)
    data = np.memmap(path, dtype="<f4", mode="r", offset=PC2_HEADER.size, shape=(samples, points, 3))
    return data


def write_pc2(path: str, points: np.ndarray, start: float = 0.0, rate: float = 1.0) -> None:
    """Writes (samples, points, 3) float32 as PC2 (used by fixtures and tests)."""
    pts = np.ascontiguousarray(points, dtype="<f4")
    samples, count, _ = pts.shape
    with open(path, "wb") as f:
        f.write(PC2_HEADER.pack(PC2_SIGNATURE, 1, count, float(start), float(rate), samples))
        f.write(pts.tobytes())


def read_mdd(path: str) -> np.ndarray:
    """(samples, points, 3) float32 view of an MDD file (big-endian, memory-mapped)."""
    size = _size(path)
    with open(path, "rb") as f:
        head = f.read(8)
    if len(head) < 8:
        raise ValueError(f"{path} is not an MDD point cache (too short)")
    samples, points = struct.unpack(">ii", head)
    offset = 8 + 4 * samples
    if points <= 0 or samples <= 0 or size < offset + 12 * points * samples:
        raise ValueError(f"{path} is not a valid MDD point cache ({samples} samples of {points} points)")
    return np.memmap(path, dtype=">f4", mode="r", offset=offset, shape=(samples, points, 3))


def _size(path: str) -> int:
    try:
        return os.path.getsize(path)
    except OSError:
        raise ValueError(f"the point cache file {path} cannot be read") from None
