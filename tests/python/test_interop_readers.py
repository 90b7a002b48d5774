"""The files `convert` and `label` write, read by independent readers: ezc3d and py-c3d (the reader
Blender's io_anim_c3d bundles) for C3D, OpenSim's rules for TRC.

Every sample in the shared data (skipped without it) and a synthetic take (always) is converted to
C3D and TRC, and stripped of its labels and labeled again from itself. The readers must see the
source's positions (within 1e-6 m), labels, rate, frame range, screen axes, events and groups; the
residual convention (-1 missing, 0 filled, > 0 a measured sample's fit error) such that a residual
filter as io_anim_c3d applies it keeps right labels and drops wrong ones; the confidence in its own
analog channels; TRC rows OpenSim reads whole."""

from __future__ import annotations

import dataclasses
import json
import pathlib
import warnings

import c3d
import ezc3d
import numpy as np
import pytest

from mocaplabel import Capture, synthetic
from mocaplabel.assemble import labeled_capture
from mocaplabel.cli import main as cli
from mocaplabel.io import read_capture, write_capture
from mocaplabel.markerset import load_markerset
from mocaplabel.template import model_from_capture

from conftest import SHARED_DATA

BENCH_SETS = pathlib.Path(__file__).resolve().parents[2] / "bench" / "markersets"
OPENSIM_SET = "opensim/full_body_41.markerset.json"
# Each sample and the marker set its lab's labels use (bench/markersets, physical markers only).
SAMPLES = {
    "mac_walk": ("c3d_samples/sample00_Motion_Analysis_Corporation_Walk1.c3d", "mac_full_body_25"),
    "mac_jump": ("c3d_samples/sample00_Motion_Analysis_Corporation_Sample_Jump2.c3d", "mac_full_body_29"),
    "ist_gait": ("c3d_samples/sample00_Innovative_Sports_Training_Gait_with_EMG.c3d", "ist_lower_body_24"),
    "ist_static": ("c3d_samples/sample00_Innovative_Sports_Training_Static_Pose.c3d", "ist_lower_body_24"),
    "cgm24": ("c3d_samples/sample00_Vicon_Motion_Systems_pyCGM2_lower_limb_CGM24_Walking01.c3d",
              "cgm24_lower_limb_28"),
    **{f"eb015{k}": (f"c3d_samples/sample01_Eb015{k}.c3d", "eb015_clusters_26") for k in ("pr", "pi", "si", "vr")},
    **{k: (f"opensim/{k}.trc", None) for k in ("subject01_static", "subject01_walk1", "subject02_static",
                                                 "subject02_running")},
}
# The run never shows L.Bicep: it is labeled from its subject's static trial, not from itself.
TEMPLATES = {"subject02_running": "opensim/subject02_static.trc"}
# The groups a written C3D does not carry from its source: the analog samples are not written, so
# their description (ANALOG) and the force plates reading them (FORCE_PLATFORM) would be false.
NOT_CARRIED = {"ANALOG", "FORCE_PLATFORM"}
# io_anim_c3d's "Max. Residual" filter: a sample is kept when 0 <= residual < limit (file units).
RESIDUAL_LIMIT_MM = 5.0


@dataclasses.dataclass
class Written:
    """One source and what the CLI wrote from it."""

    source: pathlib.Path
    markerset: pathlib.Path
    template: pathlib.Path | None
    converted: pathlib.Path  # convert -> .c3d
    converted_trc: pathlib.Path
    raw: pathlib.Path  # strip -> .c3d (labels gone, trajectories cut)
    key: dict  # strip's answer key
    labeled: pathlib.Path  # label -> .c3d
    labeled_trc: pathlib.Path


