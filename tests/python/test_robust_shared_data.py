"""The robust labeler on the lab-labeled OpenSim walk and C3D samples (skips without ../shared/data)."""

import numpy as np

from mocaplabel import _core, io, labeling, scenarios, scoring
from mocaplabel.markerset import load_markerset, markerset_from_dict
from mocaplabel.template import model_from_capture


def test_walk_from_its_static_trial_is_all_right(shared_data):
    folder = shared_data / "opensim"
    markerset = load_markerset(str(folder / "full_body_41.markerset.json"))
    walk = io.read_capture(str(folder / "subject01_walk1.trc"))
    model = model_from_capture(markerset, io.read_capture(str(folder / "subject01_static.trc")))
    rng = np.random.default_rng(11)
    truth = scenarios.random_gaps(scenarios.rotate_about_up(scenarios.truth_from_capture(walk, markerset), 120.0,
                                                            walk.up_axis), 0.05, rng=rng)
    raw = scenarios.make_raw(truth, rng)
    lab = labeling.label_points(model, raw.points, fragments=raw.fragments, up_axis=walk.up_axis)
    s = scoring.score(lab.labels, raw.truth_labels, np.isfinite(raw.points).all(axis=2), markerset.marker_count)
    assert s.marker_accuracy >= 0.995, s.summary()


def mac_full_body_markerset():
    """The Motion Analysis full-body markers (by their C3D point descriptions) of bench/markersets."""
    segments = {"pelvis": None, "femur_r": "pelvis", "tibia_r": "femur_r", "foot_r": "tibia_r", "femur_l": "pelvis",
                "tibia_l": "femur_l", "foot_l": "tibia_l", "torso": "pelvis", "head": "torso", "humerus_r": "torso",
                "radius_r": "humerus_r", "humerus_l": "torso", "radius_l": "humerus_l"}
    markers = {"Top.Head": "head", "Front.Head": "head", "Rear.Head": "head", "R.Shoulder": "torso",
               "R.Offset": "torso", "R.Elbow": "humerus_r", "R.Wrist": "radius_r", "L.Shoulder": "torso",
               "L.Elbow": "humerus_l", "L.Wrist": "radius_l", "R.ASIS": "pelvis", "L.ASIS": "pelvis",
               "V.Sacral": "pelvis"}
    for side in "RL":
        s = side.lower()
        markers.update({f"{side}.Thigh": f"femur_{s}", f"{side}.Knee": f"femur_{s}", f"{side}.Shank": f"tibia_{s}",
                        f"{side}.Ankle": f"tibia_{s}", f"{side}.Heel": f"foot_{s}", f"{side}.Toe": f"foot_{s}"})
    return markerset_from_dict({"segments": segments, "markers": markers})


def read_by_description(path):
    capture = io.read_capture(str(path))
    capture.labels = list(capture.meta["descriptions"])  # the labels name medial and lateral knee alike
    return capture


def test_walk_from_another_subjects_frame_keeps_the_trunk_and_head(shared_data):
    """Walk1 labeled from the first frame of Sample_Jump2, another subject (shank 44 vs 38.5 cm) whose
    R.Offset sits high behind the shoulder where the walker's is at mid-back: that one marker must
    not pull the start's trunk fit (it shifted the labels of head, shoulders, arms and sacrum, 56 %)."""
    folder = shared_data / "c3d_samples"
    markerset = mac_full_body_markerset()
    walk = scenarios.truth_from_capture(read_by_description(folder / "sample00_Motion_Analysis_Corporation_Walk1.c3d"),
                                        markerset)
    jump = scenarios.truth_from_capture(
        read_by_description(folder / "sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d"), markerset)
    assert np.isfinite(jump[0]).all()
    model = _core.SkeletonModel(markerset, jump[0].astype(np.float64))
    names = list(markerset.marker_names)
    for seed in (0, 1):
        raw = scenarios.make_raw(walk, np.random.default_rng(seed))
        lab = labeling.label_points(model, raw.points, fragments=raw.fragments, up_axis="Z")
        present = np.isfinite(raw.points).all(axis=2)
        s = scoring.score(lab.labels, raw.truth_labels, present, markerset.marker_count)
        assert s.marker_accuracy >= 0.85, s.summary()
        for name in ("Top.Head", "Front.Head", "Rear.Head", "R.Shoulder", "L.Shoulder", "V.Sacral", "L.Elbow"):
            mine = present & (raw.truth_labels == names.index(name))
            assert (lab.labels[mine] == names.index(name)).mean() >= 0.99, name
