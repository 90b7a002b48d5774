"""bench/label_convention: finding a pair a take names the other way round from its template."""

import pathlib
import sys

import numpy as np
import pytest

from mocaplabel import io, scenarios, synthetic
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import label_convention  # noqa: E402  (a bench module, not part of the package)


@pytest.fixture(scope="module")
def take():
    return synthetic.make_take("full", frames=240, rate=120.0, seed=1)


def exchanged(truth, names, a, b):
    truth = truth.copy()
    i, j = names.index(a), names.index(b)
    truth[:, [i, j]] = truth[:, [j, i]]
    return truth


def test_a_take_named_like_its_template_has_no_pair(take):
    assert label_convention.named_other_way(take.truth, take.model.rest, take.markerset) == []


@pytest.mark.parametrize("a, b", [("LWRA", "LWRB"), ("RASI", "LASI"), ("LFHD", "LBHD")])
def test_an_exchanged_pair_is_found_and_renamed_back(take, a, b):
    names = list(take.markerset.marker_names)
    truth = exchanged(take.truth, names, a, b)
    pairs = label_convention.named_other_way(truth, take.model.rest, take.markerset)
    assert [{names[p.a], names[p.b]} for p in pairs] == [{a, b}]
    renamed = truth[:, label_convention.renaming(pairs, len(names))]
    np.testing.assert_array_equal(np.isnan(renamed), np.isnan(take.truth))
    np.testing.assert_allclose(np.nan_to_num(renamed), np.nan_to_num(take.truth))
    assert f"{a}/{b}" in label_convention.describe(pairs, names, "take", "template") or \
        f"{b}/{a}" in label_convention.describe(pairs, names, "take", "template")


def test_a_pair_the_template_cannot_tell_apart_is_left_alone(take):
    """A mate at the same distance from both markers is no evidence either way."""
    names = list(take.markerset.marker_names)
    rest = np.array(take.model.rest)
    truth = exchanged(take.truth, names, "LWRA", "LWRB")
    # move the template's wrist pair so every mate sees both at one distance: no distinct mate left
    i, j = names.index("LWRA"), names.index("LWRB")
    rest[j] = rest[i]
    assert label_convention.named_other_way(truth, rest, take.markerset) == []


def test_the_running_take_names_both_wrist_pairs_the_other_way_round(shared_data):
    """subject02_running against the same subject's static trial: both Wrist.Med/Wrist.Lat pairs,
    and nothing else; the walk agrees with its static trial."""
    folder = shared_data / "opensim"
    markerset = load_markerset(str(folder / "full_body_41.markerset.json"))
    names = list(markerset.marker_names)

    def pairs(motion, static):
        capture = io.read_capture(str(folder / motion))
        model = model_from_capture(markerset, io.read_capture(str(folder / static)))
        found = label_convention.named_other_way(scenarios.truth_from_capture(capture, markerset), model.rest,
                                                 markerset)
        return sorted(tuple(sorted((names[p.a], names[p.b]))) for p in found)

    assert pairs("subject02_running.trc", "subject02_static.trc") == [("L.Wrist.Lat", "L.Wrist.Med"),
                                                                      ("R.Wrist.Lat", "R.Wrist.Med")]
    assert pairs("subject01_walk1.trc", "subject01_static.trc") == []
