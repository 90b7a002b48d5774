"""The command line, run as users run it: python3 -m mocaplabel in a subprocess."""

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import mocaplabel
from mocaplabel.io import read_capture, write_capture

from io_fixtures import small_capture

MARKERSET = "opensim/full_body_41.markerset.json"


def run(*args, check=True):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    r = subprocess.run([sys.executable, "-m", "mocaplabel", *map(str, args)], capture_output=True, text=True,
                       env=env, timeout=120)
    if check and r.returncode != 0:
        raise AssertionError(f"exit {r.returncode}: {r.stderr}")
    return r


def test_info_prints_counts(tmp_path):
    write_capture(tmp_path / "a.c3d", small_capture())
    out = run("info", tmp_path / "a.c3d").stdout
    assert "120 Hz" in out and "frames:  7" in out and "points:  4" in out and "M0, M1" in out


def test_convert_and_z_up(tmp_path):
    cap = small_capture(up_axis="Y")
    write_capture(tmp_path / "a.trc", cap)
    run("convert", tmp_path / "a.trc", tmp_path / "b.exr", "--z-up")
    back = read_capture(tmp_path / "b.exr")
    assert back.up_axis == "Z"
    np.testing.assert_allclose(back.points[..., 2], cap.points[..., 1], rtol=1e-6)


@pytest.mark.parametrize("args, message", [
    (["info", "/nonexistent/x.c3d"], "x.c3d"),
    (["info", "/tmp/x.bvh"], "unknown capture format"),
    (["convert", "/nonexistent/a.trc", "/tmp/b.c3d"], "a.trc"),
])
def test_bad_input_exits_2_without_traceback(args, message):
    r = run(*args, check=False)
    assert r.returncode == 2
    assert message in r.stderr and "Traceback" not in r.stderr


def test_corrupt_file_exits_2(tmp_path):
    (tmp_path / "bad.c3d").write_bytes(b"\x02\x50" + b"\x00" * 100)
    r = run("info", tmp_path / "bad.c3d", check=False)
    assert r.returncode == 2 and "bad.c3d" in r.stderr and "truncated" in r.stderr


def test_label_with_mismatched_template_exits_2(tmp_path, shared_data):
    write_capture(tmp_path / "t.c3d", small_capture())
    r = run("label", tmp_path / "t.c3d", "-o", tmp_path / "o.c3d", "--template", tmp_path / "t.c3d",
            "--markerset", shared_data / MARKERSET, "--method", "som", check=False)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "no trajectory for" in r.stderr or "not in this build" in r.stderr
    assert not (tmp_path / "o.c3d").exists()


def test_strip_writes_shuffled_fragments_and_a_key(tmp_path, shared_data):
    src = shared_data / "opensim" / "subject02_static.trc"
    run("strip", src, tmp_path / "raw.trc", "--key", tmp_path / "key.json", "--seed", "4", "--gaps", "0.05")
    raw = read_capture(tmp_path / "raw.trc")
    key = json.loads((tmp_path / "key.json").read_text())
    orig = read_capture(src)
    assert raw.columns > orig.columns  # gaps cut trajectories into fragments
    assert all(re.fullmatch(r"\*\d+", n) for n in raw.labels)
    assert [c["column"] for c in key["columns"]] == raw.labels
    # Every fragment's points are the true marker's points over its frame range.
    for k, entry in enumerate(key["columns"][:40]):
        m = orig.column(entry["marker"])
        f = np.flatnonzero(raw.present()[:, k])
        assert f[0] + 1 == entry["first_frame"] and f[-1] + 1 == entry["last_frame"]
        np.testing.assert_allclose(raw.points[f, k], orig.points[f, m], atol=1e-6)


def strip_and_label(tmp_path, shared_data, template):
    # The static trial's 8 virtual joint centres are not markers of the set (and
    # no raw capture holds them): the stripped copy keeps the set's 41 markers.
    src = shared_data / "opensim" / "subject02_static.trc"
    run("strip", src, tmp_path / "raw.c3d", "--key", tmp_path / "key.json", "--seed", "1", "--gaps", "0.03",
        "--markerset", shared_data / MARKERSET)
    r = run("label", tmp_path / "raw.c3d", "-o", tmp_path / "labeled.c3d", "--template", template,
            "--markerset", shared_data / MARKERSET, "--method", "som", "--score", tmp_path / "key.json")
    accuracy = float(re.search(r"accuracy: ([\d.]+) %", r.stdout).group(1))
    return r, accuracy


def test_label_stripped_copy_back_with_its_own_template(tmp_path, shared_data):
    template = shared_data / "opensim" / "subject02_static.trc"
    r, accuracy = strip_and_label(tmp_path, shared_data, template)
    print(r.stdout)
    assert "labeled 300 frames, 41 markers" in r.stdout
    out = read_capture(tmp_path / "labeled.c3d")
    assert out.labels[:41] == list(mocaplabel.load_markerset(str(shared_data / MARKERSET)).marker_names)
    assert accuracy == 100.0
    raw = read_capture(tmp_path / "raw.c3d")
    assert raw.columns > 41  # the gaps did cut trajectories into fragments


def test_label_with_another_subjects_template_prints_accuracy(tmp_path, shared_data):
    r, accuracy = strip_and_label(tmp_path, shared_data, shared_data / "opensim" / "subject01_static.trc")
    print(r.stdout)
    assert 0.0 <= accuracy <= 100.0


