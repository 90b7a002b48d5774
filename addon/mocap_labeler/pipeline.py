"""One labeling run, shared by the Label operator and the batch command.

    take = take_from_source(scene, source)  | take_from_file(scene, path)   main thread
    model = template_model(rig=...)         | template_model(template=..., markerset=...)
    job = LabelJob(take, model, ...)
    job.run(progress)                        any thread: no bpy, the native code releases the GIL
    result = job.write(scene)                main thread: labeled empties + animated armature

Reading and writing the scene is the scene layer's job (scene_sources,
scene_write, rig_template); this module only strings the steps together.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
import warnings
from typing import Callable, Optional

import numpy as np

from . import axes
from .mocaplabel import Capture, load_markerset, model_from_capture, model_from_markerset_file
from .mocaplabel.labeling import label_points
from .mocaplabel.review import marker_seen

# Custom properties on the labeled collection: what Export needs to write the
# markers back at the capture's own rate, frame numbers and sample count.
PROP_RATE = "mocaplabel_rate"
PROP_FIRST_FRAME = "mocaplabel_first_frame"
PROP_FRAMES = "mocaplabel_frames"
PROP_TIME0 = "mocaplabel_time0"
PROP_TIME_STEP = "mocaplabel_time_step"
PROP_UP_AXIS = "mocaplabel_file_up_axis"
# On the labeled collection: the subject as the take measures it (mocaplabel.subject), as JSON.
PROP_SUBJECT = "mocaplabel_subject"
# On the labeled collection and the armature: the name of the source they were labeled from, so
# that labeling it again replaces them.
PROP_SOURCE = "mocaplabel_source"


@dataclasses.dataclass
class Take:
    """An unlabeled take in Blender's axes and the scene frame of each sample."""

    capture: Capture
    times: np.ndarray
    name: str
    info: object = None  # scene_sources.SourceInfo when it came from the scene


def scene_fps(scene) -> float:
    return scene.render.fps / scene.render.fps_base


def sample_times(scene, rate: float, frames: int) -> np.ndarray:
    """Scene frames (possibly fractional) of a take's samples, first at frame_start."""
    return scene.frame_start + np.arange(frames, dtype=np.float64) * (scene_fps(scene) / rate)


def fit_scene_to_rate(scene, rate: float, frames: int) -> None:
    """Scene rate = capture rate (when it is a whole number) and a frame range
    covering the take, so every sample lands on a frame."""
    if abs(rate - round(rate)) < 1e-6 and 1 <= round(rate) <= 1000:
        scene.render.fps = int(round(rate))
        scene.render.fps_base = 1.0
    last = scene.frame_start + math.ceil((frames - 1) * scene_fps(scene) / rate - 1e-9)
    scene.frame_end = max(scene.frame_start, last)


def take_from_source(scene, source) -> Take:
    """The take behind a scene source (collection of empties, C3D armature, point-cache mesh)."""
    from . import scene_sources

    capture, info = scene_sources.capture_from_source(source, scene)
    capture = with_file_timing(capture, source)
    return Take(capture=capture, times=np.asarray(info.times, dtype=np.float64), name=source.name, info=info)


def _timing_holder(source):
    """The datablock carrying a take's file timing: the source, or an empty's collection."""
    if PROP_RATE in source.keys():
        return source
    for collection in getattr(source, "users_collection", ()):
        if PROP_RATE in collection.keys():
            return collection
    return None


def with_file_timing(capture: Capture, source) -> Capture:
    """A take imported (or labeled) by this add-on keeps its file's rate, first
    frame number and up axis, stored on its collection, through later runs."""
    holder = _timing_holder(source)
    if holder is None:
        return capture
    meta = dict(capture.meta, file_up_axis=str(holder.get(PROP_UP_AXIS, "Z")))
    return dataclasses.replace(capture, rate=float(holder[PROP_RATE]),
                               first_frame=int(holder.get(PROP_FIRST_FRAME, capture.first_frame)), meta=meta)


def read_capture_file(path: str) -> Capture:
    """A C3D/TRC file in Blender's axes (metres, Z up)."""
    from .mocaplabel import io

    return axes.capture_to_z_up(io.read_capture(path))


def take_from_file(scene, path: str, fit_scene: bool = False) -> Take:
    """A C3D/TRC take placed on the scene's timeline from frame_start."""
    import os

    capture = read_capture_file(path)
    if fit_scene:
        fit_scene_to_rate(scene, capture.rate, capture.frames)
    name = os.path.splitext(os.path.basename(path))[0]
    return Take(capture=capture, times=sample_times(scene, capture.rate, capture.frames), name=name)


