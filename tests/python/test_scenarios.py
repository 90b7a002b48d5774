import numpy as np
import pytest

import mocaplabel
from mocaplabel import scenarios, synthetic


@pytest.fixture(scope="module")
def take():
    return synthetic.make_take("full", frames=300, seed=11)


def present(a):
    return np.isfinite(a).all(axis=2)


def runs(mask_column):
    """(start, stop) of each True run of a 1-D bool array."""
    padded = np.concatenate([[False], mask_column, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2], edges[1::2]))


def test_random_gaps_remove_the_asked_share_and_leave_the_input(take):
    before = take.truth.copy()
    gapped = scenarios.random_gaps(take.truth, share=0.05, min_len=2, max_len=10, rng=1)
    np.testing.assert_array_equal(take.truth, before)
    assert abs((~present(gapped)).mean() - 0.05) < 1.0 / gapped[..., 0].size + 1e-12
    # Remaining samples are untouched, and gaps come in runs, not single samples.
    np.testing.assert_array_equal(gapped[present(gapped)], take.truth[present(gapped)])
    gaps = [b - a for m in range(gapped.shape[1]) for a, b in runs(~present(gapped)[:, m])]
    assert np.mean(gaps) > 2.0


def test_random_gaps_count_only_seen_samples():
    truth = np.zeros((100, 4, 3), np.float32)
    truth[:50] = np.nan
    gapped = scenarios.random_gaps(truth, share=0.1, rng=0)
    assert (~present(gapped[50:])).sum() == 20


def test_remove_markers_exactly_in_the_window(take):
    arm = scenarios.segment_markers(take.markerset, ["upperarm_l", "forearm_l", "hand_l"])
    assert len(arm) == 8
    out = scenarios.remove_markers(take.truth, arm, start_frame=100, n_frames=120)
    gone = ~present(out)
    assert gone[100:220, arm].all()
    assert gone.sum() == 120 * len(arm)
    with pytest.raises(ValueError, match="unknown segment"):
        scenarios.segment_markers(take.markerset, ["tail"])


def test_add_noise_has_the_asked_sigma_and_keeps_gaps(take):
    gapped = scenarios.random_gaps(take.truth, 0.1, rng=2)
    noisy = scenarios.add_noise(gapped, sigma_m=0.002, rng=3)
    np.testing.assert_array_equal(present(noisy), present(gapped))
    diff = (noisy - gapped)[present(gapped)]
    assert abs(diff.std() - 0.002) < 1e-4 and abs(diff.mean()) < 1e-4


@pytest.mark.parametrize("up_axis, up", [("Z", 2), ("Y", 1)])
def test_rotate_about_up_turns_about_the_centroid_line(take, up_axis, up):
    truth = take.truth if up_axis == "Z" else take.truth[..., [0, 2, 1]] * [1, 1, -1]
    turned = scenarios.rotate_about_up(truth, 90.0, up_axis)
    np.testing.assert_allclose(turned[..., up], truth[..., up])
    np.testing.assert_allclose(turned.reshape(-1, 3).mean(axis=0), truth.reshape(-1, 3).mean(axis=0), atol=1e-4)
    # Turning four times by 90 degrees is the identity; a quarter turn moves the take.
    back = truth
    for _ in range(4):
        back = scenarios.rotate_about_up(back, 90.0, up_axis)
    np.testing.assert_allclose(back, truth, atol=1e-4)
    assert np.abs(turned - truth).max() > 0.5
    # Counter-clockwise about +up: the walking direction turns from a to b.
    a, b = (up + 1) % 3, (up + 2) % 3
    step = truth[-1].mean(axis=0) - truth[0].mean(axis=0)
    step_turned = turned[-1].mean(axis=0) - turned[0].mean(axis=0)
    np.testing.assert_allclose([step_turned[a], step_turned[b]], [-step[b], step[a]], atol=1e-4)


