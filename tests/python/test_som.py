"""The SOM labeler's bindings against the NumPy reading in som_reference.py."""

import numpy as np
import pytest

import mocaplabel
from mocaplabel import _core
from mocaplabel.labeling import label_points

import som_reference as ref


def random_model(rng, markers=10, segments=4):
    """A random marker tree: segment s hangs from a random earlier one."""
    parents = [-1] + [int(rng.integers(0, s)) for s in range(1, segments)]
    marker_segments = [m % segments for m in range(markers)]
    ms = mocaplabel.MarkerSet("random", [f"s{i}" for i in range(segments)], parents,
                              [f"m{i}" for i in range(markers)], marker_segments)
    rest = rng.normal(size=(markers, 3)) * [0.25, 0.15, 0.6] + [0, 0, 1]
    return mocaplabel.SkeletonModel(ms, rest)


def rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def random_take(rng, model, frames=6, extra_slots=2, drop=0.1):
    """The model moved rigidly and jittered, slots shuffled per frame, some points missing."""
    rest = np.asarray(model.rest)
    m = len(rest)
    pts = np.full((frames, m + extra_slots, 3), np.nan, np.float32)
    R, t = rotation(rng), rng.normal(size=3)
    truth = np.full((frames, m + extra_slots), -1)
    for f in range(frames):
        a = 0.03 * f
        small = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        x = (rest @ small.T) @ R.T + t + 0.01 * f + rng.normal(scale=0.003, size=rest.shape)
        keep = rng.random(m) >= (drop if f > 0 else 0.0)
        slots = rng.permutation(m + extra_slots)[:m]
        pts[f, slots[keep]] = x[keep]
        truth[f, slots[keep]] = np.flatnonzero(keep)
    return pts, truth


@pytest.fixture(params=range(4))
def case(request):
    rng = np.random.default_rng(100 + request.param)
    model = random_model(rng, markers=int(rng.integers(6, 14)), segments=int(rng.integers(2, 6)))
    pts, _ = random_take(rng, model)
    return model, pts, request.param


def test_params_defaults_keywords_and_repr():
    p = _core.SomParams()
    assert (p.epsilon, p.sigma, p.lpm, p.max_iterations, p.tolerance) == (0.049, 0.03, 0.4, 50, 1e-4)
    assert p.symmetric_lengths is False  # the paper's length step unless asked
    q = _core.SomParams(epsilon=0.1, max_iterations=7)
    assert q.epsilon == 0.1 and q.max_iterations == 7 and q.sigma == 0.03
    q.lpm = 0.25
    assert "lpm=0.25" in repr(q)


def test_initialisation_matches_numpy(case):
    model, pts, _ = case
    cloud = pts[0]
    got = _core.som_initialise(model, cloud)
    want = ref.initialise(np.asarray(model.rest), cloud[np.isfinite(cloud).all(axis=1)].astype(np.float64))
    assert got.shape == (model.marker_set.marker_count, 3) and got.dtype == np.float64
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_labeling_matches_numpy_point_for_point(case):
    model, pts, seed = case
    # A loose tolerance, so that frames stop both by convergence and at the cap.
    params = _core.SomParams(max_iterations=40, tolerance=3e-4)
    got = _core.som_label(model, pts, params, seed=seed)
    labels, conf, positions, iterations = ref.label(model, pts, max_iterations=40, tolerance=3e-4, seed=seed)
    assert (got.iterations < 40).any()
    np.testing.assert_array_equal(got.iterations, iterations)
    np.testing.assert_allclose(got.positions, positions, atol=1e-5)
    np.testing.assert_array_equal(got.labels, labels)
    np.testing.assert_allclose(got.confidence, conf, atol=1e-5)