def template_model(rig=None, template: str = "", markerset: str = ""):
    """The skeleton model to label against: from a rig with marker empties, from a
    labeled static capture plus marker-set file, or from a marker-set file with
    rest positions. ValueError in the user's terms when the choice is incomplete."""
    if rig is not None:
        from . import rig_template

        return rig_template.model_from_rig(rig)
    if template and template.lower().endswith(".json") and not markerset:
        return model_from_markerset_file(template)
    if template:
        if not markerset:
            raise ValueError("a static template capture needs a marker-set file to say which marker "
                             "sits on which segment")
        return model_from_capture(load_markerset(markerset), read_capture_file(template))
    if markerset:
        # A marker-set file alone is a template when it carries rest positions.
        return model_from_markerset_file(markerset)
    raise ValueError("choose a template: a rig with marker empties parented to its bones, or a "
                     "static capture and a marker-set file")


def fragment_ids(capture: Capture) -> np.ndarray:
    """(frames, columns) int32: each sample's column, -1 where empty. A raw
    capture's column is one trajectory fragment; the robust method keeps one
    label along it."""
    ids = np.broadcast_to(np.arange(capture.columns, dtype=np.int32), capture.points.shape[:2])
    return np.where(capture.present(), ids, np.int32(-1)).astype(np.int32)


def marker_summary(labels: np.ndarray, confidence: np.ndarray, marker_count: int):
    """Per marker: share of frames in which some point got its label, and the
    mean confidence of those labels. labels/confidence: (frames, points)."""
    frames = labels.shape[0]
    share = np.zeros(marker_count)
    mean_conf = np.zeros(marker_count)
    valid = (labels >= 0) & (labels < marker_count)
    if frames == 0 or not valid.any():
        return share, mean_conf
    marker_idx = labels[valid]
    share = marker_seen(labels, None, marker_count).mean(axis=0)
    counts = np.bincount(marker_idx, minlength=marker_count)
    sums = np.bincount(marker_idx, weights=confidence[valid].astype(np.float64), minlength=marker_count)
    mean_conf = np.divide(sums, counts, out=np.zeros(marker_count), where=counts > 0)
    return share, mean_conf


@dataclasses.dataclass
class LabelResult:
    labeled: Capture  # markers in set order, then the points left unlabeled
    markers: list
    labeled_share: np.ndarray
    mean_confidence: np.ndarray
    seconds: float
    subject: object  # mocaplabel.subject.SubjectMeasure
    fit_error: np.ndarray = None  # per marker: median fit error of its labeled samples, metres (NaN: none)
    stretches: list = dataclasses.field(default_factory=list)  # mocaplabel.review.Stretch, rows of the take
    warnings: list = dataclasses.field(default_factory=list)  # mocaplabel.review.run_warnings
    corrections: int = 0  # corrections the run held
    collection: object = None
    armature: object = None

    @property
    def summary(self) -> str:
        share = float(np.mean(self.labeled_share)) * 100 if len(self.markers) else 0.0
        held = f", {self.corrections} correction{'s' * (self.corrections != 1)} held" if self.corrections else ""
        return (f"{len(self.markers)} markers over {self.labeled.frames} frames: "
                f"{share:.1f} % labeled, in {self.seconds:.1f} s{held}")

    def markers_only(self) -> Capture:
        """The labeled markers without the unlabeled leftovers (what Export writes)."""
        m = len(self.markers)
        residuals = None if self.labeled.residuals is None else self.labeled.residuals[:, :m]
        confidence = None if self.labeled.confidence is None else self.labeled.confidence[:, :m]
        return dataclasses.replace(self.labeled, points=self.labeled.points[:, :m],
                                   labels=list(self.labeled.labels[:m]), residuals=residuals,
                                   confidence=confidence)