def test_truth_from_capture_picks_columns_by_name(take):
    cap = take.as_capture()
    order = np.random.default_rng(0).permutation(cap.columns)
    shuffled = mocaplabel.Capture(cap.points[:, order], [cap.labels[i] for i in order] , cap.rate)
    np.testing.assert_array_equal(scenarios.truth_from_capture(shuffled, take.markerset), take.truth)
    short = mocaplabel.Capture(cap.points[:, 2:], cap.labels[2:], cap.rate)
    with pytest.raises(ValueError, match="RFHD, LFHD"):
        scenarios.truth_from_capture(short, take.markerset)


def test_ghosts_are_short_and_near_the_body(take):
    ghosts = scenarios.make_ghosts(take.truth, n_per_frame=3, rng=4, near=0.3, min_len=2, max_len=8)
    seen = present(ghosts)
    assert 2.4 < seen.sum(axis=1).mean() < 3.6
    lengths = [b - a for g in range(ghosts.shape[1]) for a, b in runs(seen[:, g])]
    # Runs in a lane never touch (a pause follows every ghost), so a run is one ghost.
    assert max(lengths) <= 8 and min(lengths) >= 1 and np.mean(lengths) > 3
    f, g = np.nonzero(seen)
    nearest = np.linalg.norm(take.truth[f] - ghosts[f, g][:, None], axis=2).min(axis=1)
    assert nearest.max() <= 0.3 + 0.25      # riding ghosts stay beside their marker; fixed ones lag a bit
    starts = [(a, lane) for lane in range(ghosts.shape[1]) for a, _ in runs(seen[:, lane])]
    first = np.array([np.linalg.norm(take.truth[a] - ghosts[a, lane], axis=1).min() for a, lane in starts])
    assert first.max() <= 0.3 + 1e-6 and first.min() >= 0.0


def test_make_raw_hides_labels_in_shuffled_slots(take):
    rng = np.random.default_rng(5)
    truth = scenarios.random_gaps(take.truth, 0.05, rng=rng)
    ghosts = scenarios.make_ghosts(truth, 2, rng)
    raw = scenarios.make_raw(truth, rng, ghosts=ghosts)
    slots_used = present(raw.points)
    counts = present(truth).sum(axis=1) + present(ghosts).sum(axis=1)
    np.testing.assert_array_equal(slots_used.sum(axis=1), counts)
    assert raw.slots == counts.max()
    # Points fill the first slots; empty slots carry -1 everywhere.
    assert (slots_used == (np.arange(raw.slots) < counts[:, None])).all()
    assert (raw.fragments[~slots_used] == -1).all() and (raw.truth_labels[~slots_used] == -1).all()
    # Every point is where the truth (or a ghost) says, and each frame holds exactly its points.
    f, s = np.nonzero(slots_used)
    is_marker = raw.truth_labels[f, s] >= 0
    np.testing.assert_array_equal(raw.points[f[is_marker], s[is_marker]],
                                  truth[f[is_marker], raw.truth_labels[f[is_marker], s[is_marker]]])
    for frame in range(0, raw.frames, 37):
        labels = raw.truth_labels[frame][raw.truth_labels[frame] >= 0]
        assert sorted(labels) == list(np.flatnonzero(present(truth)[frame]))
        ghost_pts = raw.points[frame][slots_used[frame] & (raw.truth_labels[frame] < 0)]
        expected = ghosts[frame][present(ghosts)[frame]]
        np.testing.assert_array_equal(np.sort(ghost_pts, axis=0), np.sort(expected, axis=0))
    # Shuffled: slot order does not follow marker order.
    in_order = [np.all(np.diff(raw.truth_labels[fr][raw.truth_labels[fr] >= 0]) > 0) for fr in range(raw.frames)]
    assert np.mean(in_order) < 0.05


