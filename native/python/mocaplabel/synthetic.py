"""A procedural walking figure with rigid markers: labeled takes whose truth is known.

The figure is a 15-segment kinematic tree (pelvis > thigh > shank > foot on
both sides, pelvis > torso > head, torso > upper arm > forearm > hand on both
sides) posed by smooth joint-angle curves. Conventions, in the figure's own
frame before ``yaw`` and ``offset`` are applied:

- metres, Z up, the figure faces +Y, its right hand side is +X;
- the T-pose (arms straight out along +-X, legs straight, standing with the
  soles at z = 0) is the rest pose and the first ``tpose_frames`` frames;
- then the figure blends smoothly (over ``BLEND_S``) into walking along its
  facing direction (legs swing, hips/knees/ankles bend, pelvis bobs and
  sways, torso counter-rotates, head turns) while waving both arms up and
  down at different rates, so left and right never mirror each other.

Markers sit rigidly on their segments: each has a fixed offset in its
segment's frame, so distances between markers of one segment never change.
Two marker sets share names and positions: ``"full"`` (46 markers, 2-4 per
segment, with deliberately asymmetric left/right placements as real sets use)
and ``"paper"`` (20 markers, one or two per segment group, like the set of
Weber et al. 2008). The motion does not depend on the marker set, so the
paper take is a column subset of the full take with the same seed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from . import motions as motion_keys
from ._core import MarkerSet, SkeletonModel
from .capture import Capture
from .markerset import markerset_from_dict

MARKER_SETS = ("full", "paper")
MOTIONS = ("walk",) + motion_keys.MOTIONS  # "walk": walking and waving; the rest: mocaplabel.motions
# A build (make_take's `build`) varies the figure as subjects differ: its height, each limb's length
# and every marker's place on its segment.
BUILD_HEIGHTS = (1.5, 1.95)  # metres
BUILD_LIMB_SPREAD = 0.08     # each segment's length within this share of the standard figure's
BUILD_MARKER_MOVES = (0.01, 0.03)  # metres a marker sits off its standard place
STANDARD_HEIGHT = 1.75
BLEND_S = 0.6        # seconds from T-pose to full walking amplitude
WALK_SPEED = 1.25    # metres per second at scale 1
STRIDE_HZ = 0.9      # gait cycles per second
SOLE_Z = 0.0         # the lowest sole point rests on the floor

# Segment name, parent, joint centre in the T-pose (metres, scale 1). The
# joint is the segment's origin; the segment rotates about it.
_SEGMENTS = (
    ("pelvis", None, (0.0, 0.0, 0.95)),
    ("thigh_r", "pelvis", (0.09, 0.0, 0.92)),
    ("shank_r", "thigh_r", (0.09, 0.0, 0.50)),
    ("foot_r", "shank_r", (0.09, 0.0, 0.08)),
    ("thigh_l", "pelvis", (-0.09, 0.0, 0.92)),
    ("shank_l", "thigh_l", (-0.09, 0.0, 0.50)),
    ("foot_l", "shank_l", (-0.09, 0.0, 0.08)),
    ("torso", "pelvis", (0.0, 0.0, 1.02)),
    ("head", "torso", (0.0, 0.0, 1.52)),
    ("upperarm_r", "torso", (0.18, 0.0, 1.44)),
    ("forearm_r", "upperarm_r", (0.47, 0.0, 1.44)),
    ("hand_r", "forearm_r", (0.72, 0.0, 1.44)),
    ("upperarm_l", "torso", (-0.18, 0.0, 1.44)),
    ("forearm_l", "upperarm_l", (-0.47, 0.0, 1.44)),
    ("hand_l", "forearm_l", (-0.72, 0.0, 1.44)),
)
_SEGMENT_INDEX = {name: i for i, (name, _, _) in enumerate(_SEGMENTS)}

# Marker name, segment, T-pose position (metres, scale 1). Left and right
# differ on purpose (thigh, shank, upper arm, forearm, back) the way real
# sets place one side's wand higher so a labeler can tell the sides apart.
_MARKERS = (
    ("RFHD", "head", (0.06, 0.09, 1.68)),
    ("LFHD", "head", (-0.06, 0.09, 1.68)),
    ("RBHD", "head", (0.06, -0.09, 1.65)),
    ("LBHD", "head", (-0.06, -0.09, 1.66)),
    ("C7", "torso", (0.0, -0.09, 1.50)),
    ("CLAV", "torso", (0.0, 0.08, 1.45)),
    ("STRN", "torso", (0.0, 0.11, 1.27)),
    ("RBAK", "torso", (0.09, -0.12, 1.34)),
    ("RASI", "pelvis", (0.12, 0.07, 1.00)),
    ("LASI", "pelvis", (-0.12, 0.07, 1.00)),
    ("RPSI", "pelvis", (0.05, -0.11, 1.02)),
    ("LPSI", "pelvis", (-0.05, -0.11, 1.02)),
    ("RSHO", "upperarm_r", (0.19, -0.01, 1.49)),
    ("RUPA", "upperarm_r", (0.33, -0.05, 1.45)),
    ("RELB", "upperarm_r", (0.47, -0.04, 1.44)),
    ("RFRA", "forearm_r", (0.60, 0.04, 1.45)),
    ("RWRA", "forearm_r", (0.72, 0.03, 1.44)),
    ("RWRB", "forearm_r", (0.72, -0.03, 1.43)),
    ("RFIN", "hand_r", (0.83, 0.01, 1.43)),
    ("RHND", "hand_r", (0.78, 0.04, 1.46)),
    ("LSHO", "upperarm_l", (-0.19, -0.01, 1.49)),
    ("LUPA", "upperarm_l", (-0.27, -0.05, 1.46)),
    ("LELB", "upperarm_l", (-0.47, -0.04, 1.44)),
    ("LFRA", "forearm_l", (-0.56, 0.04, 1.45)),
    ("LWRA", "forearm_l", (-0.72, 0.03, 1.44)),
    ("LWRB", "forearm_l", (-0.72, -0.03, 1.43)),
    ("LFIN", "hand_l", (-0.83, 0.01, 1.43)),
    ("LHND", "hand_l", (-0.79, -0.03, 1.46)),
    ("RTHI", "thigh_r", (0.14, 0.02, 0.72)),
    ("RTHF", "thigh_r", (0.10, 0.08, 0.64)),
    ("RKNE", "thigh_r", (0.14, 0.0, 0.50)),
    ("RTIB", "shank_r", (0.13, 0.01, 0.30)),
    ("RSHF", "shank_r", (0.09, 0.06, 0.38)),
    ("RANK", "shank_r", (0.13, -0.01, 0.08)),
    ("RHEE", "foot_r", (0.09, -0.07, 0.05)),
    ("RTOE", "foot_r", (0.09, 0.16, 0.03)),
    ("RMT5", "foot_r", (0.14, 0.10, 0.03)),
    ("LTHI", "thigh_l", (-0.14, 0.02, 0.79)),
    ("LTHF", "thigh_l", (-0.10, 0.08, 0.60)),
    ("LKNE", "thigh_l", (-0.14, 0.0, 0.50)),
    ("LTIB", "shank_l", (-0.13, 0.01, 0.23)),
    ("LSHF", "shank_l", (-0.09, 0.06, 0.41)),
    ("LANK", "shank_l", (-0.13, -0.01, 0.08)),
    ("LHEE", "foot_l", (-0.09, -0.07, 0.05)),
    ("LTOE", "foot_l", (-0.09, 0.16, 0.03)),
    ("LMT5", "foot_l", (-0.14, 0.10, 0.03)),
)
_PAPER = (
    "RFHD", "LBHD", "CLAV", "C7", "RASI", "LASI",
    "RELB", "RWRA", "RFIN", "LELB", "LWRA", "LFIN",
    "RKNE", "RANK", "RHEE", "RTOE", "LKNE", "LANK", "LHEE", "LTOE",
)
# Points of the soles, independent of the marker set, that keep the figure on
# the floor: (segment, T-pose position).
_SOLE_POINTS = (
    ("foot_r", (0.09, -0.07, 0.0)), ("foot_r", (0.09, 0.17, 0.0)),
    ("foot_l", (-0.09, -0.07, 0.0)), ("foot_l", (-0.09, 0.17, 0.0)),
)


def _marker_rows(name: str):
    if name == "full":
        return _MARKERS
    if name == "paper":
        by_name = {m[0]: m for m in _MARKERS}
        return tuple(by_name[m] for m in _PAPER)
    raise ValueError(f"unknown synthetic marker set '{name}' (choose from {', '.join(MARKER_SETS)})")


def marker_set_dict(name: str = "full") -> dict:
    """The marker set in the marker-set JSON form ``{"name", "segments", "markers"}``."""
    rows = _marker_rows(name)
    return {
        "name": f"synthetic-{name}",
        "segments": {seg: parent for seg, parent, _ in _SEGMENTS},
        "markers": {marker: seg for marker, seg, _ in rows},
    }


def rest_positions(name: str = "full", scale: float = 1.0) -> np.ndarray:
    """(markers, 3) float64 T-pose positions in metres, in marker-set order."""
    _check_scale(scale)
    return np.array([pos for _, _, pos in _marker_rows(name)], dtype=np.float64) * scale


def skeleton_model(name: str = "full", scale: float = 1.0) -> SkeletonModel:
    """The reference model: the marker set with the T-pose at this body scale as rest."""
    return SkeletonModel(markerset_from_dict(marker_set_dict(name)), rest_positions(name, scale))


def write_markerset_json(path: str, name: str = "full", with_rest: bool = True, scale: float = 1.0) -> None:
    """Writes the marker set as JSON; with ``rest_positions`` it is a complete template file."""
    data = marker_set_dict(name)
    if with_rest:
        rest = rest_positions(name, scale)
        data["rest_positions"] = {m: [round(float(v), 6) for v in rest[i]] for i, m in enumerate(data["markers"])}
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1)


@dataclass
class SyntheticTake:
    """A generated take and its truth.

    truth: (frames, markers, 3) float32 metres, every marker seen in every
        frame (no NaN); columns in ``markerset`` order.
    model: the T-pose at the take's scale (no yaw or offset: the rest pose).
    tpose_frames: how many leading frames hold the T-pose (with yaw/offset).
    """

    markerset: MarkerSet
    model: SkeletonModel
    truth: np.ndarray
    rate: float
    tpose_frames: int
    up_axis: str = "Z"
    meta: dict = field(default_factory=dict)

    @property
    def frames(self) -> int:
        return self.truth.shape[0]

    def as_capture(self) -> Capture:
        """A labeled capture: one column per marker, named after it."""
        return Capture(self.truth.copy(), list(self.markerset.marker_names), self.rate,
                       up_axis=self.up_axis, meta=dict(self.meta))


def make_take(
    markers: str = "full",
    frames: int = 600,
    rate: float = 60.0,
    tpose_frames: int = 60,
    seed: int = 0,
    scale: float = 1.0,
    yaw: float = 0.0,
    offset=(0.0, 0.0, 0.0),
    motion: str = "walk",
    build: int | None = None,
) -> SyntheticTake:
    """Generates a take: T-pose for ``tpose_frames`` frames, then ``motion``.

    rate: frames per second (the motion is defined in seconds, so a higher
        rate samples the same motion more densely).
    seed: varies the rates, amplitudes and phases of the motion by a few
        tens of percent (deterministic per seed).
    scale: body size factor (1.0 is about 1.75 m tall); walking speed scales
        with it.
    yaw: facing direction in degrees, counter-clockwise seen from above; 0
        faces +Y, 90 faces -X.
    offset: (x, y, z) metres added to every position (where the take starts).
    motion: "walk" (walking and waving), or one of mocaplabel.motions.MOTIONS (floor work, rolls,
        a cartwheel, a spinning jump, kneeling, a handstand, a fight, leaving the volume); the
        truth is NaN while the body is out of the volume.
    build: None for the standard figure, or a seed of another subject: height 1.5-1.95 m, each
        limb's length within 8 % of the standard's, every marker 1-3 cm off its standard place
        (the model is that subject's T-pose).
    """
    if frames < 1:
        raise ValueError("frames must be at least 1")
    if not rate > 0:
        raise ValueError("rate must be positive")
    if tpose_frames < 0:
        raise ValueError("tpose_frames must not be negative")
    _check_scale(scale)
    offset = np.asarray(offset, dtype=np.float64)
    if offset.shape != (3,) or not np.isfinite(offset).all():
        raise ValueError("offset must be three finite numbers")
    if motion not in MOTIONS:
        raise ValueError(f"unknown motion '{motion}' (choose from {', '.join(MOTIONS)})")
    rows = _marker_rows(markers)
    markerset = markerset_from_dict(marker_set_dict(markers))
    seg_of = np.array([_SEGMENT_INDEX[seg] for _, seg, _ in rows])
    joints = np.array([j for _, _, j in _SEGMENTS]) * scale
    rest = np.array([pos for _, _, pos in rows]) * scale
    if build is not None:
        joints, rest = _build(joints, rest, seg_of, np.random.default_rng(build))

    rng = np.random.default_rng(seed)
    if motion == "walk":
        rotations, origins = _pose(frames, rate, tpose_frames, scale, rng, joints)
        hidden, lift = np.zeros(frames, bool), np.zeros(frames)
    else:
        rotations, origins, hidden, lift = _key_pose(frames, rate, tpose_frames, scale, rng, joints, motion)
    truth = _place(rotations, origins, seg_of, rest, joints)

    # Keep the lowest sole point on the floor: a rigid vertical shift per frame. Beyond gait the
    # body rests on whatever is lowest (knees, hands, back: a marker), off it by the lift.
    sole_seg = np.array([_SEGMENT_INDEX[seg] for seg, _ in _SOLE_POINTS])
    sole_rest = _sole_rest(joints, sole_seg, scale)
    soles = _place(rotations, origins, sole_seg, sole_rest, joints)
    lowest = soles[:, :, 2].min(axis=1)
    if motion != "walk":
        lowest = np.minimum(lowest, truth[:, :, 2].min(axis=1))
    truth[:, :, 2] += (SOLE_Z + lift - lowest)[:, None]
    truth[hidden] = np.nan

    c, s = np.cos(np.radians(yaw)), np.sin(np.radians(yaw))
    heading = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    truth = truth @ heading.T + offset
    meta = {"source": "synthetic", "markers": markers, "seed": seed, "scale": scale, "yaw": yaw,
            "offset": offset.tolist(), "tpose_frames": tpose_frames, "motion": motion, "build": build}
    # The T-pose's soles on the floor, as the take's first frames stand.
    rest = rest.copy()
    rest[:, 2] -= sole_rest[:, 2].min() - SOLE_Z
    return SyntheticTake(markerset, SkeletonModel(markerset, rest), truth.astype(np.float32), float(rate),
                         int(min(tpose_frames, frames)), meta=meta)


def _sole_rest(joints, sole_seg, scale) -> np.ndarray:
    """The sole points in the T-pose of a figure with these joints: under its ankles."""
    standard = np.array([j for _, _, j in _SEGMENTS]) * scale
    sole = np.array([p for _, p in _SOLE_POINTS]) * scale
    return sole - standard[sole_seg] + joints[sole_seg]


def _build(joints, rest, seg_of, rng):
    """Another subject: the standard figure's joints and markers at another height, each segment
    longer or shorter (left and right alike), each marker moved a little on its segment."""
    height = rng.uniform(*BUILD_HEIGHTS) / STANDARD_HEIGHT
    length = {}
    for name, _, _ in _SEGMENTS:
        part = name.split("_")[0]
        if part not in length:
            length[part] = 1.0 + BUILD_LIMB_SPREAD * rng.uniform(-1.0, 1.0)
    factor = np.array([length[name.split("_")[0]] for name, _, _ in _SEGMENTS])
    built = np.empty_like(joints)
    for i, (name, parent, _) in enumerate(_SEGMENTS):
        if parent is None:
            built[i] = joints[i]
        else:
            j = _SEGMENT_INDEX[parent]
            built[i] = built[j] + factor[j] * (joints[i] - joints[j])
    moves = rng.normal(size=rest.shape)
    moves *= (rng.uniform(*BUILD_MARKER_MOVES, size=len(rest)) / np.linalg.norm(moves, axis=1))[:, None]
    markers = built[seg_of] + factor[seg_of][:, None] * (rest - joints[seg_of]) + moves
    return built * height, markers * height  # about the floor under the origin


def _check_scale(scale: float) -> None:
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError("scale must be a positive number")


def _place(rotations, origins, seg_of, rest, joints) -> np.ndarray:
    """World positions (frames, n, 3) of points rigidly attached to segments (rest: their T-pose
    positions; joints: the segments' origins in the T-pose)."""
    local = rest - joints[seg_of]                               # offsets in the segment frame
    return np.einsum("fnij,nj->fni", rotations[:, seg_of], local) + origins[:, seg_of]


def _rx(a):
    c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _ry(a):
    c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def _rz(a):
    c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _pose(frames, rate, tpose_frames, scale, rng, joints):
    """World rotation (frames, segments, 3, 3) and origin (frames, segments, 3) of every segment.

    Angles are in radians about the figure's axes: X (lateral) flexes,
    Y (forward) abducts, Z (vertical) twists. Every angle is multiplied by the
    blend weight, so the T-pose (all rotations identity) flows smoothly into
    the motion.
    """
    t_walk = np.maximum(np.arange(frames) / rate - tpose_frames / rate, 0.0)
    x = np.clip(t_walk / BLEND_S, 0.0, 1.0)
    w = x * x * (3.0 - 2.0 * x)                                   # smoothstep: C1 at both ends
    # Distance walked: the integral of speed * w, in closed form.
    walked = np.where(x < 1.0, BLEND_S * (x ** 3 - 0.5 * x ** 4), BLEND_S * 0.5 + t_walk - BLEND_S)

    def vary(value, spread=0.15):
        return value * (1.0 + spread * rng.uniform(-1.0, 1.0))

    stride = vary(STRIDE_HZ, 0.1)
    phase = 2.0 * np.pi * stride * t_walk
    wave_r, wave_l = vary(0.45, 0.2), vary(0.7, 0.2)              # arm waving, Hz (unequal on purpose)
    p = rng.uniform(0.0, 2.0 * np.pi, size=6)                     # phases of the waves and the head
    hip_amp, knee_amp, arm_swing = vary(0.42), vary(0.7), vary(0.35)

    local = {}
    for side, sign, lag in (("r", 1.0, 0.0), ("l", -1.0, np.pi)):
        ph = phase + lag
        local["thigh_" + side] = _rx(w * (0.15 + hip_amp * np.sin(ph))) @ _ry(w * sign * -0.05 * np.sin(ph))
        # The knee bends (shank backwards) mostly in swing, a little at heel strike.
        local["shank_" + side] = _rx(-w * knee_amp * (0.15 + 0.5 * (1.0 + np.sin(ph + 1.2))))
        local["foot_" + side] = _rx(w * 0.22 * np.sin(ph - 0.6))
        wave_hz, wave_p = (wave_r, p[0]) if side == "r" else (wave_l, p[1])
        wave = 2.0 * np.pi * wave_hz * t_walk + wave_p
        lower = w * (0.55 + 0.75 * np.sin(wave))                  # below horizontal; negative raises the arm
        swing = w * arm_swing * np.sin(ph + np.pi)                # arms swing against the legs
        local["upperarm_" + side] = _rx(swing) @ _ry(sign * lower) @ _rx(w * sign * 0.3 * np.sin(wave + p[2]))
        local["forearm_" + side] = _rz(sign * w * (0.35 + 0.3 * (1.0 + np.sin(wave + 1.0))))
        local["hand_" + side] = _ry(sign * w * 0.35 * np.sin(2.0 * wave + p[3]))
    local["pelvis"] = _rz(w * 0.09 * np.sin(phase)) @ _ry(w * 0.04 * np.sin(phase))
    local["torso"] = _rz(-w * 0.14 * np.sin(phase)) @ _rx(-w * 0.06 + w * 0.02 * np.sin(2.0 * phase))
    local["head"] = _rz(w * 0.3 * np.sin(2.0 * np.pi * 0.23 * t_walk + p[4])) @ _rx(
        w * 0.12 * np.sin(2.0 * np.pi * 0.37 * t_walk + p[5]))

    bob = 0.01 * scale * w * np.cos(2 * phase)
    root = joints[0] + np.stack([np.zeros(frames), WALK_SPEED * scale * walked, bob], -1)
    return _compose(local, root, joints)


def _key_pose(frames, rate, tpose_frames, scale, rng, joints, motion):
    """Rotations and origins as _pose gives them, for a motion of mocaplabel.motions, and the
    frames the body is out of the volume and its lift off the floor."""
    t = np.arange(frames) / rate - tpose_frames / rate
    track = motion_keys.sample(motion_keys.keys(motion, rng), t)
    # Out of the T-pose over BLEND_S into the motion's first key: the T-pose is every angle 0.
    x = np.clip(t / BLEND_S, 0.0, 1.0)
    w = np.where(t < 0, 0.0, x * x * (3.0 - 2.0 * x))[:, None]
    local = {}
    for name in motion_keys.JOINTS:
        a = track.angles[name] * w
        local[name] = _rx(a[:, 0]) @ _ry(a[:, 1]) @ _rz(a[:, 2])
    turn = track.turn * w
    local["pelvis"] = _rz(turn[:, 0]) @ _rx(turn[:, 1]) @ _ry(turn[:, 2]) @ _rz(turn[:, 3])
    root = joints[0] + np.concatenate([track.at * scale, np.zeros((frames, 1))], axis=1)
    rotations, origins = _compose(local, root, joints)
    return rotations, origins, track.hidden & (t >= 0), track.lift * scale * w[:, 0]


def _compose(local, root, joints):
    """Each segment's world rotation and origin from its rotation in its parent (local) and the
    root's position, down the tree."""
    frames = len(root)
    n_seg = len(_SEGMENTS)
    rotations = np.empty((frames, n_seg, 3, 3))
    origins = np.empty((frames, n_seg, 3))
    for i, (name, parent, _) in enumerate(_SEGMENTS):
        if parent is None:
            rotations[:, i] = local[name]
            origins[:, i] = root
        else:
            j = _SEGMENT_INDEX[parent]
            rotations[:, i] = rotations[:, j] @ local[name]
            origins[:, i] = origins[:, j] + rotations[:, j] @ (joints[i] - joints[j])
    return rotations, origins