def write_all(source: pathlib.Path, markerset: pathlib.Path, folder: pathlib.Path, fill=False,
              template: pathlib.Path | None = None) -> Written:
    folder.mkdir(parents=True, exist_ok=True)
    w = Written(source, markerset, template, folder / "converted.c3d", folder / "converted.trc", folder / "raw.c3d", {},
                folder / "labeled.c3d", folder / "labeled.trc")
    assert cli(["convert", str(source), str(w.converted)]) == 0
    assert cli(["convert", str(source), str(w.converted_trc)]) == 0
    key = folder / "key.json"
    assert cli(["strip", str(source), str(w.raw), "--key", str(key), "--markerset", str(markerset), "--gaps",
                "0.02"]) == 0
    w.key = json.loads(key.read_text())
    label = ["label", str(w.raw), "--template", str(template or source), "--markerset", str(markerset)]
    label += ["--fill"] if fill else []
    assert cli(label + ["-o", str(w.labeled)]) == 0
    assert cli(label + ["-o", str(w.labeled_trc)]) == 0
    return w


def synthetic_source(folder: pathlib.Path) -> tuple[pathlib.Path, pathlib.Path]:
    """A labeled synthetic take as a C3D a lab would hand over: 1 mm noise, its own events and
    subject, screen axes of a file viewed from the side."""
    folder.mkdir(parents=True, exist_ok=True)
    take = synthetic.make_take(frames=240, rate=100.0, tpose_frames=30, seed=5)
    noisy = take.truth + np.random.default_rng(5).normal(0, 0.001, take.truth.shape).astype(np.float32)
    def chars(values, width):
        return b"".join(v.encode().ljust(width) for v in values)

    events = [("EVENT", "", "USED", "", 2, [], np.int16(2).tobytes(), False),
              ("EVENT", "", "LABELS", "", -1, [11, 2], chars(["Foot Strike", "Foot Off"], 11), False),
              ("EVENT", "", "CONTEXTS", "", -1, [5, 2], chars(["Left", "Right"], 5), False),
              ("EVENT", "", "TIMES", "", 4, [2, 2], np.array([0, 0.5, 0, 1.25], np.float32).tobytes(), False),
              ("SUBJECTS", "the actors", "NAMES", "", -1, [7, 1], chars(["Figure1"], 7), False)]
    cap = Capture(noisy, list(take.markerset.marker_names), rate=take.rate, first_frame=11,
                  meta={"units": "mm", "screen": ("-Y", "+Z"), "c3d_parameters": events})
    source = folder / "synthetic.c3d"
    write_capture(source, cap)
    markerset = folder / "synthetic.markerset.json"
    synthetic.write_markerset_json(str(markerset), with_rest=False)
    return source, markerset


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """Every source written once: {name: Written}; sources of the shared data only when present."""
    out = {}
    root = tmp_path_factory.mktemp("interop")
    source, markerset = synthetic_source(root / "synthetic")
    out["synthetic"] = write_all(source, markerset, root / "synthetic", fill=True)
    if SHARED_DATA.is_dir():
        for name, (path, markers) in SAMPLES.items():
            markerset = SHARED_DATA / OPENSIM_SET if markers is None else BENCH_SETS / f"{markers}.markerset.json"
            template = SHARED_DATA / TEMPLATES[name] if name in TEMPLATES else None
            out[name] = write_all(SHARED_DATA / path, markerset, root / name, template=template)
    return out


NAMES = ["synthetic", *SAMPLES]


def take(written, name) -> Written:
    if name not in written:
        pytest.skip(f"no shared data at {SHARED_DATA}")
    return written[name]


# --- the independent readers ------------------------------------------------------------------

METRES = {"mm": 0.001, "cm": 0.01, "m": 1.0}


@dataclasses.dataclass
class Seen:
    """A C3D as one reader sees it: points (F, C, 3) metres, NaN where missing; residuals (F, C)
    in the file's units, -1 where missing; analog (channels, F) or None."""

    labels: list
    rate: float
    first_frame: int
    last_frame: int
    points: np.ndarray
    residuals: np.ndarray
    x_screen: str
    y_screen: str
    analog: np.ndarray | None
    analog_labels: list


