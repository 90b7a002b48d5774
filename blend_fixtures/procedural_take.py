"""A small procedural walking figure for the Blender fixtures (bpy-free, numpy).

Stands in for `mocaplabel.synthetic` until that lands: 13 segments, 34 markers
rigidly attached (fixed offsets in their segment's frame), metres, Z up,
facing +Y (the figure's right is +X). Everything is a closed-form function of
time, so the fixtures can be regenerated exactly.
"""

from __future__ import annotations

import numpy as np

# segment: (parent, joint (rest, world), tail (rest, world)) -- joint = bone head
SEGMENTS = {
    "pelvis": (None, (0.0, 0.0, 0.95), (0.0, 0.0, 1.05)),
    "thigh_r": ("pelvis", (0.09, 0.0, 0.92), (0.09, 0.0, 0.50)),
    "shank_r": ("thigh_r", (0.09, 0.0, 0.50), (0.09, 0.0, 0.08)),
    "foot_r": ("shank_r", (0.09, 0.0, 0.08), (0.09, 0.16, 0.02)),
    "thigh_l": ("pelvis", (-0.09, 0.0, 0.92), (-0.09, 0.0, 0.50)),
    "shank_l": ("thigh_l", (-0.09, 0.0, 0.50), (-0.09, 0.0, 0.08)),
    "foot_l": ("shank_l", (-0.09, 0.0, 0.08), (-0.09, 0.16, 0.02)),
    "torso": ("pelvis", (0.0, 0.0, 1.05), (0.0, 0.0, 1.45)),
    "head": ("torso", (0.0, 0.0, 1.50), (0.0, 0.0, 1.72)),
    "upperarm_r": ("torso", (0.18, 0.0, 1.42), (0.46, 0.0, 1.42)),
    "forearm_r": ("upperarm_r", (0.46, 0.0, 1.42), (0.72, 0.0, 1.42)),
    "upperarm_l": ("torso", (-0.18, 0.0, 1.42), (-0.46, 0.0, 1.42)),
    "forearm_l": ("upperarm_l", (-0.46, 0.0, 1.42), (-0.72, 0.0, 1.42)),
}

# marker: (segment, rest position, world) -- deliberately not mirror-symmetric
MARKERS = {
    "RASI": ("pelvis", (0.12, 0.08, 1.00)),
    "LASI": ("pelvis", (-0.12, 0.08, 1.00)),
    "SACR": ("pelvis", (0.00, -0.10, 1.02)),
    "RTHI": ("thigh_r", (0.14, 0.02, 0.72)),
    "RTHF": ("thigh_r", (0.10, 0.07, 0.62)),
    "LTHI": ("thigh_l", (-0.14, 0.00, 0.76)),
    "LTHF": ("thigh_l", (-0.10, 0.07, 0.66)),
    "RKNE": ("shank_r", (0.14, 0.00, 0.50)),
    "RTIB": ("shank_r", (0.13, 0.03, 0.30)),
    "LKNE": ("shank_l", (-0.14, 0.00, 0.50)),
    "LTIB": ("shank_l", (-0.13, 0.03, 0.26)),
    "RANK": ("foot_r", (0.13, 0.00, 0.08)),
    "RHEE": ("foot_r", (0.09, -0.06, 0.05)),
    "RTOE": ("foot_r", (0.09, 0.15, 0.03)),
    "LANK": ("foot_l", (-0.13, 0.00, 0.08)),
    "LHEE": ("foot_l", (-0.09, -0.06, 0.05)),
    "LTOE": ("foot_l", (-0.10, 0.14, 0.03)),
    "C7": ("torso", (0.00, -0.08, 1.46)),
    "STRN": ("torso", (0.00, 0.10, 1.25)),
    "CLAV": ("torso", (0.00, 0.07, 1.40)),
    "RBAK": ("torso", (0.08, -0.10, 1.28)),
    "RFHD": ("head", (0.06, 0.09, 1.66)),
    "LFHD": ("head", (-0.06, 0.09, 1.66)),
    "RBHD": ("head", (0.06, -0.08, 1.64)),
    "RSHO": ("upperarm_r", (0.19, 0.00, 1.46)),
    "RUPA": ("upperarm_r", (0.32, -0.04, 1.44)),
    "LSHO": ("upperarm_l", (-0.19, 0.00, 1.46)),
    "LUPA": ("upperarm_l", (-0.30, -0.04, 1.45)),
    "RELB": ("forearm_r", (0.46, -0.03, 1.42)),
    "RWRA": ("forearm_r", (0.72, 0.02, 1.43)),
    "RWRB": ("forearm_r", (0.72, -0.03, 1.40)),
    "LELB": ("forearm_l", (-0.46, -0.03, 1.42)),
    "LWRA": ("forearm_l", (-0.72, 0.02, 1.43)),
    "LWRB": ("forearm_l", (-0.70, -0.03, 1.40)),
}