class LabelJob:
    """A run's inputs; run() may be called on a worker thread."""

    def __init__(self, take: Take, model, rig=None, method: str = "robust", params: dict | None = None,
                 seed: int = 0, corrections=()):
        """corrections: (input row, input column name, marker name or None) items (mocaplabel.corrections
        in the take's column names); ValueError names one that does not fit the take."""
        self.take = take
        self.model = model
        self.rig = rig
        self.method = method
        self.params = dict(params or {})
        self.seed = seed
        self.labeling = None
        self.seconds = 0.0
        self._result = None
        if take.capture.frames == 0 or not take.capture.present().any():
            raise ValueError(f"'{take.name}' holds no marker samples to label")
        columns = {name: i for i, name in enumerate(take.capture.labels)}
        self.corrections = []
        for row, column, label in corrections:
            if column not in columns:
                raise ValueError(f"a correction names the point '{column}', which '{take.name}' does not have")
            self.corrections.append((int(row), columns[column], label or None))

    def run(self, progress: Optional[Callable[[int, int], Optional[bool]]] = None):
        """Labels the whole take and sums it up (result()). No bpy: safe off the main thread."""
        start = time.perf_counter()
        capture = self.take.capture
        self.labeling = label_points(self.model, capture.points, method=self.method, params=self.params,
                                     fragments=fragment_ids(capture), up_axis=capture.up_axis,
                                     seed=self.seed, progress=progress, corrections=self.corrections)
        self.seconds = time.perf_counter() - start
        self._result = None
        self.result()
        return self.labeling

    def result(self) -> LabelResult:
        """The labeled capture, per-marker numbers, doubtful stretches and warnings (no bpy)."""
        from .mocaplabel import assemble, review, subject

        if self.labeling is None:
            raise RuntimeError("run() first")
        if self._result is not None:
            return self._result
        capture = self.take.capture
        labels, confidence = np.asarray(self.labeling.labels), np.asarray(self.labeling.confidence)
        labeled = assemble.labeled_capture(capture, self.model, self.labeling, fill=False)
        markers = list(self.model.marker_set.marker_names)
        share, conf = marker_summary(labels, confidence, len(markers))
        measure = subject.measure_subject(self.model, capture.points, labels)
        fit = review.fit_errors(labeled, len(markers))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a marker never labeled: NaN
            fit_error = np.nanmedian(fit, axis=0) if len(fit) else np.full(len(markers), np.nan)
        present = capture.present()
        stretches = review.doubtful_stretches(markers, labels, confidence, present, fit)
        run_warnings = review.assess(labels, confidence, present, fit)
        self._result = LabelResult(labeled=labeled, markers=markers, labeled_share=share, mean_confidence=conf,
                                   seconds=self.seconds, subject=measure, fit_error=fit_error,
                                   stretches=stretches, warnings=run_warnings, corrections=len(self.corrections))
        return self._result

    def write(self, scene, armature: bool = True, name: str | None = None, into=None,
              replace=None) -> LabelResult:
        """Writes the labeled empties (and the animated armature) as new objects, both in the
        collection `into` (default: the scene's), after removing `replace` (the earlier result of
        the same source: its labeled collection and armature, scene_write.remove_result)."""
        from . import scene_write

        self._check_rig_alive()  # before writing anything, so a failure leaves nothing half done
        result = self.result()
        if replace is not None:
            scene_write.remove_result(*replace)
        name = name or self.take.name
        labeled = result.markers_only()
        confidence = labeled.confidence if labeled.confidence is not None else \
            labeled.present().astype(np.float32)
        confidence = np.clip(confidence, 0.0, 1.0).astype(np.float32)
        times = self.take.times
        result.collection = scene_write.write_labeled_empties(scene, labeled, confidence, times,
                                                              f"{name} labeled", parent=into)
        remember_timing(result.collection, self.take)
        result.collection[PROP_SUBJECT] = json.dumps(result.subject.as_dict())
        result.collection[PROP_SOURCE] = self.take.name
        if armature:
            result.armature = scene_write.write_armature_animation(scene, self.rig, self.model, labeled,
                                                                   times, f"{name} skeleton", into=into)
            result.armature[PROP_SOURCE] = self.take.name
        return result


    def _check_rig_alive(self) -> None:
        if self.rig is None:
            return
        try:
            self.rig.name
        except ReferenceError:
            raise ValueError("the template rig was deleted while labeling; nothing was written") from None


def remember_timing(collection, take: Take) -> None:
    """Stores the take's rate, frame numbers and sample times on the output, so
    Export can write the markers at the capture's own rate and count."""
    capture = take.capture
    collection[PROP_RATE] = float(capture.rate)
    collection[PROP_FIRST_FRAME] = int(capture.first_frame)
    collection[PROP_FRAMES] = int(capture.frames)
    collection[PROP_TIME0] = float(take.times[0]) if len(take.times) else 0.0
    step = float(take.times[1] - take.times[0]) if len(take.times) > 1 else 1.0
    collection[PROP_TIME_STEP] = step
    collection[PROP_UP_AXIS] = str(capture.meta.get("file_up_axis", capture.up_axis))