def test_fragments_are_contiguous_runs_with_unique_ids(take):
    rng = np.random.default_rng(6)
    truth = scenarios.random_gaps(take.truth, 0.05, rng=rng)
    raw = scenarios.make_raw(truth, rng, ghosts=1.5)
    expected_runs = sum(len(runs(present(truth)[:, m])) for m in range(truth.shape[1]))
    assert (raw.fragment_truth >= 0).sum() == expected_runs
    ids = raw.fragments[raw.fragments >= 0]
    assert set(np.unique(ids)) == set(range(raw.n_fragments))
    first_frames = []
    for frag in range(raw.n_fragments):
        f, s = np.nonzero(raw.fragments == frag)
        assert np.array_equal(f, np.arange(f[0], f[0] + f.size))           # contiguous, one point a frame
        assert (raw.truth_labels[f, s] == raw.fragment_truth[frag]).all()   # one marker (or ghost) per run
        first_frames.append(f[0])
        m = raw.fragment_truth[frag]
        if m >= 0:           # a whole run: seen throughout, unseen just before and after
            assert present(truth)[f, m].all()
            assert f[0] == 0 or not present(truth)[f[0] - 1, m]
            assert f[-1] == raw.frames - 1 or not present(truth)[f[-1] + 1, m]
    assert np.all(np.diff(first_frames) >= 0)                               # numbered by first frame


def test_raw_as_capture_one_column_per_fragment(take):
    rng = np.random.default_rng(7)
    raw = scenarios.make_raw(scenarios.random_gaps(take.truth, 0.05, rng=rng), rng, ghosts=2)
    cap = raw.as_capture(60.0, up_axis="Z", names="Unlabeled {}", rng=8)
    assert cap.columns == raw.n_fragments and cap.labels[1] == "Unlabeled 1"
    ids = np.array(cap.meta["fragment_ids"])
    assert sorted(ids) == list(range(raw.n_fragments)) and not np.array_equal(ids, np.sort(ids))
    np.testing.assert_array_equal(cap.meta["truth_markers"], raw.fragment_truth[ids])
    for col in range(0, cap.columns, 7):
        f, s = np.nonzero(raw.fragments == ids[col])
        np.testing.assert_array_equal(np.flatnonzero(cap.present()[:, col]), f)
        np.testing.assert_array_equal(cap.points[f, col], raw.points[f, s])


def test_scenarios_are_seeded(take):
    def build(seed):
        rng = np.random.default_rng(seed)
        t = scenarios.add_noise(scenarios.random_gaps(take.truth, 0.05, rng=rng), 0.001, rng)
        return scenarios.make_raw(t, rng, ghosts=3)

    a, b, c = build(9), build(9), build(10)
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.fragments, b.fragments)
    assert a.points.shape != c.points.shape or not np.array_equal(a.points, c.points, equal_nan=True)


def test_bad_shapes_raise_value_error():
    with pytest.raises(ValueError, match="frames, markers, 3"):
        scenarios.make_raw(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="ghosts must have shape"):
        scenarios.make_raw(np.zeros((4, 2, 3)), ghosts=np.zeros((5, 1, 3)))
    with pytest.raises(ValueError, match="share"):
        scenarios.random_gaps(np.zeros((4, 2, 3)), share=1.5)


def test_swap_fragments_exchange_two_near_markers_mid_fragment(take):
    rng = np.random.default_rng(3)
    raw = scenarios.make_raw(take.truth, rng)
    swapped = scenarios.swap_fragments(raw, 6, rng)
    np.testing.assert_array_equal(swapped.truth_labels, raw.truth_labels)
    np.testing.assert_array_equal(np.isnan(swapped.points), np.isnan(raw.points))
    ok = swapped.fragments >= 0
    np.testing.assert_array_equal(ok, raw.fragments >= 0)
    # every fragment id stays one per frame; some now carry two markers, each a contiguous run
    for f in range(swapped.frames):
        ids = swapped.fragments[f][ok[f]]
        assert ids.size == np.unique(ids).size
    frag, truth = swapped.fragments[ok], swapped.truth_labels[ok]
    carried = {int(i): set(truth[frag == i].tolist()) for i in np.unique(frag)}
    two = [i for i, markers in carried.items() if len(markers) > 1]
    assert 2 <= len(two) <= 12  # 6 swaps: two fragments each (fewer if one is swapped twice)
    assert all(len(markers) == 1 for markers in
               ({int(i): set(raw.truth_labels[ok][raw.fragments[ok] == i].tolist())
                 for i in np.unique(raw.fragments[ok])}).values())