SEGMENT_NAMES = list(SEGMENTS)
MARKER_NAMES = list(MARKERS)


def markerset_dict() -> dict:
    """The marker set in the project's JSON form, with rest positions."""
    return {
        "name": "fixture-figure",
        "segments": {s: p for s, (p, _, _) in SEGMENTS.items()},
        "markers": {m: s for m, (s, _) in MARKERS.items()},
        "rest_positions": {m: list(p) for m, (_, p) in MARKERS.items()},
    }


def rest_positions() -> np.ndarray:
    return np.array([p for _, p in MARKERS.values()], dtype=np.float64)


def _rot(axis: str, angle: np.ndarray) -> np.ndarray:
    """(F,3,3) rotations about a world axis."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(angle), np.zeros_like(angle)
    if axis == "X":
        rows = [[one, zero, zero], [zero, c, -s], [zero, s, c]]
    elif axis == "Y":
        rows = [[c, zero, s], [zero, one, zero], [-s, zero, c]]
    else:
        rows = [[c, -s, zero], [s, c, zero], [zero, zero, one]]
    return np.moveaxis(np.array(rows), [0, 1], [-2, -1])


def _local_rotation(segment: str, t: np.ndarray) -> np.ndarray:
    w = 2 * np.pi * 1.1
    side = 1.0 if segment.endswith("_r") else -1.0
    if segment.startswith("thigh"):
        return _rot("X", side * 0.45 * np.sin(w * t))
    if segment.startswith("shank"):
        return _rot("X", -(0.35 + 0.3 * np.sin(w * t + side)))
    if segment.startswith("foot"):
        return _rot("X", 0.2 * np.sin(w * t + 0.5 * side))
    if segment == "torso":
        return _rot("Z", 0.1 * np.sin(w * t)) @ _rot("X", 0.05 * np.sin(2 * w * t))
    if segment == "head":
        return _rot("Z", 0.25 * np.sin(0.5 * w * t))
    if segment.startswith("upperarm"):
        return _rot("X", -side * 0.3 * np.sin(w * t)) @ _rot("Y", side * (0.7 + 0.25 * np.sin(0.7 * w * t)))
    if segment.startswith("forearm"):
        return _rot("Z", side * (0.3 + 0.25 * np.sin(w * t + 1.0)))
    raise KeyError(segment)


def segment_transforms(frames: int, rate: float) -> dict:
    """segment -> (F,4,4) world transform mapping rest-world points to time t."""
    t = np.arange(frames, dtype=np.float64) / rate
    out = {}
    for seg, (parent, joint, _) in SEGMENTS.items():
        j = np.array(joint)
        m = np.tile(np.eye(4), (frames, 1, 1))
        if parent is None:
            rot = _rot("Z", 0.15 * np.sin(2 * np.pi * 0.5 * t))
            pos = j + np.stack([0.05 * np.sin(2 * np.pi * 0.3 * t), 0.9 * t,
                                0.02 * np.sin(2 * np.pi * 2.2 * t)], axis=1)
            m[:, :3, :3] = rot
            m[:, :3, 3] = pos - rot @ j
        else:
            rot = _local_rotation(seg, t)
            local = np.tile(np.eye(4), (frames, 1, 1))
            local[:, :3, :3] = rot
            local[:, :3, 3] = j - rot @ j  # rotate about the joint
            m = out[parent] @ local
        out[seg] = m
    return out


def truth(frames: int = 160, rate: float = 100.0) -> np.ndarray:
    """(F, markers, 3) float32 world positions of every marker, never missing."""
    transforms = segment_transforms(frames, rate)
    rest = rest_positions()
    pts = np.empty((frames, len(MARKERS), 3), dtype=np.float64)
    for i, (seg, _) in enumerate(MARKERS.values()):
        m = transforms[seg]
        pts[:, i] = m[:, :3, :3] @ rest[i] + m[:, :3, 3]
    return pts.astype(np.float32)


def unlabeled(points: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Columns shuffled and gaps cut: (points (F,C,3) with NaN gaps, order)
    where column j holds marker order[j]. Every column keeps its first and
    last sample so the take's time span is known."""
    rng = np.random.default_rng(seed)
    frames, markers, _ = points.shape
    order = rng.permutation(markers)
    out = points[:, order].copy()
    for c in range(markers):
        for _ in range(int(rng.integers(1, 3))):
            length = int(rng.integers(3, 16))
            start = int(rng.integers(1, frames - length - 1))
            out[start:start + length, c] = np.nan
    return out, order


def static_take(frames: int = 30, seed: int = 5) -> np.ndarray:
    """(F, markers, 3) float32: the rest pose held still with sub-millimetre jitter."""
    rng = np.random.default_rng(seed)
    rest = rest_positions()
    jitter = rng.uniform(-0.0005, 0.0005, size=(frames,) + rest.shape)
    return (rest[None] + jitter).astype(np.float32)
