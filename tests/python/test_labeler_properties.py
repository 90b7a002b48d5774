"""Both labelers through the Python entry point, on takes of every strange shape:
each gives a well-formed labeling (and a labeled capture, filled or not) or a
ValueError naming what is wrong; never a crash, a hang or a label out of range.
`make sanitize` runs these against the module built with ASan and UBSan."""

import zlib

import numpy as np
import pytest

from mocaplabel import Capture, SkeletonModel, markerset_from_dict, synthetic
from mocaplabel.assemble import labeled_capture
from mocaplabel.labeling import METHODS, label_points


@pytest.fixture(scope="module")
def walk():
    return synthetic.make_take("paper", frames=24, rate=60.0, tpose_frames=6, seed=2)


def damaged(walk, damage: str, frames: int, rng):
    """(points, fragments) of the walk's first frames, slots shuffled, with one damage."""
    truth = walk.truth[:frames].astype(np.float32)
    markers = truth.shape[1]
    extra = 9 * markers if damage == "ghost cloud" else 0
    points = np.full((frames, markers + extra, 3), np.nan, np.float32)
    fragments = np.full((frames, markers + extra), -1, np.int32)
    for f in range(frames):
        order = rng.permutation(markers + extra)
        points[f, order[:markers]] = truth[f]
        fragments[f, order[:markers]] = np.arange(markers)
        if extra:
            points[f, order[markers:]] = rng.uniform(-2, 2, (extra, 3))
    seen = np.isfinite(points).all(axis=2)
    cells = np.argwhere(seen)
    pick = cells[rng.integers(0, len(cells), max(1, len(cells) // 10))] if len(cells) else cells
    if damage == "one coordinate NaN":
        points[pick[:, 0], pick[:, 1], 1] = np.nan
    elif damage == "inf and 1e30":
        points[pick[:, 0], pick[:, 1], 2] = np.inf
        points[pick[::2, 0], pick[::2, 1], 0] = 1e30
    elif damage == "empty frames":
        points[1::3] = np.nan
        fragments[1::3] = -1
    elif damage == "one point":
        points[:, 1:] = np.nan
        fragments[:, 1:] = -1
        points[:, 0] = (0.0, 0.0, 1.0)
    elif damage == "all at one position":
        points[seen] = (0.1, 0.2, 1.0)
    elif damage == "negative ids":
        fragments[fragments >= 0] = -2 - fragments[fragments >= 0]
    elif damage == "huge ids":
        fragments[fragments >= 0] = np.iinfo(np.int32).max - fragments[fragments >= 0]
    elif damage == "sparse ids":
        fragments[fragments >= 0] = fragments[fragments >= 0] * 1000003 % 2000000000
    elif damage == "an id twice in a frame":
        fragments[fragments >= 0] //= 2
    return points, fragments


DAMAGES = ["none", "ghost cloud", "one coordinate NaN", "inf and 1e30", "empty frames", "one point",
           "all at one position", "negative ids", "huge ids", "sparse ids", "an id twice in a frame"]


def check_labeling(labeling, model, points, fill):
    labels, confidence = np.asarray(labeling.labels), np.asarray(labeling.confidence)
    assert labels.shape == confidence.shape == points.shape[:2]
    assert labels.min(initial=-1) >= -1 and labels.max(initial=-1) < len(model.marker_set.marker_names)
    present = np.isfinite(points).all(axis=2)
    assert (labels[~present] == -1).all(), "a label on no point"
    assert np.isfinite(confidence).all() and (confidence >= 0).all() and (confidence <= 1).all()
    capture = Capture(points, [f"*{k}" for k in range(points.shape[1])], 60.0)
    out = labeled_capture(capture, model, labeling, fill=fill)
    assert out.frames == points.shape[0] and out.columns >= len(model.marker_set.marker_names)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("frames", [1, 2, 3, 24])
@pytest.mark.parametrize("damage", DAMAGES)
def test_a_labeling_or_a_value_error(walk, method, frames, damage):
    rng = np.random.default_rng(zlib.crc32(f"{method} {frames} {damage}".encode()))
    points, fragments = damaged(walk, damage, frames, rng)
    params = {"keep_positions": True} if method == "robust" else {}
    try:
        labeling = label_points(walk.model, points, method=method, fragments=fragments, params=params, seed=1)
    except ValueError as e:
        assert str(e), "an error must say what is wrong"
        return
    for fill in (False, True):
        check_labeling(labeling, walk.model, points, fill)


@pytest.mark.parametrize("method", METHODS)
def test_templates_that_are_odd_but_a_body(walk, method):
    markerset = walk.model.marker_set
    rest = np.array(walk.model.rest)
    rest[1] = rest[0]  # two markers at one place
    twins = SkeletonModel(markerset, rest)
    spec = {"segments": {"body": None, "prop": "body"}, "markers": {"a": "body", "b": "body", "c": "body"}}
    bare = SkeletonModel(markerset_from_dict(spec), np.array([[0, 0, 1.0], [0.2, 0, 1.2], [0, 0.1, 1.6]]))
    for model in (twins, bare):
        n = len(model.marker_set.marker_names)
        points = np.asarray(model.rest, np.float32)[None].repeat(5, axis=0)
        labeling = label_points(model, points, method=method, seed=0)
        check_labeling(labeling, model, points, fill=True)
        assert np.asarray(labeling.labels).shape == (5, n)


@pytest.mark.parametrize("method", METHODS)
def test_shapes_the_entry_point_refuses_by_name(walk, method):
    with pytest.raises(ValueError, match="no frames"):
        label_points(walk.model, np.zeros((0, 5, 3), np.float32), method=method)
    with pytest.raises(ValueError, match="every sample is missing"):
        label_points(walk.model, np.full((3, 5, 3), np.nan, np.float32), method=method)
    with pytest.raises(ValueError):
        label_points(walk.model, np.zeros((3, 5), np.float32), method=method)  # not (frames, slots, 3)