def test_swap_fragments_says_when_nothing_can_swap():
    truth = np.zeros((5, 1, 3), dtype=np.float32)  # one marker: no pair to swap
    with pytest.raises(ValueError, match="places to swap"):
        scenarios.swap_fragments(scenarios.make_raw(truth, np.random.default_rng(0)), 1, np.random.default_rng(0))


def test_cut_fragments_split_runs_where_the_marker_stays_seen(take):
    rng = np.random.default_rng(5)
    raw = scenarios.make_raw(take.truth, rng)
    cut = scenarios.cut_fragments(raw, 15, rng)
    np.testing.assert_array_equal(cut.points, raw.points)
    np.testing.assert_array_equal(cut.truth_labels, raw.truth_labels)
    assert cut.n_fragments == raw.n_fragments + 15
    ok = cut.fragments >= 0
    np.testing.assert_array_equal(ok, raw.fragments >= 0)
    frag, truth = cut.fragments[ok], cut.truth_labels[ok]
    # each fragment, old or new, still carries one marker, the one fragment_truth names
    for i in np.unique(frag):
        assert set(truth[frag == i].tolist()) == {int(cut.fragment_truth[i])}
    # every cut falls inside a visible run: the new fragment's first frame had the marker seen before it
    for i in range(raw.n_fragments, cut.n_fragments):
        f, s = np.argwhere(cut.fragments == i)[0]
        marker = cut.truth_labels[f, s]
        assert f > 0 and marker in cut.truth_labels[f - 1]


def lane_runs(tracks):
    """(lane, start, stop) of every run of seen points in a (frames, lanes, 3) track array."""
    seen = present(tracks)
    return [(lane, a, b) for lane in range(tracks.shape[1]) for a, b in runs(seen[:, lane])]


def test_drifting_ghosts_start_beside_a_marker_and_follow_it_with_a_drifting_offset(take):
    before = take.truth.copy()
    ghosts = scenarios.drifting_ghosts(take.truth, n_per_frame=2.5, rng=4, min_dist=0.04, max_dist=0.20,
                                       min_len=3, max_len=30)
    np.testing.assert_array_equal(take.truth, before)
    assert 2.0 < present(ghosts).sum(axis=1).mean() < 3.0
    found = lane_runs(ghosts)
    inside = [b - a for _, a, b in found if a > 0 and b < take.truth.shape[0]]
    assert min(inside) >= 3 and max(b - a for _, a, b in found) <= 30 and 10 < np.mean(inside) < 23
    drifted = 0
    for lane, a, b in found:
        # one marker stays 4-20 cm from the ghost over its whole run: the one it started beside
        d = np.linalg.norm(take.truth[a:b] - ghosts[a:b, lane][:, None], axis=2)
        beside = ((d >= 0.04 - 1e-5) & (d <= 0.20 + 1e-5)).all(axis=0)
        assert beside.any()
        m = int(np.flatnonzero(beside)[0])
        offsets = ghosts[a:b, lane] - take.truth[a:b, m]
        drifted += b - a >= 10 and np.linalg.norm(offsets - offsets[0], axis=1).max() > 0.005
    assert drifted >= 0.8 * sum(b - a >= 10 for _, a, b in found)  # not riding at a fixed offset
    again = scenarios.drifting_ghosts(take.truth, n_per_frame=2.5, rng=4)
    np.testing.assert_array_equal(again, ghosts)


def test_drifting_ghost_holds_its_hidden_markers_last_place():
    truth = np.zeros((40, 1, 3), np.float32)
    truth[:, 0, 0] = np.arange(40) * 0.01           # a marker moving 1 cm a frame, hidden from frame 5
    truth[5:] = np.nan
    for seed in range(50):  # the first draw whose ghost starts while the marker is seen and outlives it
        ghosts = scenarios.drifting_ghosts(truth, n_per_frame=0.5, rng=seed, min_len=20, max_len=20, drift=0.0)
        lane, a, b = next(((lane, a, b) for lane, a, b in lane_runs(ghosts) if a < 5 < b), (None, 0, 0))
        if lane is not None:
            break
    assert lane is not None
    moved = np.linalg.norm(np.diff(ghosts[a:b, lane], axis=0), axis=1)
    np.testing.assert_allclose(moved[: 4 - a], 0.01, atol=1e-6)      # follows while the marker is seen
    np.testing.assert_allclose(moved[4 - a:], 0.0, atol=1e-6)        # then stays where it was last seen


