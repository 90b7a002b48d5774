"""The Label operator: reads the source on the main thread, labels on a worker
thread while Blender stays responsive (progress bar, Esc cancels), writes the
labeled empties and armature back on the main thread as one undo step.

In background mode timers never fire, so execute() does the whole job at once.
"""

from __future__ import annotations

import json
import threading

import bpy

from . import pipeline
from .modes import object_mode
from .errors import USER_ERRORS, user_message
from .mocaplabel import Cancelled


def status_text(context, text: str | None) -> None:
    """The status-bar text while a run goes on (None clears it); nothing where
    the context has no workspace."""
    workspace = getattr(context, "workspace", None)
    if workspace is not None:
        workspace.status_text_set(text)


def store_result(settings, result: pipeline.LabelResult, times=None) -> None:
    """Keeps the run's per-marker numbers, doubtful stretches (in scene frames: `times` are the
    scene frames of the take's rows) and warnings on the scene settings for the panel."""
    settings.results.clear()
    doubtful = {}
    for stretch in result.stretches:
        doubtful[stretch.marker] = doubtful.get(stretch.marker, 0) + 1
    fit = result.fit_error if result.fit_error is not None else [float("nan")] * len(result.markers)
    for name, share, conf, error in zip(result.markers, result.labeled_share, result.mean_confidence, fit):
        item = settings.results.add()
        item.name = name
        item.labeled_share = float(share) * 100.0
        item.mean_confidence = float(conf)
        item.fit_error = float(error) * 1000.0 if error == error else -1.0
        item.doubtful = doubtful.get(name, 0)
    settings.stretches.clear()
    for stretch in result.stretches:
        item = settings.stretches.add()
        item.marker = stretch.marker
        first, last = stretch.start, stretch.end - 1
        item.frame_start = int(round(times[first])) if times is not None else first
        item.frame_end = int(round(times[last])) if times is not None else last
        item.reasons = ", ".join(stretch.reasons)
        item.markers = ", ".join(stretch.markers)
    settings.result_warnings = "\n".join(result.warnings)
    settings.result_summary = result.summary
    settings.result_subject = result.subject.summary()
    settings.result_segment_scales = json.dumps(result.subject.segment_scales())
    settings.result_collection = result.collection
    settings.result_armature = result.armature


def active_source(context):
    """The active object when it can be a source (an io_anim_c3d import leaves its armature
    active), else None."""
    from .scene_sources import looks_like_source

    ob = getattr(context, "active_object", None)
    return ob if looks_like_source(ob) else None


def chosen_source(context, adopt: bool = False):
    """The Source setting, or when it is empty the active object that can be one (set as the
    Source when `adopt`, so the panel shows what was labeled)."""
    settings = context.scene.mocaplabel
    source = settings.source()
    if source is not None:
        return source
    source = active_source(context)
    if source is not None and adopt:
        settings.source_kind = "OBJECT"
        settings.source_object = source
    return source


def template_problem(settings) -> str | None:
    """Why the template settings cannot label yet, or None."""
    if settings.template_kind == "RIG" and settings.rig is None:
        return "Choose a template rig (Template Tools make one), or switch Template to File"
    if settings.template_kind == "FILE" and not (settings.template_path or settings.markerset_path):
        return "Choose a static capture and its marker set (or a marker set with rest positions)"
    return None


def earlier_results(source_name: str):
    """(labeled collection, armature) that an earlier run on this source wrote, each or None."""
    collection = next((c for c in bpy.data.collections if c.get(pipeline.PROP_SOURCE) == source_name), None)
    armature = next((o for o in bpy.data.objects
                     if o.type == "ARMATURE" and o.get(pipeline.PROP_SOURCE) == source_name), None)
    return collection, armature


def prepare_job(context) -> pipeline.LabelJob:
    """The run's inputs from the panel settings (main thread: reads the scene)."""
    settings = context.scene.mocaplabel
    source = chosen_source(context, adopt=True)
    if source is None:
        raise ValueError("choose the unlabeled markers to label (Source)")
    rig = settings.rig if settings.template_kind == "RIG" else None
    if settings.template_kind == "RIG" and rig is None:
        raise ValueError("choose a template rig, or switch the template to a file")
    template = bpy.path.abspath(settings.template_path) if settings.template_kind == "FILE" else ""
    markerset = bpy.path.abspath(settings.markerset_path) if settings.template_kind == "FILE" else ""
    model = pipeline.template_model(rig=rig, template=template, markerset=markerset)
    take = pipeline.take_from_source(context.scene, source)
    job = pipeline.LabelJob(take, model, rig=rig, method=settings.method, params=settings.method_params(),
                            seed=settings.seed, corrections=settings.held_corrections(take.name))
    job.source = source
    return job


