"""Writing labeling results into the scene as new objects (sources are never touched).

- write_labeled_empties: one empty per column of a labeled capture, keyed at
  every sample time the marker was seen and nowhere else, with the labeling
  confidence as an animated custom property `confidence` keyed alongside.
- write_armature_animation: a new armature (a copy of the user's rig, or one
  built from the model) whose bones follow the labeled markers: each
  segment's pose is the rigid fit of its rest markers (plus its joint, carried
  by the parent's fit) to the seen markers, frame by frame.

Keys go in with keyframe_points.add + foreach_set, never one call per key.
"""

from __future__ import annotations

import bpy
import numpy as np

from . import compat
from .fcurve_keys import write_keys
from .mocaplabel import Capture
from .rig_template import rig_from_rest
from .scene_sources import PROP_CONFIDENCE, PROP_LABEL
# Weight of a bone's joint (carried by the parent's fit) against one marker,
# used only on frames where fewer than three of the segment's markers are
# seen. Small, so the bone still follows its own markers closely; it fixes the
# spin about the line through two markers.
JOINT_WEIGHT = 0.01


def _z_up(points: np.ndarray, up_axis: str) -> np.ndarray:
    """Scene coordinates: a Y-up capture is turned Z-up as (x, y, z) -> (x, -z, y)."""
    if up_axis == "Y":
        return np.stack([points[..., 0], -points[..., 2], points[..., 1]], axis=-1)
    return points


def _times_for(scene, frames: int, rate: float, times) -> np.ndarray:
    if times is None:
        fps = scene.render.fps / scene.render.fps_base
        return scene.frame_start + np.arange(frames, dtype=np.float64) * fps / rate
    times = np.asarray(times, dtype=np.float64)
    if times.shape != (frames,):
        raise ValueError(f"times must have one entry per capture frame ({frames}), not {times.shape}")
    if frames > 1 and not (np.diff(times) > 0).all():
        raise ValueError("times must increase")
    return times


def write_labeled_empties(scene, labeled: Capture, confidence=None, times=None,
                          collection_name: str = "Labeled markers", parent=None):
    """New collection `collection_name` under `parent` (default: the scene's
    collection) with one empty per
    column of `labeled` (named by its label; Blender adds .001 on a clash, the
    exact label is kept in the `mocap_label` property).

    confidence: (frames, columns) floats, keyed as `confidence` (constant
        interpolation) at the same times as the location; None takes the
        capture's confidence, else 1.
    times: (frames,) scene frames of the capture rows; None maps the rate onto
        the scene's fps from its start frame.
    Returns the collection.
    """
    frames, columns = labeled.frames, labeled.columns
    if confidence is None:
        confidence = labeled.confidence if labeled.confidence is not None else np.ones((frames, columns))
    confidence = np.asarray(confidence, dtype=np.float32)
    if confidence.shape != (frames, columns):
        raise ValueError(f"confidence must have shape ({frames}, {columns}), not {confidence.shape}")
    times = _times_for(scene, frames, labeled.rate, times)
    points = _z_up(labeled.points, labeled.up_axis)
    seen = np.isfinite(points).all(axis=2)
    collection = bpy.data.collections.new(collection_name)
    (parent or scene.collection).children.link(collection)
    for c, label in enumerate(labeled.labels):
        ob = bpy.data.objects.new(label, None)
        ob.empty_display_size = 0.02
        ob[PROP_LABEL] = label
        ob[PROP_CONFIDENCE] = 0.0
        collection.objects.link(ob)
        rows = seen[:, c]
        if not rows.any():
            continue
        writer = compat.ChannelWriter(ob, f"{ob.name}Action")
        t = times[rows]
        for axis in range(3):
            write_keys(writer.new_fcurve("location", axis, "Object Transforms"), t, points[rows, c, axis])
        write_keys(writer.new_fcurve(f'["{PROP_CONFIDENCE}"]', 0, "Labeling"), t, confidence[rows, c],
                   interpolation="CONSTANT")
        ob.location = points[np.flatnonzero(rows)[0], c]
    return collection


# --- armature ---------------------------------------------------------------------------------