def test_static_reflections_stay_put_far_from_the_body(take):
    before = take.truth.copy()
    far = scenarios.static_reflections(take.truth, n_per_frame=3.0, rng=5, min_dist=0.5, max_dist=3.0,
                                       min_len=10, max_len=40, up_axis="Z")
    np.testing.assert_array_equal(take.truth, before)
    assert 2.4 < present(far).sum(axis=1).mean() < 3.6
    floor = np.nanmin(take.truth[..., 2])
    found = lane_runs(far)
    assert min(b - a for _, a, b in found if a > 0 and b < take.truth.shape[0]) >= 10
    distances = []
    for lane, a, b in found:
        np.testing.assert_array_equal(far[a:b, lane], np.broadcast_to(far[a, lane], (b - a, 3)))  # fixed
        distances.append(np.linalg.norm(far[a, lane] - take.truth[a].mean(axis=0)))
        assert far[a, lane, 2] >= floor - 1e-6
    assert len(distances) >= 30 and 0.5 - 1e-5 <= min(distances) < 1.0 and 2.5 < max(distances) <= 3.0 + 1e-5
    default = scenarios.static_reflections(take.truth, 0.5, rng=5)
    assert np.mean([b - a for _, a, b in lane_runs(default)]) >= 60 or default.shape[0] < 120


def test_ghost_kinds_stack_into_one_raw_take(take):
    rng = np.random.default_rng(8)
    ghosts = np.concatenate([scenarios.drifting_ghosts(take.truth, 2.5, rng),
                             scenarios.static_reflections(take.truth, 0.5, rng)], axis=1)
    raw = scenarios.make_raw(take.truth, rng, ghosts=ghosts)
    points = present(raw.points)
    assert 2.4 < (points & (raw.truth_labels < 0)).sum(axis=1).mean() < 3.6


def test_cut_runs_cut_marker_fragments_into_pieces_of_the_asked_mean_length(take):
    rng = np.random.default_rng(9)
    raw = scenarios.make_raw(take.truth, rng, ghosts=scenarios.drifting_ghosts(take.truth, 2.0, rng))
    ghost_samples = {int(i): set(zip(*np.nonzero(raw.fragments == i)))
                     for i in np.flatnonzero(raw.fragment_truth < 0)}
    for mean, low, high in [(20.0, 16.0, 22.0), (150.0, 80.0, 125.0)]:
        # runs of 300 frames cut after each frame with chance 1/mean: pieces of 300 / (1 + 299 / mean) on average
        cut = scenarios.cut_runs(raw, mean, rng)
        np.testing.assert_array_equal(cut.points, raw.points)
        np.testing.assert_array_equal(cut.truth_labels, raw.truth_labels)
        np.testing.assert_array_equal(cut.fragments >= 0, raw.fragments >= 0)
        ids = np.unique(cut.fragments[cut.fragments >= 0])
        np.testing.assert_array_equal(ids, np.arange(cut.n_fragments))
        first_frames, lengths, cut_ghosts = [], [], {}
        for i in ids:
            f, s = np.nonzero(cut.fragments == i)
            assert np.array_equal(f, np.arange(f[0], f[0] + f.size))                # contiguous
            assert (cut.truth_labels[f, s] == cut.fragment_truth[i]).all()           # one marker or ghost
            assert np.unique(raw.fragments[f, s]).size == 1                          # inside one old run
            first_frames.append(f[0])
            if cut.fragment_truth[i] >= 0:
                lengths.append(f.size)
            else:
                cut_ghosts[int(raw.fragments[f[0], s[0]])] = set(zip(f, s))
        assert np.all(np.diff(first_frames) >= 0)                                    # numbered by first frame
        assert low < np.mean(lengths) < high
        assert cut_ghosts == ghost_samples                                           # ghosts stay whole
    with pytest.raises(ValueError, match="mean_length"):
        scenarios.cut_runs(raw, 0.5)