def by_ezc3d(path) -> Seen:
    c = ezc3d.c3d(str(path))
    point = c["parameters"]["POINT"]
    labels = list(point["LABELS"]["value"])
    k = 2
    while f"LABELS{k}" in point:
        labels += list(point[f"LABELS{k}"]["value"])
        k += 1
    unit = METRES[point["UNITS"]["value"][0].strip()]
    residuals = c["data"]["meta_points"]["residuals"][0].T
    points = c["data"]["points"][:3].transpose(2, 1, 0) * unit
    points[residuals < 0] = np.nan
    analog = c["data"]["analogs"][0] if c["parameters"]["ANALOG"]["USED"]["value"][0] else None
    return Seen([s.strip() for s in labels][:points.shape[1]], float(point["RATE"]["value"][0]),
                c["header"]["points"]["first_frame"] + 1, c["header"]["points"]["last_frame"] + 1, points, residuals,
                point["X_SCREEN"]["value"][0], point["Y_SCREEN"]["value"][0], analog,
                [s.strip() for s in c["parameters"]["ANALOG"].get("LABELS", {"value": []})["value"]])


def by_py_c3d(path) -> Seen:
    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "No analog data found in file." is not an error
        r = c3d.Reader(handle)
        frames = list(r.read_frames(copy=True))
        unit = METRES[r.get("POINT:UNITS").string_value.strip()]
        data = np.array([p for _, p, _ in frames])
        analog = np.array([a[:, 0] for _, _, a in frames]).T if r.analog_used else None
        screen = [r.get(f"POINT:{k}_SCREEN") for k in "XY"]
        screen = [s.string_value.strip() if s is not None else "" for s in screen]
        # py-c3d lists every LABELS entry, also those beyond POINT:USED.
        seen = Seen([s.strip() for s in r.point_labels][:data.shape[1]], float(r.point_rate), r.first_frame,
                    r.last_frame, data[..., :3] * unit, data[..., 3], screen[0], screen[1], analog,
                    [s.strip() for s in r.analog_labels] if r.analog_used else [])
    seen.points[seen.residuals < 0] = np.nan
    return seen


READERS = {"ezc3d": by_ezc3d, "py-c3d": by_py_c3d}


def source_seen(path: pathlib.Path) -> Seen:
    """The source as an independent reader sees it: py-c3d for a C3D (ezc3d reads no MIPS files),
    our reader for a TRC (OpenSim's own format; our TRC reader is checked in test_io_formats)."""
    if path.suffix == ".c3d":
        return by_py_c3d(path)
    cap = read_capture(path)
    return Seen(list(cap.labels), cap.rate, cap.first_frame, cap.first_frame + cap.frames - 1, cap.points,
                np.where(cap.present(), 0.0, -1.0), "+X", "+" + cap.up_axis, None, [])


def events_by_ezc3d(path):
    """EVENT's labels, contexts and times (seconds, (2, n)), None without the group."""
    params = ezc3d.c3d(str(path))["parameters"]
    if "EVENT" not in params:
        return None
    e = params["EVENT"]
    return ([s.strip() for s in e["LABELS"]["value"]], [s.strip() for s in e["CONTEXTS"]["value"]],
            np.round(np.asarray(e["TIMES"]["value"], float).reshape(2, -1), 5).tolist())


def events_by_py_c3d(path):
    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = c3d.Reader(handle)
        if r.get("EVENT:TIMES") is None:
            return None
        times = r.get("EVENT:TIMES").float_array.reshape(-1, 2).T  # py-c3d: (n, 2), C order
        return ([s.strip() for s in r.get("EVENT:LABELS").string_array],
                [s.strip() for s in r.get("EVENT:CONTEXTS").string_array],
                np.round(times.astype(float), 5).tolist())


EVENT_READERS = {"ezc3d": events_by_ezc3d, "py-c3d": events_by_py_c3d}


def source_events(path):
    return events_by_py_c3d(path) if path.suffix == ".c3d" else None


def groups_of(path):
    """{group: parameter names} of a C3D as our reader carries it (upper-case, as readers match)."""
    groups = {}
    for p in read_capture(path).meta.get("c3d_parameters", []):
        groups.setdefault(p[0].upper(), set()).add(p[2].upper())
    return groups


def expected_screen(src: Seen):
    """The screen axes a written file must give: the source's, or the default view of Z up."""
    return (src.x_screen, src.y_screen) if src.y_screen else ("+X", "+Z")


# --- convert ------------------------------------------------------------------------------------