class _Worker:
    """Runs job.run on a thread; progress and cancel cross threads through plain
    attributes (no bpy off the main thread)."""

    def __init__(self, job: pipeline.LabelJob):
        self.job = job
        self.done = 0
        self.total = 0
        self.cancel = False
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, name="mocaplabel-label", daemon=True)

    def _progress(self, done: int, total: int) -> bool:
        self.done, self.total = done, total
        return not self.cancel

    def _run(self) -> None:
        try:
            self.job.run(progress=self._progress)
        except BaseException as e:  # handed to the main thread, reported there
            self.error = e

    @property
    def fraction(self) -> float:
        return self.done / self.total if self.total else 0.0


class MOCAPLABEL_OT_label(bpy.types.Operator):
    """Label the unlabeled markers of the source against the template and write labeled empties and an animated armature (Esc cancels)"""  # noqa: E501 (Blender's tooltip is the docstring's one line)

    bl_idname = "mocaplabel.label"
    bl_label = "Label Markers"
    bl_options = {"REGISTER", "UNDO"}

    _timer = None
    _worker = None
    running = False  # one interactive run at a time (class-wide)

    @classmethod
    def poll(cls, context):
        settings = getattr(context.scene, "mocaplabel", None)
        if cls.running:
            cls.poll_message_set_safe("Labeling is already running (Esc cancels it)")
            return False
        if settings is None:
            return False
        if settings.source() is None and active_source(context) is None:
            cls.poll_message_set_safe("Choose the unlabeled markers (Source), or make an imported take "
                                      "the active object")
            return False
        problem = template_problem(settings)
        if problem:
            cls.poll_message_set_safe(problem)
            return False
        return True

    @classmethod
    def poll_message_set_safe(cls, text):
        # poll_message_set exists from 3.0; keep poll() working without it.
        if hasattr(cls, "poll_message_set"):
            cls.poll_message_set(text)

    def execute(self, context):
        """Synchronous run: background mode, scripts, redo."""
        try:
            with object_mode(context):
                job = prepare_job(context)
            job.run()
            return self._finish(context, job)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        try:
            with object_mode(context):
                job = prepare_job(context)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}
        self._worker = _Worker(job)
        self._worker.thread.start()
        MOCAPLABEL_OT_label.running = True
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 1000)
        status_text(context, "Labeling markers... (Esc to cancel)")
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        worker = self._worker
        if event.type == "ESC":
            worker.cancel = True  # the native loop sees it at its next progress call
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        context.window_manager.progress_update(int(worker.fraction * 1000))
        if worker.thread.is_alive():
            status_text(context, f"Labeling markers: {worker.fraction * 100:.0f} % (Esc to cancel)")
            return {"RUNNING_MODAL"}
        self._stop(context)
        # Esc after the native labeling ended (while the run was summed up) still cancels.
        if worker.cancel and (worker.error is None or isinstance(worker.error, Cancelled)):
            self.report({"WARNING"}, "Labeling cancelled; the scene is unchanged")
            return {"CANCELLED"}
        if worker.error is not None:
            if isinstance(worker.error, Cancelled):
                self.report({"WARNING"}, "Labeling cancelled; the scene is unchanged")
                return {"CANCELLED"}
            if isinstance(worker.error, USER_ERRORS):
                self.report({"ERROR"}, user_message(worker.error))
                return {"CANCELLED"}
            raise worker.error
        try:
            return self._finish(context, worker.job)
        except USER_ERRORS as e:
            self.report({"ERROR"}, user_message(e))
            return {"CANCELLED"}

    def cancel(self, context):
        # Blender is closing the window or file: stop the worker and wait for it.
        if self._worker is not None:
            self._worker.cancel = True
            self._worker.thread.join()
        self._stop(context)

    def _stop(self, context):
        MOCAPLABEL_OT_label.running = False
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        status_text(context, None)

    def _finish(self, context, job: pipeline.LabelJob):
        result = write_result(context, job)
        if result.warnings:
            self.report({"WARNING"}, f"{result.summary}. Poor result: {'; '.join(result.warnings)}")
        else:
            self.report({"INFO"}, result.summary)
        return {"FINISHED"}


def write_result(context, job: pipeline.LabelJob) -> pipeline.LabelResult:
    """Writes a finished run beside its source, in place of the source's earlier result, and
    keeps its numbers for the panel (one undo step with the operator that calls it)."""
    from .scene_sources import parent_collection

    scene = context.scene
    settings = scene.mocaplabel
    source = getattr(job, "source", None)
    into = parent_collection(scene, source) if source is not None else None
    with object_mode(context):
        result = job.write(scene, armature=settings.make_armature, into=into,
                           replace=earlier_results(job.take.name))
    store_result(settings, result, job.take.times)
    return result


classes = (MOCAPLABEL_OT_label,)
