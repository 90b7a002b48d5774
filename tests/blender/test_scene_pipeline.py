"""The scene layer end to end with a labeler: read an unlabeled take from the
scene, label it against a static template read from the same scene, write
labeled empties and a skeleton back. Skips until the labelers are built in."""

import numpy as np
import pytest

from fixture_scenes import make_fixtures, open_fixture
from mocap_labeler import scene_write
from mocap_labeler.mocaplabel import _core, markerset_from_dict, model_from_capture
from mocap_labeler.scene_sources import capture_from_source, find_source


# The scene layer is under test here, not the labelers (their own tests and
# benchmarks judge them): the bar is "clearly labeled", far above chance (1/46).
# The paper's SOM loses markers occluded on a moving limb (a known failure its
# tests keep as an xfail); it labeled 73 % of this take's samples right when
# this was written, the robust labeler 100 %.
MIN_ACCURACY = {"robust": 0.95, "som": 0.5}


@pytest.mark.parametrize("method, native", [("robust", "robust_label"), ("som", "som_label")])
def test_label_unlabeled_take_from_scene_and_write_back(method, native):
    if not hasattr(_core, native):
        pytest.skip(f"this build has no {method} labeler yet")
    assemble = pytest.importorskip("mocap_labeler.mocaplabel.assemble")
    from mocap_labeler.mocaplabel.labeling import label_points

    scene = open_fixture("05_rigless")
    static, _ = capture_from_source(find_source(scene, "Static"), scene)
    model = model_from_capture(markerset_from_dict(make_fixtures.markerset_dict()), static)
    cap, info = capture_from_source(find_source(scene, "Unlabeled"), scene)
    fragments = np.where(cap.present(), np.arange(cap.columns, dtype=np.int32)[None], -1).astype(np.int32)
    labeling = label_points(model, cap.points, method=method, fragments=fragments, up_axis="Z")
    _, _, order = make_fixtures.expected_unlabeled(seed=5)
    names = list(model.marker_set.marker_names)
    true_label = np.array([names.index(make_fixtures.marker_names()[m]) for m in order])
    labels = np.asarray(labeling.labels)
    seen = cap.present()
    accuracy = float((labels == true_label[None])[seen].mean())
    print(f"{method}: {accuracy:.4f} of {seen.sum()} samples labeled right")
    assert accuracy > MIN_ACCURACY[method], f"{method}: {accuracy:.3f} of samples labeled right"

    labeled = assemble.labeled_capture(cap, model, labeling)
    col = scene_write.write_labeled_empties(scene, labeled, None, info.times, "Labeled")
    rig = scene_write.write_armature_animation(scene, None, model, labeled, info.times, "Skeleton")
    assert len(col.objects) == labeled.columns and rig.type == "ARMATURE"