def _marker_positions(model, labeled) -> np.ndarray:
    """(F, M, 3) float64 positions of the model's markers, NaN where unseen."""
    names = model.marker_set.marker_names
    if isinstance(labeled, Capture):
        pts = _z_up(labeled.points, labeled.up_axis)
        out = np.full((labeled.frames, len(names), 3), np.nan)
        for m, name in enumerate(names):
            if name in labeled.labels:
                out[:, m] = pts[:, labeled.column(name)]
        return out
    arr = np.asarray(labeled, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[1:] != (len(names), 3):
        raise ValueError(f"positions must have shape (frames, {len(names)}, 3), not {arr.shape}")
    return arr


def rigid_fit(rest: np.ndarray, observed: np.ndarray, weights: np.ndarray):
    """Per-frame least-squares rigid transforms (Kabsch) mapping rest points onto observed.

    rest (F,K,3) or (K,3), observed (F,K,3), weights (F,K) (0 = unseen).
    Returns (transforms (F,4,4), ok (F,) bool): ok needs three weighted,
    non-collinear points.
    """
    frames = observed.shape[0]
    rest = np.broadcast_to(rest, observed.shape)
    w = np.where(weights > 0, weights, 0.0)
    obs = np.where(w[..., None] > 0, observed, 0.0)
    total = w.sum(axis=1)
    safe = np.maximum(total, 1e-12)[:, None]
    cr = (w[..., None] * rest).sum(axis=1) / safe
    co = (w[..., None] * obs).sum(axis=1) / safe
    a = (rest - cr[:, None]) * w[..., None]
    b = np.where(w[..., None] > 0, obs - co[:, None], 0.0)
    h = np.matmul(np.transpose(a, (0, 2, 1)), b)
    u, s, vt = np.linalg.svd(h)
    v = np.transpose(vt, (0, 2, 1))
    # det(V U^T) = det(V) det(U): -1 means the best orthogonal fit is a reflection
    d = np.sign(np.linalg.det(v) * np.linalg.det(u))
    d[d == 0] = 1.0
    v[:, :, 2] *= d[:, None]
    rot = np.matmul(v, np.transpose(u, (0, 2, 1)))
    out = np.tile(np.eye(4), (frames, 1, 1))
    out[:, :3, :3] = rot
    out[:, :3, 3] = co - np.einsum("fij,fj->fi", rot, cr)
    spread = np.sqrt(np.maximum(s[:, 1], 0.0) / safe[:, 0])
    ok = ((w > 0).sum(axis=1) >= 3) & (spread > 1e-4)
    return out, ok


def _rigid_inverse(t: np.ndarray) -> np.ndarray:
    """Inverse of (F,4,4) rigid transforms (transpose the rotation): far cheaper than linalg.inv."""
    out = np.zeros_like(t)
    rt = np.transpose(t[:, :3, :3], (0, 2, 1))
    out[:, :3, :3] = rt
    out[:, :3, 3] = -np.einsum("fij,fj->fi", rt, t[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out


def _hold_index(ok: np.ndarray) -> np.ndarray:
    """For each frame, the latest frame at or before it with a fit (the first fit before any)."""
    idx = np.where(ok, np.arange(len(ok)), -1)
    np.maximum.accumulate(idx, out=idx)
    idx[idx < 0] = int(np.flatnonzero(ok)[0])
    return idx


def _swing(transforms, pivot, rest_point, target, mask):
    """Turns transforms[mask] about pivot (F,3) by the smallest rotation that
    carries the transformed rest_point (F,3 in rest space) onto target (F,3)."""
    f = np.flatnonzero(mask)
    if len(f) == 0:
        return transforms
    t = transforms[f]
    current = np.einsum("fij,fj->fi", t[:, :3, :3], rest_point[f]) + t[:, :3, 3] - pivot[f]
    wanted = target[f] - pivot[f]
    a = current / np.maximum(np.linalg.norm(current, axis=1, keepdims=True), 1e-12)
    b = wanted / np.maximum(np.linalg.norm(wanted, axis=1, keepdims=True), 1e-12)
    axis = np.cross(a, b)
    sin = np.linalg.norm(axis, axis=1)
    cos = np.einsum("fi,fi->f", a, b)
    k = axis / np.maximum(sin, 1e-12)[:, None]
    kx = np.zeros((len(f), 3, 3))
    kx[:, 0, 1], kx[:, 0, 2], kx[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    kx -= np.transpose(kx, (0, 2, 1))
    rot = np.eye(3) + sin[:, None, None] * kx + (1 - cos)[:, None, None] * (kx @ kx)
    turn = np.tile(np.eye(4), (len(f), 1, 1))
    turn[:, :3, :3] = rot
    turn[:, :3, 3] = pivot[f] - np.einsum("fij,fj->fi", rot, pivot[f])
    out = transforms.copy()
    out[f] = turn @ t
    return out


def _quaternions(rot: np.ndarray) -> np.ndarray:
    """(F,3,3) rotations -> (F,4) unit quaternions (w,x,y,z), sign kept continuous."""
    m = rot
    trace = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    cand = np.stack([
        np.stack([1 + trace, m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], 1),
        np.stack([m[:, 2, 1] - m[:, 1, 2], 1 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2], m[:, 0, 1] + m[:, 1, 0],
                  m[:, 0, 2] + m[:, 2, 0]], 1),
        np.stack([m[:, 0, 2] - m[:, 2, 0], m[:, 0, 1] + m[:, 1, 0], 1 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2],
                  m[:, 1, 2] + m[:, 2, 1]], 1),
        np.stack([m[:, 1, 0] - m[:, 0, 1], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1],
                  1 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2]], 1),
    ], axis=1)  # (F, 4 candidates, 4); the one with the largest norm is the stable one
    norms = np.linalg.norm(cand, axis=2)
    q = cand[np.arange(len(m)), np.argmax(norms, axis=1)]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1
    # continuity: q and -q are the same rotation; flip so neighbours agree
    flips = np.sign(np.einsum("fi,fi->f", q[1:], q[:-1]))
    flips[flips == 0] = 1.0
    q[1:] *= np.cumprod(flips)[:, None]
    return q


