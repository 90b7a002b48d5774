"""The batch command as users run it: a fresh Blender with only the unzipped
add-on, `--python-expr "import mocap_labeler.batch as b; b.main()" -- label ...`."""

import bpy
import numpy as np
import pytest

from blender_subprocess import run_batch, unzip_addon
from conftest import FIXTURES
from fixture_scenes import make_fixtures
from label_checks import exported_share_right, write_raw_take

RIG_SCENE = FIXTURES / "04_rig_with_markers.blend"


@pytest.fixture(scope="module")
def user_scripts(tmp_path_factory):
    return unzip_addon(tmp_path_factory.mktemp("batch") / "user")


def blend_contents(path):
    """(object names, collection names) of a .blend, read without opening it."""
    with bpy.data.libraries.load(str(path)) as (src, _dst):
        return set(src.objects), set(src.collections)


def test_label_scene_source_with_rig_and_export(user_scripts, tmp_path):
    out, trc = tmp_path / "labeled.blend", tmp_path / "labeled.trc"
    done = run_batch(["label", "--source", "Unlabeled", "--rig", "Rig", "-o", str(out), "--export", str(trc)],
                     user_scripts, blend=RIG_SCENE)
    assert done.returncode == 0, done.stderr
    assert "labeled" in done.stdout and str(out) in done.stdout
    objects, collections = blend_contents(out)
    assert "Unlabeled labeled" in collections
    assert "Unlabeled skeleton" in objects
    assert "Rig" in objects and "Unlabeled" in collections  # the sources are kept
    from mocap_labeler.mocaplabel import io

    labeled = io.read_capture(str(trc))
    assert sorted(labeled.labels) == sorted(make_fixtures.marker_names())
    assert labeled.frames == 160 and labeled.rate == pytest.approx(100.0)
    assert labeled.present().mean() > 0.9
    assert sorted(p.name for p in tmp_path.iterdir()) == ["labeled.blend", "labeled.trc"]


def test_label_file_input_with_static_template(user_scripts, tmp_path):
    take, take_path, template = write_raw_take(tmp_path, frames=90, seed=3, gap_share=0.03)
    out, c3d = tmp_path / "out.blend", tmp_path / "labeled.c3d"
    done = run_batch(["label", str(take_path), "-o", str(out), "--template", str(template), "--export", str(c3d)],
                     user_scripts, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    labeled, right = exported_share_right(c3d, take)
    assert labeled.labels == list(take.markerset.marker_names)
    assert labeled.frames == 90 and labeled.rate == pytest.approx(60.0)
    assert right > 0.95
    assert labeled.present().mean() > 0.9


def test_usage_errors_exit_2_with_the_reason(user_scripts, tmp_path):
    out = tmp_path / "out.blend"
    done = run_batch(["label", "-o", str(out), "--rig", "Rig"], user_scripts)
    assert done.returncode == 2
    assert "give either an INPUT file or --source NAME" in done.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv, reason", [
    (["label", "x.c3d", "-o", "out.txt", "--rig", "R"], "must be a .blend"),
    (["label", "x.c3d", "--source", "S", "-o", "o.blend", "--rig", "R"], "not both"),
    (["label", "x.c3d", "-o", "o.blend"], "--rig ARMATURE or --template"),
    (["label", "x.c3d", "-o", "o.blend", "--rig", "R", "--template", "t.json"], "--rig ARMATURE or --template"),
    (["label", "x.c3d", "-o", "o.blend", "--rig", "R", "--export", "o.exr"], "writes .c3d or .trc"),
    (["label", "x.c3d", "-o", "o.blend", "--rig", "R", "--param", "sigma"], "KEY=VALUE"),
    (["label", "x.c3d", "-o", "o.blend", "--rig", "R", "--method", "magic"], "invalid choice"),
    (["relabel"], "invalid choice"),
])
def test_command_line_checks(argv, reason):
    from mocap_labeler import batch

    with pytest.raises(batch.UsageError, match=reason):
        batch.parse_args(argv)


def test_command_line_takes_params_and_blender_args():
    from mocap_labeler import batch

    argv = ["blender", "-b", "--python-expr", "x", "--", "label", "t.trc", "-o", "o.blend", "--template",
            "s.trc", "--markerset", "m.json", "--method", "som", "--param", "sigma=0.5", "--param", "lpm = 3"]
    args = batch.parse_args(batch.script_args(argv))
    assert (args.input, args.output, args.template, args.markerset) == ("t.trc", "o.blend", "s.trc", "m.json")
    assert args.method == "som" and args.params == {"sigma": "0.5", "lpm": "3"}


def test_failed_run_exits_1_and_leaves_the_old_output(user_scripts, tmp_path):
    out = tmp_path / "out.blend"
    out.write_bytes(b"previous result")
    done = run_batch(["label", "--source", "NoSuchTake", "--rig", "Rig", "-o", str(out)], user_scripts,
                     blend=RIG_SCENE)
    assert done.returncode == 1
    assert "no object or collection named 'NoSuchTake'" in done.stderr
    assert "Traceback" not in done.stderr
    assert out.read_bytes() == b"previous result"
    assert [p.name for p in tmp_path.iterdir()] == ["out.blend"]


def test_missing_input_file_is_named(empty_scene, tmp_path):
    from mocap_labeler import batch
    from mocap_labeler.errors import USER_ERRORS, user_message

    args = batch.parse_args(["label", str(tmp_path / "missing.trc"), "-o", str(tmp_path / "o.blend"),
                             "--template", str(tmp_path / "t.json")])
    with pytest.raises(USER_ERRORS) as error:
        batch.run(args, log=lambda _line: None)
    assert "missing.trc" in user_message(error.value)
    assert list(tmp_path.iterdir()) == []


