"""Every lab file of ../shared/data reads, with the counts its README states."""

import numpy as np

from mocaplabel.io import read_capture

# name: (rate, frames, points) where the data README gives them.
EXPECTED = {
    "opensim/subject01_static.trc": (60, 300, 49),
    "opensim/subject01_walk1.trc": (60, 151, 41),
    "opensim/subject02_static.trc": (60, 300, 49),
    "opensim/subject02_running.trc": (60, 600, 41),
    "c3d_samples/sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d": (120, 264, 51),
    "c3d_samples/sample00_Motion_Analysis_Corporation_Walk1.c3d": (60, 151, 49),
    "c3d_samples/sample00_Innovative_Sports_Training_Gait_with_EMG.c3d": (60, None, None),
    "c3d_samples/sample00_Vicon_Motion_Systems_pyCGM2_lower_limb_CGM24_Walking01.c3d": (100, None, 171),
    "c3d_samples/sample01_Eb015pi.c3d": (50, None, 26),
}


def test_every_shared_file_reads(shared_data):
    files = sorted(shared_data.glob("*/*.c3d")) + sorted(shared_data.glob("*/*.trc"))
    assert files
    for path in files:
        cap = read_capture(path)
        assert cap.frames > 0 and cap.columns > 0, path
        assert 10 <= cap.rate <= 1000, path
        assert len(cap.labels) == cap.columns
        assert cap.present().any(axis=0).sum() > 0
        # Metres: a lab's volume, not millimetres.
        assert np.nanmax(np.abs(cap.points)) < 20, path
        rel = str(path.relative_to(shared_data))
        if rel in EXPECTED:
            rate, frames, points = EXPECTED[rel]
            assert cap.rate == rate, rel
            assert frames is None or cap.frames == frames, rel
            assert points is None or cap.columns == points, rel


def test_eb015_processor_formats_agree(shared_data):
    names = ["pi", "pr", "si", "vr"]
    caps = [read_capture(shared_data / "c3d_samples" / f"sample01_Eb015{n}.c3d") for n in names]
    ref = caps[0]
    assert 0.015 < ref.missing_share() < 0.025  # about 1.9 % per the README
    for cap in caps[1:]:
        np.testing.assert_array_equal(cap.present(), ref.present())
        np.testing.assert_allclose(cap.points, ref.points, atol=1e-6, rtol=0)
        assert cap.labels == ref.labels and cap.rate == ref.rate


def test_analog_is_skipped_so_frames_do_not_drift(shared_data):
    # With EMG between the frames, a wrong frame size would shear trajectories
    # apart; a walking foot moves a few cm per frame at most.
    cap = read_capture(shared_data / "c3d_samples" / "sample00_Innovative_Sports_Training_Gait_with_EMG.c3d")
    steps = np.linalg.norm(np.diff(cap.points, axis=0), axis=2)
    assert np.nanmax(steps) < 0.2


def test_walk1_empty_virtual_points(shared_data):
    cap = read_capture(shared_data / "c3d_samples" / "sample00_Motion_Analysis_Corporation_Walk1.c3d")
    assert 0.14 < cap.missing_share() < 0.18  # 16 % per the README


def test_trc_is_y_up_millimetres(shared_data):
    cap = read_capture(shared_data / "opensim" / "subject01_walk1.trc")
    assert cap.up_axis == "Y" and cap.meta["units"] == "mm"
    # Standing subject: the Y coordinates are heights of about 0..1.9 m.
    assert 0.5 < np.nanmedian(cap.points[..., 1]) < 1.5
    z = read_capture(shared_data / "opensim" / "subject01_walk1.trc", z_up=True)
    np.testing.assert_array_equal(z.points[..., 2], cap.points[..., 1])