def fit_bone_poses(rig, model, positions: np.ndarray) -> dict:
    """Armature-space pose transforms per bone: bone -> (F,4,4) mapping the
    bone's rest (armature space) to its pose at each frame.

    positions: (F, M, 3) world positions of the model's markers (NaN unseen).
    A bone's fit uses its segment's seen markers and its head as carried by
    the parent's pose; a bone without enough points holds its last fit, and a
    bone never fitted (or without markers) moves with its parent.
    """
    inv = np.linalg.inv(np.array(rig.matrix_world, dtype=np.float64))
    pts = positions @ inv[:3, :3].T + inv[:3, 3]
    rest = np.asarray(model.rest, dtype=np.float64) @ inv[:3, :3].T + inv[:3, 3]
    seg_of = {name: i for i, name in enumerate(model.marker_set.segment_names)}
    missing = [s for s in seg_of if s not in rig.data.bones]
    if missing:
        raise ValueError(f"the rig has no bone for segment(s) {', '.join(missing)}")
    marker_seg = np.array(model.marker_set.marker_segments)
    frames = pts.shape[0]
    seen = np.isfinite(pts).all(axis=2)
    poses: dict = {}
    for bone in _parents_first(rig.data.bones):
        parent = poses.get(bone.parent.name) if bone.parent else None
        follow = parent if parent is not None else np.tile(np.eye(4), (frames, 1, 1))
        idx = np.flatnonzero(marker_seg == seg_of[bone.name]) if bone.name in seg_of else []
        if len(idx) == 0:
            poses[bone.name] = follow
            continue
        head = np.array(bone.head_local, dtype=np.float64)
        ref = np.vstack([rest[idx], head[None]])
        obs = np.concatenate([pts[:, idx], np.zeros((frames, 1, 3))], axis=1)
        weights = np.concatenate([seen[:, idx].astype(np.float64), np.zeros((frames, 1))], axis=1)
        if parent is not None:  # the joint rides with the parent segment
            obs[:, -1] = np.einsum("fij,j->fi", parent[:, :3, :3], head) + parent[:, :3, 3]
            # only where the segment's own markers cannot fix its pose
            weights[:, -1] = np.where(seen[:, idx].sum(axis=1) < 3, JOINT_WEIGHT, 0.0)
        fit, ok = rigid_fit(ref, obs, weights)
        if not ok.any():
            poses[bone.name] = follow
            continue
        # Without a fit, keep the last pose relative to the parent (not in
        # armature space, where the parent moves on), then swing it about the
        # joint onto a lone seen marker.
        relative = _rigid_inverse(follow) @ fit
        held = follow @ relative[_hold_index(ok)]
        held[ok] = fit[ok]
        count = seen[:, idx].sum(axis=1)
        rows = np.arange(frames)
        first = np.argmax(seen[:, idx], axis=1)
        if parent is not None:
            held = _swing(held, obs[:, -1], rest[idx][first], pts[:, idx][rows, first], ~ok & (count == 1))
        else:
            # a root has no joint: move the held pose onto the first seen
            # marker, then swing about it onto a second one
            part = ~ok & (count >= 1)
            target = pts[:, idx][rows, first]
            now = np.einsum("fij,fj->fi", held[:, :3, :3], rest[idx][first]) + held[:, :3, 3]
            held[part, :3, 3] += (target - now)[part]
            second = len(idx) - 1 - np.argmax(seen[:, idx][:, ::-1], axis=1)
            held = _swing(held, target, rest[idx][second], pts[:, idx][rows, second], ~ok & (count == 2))
        poses[bone.name] = held
    return poses


