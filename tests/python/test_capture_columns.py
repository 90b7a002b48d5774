"""Finding a marker set's markers in a capture: by label, or by point description
where the labels do not tell them apart (as Motion Analysis files label them)."""

import pathlib

import numpy as np
import pytest

from mocaplabel import Capture, load_markerset, model_from_capture


def capture(labels, descriptions=None):
    meta = {"descriptions": descriptions} if descriptions is not None else {}
    points = np.arange(2 * len(labels) * 3, dtype=np.float32).reshape(2, len(labels), 3)
    return Capture(points, labels, 100.0, meta=meta)


def test_labels_are_looked_up_first():
    cap = capture(["A", "B", "C"], ["x", "y", "z"])
    assert cap.columns_of(["C", "A"]) == [2, 0]


def test_descriptions_serve_when_the_labels_repeat_or_lack_a_name():
    cap = capture(["RKNE", "RANK", "RKNE"], ["R.Knee", "R.Ankle", "R.Knee.Medial"])
    assert cap.columns_of(["R.Knee.Medial", "R.Knee"]) == [2, 0]
    with pytest.raises(ValueError, match="more than one trajectory labeled: RKNE"):
        cap.columns_of(["RKNE", "RANK"])


def test_every_missing_name_is_named():
    cap = capture(["A", "B"], ["x", "y"])
    with pytest.raises(ValueError, match="no trajectory for: C, D"):
        cap.columns_of(["A", "C", "D"])
    with pytest.raises(ValueError, match="no trajectory for: z"):
        capture(["A", "B"]).columns_of(["z"])


def test_a_description_named_set_builds_a_template_from_the_file(shared_data):
    from mocaplabel import io

    take = shared_data / "c3d_samples" / "sample00_Motion_Analysis_Corporation_Walk1.c3d"
    sets = pathlib.Path(__file__).resolve().parents[2] / "bench" / "markersets"
    markerset = load_markerset(str(sets / "mac_full_body_25.markerset.json"))
    model = model_from_capture(markerset, io.read_capture(str(take)))
    assert model.rest.shape == (25, 3) and np.isfinite(model.rest).all()
