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
