"""bench/start_frames: one frame labeled alone, scored against the slots its points were shuffled into."""

import pathlib
import sys
import types

import numpy as np

from mocaplabel import synthetic

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import start_frames  # noqa: E402  (a bench module, not part of the package)


def test_a_frame_in_the_template_pose_counts_every_marker_right():
    take = synthetic.make_take("full", frames=1, rate=120.0, seed=3)
    rest = np.asarray(take.model.rest, dtype=np.float32)
    row = types.SimpleNamespace(truth=np.stack([rest, rest + np.float32(0.5)]), templates={"T-pose": take.model},
                                up_axis="Z")
    right, seen = start_frames.frames_right(row, "T-pose", 2, None)
    assert seen == 2 * rest.shape[0]
    assert right == seen


def test_a_hidden_marker_is_not_counted_and_a_wrong_template_scores_below_all():
    take = synthetic.make_take("full", frames=1, rate=120.0, seed=3)
    rest = np.asarray(take.model.rest, dtype=np.float32).copy()
    rest[0] = np.nan
    # the template's markers in another order: the labels it gives are the wrong names
    names = list(take.model.marker_set.marker_names)
    order = np.roll(np.arange(len(names)), 1)
    from mocaplabel import _core

    shuffled = _core.SkeletonModel(take.model.marker_set, np.asarray(take.model.rest, dtype=np.float64)[order])
    row = types.SimpleNamespace(truth=rest[None], templates={"wrong": shuffled, "right": take.model}, up_axis="Z")
    right, seen = start_frames.frames_right(row, "right", 1, None)
    assert seen == len(names) - 1 and right == seen
    wrong, _ = start_frames.frames_right(row, "wrong", 1, None)
    assert wrong < seen
