"""The synthetic figure beyond gait (mocaplabel.motions) and in other builds: each motion goes where
it says (lying, upside down, turning over, fast hands, out of the volume and back), the body stays
rigid per segment and on the floor, and a build is another subject."""

import numpy as np
import pytest

from mocaplabel import labeling, motions, scenarios, scoring, synthetic

RATE = 120.0


def take(motion, frames=3000, **kw):
    return synthetic.make_take("full", frames=frames, rate=RATE, seed=3, motion=motion, **kw)


def columns(t, *names):
    order = list(t.markerset.marker_names)
    return [order.index(n) for n in names]


def trunk_tilt(t):
    """Per frame, the angle (degrees) between the pelvis-to-head line and the vertical."""
    pelvis = t.truth[:, columns(t, "RASI", "LASI", "RPSI", "LPSI")].mean(axis=1)
    head = t.truth[:, columns(t, "RFHD", "LFHD", "RBHD", "LBHD")].mean(axis=1)
    d = head - pelvis
    return np.degrees(np.arccos(np.clip(d[:, 2] / np.linalg.norm(d, axis=1), -1.0, 1.0)))


@pytest.mark.parametrize("motion", motions.MOTIONS)
def test_every_motion_is_rigid_per_segment_and_stands_on_the_floor(motion):
    t = take(motion)
    seen = np.isfinite(t.truth).all(axis=(1, 2))
    assert seen[: t.tpose_frames].all() and seen.mean() > 0.5
    segments = np.asarray(t.markerset.marker_segments)
    rest = np.asarray(t.model.rest)
    for s in np.unique(segments):
        a, b = np.flatnonzero(segments == s)[:2]
        d = np.linalg.norm(t.truth[seen, a] - t.truth[seen, b], axis=1)
        np.testing.assert_allclose(d, np.linalg.norm(rest[a] - rest[b]), atol=1e-5)
    lowest = t.truth[seen, :, 2].min(axis=1)
    assert lowest.min() >= -1e-6  # never below the floor
    assert np.median(lowest) < 0.06  # and mostly on it (a marker sits a few cm off the skin)


def test_the_motions_turn_the_body_every_way():
    assert trunk_tilt(take("floor")).max() > 80  # lying and crawling
    assert trunk_tilt(take("handstand")).max() > 170  # upside down
    assert trunk_tilt(take("roll")).max() > 170  # through the full turn
    assert trunk_tilt(take("cartwheel")).max() > 170
    spin = take("spin_jump")
    pelvis = spin.truth[:, columns(spin, "RASI", "LASI", "RPSI", "LPSI")].mean(axis=1)
    assert pelvis[:, 2].max() - pelvis[spin.tpose_frames, 2] > 0.2  # off the floor


def test_the_fight_moves_a_hand_at_10_m_s():
    t = take("fight")
    speed = np.linalg.norm(np.diff(t.truth, axis=0), axis=2) * RATE
    assert speed[:, columns(t, "RFIN", "LFIN", "RHND", "LHND")].max() >= 10.0


def test_away_leaves_the_volume_for_1_to_10_s_and_comes_back_elsewhere():
    for seed in range(3):
        t = synthetic.make_take("full", frames=3000, rate=RATE, seed=seed, motion="away")
        seen = np.isfinite(t.truth).all(axis=(1, 2))
        edges = np.flatnonzero(np.diff(seen.astype(int)))  # the motion repeats: each round leaves once
        assert len(edges) >= 2
        for out, back in zip(edges[::2] + 1, edges[1::2] + 1):
            assert 1.0 <= (back - out) / RATE <= 10.0
            before, after = t.truth[out - 1].mean(axis=0), t.truth[back].mean(axis=0)
            assert np.linalg.norm((after - before)[:2]) > 1.0


def test_a_build_is_another_subject():
    standard = np.asarray(synthetic.make_take("full", frames=1, seed=0).model.rest)
    heights = []
    for build in range(8):
        rest = np.asarray(synthetic.make_take("full", frames=1, seed=0, build=build).model.rest)
        heights.append(rest[:, 2].max())
        assert not np.allclose(rest, standard, atol=0.005)
        assert rest[:, 2].min() > 0  # the T-pose's soles on the floor
    assert 1.35 <= min(heights) < max(heights) <= 1.95  # the head markers of 1.5-1.95 m subjects
    again = np.asarray(synthetic.make_take("full", frames=1, seed=0, build=3).model.rest)
    np.testing.assert_array_equal(again, np.asarray(synthetic.make_take("full", frames=1, seed=0, build=3).model.rest))


def test_unknown_motion_is_refused():
    with pytest.raises(ValueError, match="unknown motion"):
        take("moonwalk", frames=10)


def test_a_take_that_starts_lying_on_the_floor_is_labeled_from_its_first_frame():
    # The floor motion from 3 s on: the first frame the labeler sees is a body on its back.
    t = take("floor", frames=1200)
    first = int(3.0 * RATE) + t.tpose_frames
    assert trunk_tilt(t)[first] > 80
    raw = scenarios.make_raw(t.truth[first:], np.random.default_rng(1))
    lab = labeling.label_points(t.model, raw.points, method="robust", fragments=raw.fragments, up_axis="Z")
    present = np.isfinite(raw.points).all(axis=2)
    s = scoring.score(lab.labels, raw.truth_labels, present, t.markerset.marker_count)
    assert s.marker_accuracy >= 0.999
