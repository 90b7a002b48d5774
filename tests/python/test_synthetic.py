import itertools

import numpy as np
import pytest

import mocaplabel
from mocaplabel import synthetic


@pytest.fixture(scope="module")
def take():
    # 4 s keeps coordinates below 4 m, where float32 still resolves 1e-6 m distances.
    return synthetic.make_take("full", frames=240, rate=60.0, tpose_frames=60, seed=3)


def segment_groups(markerset):
    groups = {}
    for i, seg in enumerate(markerset.marker_segments):
        groups.setdefault(seg, []).append(i)
    return groups


def test_segments_stay_rigid(take):
    pts = take.truth.astype(np.float64)
    for seg, members in segment_groups(take.markerset).items():
        for a, b in itertools.combinations(members, 2):
            d = np.linalg.norm(pts[:, a] - pts[:, b], axis=1)
            assert np.ptp(d) < 1e-6, (take.markerset.segment_names[seg], a, b)


def test_distances_across_joints_do_change(take):
    # A rigid body overall would also pass the rigidity test: the joints must move.
    names = take.markerset.marker_names
    d = np.linalg.norm(take.truth[:, names.index("RFIN")] - take.truth[:, names.index("RASI")], axis=1)
    assert np.ptp(d) > 0.2


def test_starts_in_the_t_pose_and_then_moves(take):
    np.testing.assert_allclose(take.truth[: take.tpose_frames], np.broadcast_to(take.model.rest, (60, 46, 3)),
                               atol=1e-6)
    rest = take.model.rest
    names = take.markerset.marker_names
    # Arms straight out along X at shoulder height, fingers farthest out.
    for side, sign in (("R", 1), ("L", -1)):
        fin, sho = rest[names.index(side + "FIN")], rest[names.index(side + "SHO")]
        assert sign * (fin[0] - sho[0]) > 0.5 and abs(fin[2] - sho[2]) < 0.1
    centred = take.truth[-1] - take.truth[-1].mean(axis=0)
    assert np.abs(centred - (rest - rest.mean(axis=0))).max() > 0.2


def test_motion_is_smooth_including_the_blend_out_of_the_t_pose(take):
    acc = np.linalg.norm(np.diff(take.truth.astype(np.float64), 2, axis=0), axis=2) * take.rate ** 2
    assert acc.max() < 80.0          # m/s^2: hands waving, no jumps
    assert acc[: take.tpose_frames - 1].max() < 1e-3


def test_markers_are_distinct(take):
    pts = take.truth
    d = np.linalg.norm(pts[:, :, None] - pts[:, None, :], axis=3)
    d[:, np.arange(46), np.arange(46)] = np.inf
    assert d.min() > 0.03
    assert np.isfinite(pts).all()


def test_walks_forward_along_its_facing_direction():
    for yaw, direction in ((0.0, [0, 1]), (90.0, [-1, 0]), (180.0, [0, -1])):
        t = synthetic.make_take(frames=300, yaw=yaw, seed=1)
        travel = t.truth[-1].mean(axis=0) - t.truth[0].mean(axis=0)
        assert np.dot(travel[:2], direction) > 2.0
        assert np.linalg.norm(travel[:2] - np.dot(travel[:2], direction) * np.array(direction)) < 0.3


def test_yaw_and_offset_do_what_they_say():
    base = synthetic.make_take(frames=120, seed=5).truth.astype(np.float64)
    turned = synthetic.make_take(frames=120, seed=5, yaw=30.0, offset=(1.0, -2.0, 0.5)).truth
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    expected = base @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [1.0, -2.0, 0.5]
    np.testing.assert_allclose(turned, expected, atol=2e-6)


def test_scale_scales_the_body():
    small = synthetic.make_take(frames=150, seed=2, scale=1.0)
    tall = synthetic.make_take(frames=150, seed=2, scale=1.2)
    np.testing.assert_allclose(tall.model.rest, 1.2 * small.model.rest, atol=1e-12)
    np.testing.assert_allclose(synthetic.skeleton_model("full", 1.2).rest, tall.model.rest)
    # Same motion at another size: the whole take scales about the origin (feet on the floor).
    np.testing.assert_allclose(tall.truth, 1.2 * small.truth, atol=1e-5)


def test_seed_varies_the_motion_reproducibly():
    a = synthetic.make_take(frames=200, seed=1).truth
    np.testing.assert_array_equal(a, synthetic.make_take(frames=200, seed=1).truth)
    assert np.abs(a - synthetic.make_take(frames=200, seed=2).truth).max() > 0.05


def test_full_marker_set_shape():
    data = synthetic.marker_set_dict("full")
    s = mocaplabel.markerset_from_dict(data)
    assert 40 <= s.marker_count <= 50
    assert len(s.segment_names) == 15
    parents = {seg: p for seg, p in data["segments"].items()}
    assert parents["pelvis"] is None and parents["hand_l"] == "forearm_l" and parents["head"] == "torso"
    assert parents["foot_r"] == "shank_r" and parents["upperarm_r"] == "torso"
    rest = synthetic.rest_positions("full")
    for seg, members in segment_groups(s).items():
        assert 2 <= len(members) <= 4, s.segment_names[seg]
        if len(members) >= 3:       # not collinear: a plane's worth of spread
            sv = np.linalg.svd(rest[members] - rest[members].mean(axis=0), compute_uv=False)
            assert sv[1] > 0.01, s.segment_names[seg]


def test_left_and_right_are_not_mirror_images():
    names = synthetic.marker_set_dict("full")["markers"]
    rest = dict(zip(names, synthetic.rest_positions("full")))
    mirrored = [np.abs(rest["L" + m[1:]] - rest[m] * [-1, 1, 1]).max()
                for m in names if m.startswith("R") and "L" + m[1:] in rest]
    assert max(mirrored) > 0.03 and sum(d > 0.02 for d in mirrored) >= 4


def test_paper_set_is_a_column_subset_of_the_full_take():
    full = synthetic.make_take("full", frames=100, seed=4)
    paper = synthetic.make_take("paper", frames=100, seed=4)
    assert 18 <= paper.markerset.marker_count <= 22
    columns = [full.markerset.marker_names.index(m) for m in paper.markerset.marker_names]
    np.testing.assert_array_equal(paper.truth, full.truth[:, columns])


def test_template_file_round_trip(tmp_path):
    path = tmp_path / "synthetic.json"
    synthetic.write_markerset_json(str(path), "paper", scale=0.9)
    model = mocaplabel.model_from_markerset_file(str(path))
    np.testing.assert_allclose(model.rest, synthetic.skeleton_model("paper", 0.9).rest, atol=1e-6)
    assert model.marker_set.marker_names == synthetic.skeleton_model("paper").marker_set.marker_names


def test_as_capture_has_one_named_column_per_marker(take):
    cap = take.as_capture()
    assert cap.labels == take.markerset.marker_names
    assert cap.rate == 60.0 and cap.up_axis == "Z" and cap.missing_share() == 0.0
    np.testing.assert_array_equal(cap.points, take.truth)


@pytest.mark.parametrize("kwargs, message", [
    ({"markers": "tiny"}, "unknown synthetic marker set"),
    ({"frames": 0}, "frames"),
    ({"rate": 0.0}, "rate"),
    ({"scale": -1.0}, "scale"),
    ({"offset": (0, 1)}, "offset"),
])
def test_bad_arguments_raise_value_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        synthetic.make_take(**kwargs)
