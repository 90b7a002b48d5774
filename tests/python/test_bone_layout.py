"""Bones of a rig built from markers (mocaplabel.bone_layout): a skeleton's shape, on the
synthetic figure and on a lab's static trial."""

import numpy as np
import pytest

from mocaplabel import load_markerset, synthetic
from mocaplabel.bone_layout import CLUSTERLESS_BONE_LENGTH, MIN_BONE_LENGTH, bone_layout
from mocaplabel.io import read_capture
from mocaplabel.markerset import markerset_from_dict

UP = np.array([0.0, 0.0, 1.0])


def figure(drop_segments=()):
    data = synthetic.marker_set_dict()
    keep = [i for i, seg in enumerate(data["markers"].values()) if seg not in drop_segments]
    data = {"name": data["name"],
            "segments": {s: p for s, p in data["segments"].items() if s not in drop_segments},
            "markers": {m: s for m, s in data["markers"].items() if s not in drop_segments}}
    return markerset_from_dict(data), synthetic.rest_positions()[keep]


def bones(markerset, rest):
    return dict(zip(markerset.segment_names, bone_layout(markerset, rest)))


def markers_of(markerset, rest, segment):
    seg = markerset.segment_names.index(segment)
    return rest[[i for i, s in enumerate(markerset.marker_segments) if s == seg]]


def test_a_chain_runs_into_the_child_no_sibling_mirrors_and_limbs_branch_off():
    markerset, rest = figure()
    b = bones(markerset, rest)
    np.testing.assert_allclose(b["pelvis"][1], b["torso"][0])  # not towards the hips
    np.testing.assert_allclose(b["torso"][1], b["head"][0])    # not towards the shoulders
    np.testing.assert_allclose(b["thigh_r"][1], b["shank_r"][0])
    pelvis = b["pelvis"][1] - b["pelvis"][0]
    assert pelvis @ UP > 0.9 * np.linalg.norm(pelvis) and np.linalg.norm(pelvis) > 0.1


def test_a_root_with_only_limbs_points_away_from_them():
    markerset, rest = figure(drop_segments=("torso", "head", "upperarm_r", "forearm_r", "hand_r",
                                            "upperarm_l", "forearm_l", "hand_l"))
    head, tail = bones(markerset, rest)["pelvis"]
    hips = (bones(markerset, rest)["thigh_r"][0] + bones(markerset, rest)["thigh_l"][0]) / 2
    assert (tail - head) @ (head - hips) > 0.9 * np.linalg.norm(tail - head) * np.linalg.norm(head - hips)


def test_a_last_bone_ends_where_its_markers_reach():
    markerset, rest = figure()
    b = bones(markerset, rest)
    toe = rest[markerset.marker_names.index("RTOE")]
    ankle, foot_end = b["foot_r"]
    assert np.linalg.norm(foot_end - toe) < 0.05  # a foot runs from the ankle to the toes
    assert foot_end[2] > -0.02 and (foot_end - ankle)[1] > 0.1  # forwards, not into the floor
    top = markers_of(markerset, rest, "head")[:, 2].max()
    assert -0.01 < b["head"][1][2] - top < 0.05  # a head ends at its top


def test_joints_between_midline_segments_stay_on_the_midline():
    # the synthetic figure's head markers are a mirror pair front and back: the neck sits
    # between them, not beside the back pair's nearer marker
    markerset, rest = figure()
    neck, crown = bones(markerset, rest)["head"]
    assert abs(neck[0]) < 0.01 and abs(crown[0]) < 0.01


def test_a_segment_without_markers_gets_a_short_bone_along_its_parent():
    markerset, rest = figure()
    rest = rest.copy()
    rest[[i for i, s in enumerate(markerset.marker_segments)
          if markerset.segment_names[s] == "hand_r"]] = np.nan
    b = bones(markerset, rest)
    head, tail = b["hand_r"]
    forearm = b["forearm_r"][1] - b["forearm_r"][0]
    np.testing.assert_allclose(head, b["forearm_r"][1])
    assert np.linalg.norm(tail - head) == pytest.approx(CLUSTERLESS_BONE_LENGTH)
    assert (tail - head) @ forearm > 0.99 * CLUSTERLESS_BONE_LENGTH * np.linalg.norm(forearm)


def test_every_bone_has_a_length_one_can_see_and_pick():
    markerset, rest = figure()
    rest = rest.copy()
    wrist = markers_of(markerset, rest, "hand_r").mean(axis=0)
    for i, s in enumerate(markerset.marker_segments):
        if markerset.segment_names[s] == "hand_r":
            rest[i] = wrist  # a hand whose markers all sit at one point
    for head, tail in bone_layout(markerset, rest):
        assert np.linalg.norm(tail - head) >= MIN_BONE_LENGTH - 1e-12


def test_a_lab_static_trial_gives_an_upright_symmetric_skeleton(shared_data):
    folder = shared_data / "opensim"
    markerset = load_markerset(str(folder / "full_body_41.markerset.json"))
    static = read_capture(str(folder / "subject01_static.trc"))  # Y up
    rest = np.array([static.points[0, static.column(m)] for m in markerset.marker_names], dtype=np.float64)
    b = bones(markerset, rest)
    at = {m: rest[i] for i, m in enumerate(markerset.marker_names)}
    pairs = [(at[m], at["L" + m[1:]]) for m in at if m.startswith("R.") and "L" + m[1:] in at]
    across = np.mean([(left - right) / np.linalg.norm(left - right) for right, left in pairs], axis=0)
    across /= np.linalg.norm(across)
    middle = np.mean([(left + right) / 2 for right, left in pairs], axis=0)  # the midplane's point
    up = np.array([0.0, 1.0, 0.0])
    for end in b["head"]:
        assert abs((end - middle) @ across) < 0.03  # the head on the body's midplane
    for seg in ("pelvis", "torso", "head"):
        head, tail = b[seg]
        assert (tail - head) @ up > 0.8 * np.linalg.norm(tail - head), seg
    floor = min(at[m][1] for m in at)
    for side in "RL":
        ankle, end = b[f"calcn_{side.lower()}"]
        assert end[1] > floor - 0.02  # not into the floor
        assert (end - ankle) @ (at[f"{side}.Toe.Tip"] - at[f"{side}.Heel"]) > 0  # towards the toes
