import json

import numpy as np
import pytest

import mocaplabel


def write(tmp_path, data, name="set.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


LEG = {
    "name": "leg",
    "segments": {"pelvis": None, "thigh": "pelvis"},
    "markers": {"P1": "pelvis", "P2": "pelvis", "T1": "thigh"},
}


def test_markerset_keeps_file_order(tmp_path):
    s = mocaplabel.load_markerset(write(tmp_path, LEG))
    assert s.marker_names == ["P1", "P2", "T1"]
    assert s.segment_parents == [-1, 0]
    assert s.marker_segments == [0, 0, 1]


@pytest.mark.parametrize(
    "broken, message",
    [
        ({**LEG, "markers": {"P1": "nowhere"}}, "unknown segment 'nowhere'"),
        ({**LEG, "segments": {"pelvis": "ghost"}}, "unknown parent 'ghost'"),
        ({**LEG, "markers": {}}, "'markers' must be"),
        ({**LEG, "segments": {"a": "b", "b": "a"}, "markers": {"x": "a"}}, "cycle"),
    ],
)
def test_bad_markerset_names_the_problem(tmp_path, broken, message):
    with pytest.raises(ValueError, match=message):
        mocaplabel.load_markerset(write(tmp_path, broken))


def test_markerset_file_with_rest_positions_is_a_model(tmp_path):
    rest = {"P1": [0, 0, 1], "P2": [0.2, 0, 1], "T1": [0, 0, 0.6]}
    model = mocaplabel.model_from_markerset_file(write(tmp_path, {**LEG, "rest_positions": rest}))
    np.testing.assert_allclose(model.rest, [[0, 0, 1], [0.2, 0, 1], [0, 0, 0.6]])
    assert model.marker_parents == [-1, 0, 0]


def test_nan_rest_position_is_rejected(tmp_path):
    rest = {"P1": [0, 0, float("nan")], "P2": [0.2, 0, 1], "T1": [0, 0, 0.6]}
    with pytest.raises(ValueError, match="not finite"):
        mocaplabel.model_from_markerset_file(write(tmp_path, {**LEG, "rest_positions": rest}))


def test_model_from_capture_uses_labeled_columns(tmp_path):
    s = mocaplabel.load_markerset(write(tmp_path, LEG))
    pts = np.full((4, 4, 3), np.nan, np.float32)
    pts[:, 0] = [0, 0, 0.6]   # T1
    pts[:, 1] = [0, 0, 1]     # P1
    pts[:, 2] = [0.2, 0, 1]   # P2
    cap = mocaplabel.Capture(pts, ["T1", "P1", "P2", "junk"], rate=100.0)
    model = mocaplabel.model_from_capture(s, cap)
    np.testing.assert_allclose(model.rest, [[0, 0, 1], [0.2, 0, 1], [0, 0, 0.6]], atol=1e-6)
    with pytest.raises(ValueError, match="no trajectory for: T1"):
        mocaplabel.model_from_capture(s, mocaplabel.Capture(pts[:, 1:], ["P1", "P2", "junk"], rate=100.0))