def test_symmetric_length_option_matches_numpy(case):
    model, pts, seed = case
    got = _core.som_label(model, pts, _core.SomParams(max_iterations=10, symmetric_lengths=True), seed=seed)
    labels, _, positions, iterations = ref.label(model, pts, max_iterations=10, seed=seed, symmetric_lengths=True)
    np.testing.assert_array_equal(got.iterations, iterations)
    np.testing.assert_allclose(got.positions, positions, atol=1e-5)
    np.testing.assert_array_equal(got.labels, labels)


def test_random_stream_matches_numpy():
    # The shuffles are the one place where the two readings could silently disagree.
    rng = ref.frame_stream(12345, 7)
    assert ref.shuffled(10, rng) != list(range(10))
    # Known splitmix64 outputs for state 0 (from the reference C implementation).
    s = ref.SplitMix64(0)
    assert [s.next() for _ in range(2)] == [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4]


def test_empty_frame_keeps_neurons_and_uses_no_iteration():
    rng = np.random.default_rng(5)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=4, drop=0.0)
    pts[2] = np.nan
    lab = _core.som_label(model, pts)
    assert lab.iterations[2] == 0 and lab.iterations[1] > 0
    np.testing.assert_array_equal(lab.positions[2], lab.positions[1])
    assert (lab.labels[2] == -1).all() and (lab.confidence[2] == 0).all()


def test_labels_only_where_points_are():
    rng = np.random.default_rng(6)
    model = random_model(rng)
    pts, truth = random_take(rng, model, frames=3)
    lab = _core.som_label(model, pts)
    present = np.isfinite(pts).all(axis=2)
    assert ((lab.labels >= 0) == present).all()
    assert ((lab.confidence > 0) <= present).all() and (lab.confidence <= 1).all()


def test_same_seed_same_result():
    rng = np.random.default_rng(8)
    model = random_model(rng)
    pts, _ = random_take(rng, model)
    a, b = _core.som_label(model, pts, seed=3), _core.som_label(model, pts, seed=3)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.labels, b.labels)


def test_error_metric_matches_direct_numpy(case):
    model, pts, seed = case
    lab = _core.som_label(model, pts, _core.SomParams(max_iterations=20), seed=seed)
    per_frame, mean = _core.som_error(lab, pts, max_iterations=20)
    want_frames, want_mean = ref.error(lab.labels, lab.positions, lab.iterations, pts, 20)
    np.testing.assert_allclose(per_frame, want_frames, rtol=1e-9)
    assert mean == pytest.approx(want_mean, rel=1e-12)


def test_error_metric_is_nan_for_frames_without_points():
    rng = np.random.default_rng(9)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=3)
    pts[1] = np.nan
    per_frame, mean = _core.som_error(_core.som_label(model, pts), pts)
    assert np.isnan(per_frame[1]) and np.isfinite(per_frame[[0, 2]]).all()
    assert mean == pytest.approx(np.nanmean(per_frame))


def test_grid_search_shape_argmin_and_cells():
    rng = np.random.default_rng(10)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=4)
    eps, sig, lpm = [0.02, 0.049, 0.1], [0.02, 0.05], [0.2, 0.4, 0.8, 1.0]
    errors, best = _core.som_grid_search(model, pts, eps, sig, lpm, max_iterations=15, seed=2)
    assert errors.shape == (3, 2, 4) and np.isfinite(errors).all()
    i, j, k = np.unravel_index(np.argmin(errors), errors.shape)
    assert best == (eps[i], sig[j], lpm[k])
    # One cell is exactly a labeling run scored by som_error.
    lab = _core.som_label(model, pts, _core.SomParams(epsilon=eps[1], sigma=sig[0], lpm=lpm[2], max_iterations=15),
                          seed=2)
    assert errors[1, 0, 2] == pytest.approx(_core.som_error(lab, pts, 15)[1], rel=1e-12)
    sym, _ = _core.som_grid_search(model, pts, [0.049], [0.02], [0.8], max_iterations=15, symmetric_lengths=True,
                                   seed=2)
    lab = _core.som_label(model, pts, _core.SomParams(epsilon=0.049, sigma=0.02, lpm=0.8, max_iterations=15,
                                                      symmetric_lengths=True), seed=2)
    assert sym[0, 0, 0] == pytest.approx(_core.som_error(lab, pts, 15)[1], rel=1e-12)
    assert sym[0, 0, 0] != pytest.approx(errors[1, 0, 2], rel=1e-9)


