"""Where the bones of a rig built from markers go: one bone per segment of a
marker set, from the markers' rest positions alone (no bpy: the add-on's
Create Rig from Markers and its result skeletons lay bones out with this).

- A joint lies halfway between the sides of the parent's and the child's
  marker clusters that face each other (a side: the mean of the markers on
  that half of the cluster), so a joint of two segments on the body's
  midline stays on it whichever single marker lies nearest.
- A bone runs to the joint of the child that continues its chain. Children
  of the same shape (two legs from a pelvis, two arms from a torso, five
  fingers) are branches; the one child of a shape no sibling has (the torso
  from a pelvis, the head from a torso) continues the chain. A bone whose
  children are all branches ends at their joints' mean, except a root, which
  points away from its branches (a lower-body pelvis points up, as rigs do).
- A bone with no child ends at the side of its cluster away from its joint
  (a head at its top, a foot at its toes, a forearm at the wrist).
"""

from __future__ import annotations

import numpy as np

from ._core import MarkerSet

MIN_BONE_LENGTH = 0.02  # metres; shorter bones are lengthened so they can be seen and picked
CLUSTERLESS_BONE_LENGTH = 0.05  # metres; a segment without markers gets a short bone along its parent


def segment_clusters(markerset: MarkerSet, rest: np.ndarray) -> list[np.ndarray | None]:
    """Per segment, the rest positions of its markers that are finite (None when it has none)."""
    rest = np.asarray(rest, dtype=np.float64)
    members: list[list[int]] = [[] for _ in markerset.segment_names]
    for marker, segment in enumerate(markerset.marker_segments):
        if np.isfinite(rest[marker]).all():
            members[segment].append(marker)
    return [rest[m] if m else None for m in members]


def bone_layout(markerset: MarkerSet, rest: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """(head, tail) per segment, in the rest positions' frame (see the module docstring)."""
    parents = list(markerset.segment_parents)
    clusters = segment_clusters(markerset, rest)
    centres = [c.mean(axis=0) if c is not None else None for c in clusters]
    children = [[c for c, p in enumerate(parents) if p == s] for s in range(len(parents))]
    shapes = _subtree_shapes(children, parents)
    order = _parents_first(parents)

    heads: list[np.ndarray | None] = [None] * len(parents)
    for s in order:
        if centres[s] is None:
            continue
        carrier = _nearest_ancestor_with_markers(s, parents, centres)
        heads[s] = centres[s] if carrier < 0 else _joint(clusters[carrier], clusters[s])

    layout: list = [None] * len(parents)
    for s in order:
        head = heads[s]
        if head is None:  # no markers: a short bone from the parent's tail, along the parent
            if parents[s] < 0:
                head, along = np.zeros(3), np.array([0.0, 0.0, 1.0])
            else:
                parent_head, parent_tail = layout[parents[s]]
                head, along = parent_tail, _unit(parent_tail - parent_head)
            layout[s] = (head, head + CLUSTERLESS_BONE_LENGTH * along)
            continue
        joints = [c for c in children[s] if heads[c] is not None]
        chain = [c for c in joints if sum(shapes[o] == shapes[c] for o in joints) == 1]
        if chain:
            tail = np.mean([heads[c] for c in chain], axis=0)
        elif joints and parents[s] >= 0:
            tail = np.mean([heads[c] for c in joints], axis=0)
        elif joints:
            tail = 2 * head - np.mean([heads[c] for c in joints], axis=0)
        else:
            tail = _facing_side(clusters[s], 2 * centres[s] - head)  # the side away from its joint
        if np.linalg.norm(tail - head) < MIN_BONE_LENGTH:
            away = tail - head if np.linalg.norm(tail - head) > 1e-9 else centres[s] - head
            tail = head + MIN_BONE_LENGTH * _unit(away)
        layout[s] = (np.asarray(head, dtype=np.float64), np.asarray(tail, dtype=np.float64))
    return layout


def _joint(parent_markers: np.ndarray, child_markers: np.ndarray) -> np.ndarray:
    """Halfway between the sides of the two clusters that face each other."""
    parent_centre, child_centre = parent_markers.mean(axis=0), child_markers.mean(axis=0)
    return (_facing_side(parent_markers, child_centre) + _facing_side(child_markers, parent_centre)) / 2


def _facing_side(markers: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """The mean of the markers on the half of their cluster that faces `towards`: a mirror pair
    counts as one (their mean), so a joint between midline segments stays on the midline."""
    centre = markers.mean(axis=0)
    if np.linalg.norm(towards - centre) < 1e-9:
        return centre
    facing = markers[(markers - centre) @ _unit(towards - centre) >= 0.0]
    return facing.mean(axis=0)


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 else np.array([0.0, 0.0, 1.0])


def _nearest_ancestor_with_markers(s: int, parents: list[int], centres: list) -> int:
    p = parents[s]
    while p >= 0 and centres[p] is None:
        p = parents[p]
    return p


def _subtree_shapes(children: list[list[int]], parents: list[int]) -> list[str]:
    """A string per segment that two segments share when their subtrees have the same shape."""
    shapes = [""] * len(parents)
    for s in reversed(_parents_first(parents)):
        shapes[s] = "(" + "".join(sorted(shapes[c] for c in children[s])) + ")"
    return shapes


def _parents_first(parents: list[int]) -> list[int]:
    order, placed = [], set()
    while len(order) < len(parents):
        for s, p in enumerate(parents):
            if s not in placed and (p < 0 or p in placed):
                order.append(s)
                placed.add(s)
    return order
