"""What a person is pointed to after a run: warnings for a poor run, doubtful stretches per marker."""

import json

import numpy as np

from mocaplabel import review, synthetic
from mocaplabel.io import write_capture
from test_cli import run


def test_a_swap_along_a_trajectory_is_a_doubtful_stretch_of_both_markers():
    frames = 40
    labels = np.tile(np.array([0, 1, 2], dtype=np.int32), (frames, 1))
    labels[20:, 0], labels[20:, 1] = 1, 0  # columns 0 and 1 exchange their labels at frame 20
    confidence = np.ones(labels.shape, dtype=np.float32)
    present = np.ones(labels.shape, dtype=bool)
    fit = np.full((frames, 3), 0.001)
    stretches = review.doubtful_stretches(["A", "B", "C"], labels, confidence, present, fit)
    assert [(s.marker, s.start, s.end, s.reasons, s.markers) for s in stretches] == [
        ("A", 19, 21, ["label change"], ["A", "B"]), ("B", 19, 21, ["label change"], ["B", "A"])]


def test_a_gap_is_no_label_change_but_poor_fits_and_low_confidence_are_doubtful():
    frames = 60
    labels = np.tile(np.array([0, 1], dtype=np.int32), (frames, 1))
    present = np.ones(labels.shape, dtype=bool)
    labels[10:15, 0], present[10:15, 0] = -1, False  # a gap: the point is gone, not relabeled
    confidence = np.ones(labels.shape, dtype=np.float32)
    confidence[30:33, 1] = 0.2
    fit = np.full((frames, 2), 0.001)
    fit[40:44, 0] = 0.06
    fit[47, 0] = 0.06  # within JOIN_FRAMES of the others: one stretch
    stretches = review.doubtful_stretches(["A", "B"], labels, confidence, present, fit)
    assert [(s.marker, s.start, s.end, s.reasons) for s in stretches] == [
        ("A", 40, 48, ["poor fit"]), ("B", 30, 33, ["low confidence"])]


def test_run_warnings_name_each_poor_measure_and_none_for_a_good_run():
    assert review.run_warnings(0.97, 0.99, 0.01) == []
    poor = review.run_warnings(0.64, 0.3, 0.2)
    assert len(poor) == 3 and poor[0].startswith("only 64 %") and "20 %" in poor[1] and "0.30" in poor[2]
    labels = np.array([[0, -1], [0, 1]])
    present = np.ones((2, 2), dtype=bool)
    fit = np.array([[0.001, np.nan], [0.001, 0.001]])
    # 3 of 4 marker samples labeled: 75 %
    assert review.assess(labels, np.ones((2, 2)), present, fit)[0].startswith("only 75 %")


def test_cli_label_warns_on_stderr_when_the_template_is_no_body(tmp_path):
    take = synthetic.make_take("full", frames=200, rate=60.0, tpose_frames=0, seed=5)
    from mocaplabel import scenarios

    raw = scenarios.make_raw(take.truth, rng=2)
    write_capture(tmp_path / "take.c3d", raw.as_capture(60.0, rng=3))
    good = synthetic.marker_set_dict("full")
    good["rest_positions"] = {m: take.model.rest[i].tolist() for i, m in enumerate(take.markerset.marker_names)}
    (tmp_path / "good.json").write_text(json.dumps(good))
    r = run("label", tmp_path / "take.c3d", "-o", tmp_path / "a.c3d", "--template", tmp_path / "good.json")
    assert "warning" not in r.stderr
    rng = np.random.default_rng(0)
    bad = dict(good, rest_positions={m: (np.asarray(p) + rng.normal(0, 0.15, 3)).tolist()
                                     for m, p in good["rest_positions"].items()})
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    r = run("label", tmp_path / "take.c3d", "-o", tmp_path / "b.c3d", "--template", tmp_path / "bad.json")
    assert r.returncode == 0 and "mocaplabel: warning:" in r.stderr, r.stderr
