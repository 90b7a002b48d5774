"""Round trips through every format: same floats, labels, rate and missing pattern."""

import os

import numpy as np
import pytest

import mocaplabel
from mocaplabel import _core
from mocaplabel.io import read_capture, to_z_up, write_capture

from io_fixtures import small_capture


def assert_same_points(a, b):
    np.testing.assert_array_equal(np.isnan(a.points), np.isnan(b.points))
    np.testing.assert_array_equal(a.points[~np.isnan(a.points)], b.points[~np.isnan(b.points)])


@pytest.mark.parametrize("ext", [".c3d", ".trc", ".exr"])
def test_round_trip_keeps_everything_in_metres(tmp_path, ext):
    cap = small_capture(units="m", up_axis="Y")
    path = tmp_path / f"take{ext}"
    write_capture(path, cap)
    back = read_capture(path)
    assert_same_points(cap, back)
    assert back.labels == cap.labels
    assert back.rate == cap.rate
    assert back.first_frame == 23
    assert back.up_axis == "Y"


def test_pc2_round_trip_keeps_points_and_start(tmp_path):
    cap = small_capture()
    path = tmp_path / "take.pc2"
    write_capture(path, cap)
    back = read_capture(path, rate=120.0)
    assert_same_points(cap, back)
    assert back.labels == ["P1", "P2", "P3", "P4"]  # PC2 has no names
    assert back.rate == 120.0 and back.first_frame == 23
    # The file is exactly the 32-byte header plus float32 xyz.
    assert os.path.getsize(path) == 32 + cap.points.size * 4
    assert open(path, "rb").read(12) == b"POINTCACHE2\0"


@pytest.mark.parametrize("ext", [".c3d", ".trc"])
def test_millimetre_files_read_back_to_the_same_floats(tmp_path, ext):
    cap = small_capture(units="mm")
    path = tmp_path / f"take{ext}"
    write_capture(path, cap)
    back = read_capture(path)
    assert back.meta["units"] == "mm"
    if ext == ".trc":
        assert_same_points(cap, back)  # the text is chosen to read back exactly
    else:
        # float32 millimetres cannot hold every float32 metre value: within one ulp.
        np.testing.assert_array_equal(np.isnan(cap.points), np.isnan(back.points))
        np.testing.assert_allclose(back.points, cap.points, rtol=2e-7, atol=0)


def test_c3d_residuals_round_trip_with_missing_and_filled(tmp_path):
    cap = small_capture()
    cap.residuals[1, 1] = 0.0        # filled
    cap.points[1, 1] = [0.5, 0.5, 0.5]
    write_capture(tmp_path / "r.c3d", cap)
    back = read_capture(tmp_path / "r.c3d")
    np.testing.assert_allclose(back.residuals, cap.residuals, atol=1e-8)  # metres, like the points
    assert back.residuals[1, 1] == 0.0
    assert (back.residuals[np.isnan(back.points[..., 0])] == -1).all()


def test_c3d_without_residuals_marks_present_samples_measured(tmp_path):
    cap = small_capture(residuals=False)
    write_capture(tmp_path / "n.c3d", cap)
    back = read_capture(tmp_path / "n.c3d")
    present = cap.present()
    assert (back.residuals[present] > 0).all() and (back.residuals[~present] < 0).all()


def test_c3d_beyond_255_labels_and_65535_frames_header_fields(tmp_path):
    cap = small_capture(frames=3, columns=300)
    write_capture(tmp_path / "wide.c3d", cap)
    back = read_capture(tmp_path / "wide.c3d")
    assert back.labels == cap.labels  # LABELS + LABELS2
    assert_same_points(cap, back)


def test_c3d_long_take_uses_trial_range(tmp_path):
    frames = 70000
    pts = np.zeros((frames, 1, 3), np.float32) + np.arange(frames, dtype=np.float32)[:, None, None] * 1e-4 + 1
    cap = mocaplabel.Capture(pts, ["A"], rate=1000.0, first_frame=5, meta={"units": "m"})
    write_capture(tmp_path / "long.c3d", cap)
    back = read_capture(tmp_path / "long.c3d")
    assert back.frames == frames and back.first_frame == 5
    assert_same_points(cap, back)


def test_exr_alpha_zero_and_nan_are_missing(tmp_path):
    cap = small_capture()
    write_capture(tmp_path / "c.exr", cap)
    back = read_capture(tmp_path / "c.exr")
    np.testing.assert_array_equal(back.present(), cap.present())


def test_z_up_turns_y_up_about_x():
    pts = np.array([[[1.0, 2.0, 3.0]]], np.float32)
    cap = mocaplabel.Capture(pts, ["A"], rate=60.0, up_axis="Y")
    z = to_z_up(cap)
    np.testing.assert_array_equal(z.points[0, 0], [1.0, -3.0, 2.0])
    assert z.up_axis == "Z"
    assert to_z_up(z) is z


def test_convert_chain_through_all_formats_keeps_points(tmp_path):
    cap = small_capture(units="m")
    path = tmp_path / "a.c3d"
    write_capture(path, cap)
    for ext in (".trc", ".exr", ".pc2", ".c3d"):
        nxt = tmp_path / f"b{ext}"
        write_capture(nxt, read_capture(path, rate=120.0), units="m")
        path = nxt
    assert_same_points(cap, read_capture(path))


def test_unknown_extension_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match="unknown capture format"):
        read_capture(tmp_path / "x.bvh")


def test_writer_rejects_bad_shapes(tmp_path):
    with pytest.raises(ValueError, match="labels"):
        _core.write_c3d(str(tmp_path / "x.c3d"), np.zeros((2, 3, 3), np.float32), ["a"], 60.0)
    with pytest.raises(ValueError, match="rate"):
        _core.write_trc(str(tmp_path / "x.trc"), np.zeros((2, 1, 3), np.float32), ["a"], 0.0)


@pytest.mark.parametrize("ext", [".c3d", ".trc", ".pc2"])
def test_empty_take_round_trips(tmp_path, ext):
    cap = mocaplabel.Capture(np.zeros((0, 2, 3), np.float32), ["A", "B"], rate=50.0, meta={"units": "m"})
    write_capture(tmp_path / f"e{ext}", cap)
    back = read_capture(tmp_path / f"e{ext}", rate=50.0)
    assert back.frames == 0 and back.columns == 2