@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize("name", NAMES)
def test_a_converted_c3d_reads_as_its_source(written, name, reader):
    w = take(written, name)
    src, out = source_seen(w.source), READERS[reader](w.converted)
    assert out.labels == src.labels
    assert out.rate == pytest.approx(src.rate) and (out.first_frame, out.last_frame) == (src.first_frame,
                                                                                         src.last_frame)
    np.testing.assert_array_equal(np.isnan(out.points), np.isnan(src.points))
    seen = np.isfinite(src.points)
    assert np.abs(out.points[seen] - src.points[seen]).max() < 1e-6
    assert (out.x_screen, out.y_screen) == expected_screen(src)
    # Residuals keep their meaning: missing -1, filled 0, measured > 0 (within the written step).
    # ezc3d takes the residual from the other byte of the word than the C3D manual, py-c3d and
    # io_anim_c3d do (its residual is their camera mask): with it, only "missing" is compared.
    step = abs(point_scale(w.converted))
    np.testing.assert_array_equal(out.residuals < 0, src.residuals < 0)
    if w.source.suffix == ".c3d" and reader == "py-c3d":
        np.testing.assert_array_equal(out.residuals == 0, src.residuals == 0)
        measured = src.residuals > 0
        assert np.all(np.abs(out.residuals[measured] - np.minimum(src.residuals[measured], 255 * step)) <= step)


def point_scale(path) -> float:
    with open(path, "rb") as handle:
        return float(c3d.Reader(handle).point_scale)


@pytest.mark.parametrize("reader", EVENT_READERS)
@pytest.mark.parametrize("name", NAMES)
def test_a_converted_c3d_keeps_the_events_and_every_group_it_does_not_own(written, name, reader):
    w = take(written, name)
    assert EVENT_READERS[reader](w.converted) == source_events(w.source)
    if w.source.suffix == ".c3d":
        source, out = groups_of(w.source), groups_of(w.converted)
        for group, params in source.items():
            assert out.get(group) == params, f"{group} lost {params - out.get(group, set())}"
        assert not NOT_CARRIED & set(out)


# --- label --------------------------------------------------------------------------------------

def truth_right(w: Written, labeled: Seen) -> tuple[np.ndarray, np.ndarray]:
    """(right, measured), (F, C) each: where the labeled file holds a raw point whose answer key
    says it is that column's marker, and where it holds any measured point."""
    raw = by_py_c3d(w.raw)
    marker_of = {c["column"]: c["marker"] for c in w.key["columns"]}
    right = np.zeros(labeled.residuals.shape, bool)
    for c, column in enumerate(raw.labels):
        marker = marker_of[column]
        if marker is None or marker not in labeled.labels:
            continue
        j = labeled.labels.index(marker)
        same = np.all(np.abs(labeled.points[:, j] - raw.points[:, c]) < 1e-6, axis=1)
        right[:, j] |= same
    return right, labeled.residuals > 0


@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize("name", NAMES)
def test_a_labeled_c3d_reads_right_in_every_reader(written, name, reader):
    w = take(written, name)
    src, out, ours = source_seen(w.source), READERS[reader](w.labeled), read_capture(w.labeled)
    assert out.labels == list(ours.labels) and out.labels[:len(w.key["markers"])] == w.key["markers"]
    assert out.rate == pytest.approx(src.rate) and (out.first_frame, out.last_frame) == (src.first_frame,
                                                                                         src.last_frame)
    assert (out.x_screen, out.y_screen) == expected_screen(src)
    # Every measured sample is a point of the raw take in that frame, where our reader has it.
    raw = by_py_c3d(w.raw)
    measured = out.residuals > 0
    for f, c in zip(*np.nonzero(measured)):
        distance = np.abs(raw.points[f] - out.points[f, c]).max(axis=1)
        assert np.min(distance[np.isfinite(distance)], initial=np.inf) < 1e-6
    seen = np.isfinite(ours.points)
    np.testing.assert_array_equal(np.isnan(out.points), ~seen)
    assert np.abs(out.points[seen] - ours.points[seen]).max() < 1e-6
    # The confidence: one analog channel per point, labeled as the point, read back by our reader.
    assert out.analog_labels == out.labels
    np.testing.assert_allclose(out.analog, ours.confidence.T, atol=1e-7)
    assert ((out.analog >= 0) & (out.analog <= 1)).all()