def test_bad_param_exits_2(tmp_path, shared_data):
    src = shared_data / "opensim" / "subject02_static.trc"
    r = run("label", src, "-o", tmp_path / "o.c3d", "--template", src, "--markerset", shared_data / MARKERSET,
            "--method", "som", "--param", "no_such_thing=1", check=False)
    assert r.returncode == 2 and "unknown parameter 'no_such_thing'" in r.stderr


def test_installed_command_labels_a_raw_take(tmp_path):
    """`pip install .` puts a `mocaplabel` command beside the interpreter; it labels
    a raw take (shuffled fragments, gaps) with the default method."""
    from mocaplabel import scenarios, synthetic

    command = os.path.join(os.path.dirname(sys.executable), "mocaplabel")
    assert os.access(command, os.X_OK), f"no installed `mocaplabel` command beside {sys.executable}"
    take = synthetic.make_take("full", frames=120, rate=60.0, tpose_frames=20, seed=6)
    raw = scenarios.make_raw(scenarios.random_gaps(take.truth, share=0.03, rng=1), rng=2)
    write_capture(tmp_path / "take.c3d", raw.as_capture(60.0, rng=3))
    synthetic.write_markerset_json(str(tmp_path / "template.json"), "full")
    r = subprocess.run([command, "label", tmp_path / "take.c3d", "-o", tmp_path / "labeled.c3d",
                        "--template", tmp_path / "template.json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    labeled = read_capture(tmp_path / "labeled.c3d")
    assert labeled.labels[:len(take.markerset.marker_names)] == list(take.markerset.marker_names)
    markers = len(take.markerset.marker_names)
    seen = labeled.present()[:, :markers]
    err = np.linalg.norm(labeled.points[:, :markers][seen] - take.truth[seen], axis=1)
    assert seen.mean() > 0.9 and (err < 1e-3).mean() > 0.99


def test_label_with_a_set_named_by_point_descriptions(tmp_path, shared_data):
    """Motion Analysis names the medial and lateral knee markers alike (RKNE twice); the
    marker set names them by their descriptions, and the CLI finds them there as Python does."""
    import pathlib

    take = shared_data / "c3d_samples" / "sample00_Motion_Analysis_Corporation_Walk1.c3d"
    markerset = pathlib.Path(__file__).resolve().parents[2] / "bench" / "markersets" / "mac_full_body_25.markerset.json"
    run("strip", take, tmp_path / "raw.c3d", "--key", tmp_path / "key.json", "--seed", "2", "--gaps", "0.02",
        "--markerset", markerset)
    r = run("label", tmp_path / "raw.c3d", "-o", tmp_path / "labeled.c3d", "--template", take,
            "--markerset", markerset, "--score", tmp_path / "key.json")
    assert "labeled 151 frames, 25 markers" in r.stdout
    # The names found in the descriptions: most labels right (the rest is the labeler's own
    # accuracy on this take, from a template of the whole walk).
    accuracy = float(re.search(r"accuracy: ([\d.]+) %", r.stdout).group(1))
    assert accuracy > 80.0


@pytest.mark.parametrize("frames, message", [(0, "the take has no frames"), (5, "every sample is missing")])
@pytest.mark.parametrize("method", ["robust", "som"])
def test_label_a_take_with_nothing_to_label_exits_2(tmp_path, frames, message, method):
    from mocaplabel import Capture, synthetic

    empty = Capture(np.full((frames, 4, 3), np.nan, np.float32), [f"*{k}" for k in range(4)], 100.0)
    write_capture(tmp_path / "empty.c3d", empty)
    synthetic.write_markerset_json(str(tmp_path / "template.json"), "full")
    r = run("label", tmp_path / "empty.c3d", "-o", tmp_path / "out.c3d", "--template", tmp_path / "template.json",
            "--method", method, check=False)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "out.c3d").exists()


def test_label_reports_the_subject_it_measured(tmp_path):
    """`label` prints the subject's size over the template's and --subject writes every
    measured distance as JSON."""
    from mocaplabel import scenarios, synthetic

    take = synthetic.make_take("full", frames=160, rate=60.0, tpose_frames=0, seed=5, scale=1.08)
    raw = scenarios.make_raw(take.truth, rng=2)
    write_capture(tmp_path / "take.c3d", raw.as_capture(60.0, rng=3))
    synthetic.write_markerset_json(str(tmp_path / "template.json"), "full")
    r = run("label", tmp_path / "take.c3d", "-o", tmp_path / "labeled.c3d", "--template", tmp_path / "template.json",
            "--subject", tmp_path / "subject.json")
    scale = float(re.search(r"subject: ([\d.]+) x the template's size", r.stdout).group(1))
    assert scale == pytest.approx(1.08, abs=0.01)
    data = json.loads((tmp_path / "subject.json").read_text())
    assert data["scale"] == pytest.approx(scale, abs=1e-3)
    assert set(data["segment_scales"]) >= {"pelvis", "thigh_r", "head"}
    rigid = [d for d in data["distances"] if d["rigid"]]
    assert rigid and all(d["measured"] == pytest.approx(1.08 * d["template"], rel=0.01) for d in rigid)
    assert not list(tmp_path.glob(".*.part"))  # written atomically: no temporary left
