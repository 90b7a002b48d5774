"""Corrections: the file form, the Python API and the CLI hold them; on lab takes the labeler
gets wrong, a few corrections from the truth bring it right (the lab takes skip without
../shared/data)."""

import json

import numpy as np
import pytest

from mocaplabel import corrections, io, labeling, scenarios, scoring, synthetic
from mocaplabel.io import read_capture, write_capture
from test_cli import run


def small_take(seed=5):
    take = synthetic.make_take("full", frames=120, rate=60.0, tpose_frames=0, seed=seed)
    return take, scenarios.make_raw(take.truth, rng=2)


def test_the_file_form_names_columns_and_markers():
    data = [{"frame": 4, "column": "C2", "label": "LWRA"}, {"frame": 0, "column": "C0", "label": None}]
    assert corrections.from_json(data, ["C0", "C1", "C2"]) == [(4, 2, "LWRA"), (0, 0, None)]
    assert corrections.to_json([(4, 2, "LWRA")], ["C0", "C1", "C2"]) == [data[0]]


@pytest.mark.parametrize("data, message", [
    ({"frame": 0}, "a JSON list"),
    ([{"frame": 0, "column": "C0"}], "entry 0: expected an object with exactly"),
    ([{"frame": -1, "column": "C0", "label": None}], "entry 0: frame must be"),
    ([{"frame": True, "column": "C0", "label": None}], "entry 0: frame must be"),
    ([{"frame": 0, "column": "C0", "label": None}, {"frame": 0, "column": "X", "label": None}],
     "entry 1: the input has no column 'X'"),
    ([{"frame": 0, "column": "C0", "label": 3}], "label must be a marker name or null"),
])
def test_a_bad_file_names_the_entry(data, message):
    with pytest.raises(ValueError, match=message):
        corrections.from_json(data, ["C0", "C1"])


def test_label_points_holds_a_correction_and_names_bad_ones():
    take, raw = small_take()
    names = list(take.markerset.marker_names)
    slot = int(np.flatnonzero(raw.truth_labels[30] == 0)[0])  # marker 0's point at frame 30
    lab = labeling.label_points(take.model, raw.points, fragments=raw.fragments, corrections=[(30, slot, names[1])])
    labels = np.asarray(lab.labels)
    assert labels[30, slot] == 1 and (labels[30] == 1).sum() == 1
    som = labeling.label_points(take.model, raw.points, method="som", corrections=[(30, slot, None)])
    assert np.asarray(som.labels)[30, slot] == -1
    with pytest.raises(ValueError, match="'nope' is not a marker of the template"):
        labeling.label_points(take.model, raw.points, corrections=[(30, slot, "nope")])
    with pytest.raises(ValueError, match="frames 0 to 119"):
        labeling.label_points(take.model, raw.points, corrections=[(500, slot, None)])
    holed = raw.points.copy()
    holed[30, slot] = np.nan
    with pytest.raises(ValueError, match=r"correction 0 \(frame 30, column \d+\): no point there"):
        labeling.label_points(take.model, holed, corrections=[(30, slot, None)])


def test_cli_label_holds_the_corrections_file(tmp_path):
    take, raw = small_take()
    write_capture(tmp_path / "take.c3d", raw.as_capture(60.0, rng=3))
    synthetic.write_markerset_json(str(tmp_path / "template.json"), "full")
    source = read_capture(str(tmp_path / "take.c3d"))
    names = list(take.markerset.marker_names)
    column = int(np.flatnonzero(np.isfinite(source.points[40]).all(axis=1))[0])
    fix = [{"frame": 40, "column": source.labels[column], "label": names[3]}]
    (tmp_path / "fix.json").write_text(json.dumps(fix))
    run("label", tmp_path / "take.c3d", "-o", tmp_path / "labeled.c3d", "--template", tmp_path / "template.json",
        "--corrections", tmp_path / "fix.json")
    out = read_capture(str(tmp_path / "labeled.c3d"))
    np.testing.assert_allclose(out.points[40, out.labels.index(names[3])], source.points[40, column], atol=1e-5)
    (tmp_path / "bad.json").write_text(json.dumps([{"frame": 40, "column": "nope", "label": None}]))
    r = run("label", tmp_path / "take.c3d", "-o", tmp_path / "x.c3d", "--template", tmp_path / "template.json",
            "--corrections", tmp_path / "bad.json", check=False)
    assert r.returncode == 2 and "bad.json: entry 0: the input has no column 'nope'" in r.stderr
    assert not (tmp_path / "x.c3d").exists()


def corrected(model, raw, present, names, up_axis, most=3):
    """The accuracy after 0, 1, ... corrections, each told from the truth (scoring.next_correction)."""
    fixes, shares = [], []
    while True:
        labels = np.asarray(labeling.label_points(model, raw.points, fragments=raw.fragments, up_axis=up_axis,
                                                  corrections=fixes).labels)
        shares.append(scoring.score(labels, raw.truth_labels, present, len(names)).marker_accuracy)
        for frame, slot, label in fixes:  # every correction is held at its frame
            assert labels[frame, slot] == (names.index(label) if label else -1)
        if shares[-1] >= 0.995 or len(fixes) == most:
            return shares, labels
        frame, slot, marker = scoring.next_correction(labels, raw.truth_labels, present)
        fixes.append((frame, slot, names[marker] if marker >= 0 else None))


def test_a_correction_is_carried_past_the_gap_of_a_hidden_arm(shared_data):
    """The walk from another subject's static trial with the left arm hidden for 2 s: the labeler
    gets part of the take wrong; corrections at the first wrong frame bring it to 99.5 %, the arm
    right after it comes back too (the correction is carried past the gap, not only along its
    fragment)."""
    folder = shared_data / "opensim"
    from mocaplabel.markerset import load_markerset
    from mocaplabel.template import model_from_capture

    markerset = load_markerset(str(folder / "full_body_41.markerset.json"))
    walk = io.read_capture(str(folder / "subject01_walk1.trc"))
    model = model_from_capture(markerset, io.read_capture(str(folder / "subject02_static.trc")))
    truth = scenarios.truth_from_capture(walk, markerset)
    draw = scenarios.scenario_draw("arm", truth, walk.rate, walk.up_axis, markerset, ["humerus_l", "radius_l"],
                                   np.random.default_rng(3))
    names = list(markerset.marker_names)
    shares, labels = corrected(model, draw.raw, draw.present, names, walk.up_axis)
    assert shares[0] < 0.995, f"the labeler got this take right without corrections ({shares}): pick a harder one"
    assert shares[-1] >= 0.995, shares
    back = slice(draw.window[1] + 5, None)
    present, truth_labels = draw.present[back], draw.raw.truth_labels[back]
    arm = np.isin(truth_labels, [names.index(n) for n in names if "Elbow" in n or "Wrist" in n or "Bicep" in n])
    assert (labels[back][present & arm] == truth_labels[present & arm]).mean() >= 0.99