@pytest.mark.parametrize("reader", EVENT_READERS)
@pytest.mark.parametrize("name", NAMES)
def test_a_labeled_c3d_keeps_the_events(written, name, reader):
    w = take(written, name)
    assert EVENT_READERS[reader](w.labeled) == source_events(w.source)


def test_residuals_of_a_labeled_take_are_fit_errors_a_filter_keeps_right_labels_by(written):
    # The synthetic figure's segments are rigid: at io_anim_c3d's filter limit of a few
    # millimetres every right label stays, a filled sample (residual 0) stays, a gap (-1) goes.
    w = written["synthetic"]
    out = by_py_c3d(w.labeled)
    right, measured = truth_right(w, out)
    markers = len(w.key["markers"])
    keep = (out.residuals >= 0) & (out.residuals < RESIDUAL_LIMIT_MM)
    assert right[:, :markers].sum() > 0.9 * measured[:, :markers].sum()
    assert keep[right].all(), (f"{(~keep[right]).sum()} right labels filtered out, residuals up to "
                               f"{out.residuals[right].max():.2f} mm")
    filled = out.residuals == 0
    assert filled[:, :markers].any(), "--fill fills the gaps"
    assert (out.residuals[np.isnan(out.points).any(axis=2)] == -1).all()
    # Points left unlabeled carry the largest residual the file holds: a filter drops them.
    if out.residuals.shape[1] > markers:
        assert not keep[:, markers:][measured[:, markers:]].any()


@pytest.mark.parametrize("name", NAMES)
def test_a_wrong_label_has_a_larger_residual_than_the_right_ones(written, name, tmp_path):
    # Two markers of different segments exchanged for a stretch of 20 frames: a residual filter
    # must rank the wrong samples above (nearly) every right one of the take.
    w = take(written, name)
    cap = read_capture(w.source)
    markerset = load_markerset(str(w.markerset))
    model = model_from_capture(markerset, read_capture(w.template) if w.template else cap)
    columns = cap.columns_of(list(markerset.marker_names))
    segments = list(markerset.marker_segments)
    a = 0
    b = next(m for m in range(markerset.marker_count) if segments[m] != segments[a])
    labels = np.where(cap.present()[:, columns], np.arange(markerset.marker_count), -1).astype(np.int32)
    frames = np.flatnonzero((labels[:, a] >= 0) & (labels[:, b] >= 0))[:20]
    labels[frames, a], labels[frames, b] = b, a
    points = cap.points[:, columns]
    labeling = Labeling(labels, np.where(labels >= 0, 1.0, 0.0).astype(np.float32), np.zeros((0, 0, 3), np.float32))
    out = labeled_capture(Capture(points, list(markerset.marker_names), rate=cap.rate), model, labeling)
    wrong = out.residuals[frames][:, [a, b]]
    rest = np.ones(out.residuals.shape, bool)
    rest[np.ix_(frames, [a, b])] = False
    right = out.residuals[rest & (out.residuals > 0)]
    assert np.median(wrong) > np.quantile(right, 0.99), (np.median(wrong), np.quantile(right, 0.99))


@dataclasses.dataclass
class Labeling:
    """What labeled_capture reads of a labeling."""

    labels: np.ndarray
    confidence: np.ndarray
    positions: np.ndarray


# --- TRC ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind", ["converted_trc", "labeled_trc"])
@pytest.mark.parametrize("name", NAMES)
def test_every_trc_row_has_the_fields_opensim_reads(written, name, kind):
    path = getattr(take(written, name), kind)
    lines = path.read_text().split("\n")
    assert lines[0].split("\t")[3] == path.name  # the file's own name, not a temporary one
    header = dict(zip(lines[1].split("\t"), lines[2].split("\t")))
    markers, frames = int(header["NumMarkers"]), int(header["NumFrames"])
    rows = [line for line in lines[5:] if line.strip()]
    assert len(rows) == frames
    for row in rows:
        # OpenSim splits on tabs and drops an empty last field: a row must end in a value.
        fields = row.split("\t")
        assert len(fields) == 2 + 3 * markers and fields[-1] != ""