def _parents_first(bones) -> list:
    out = []

    def visit(b):
        out.append(b)
        for child in b.children:
            visit(child)

    for b in bones:
        if b.parent is None:
            visit(b)
    return out


def write_armature_animation(scene, template_rig, model, labeled, times=None, name: str = "Labeled rig",
                             into=None):
    """A NEW armature object animated so its skeleton follows the labeled markers.

    template_rig: the user's rig (copied with its data; the original is never
        changed; `model` must then be model_from_rig(template_rig)), or None to
        build a rig from the model's rest positions (rig_template.rig_from_rest).
    labeled: a labeled Capture (columns matched to the model's markers by
        label) or (F, markers, 3) world positions in model marker order
        (e.g. fitted positions).
    times: (F,) scene frames; None maps the capture rate onto the scene fps.
    Every bone whose segment has markers gets location and quaternion keys at
    every time; the copy's bone constraints are turned off so nothing pulls
    the bones off the markers. The object goes into the collection `into`
    (default: the scene's). Returns the new object.
    """
    positions = _marker_positions(model, labeled)
    rate = labeled.rate if isinstance(labeled, Capture) else None
    if times is None and rate is None:
        raise ValueError("times are needed when positions are given as an array")
    times = _times_for(scene, positions.shape[0], rate or 1.0, times)
    if template_rig is not None:
        if template_rig.type != "ARMATURE":
            raise ValueError("the template rig must be an armature")
        rig = template_rig.copy()
        rig.data = template_rig.data.copy()
        rig.animation_data_clear()
        rig.name = name
        rig.data.name = name
        scene.collection.objects.link(rig)
    else:
        rig = rig_from_rest(scene, model.marker_set, model.rest, name)
    if not np.isfinite(positions).all(axis=2).any():
        raise ValueError("no labeled marker is ever seen, so there is nothing to follow")
    poses = fit_bone_poses(rig, model, positions)
    segments = set(model.marker_set.segment_names)
    markers_on = {model.marker_set.segment_names[s] for s in model.marker_set.marker_segments}
    writer = compat.ChannelWriter(rig, f"{name}Action")
    for pb in rig.pose.bones:
        # the copy's own constraints (IK, copy rotation...) would pull the bones
        # off the markers; the user's rig keeps its constraints
        for constraint in pb.constraints:
            compat.disable_constraint(constraint)
        pb.rotation_mode = "QUATERNION"
        pb.location = (0.0, 0.0, 0.0)
        pb.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
        pb.scale = (1.0, 1.0, 1.0)
    for bone in rig.data.bones:
        if bone.name not in segments or bone.name not in markers_on:
            continue
        rest = np.array(bone.matrix_local, dtype=np.float64)
        parent_pose = poses[bone.parent.name] if bone.parent else np.tile(np.eye(4), (len(times), 1, 1))
        # basis = rest^-1 @ parent_pose^-1 @ pose @ rest  (pose transforms act on rest space)
        basis = np.linalg.inv(rest) @ _rigid_inverse(parent_pose) @ poses[bone.name] @ rest
        path = f'pose.bones["{bpy.utils.escape_identifier(bone.name)}"]'
        quat = _quaternions(basis[:, :3, :3])
        for axis in range(3):
            write_keys(writer.new_fcurve(f"{path}.location", axis, bone.name), times, basis[:, axis, 3])
        for axis in range(4):
            write_keys(writer.new_fcurve(f"{path}.rotation_quaternion", axis, bone.name), times, quat[:, axis])
    rig["mocap_labeled"] = True
    if into is not None and into != scene.collection:
        into.objects.link(rig)
        scene.collection.objects.unlink(rig)
    return rig


def remove_result(collection, armature) -> None:
    """Removes an earlier labeling result: the labeled collection with its empties, the
    armature with its data, and the actions only they used (either may be None or already
    deleted by the user)."""
    actions, obs = [], []
    for ob in ([] if not _alive(collection) else list(collection.objects)) + ([armature] if _alive(armature) else []):
        if ob.animation_data is not None and ob.animation_data.action is not None:
            actions.append(ob.animation_data.action)
        obs.append(ob)
    data = [ob.data for ob in obs if ob.type == "ARMATURE"]
    for ob in obs:
        bpy.data.objects.remove(ob, do_unlink=True)
    if _alive(collection):
        bpy.data.collections.remove(collection)
    for block, store in [(d, bpy.data.armatures) for d in data] + [(a, bpy.data.actions) for a in actions]:
        if block.users == 0:
            store.remove(block)


def _alive(block) -> bool:
    """Whether a datablock reference still points at something (the user may have deleted it)."""
    if block is None:
        return False
    try:
        block.name
    except ReferenceError:
        return False
    return True