def test_progress_is_reported_and_can_cancel():
    rng = np.random.default_rng(11)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=5)
    calls = []
    _core.som_label(model, pts, progress=lambda d, t: calls.append((d, t)))
    assert calls[0] == (0, 5) and calls[-1] == (5, 5)

    def broken(done, total):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        _core.som_label(model, pts, progress=broken)
    with pytest.raises(mocaplabel.Cancelled):
        _core.som_label(model, pts, progress=lambda d, t: d < 2)
    grid_calls = []
    _core.som_grid_search(model, pts, [0.05], [0.03], [0.2, 0.4], progress=lambda d, t: grid_calls.append((d, t)))
    assert grid_calls[-1] == (10, 10)
    with pytest.raises(mocaplabel.Cancelled):
        _core.som_grid_search(model, pts, [0.05], [0.03], [0.2, 0.4], progress=lambda d, t: False)


def test_label_points_dispatches_to_the_som():
    rng = np.random.default_rng(12)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=3)
    lab = label_points(model, pts, method="som", params={"epsilon": "0.06", "max_iterations": 9}, seed=4)
    direct = _core.som_label(model, pts, _core.SomParams(epsilon=0.06, max_iterations=9), seed=4)
    np.testing.assert_array_equal(lab.labels, direct.labels)
    assert lab.iterations.max() <= 9


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(epsilon=float("nan")), "epsilon"),
        (dict(epsilon=0.0), "epsilon"),
        (dict(sigma=0.0), "sigma"),
        (dict(sigma=float("inf")), "sigma"),
        (dict(lpm=-0.1), "lpm"),
        (dict(max_iterations=0), "max_iterations"),
        (dict(tolerance=float("nan")), "tolerance"),
    ],
)
def test_bad_params_raise_value_error(kwargs, message):
    rng = np.random.default_rng(13)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=2)
    with pytest.raises(ValueError, match=message):
        _core.som_label(model, pts, _core.SomParams(**kwargs))


def test_bad_input_raises_value_error():
    rng = np.random.default_rng(14)
    model = random_model(rng)
    pts, _ = random_take(rng, model, frames=3)
    with pytest.raises(ValueError, match=r"shape \(frames, points, 3\)"):
        _core.som_label(model, pts[0])
    with pytest.raises(ValueError, match=r"shape \(frames, points, 3\)"):
        _core.som_label(model, pts[..., :2])
    empty_first = pts.copy()
    empty_first[0] = np.nan
    with pytest.raises(ValueError, match="first frame has no points"):
        _core.som_label(model, empty_first)
    with pytest.raises(ValueError, match="no frames"):
        _core.som_label(model, pts[:0])
    with pytest.raises(ValueError, match="without points"):
        _core.som_initialise(model, np.full((4, 3), np.nan, np.float32))
    with pytest.raises(ValueError, match=r"shape \(points, 3\)"):
        _core.som_initialise(model, pts)
    lab = _core.som_label(model, pts)
    with pytest.raises(ValueError, match="labeling is for"):
        _core.som_error(lab, pts[:2])
    with pytest.raises(ValueError, match="max_iterations"):
        _core.som_error(lab, pts, max_iterations=0)
    with pytest.raises(ValueError, match="must not be empty"):
        _core.som_grid_search(model, pts, [], [0.03], [0.4])
    with pytest.raises(ValueError, match="sigma"):
        _core.som_grid_search(model, pts, [0.05], [0.03, -1.0], [0.4])