def test_occlusions_hide_a_group_together_for_10_to_60_frames(take):
    groups = [scenarios.segment_markers(take.markerset, [s]) for s in take.markerset.segment_names]
    groups = [g for g in groups if g]
    before = take.truth.copy()
    for seed in range(5):
        one = scenarios.occlusions(take.truth, share=1e-4, groups=groups, rng=seed)  # one occlusion (1 sample)
        gone = ~present(one)
        frames, markers = np.flatnonzero(gone.any(axis=1)), np.flatnonzero(gone.any(axis=0))
        assert gone[frames[0]:frames[-1] + 1][:, markers].all() and gone.sum() == frames.size * markers.size
        assert 10 <= frames.size <= 60
        group = next(g for g in groups if markers[0] in g)
        assert set(markers) <= set(group) and markers.size >= min(2, len(group))
        near = scenarios.occlusions(take.truth, share=1e-4, rng=seed)  # a marker and its 1-4 nearest
        assert 2 <= (~present(near)).any(axis=0).sum() <= 5
    np.testing.assert_array_equal(take.truth, before)
    many = scenarios.occlusions(take.truth, share=0.03, groups=groups, rng=7)
    biggest = 60 * max(len(g) for g in groups)
    assert 0.03 <= (~present(many)).mean() <= 0.03 + biggest / present(many).size
    lengths = [b - a for m in range(many.shape[1]) for a, b in runs(~present(many)[:, m])]
    assert min(lengths) >= 10


def test_half_rate_and_mid_motion_start(take):
    half = scenarios.every_other_frame(take.truth)
    np.testing.assert_array_equal(half, take.truth[::2])
    half[0] = 0.0
    assert not np.array_equal(take.truth[0], half[0])              # a copy
    starts = set()
    for seed in range(20):
        late = scenarios.start_mid_motion(take.truth, rng=seed)
        first = take.truth.shape[0] - late.shape[0]
        assert 75 <= first <= 150
        np.testing.assert_array_equal(late, take.truth[first:])
        starts.add(first)
    assert len(starts) > 10
    np.testing.assert_array_equal(scenarios.start_mid_motion(take.truth, rng=3),
                                  scenarios.start_mid_motion(take.truth, rng=3))


@pytest.mark.parametrize("name", scenarios.SCENARIOS)
def test_every_scenario_draws_a_raw_take_its_seed_repeats(name):
    take = synthetic.make_take("full", frames=240, rate=60.0, seed=1)
    arm = ["upperarm_l", "forearm_l"]
    a = scenarios.scenario_draw(name, take.truth, 60.0, "Z", take.markerset, arm, rng=5)
    b = scenarios.scenario_draw(name, take.truth, 60.0, "Z", take.markerset, arm, rng=5)
    np.testing.assert_array_equal(a.raw.points, b.raw.points)
    np.testing.assert_array_equal(a.raw.truth_labels, b.raw.truth_labels)
    frames = 120 if name == "halfrate" else a.whole.shape[0]
    assert a.raw.points.shape[0] == frames and a.present.shape == a.raw.points.shape[:2]
    seen = a.raw.truth_labels >= 0
    assert seen.any() and np.array_equal(a.present, np.isfinite(a.raw.points).all(axis=2))
    assert (a.raw.truth_labels[~a.present] == -1).all()
    ghosts = a.present & ~seen
    assert ghosts.any() == (name in ("ghosts", "all"))
    assert (a.window is not None) == (name in ("arm", "lost"))
    if name == "arm":
        gone, back = a.window
        hidden = np.isin(a.raw.truth_labels[back - 120:back], gone)
        assert not hidden.any() and np.isin(a.raw.truth_labels[back:], gone).any()


def test_an_unknown_scenario_is_named():
    take = synthetic.make_take("full", frames=30, seed=0)
    with pytest.raises(ValueError, match="unknown scenario 'gaps3'"):
        scenarios.scenario_draw("gaps3", take.truth, 60.0, "Z", take.markerset, [], rng=0)