def test_real_walk_labeled_from_its_static_trial(user_scripts, tmp_path):
    """OpenSim's subject 1 (Y-up, millimetres, 60 Hz): the walk labeled against the
    static trial, exported and compared with the lab's own labels."""
    from conftest import SHARED_DATA

    data = SHARED_DATA / "opensim"
    if not (data / "subject01_walk1.trc").is_file():
        pytest.skip(f"no shared data at {SHARED_DATA}")
    from mocap_labeler.mocaplabel import io

    out, trc = tmp_path / "walk.blend", tmp_path / "walk_labeled.trc"
    done = run_batch(["label", str(data / "subject01_walk1.trc"), "-o", str(out), "--template",
                      str(data / "subject01_static.trc"), "--markerset", str(data / "full_body_41.markerset.json"),
                      "--export", str(trc)], user_scripts)
    assert done.returncode == 0, done.stderr
    source, labeled = io.read_capture(str(data / "subject01_walk1.trc")), io.read_capture(str(trc))
    assert (labeled.frames, labeled.rate, labeled.first_frame, labeled.up_axis) == \
        (source.frames, source.rate, source.first_frame, source.up_axis)
    right = total = 0
    for m, name in enumerate(labeled.labels):
        c = source.column(name)
        seen = source.present()[:, c]
        both = seen & labeled.present()[:, m]
        right += int((np.linalg.norm(labeled.points[both, m] - source.points[both, c], axis=1) < 2e-3).sum())
        total += int(seen.sum())
    assert right / total > 0.9, f"{right / total:.1%} of the lab's samples labeled as the lab did"


def write_static(folder, take, extra: int = 1):
    """A labeled static trial of the synthetic subject (its T-pose frames) with `extra` markers the
    marker set does not name, as a C3D; and the bare marker set (no rest positions) as JSON."""
    from mocap_labeler.mocaplabel import Capture, io, synthetic

    static = take.truth[:20]
    points = np.concatenate([static, static[:, :extra] + 0.05], axis=1).astype(np.float32)
    labels = list(take.markerset.marker_names) + [f"EXTRA{i}" for i in range(extra)]
    path, markerset = folder / "static.c3d", folder / "set.json"
    io.write_capture(str(path), Capture(points, labels, 60.0))
    synthetic.write_markerset_json(str(markerset), "full", with_rest=False)
    return path, markerset


def test_make_rig_then_label_against_it(user_scripts, tmp_path):
    """The batch rig route: make-rig writes a template rig of the set's markers only (naming the
    one left out), and label --rig uses it as well as the file route does."""
    take, take_path, _template = write_raw_take(tmp_path, frames=90, seed=3, gap_share=0.03)
    static, markerset = write_static(tmp_path, take)
    rig_blend = tmp_path / "rig.blend"
    done = run_batch(["make-rig", str(static), "--markerset", str(markerset), "-o", str(rig_blend),
                      "--name", "Subject"], user_scripts)
    assert done.returncode == 0, done.stderr
    assert "left out (not in the marker set): EXTRA0" in done.stdout
    objects, _collections = blend_contents(rig_blend)
    assert "Subject" in objects and "EXTRA0" not in objects
    assert set(take.markerset.marker_names) <= objects
    out, c3d = tmp_path / "out.blend", tmp_path / "labeled.c3d"
    done = run_batch(["label", str(take_path), "--scene", str(rig_blend), "--rig", "Subject", "-o", str(out),
                      "--export", str(c3d)], user_scripts, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    from mocap_labeler.mocaplabel import io

    labeled = io.read_capture(str(c3d))  # in the rig's marker order
    assert sorted(labeled.labels) == sorted(take.markerset.marker_names)
    truth = take.truth[:, [list(take.markerset.marker_names).index(m) for m in labeled.labels]]
    seen = labeled.present()
    assert (np.linalg.norm(labeled.points[seen] - truth[seen], axis=1) < 1e-3).mean() > 0.95


def test_label_holds_a_corrections_file(user_scripts, tmp_path):
    import json

    from mocap_labeler.mocaplabel import io

    take, take_path, template = write_raw_take(tmp_path, frames=90, seed=3)
    raw = io.read_capture(str(take_path))
    column = int(np.flatnonzero(raw.present()[30])[0])
    names = list(take.markerset.marker_names)
    fix = tmp_path / "fix.json"
    fix.write_text(json.dumps([{"frame": 30, "column": raw.labels[column], "label": names[5]}]))
    out, c3d = tmp_path / "out.blend", tmp_path / "labeled.c3d"
    done = run_batch(["label", str(take_path), "-o", str(out), "--template", str(template), "--export", str(c3d),
                      "--corrections", str(fix)], user_scripts, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "1 correction held" in done.stdout
    labeled = io.read_capture(str(c3d))
    np.testing.assert_allclose(labeled.points[30, labeled.labels.index(names[5])], raw.points[30, column],
                               atol=1e-5)


def test_a_poor_result_warns_on_stderr_and_still_succeeds(user_scripts, tmp_path):
    import json

    take, take_path, template = write_raw_take(tmp_path, frames=90, seed=3)
    data = json.loads(template.read_text())
    rng = np.random.default_rng(0)
    data["rest_positions"] = {m: (np.asarray(p) + rng.normal(0, 0.15, 3)).tolist()
                              for m, p in data["rest_positions"].items()}
    template.write_text(json.dumps(data))
    done = run_batch(["label", str(take_path), "-o", str(tmp_path / "out.blend"), "--template", str(template)],
                     user_scripts, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "mocap_labeler: warning:" in done.stderr
