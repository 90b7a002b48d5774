"""The interactive Label path (invoke/modal with a timer) cannot run in
background mode, where timers never fire and invoke falls back to execute().
These tests drive the operator's modal() by hand with timer and Esc events,
so the state machine (progress, cancel, finish) is checked headless."""

from types import SimpleNamespace

import bpy

from fixture_scenes import open_fixture
from label_checks import object_names
from mocap_labeler.ops_label import MOCAPLABEL_OT_label
from test_ops_label import set_up_label


class HandDriven:
    """Borrows the operator's methods; reports are collected instead of shown."""

    modal = MOCAPLABEL_OT_label.modal
    _stop = MOCAPLABEL_OT_label._stop
    _finish = MOCAPLABEL_OT_label._finish

    def __init__(self, context):
        from mocap_labeler import ops_label

        self._timer = None
        self.reports = []
        self._worker = ops_label._Worker(ops_label.prepare_job(context))

    def report(self, kind, message):
        self.reports.append((set(kind), message))


TIMER = SimpleNamespace(type="TIMER")
ESC = SimpleNamespace(type="ESC")
MOUSE = SimpleNamespace(type="MOUSEMOVE")


def test_timer_events_finish_the_run_and_write_the_result():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    op = HandDriven(bpy.context)
    assert op.modal(bpy.context, MOUSE) == {"PASS_THROUGH"}
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    assert op.modal(bpy.context, TIMER) == {"FINISHED"}
    assert scene.mocaplabel.result_collection is not None
    assert len(scene.mocaplabel.results) > 0
    assert op.reports and "INFO" in op.reports[-1][0]


def test_esc_cancels_and_leaves_the_scene_as_it_was():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    before = object_names()
    op = HandDriven(bpy.context)
    assert op.modal(bpy.context, ESC) == {"RUNNING_MODAL"}
    assert op._worker.cancel
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    assert op.modal(bpy.context, TIMER) == {"CANCELLED"}
    assert object_names() == before
    assert scene.mocaplabel.result_collection is None
    assert any("cancelled" in message for _kind, message in op.reports)


def test_labeler_errors_arrive_as_reports_not_tracebacks():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    op = HandDriven(bpy.context)
    op._worker.job.params = {"no_such_parameter": 1}
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    assert op.modal(bpy.context, TIMER) == {"CANCELLED"}
    kind, message = op.reports[-1]
    assert kind == {"ERROR"} and "no_such_parameter" in message


def test_no_second_run_while_one_is_running():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    assert bpy.ops.mocaplabel.label.poll()
    MOCAPLABEL_OT_label.running = True
    try:
        assert not bpy.ops.mocaplabel.label.poll()
    finally:
        MOCAPLABEL_OT_label.running = False
    assert bpy.ops.mocaplabel.label.poll()


def test_deleted_rig_during_a_run_is_reported():
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    op = HandDriven(bpy.context)
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    scene.mocaplabel.rig = None
    bpy.data.objects.remove(bpy.data.objects["Rig"])
    before = object_names()
    assert op.modal(bpy.context, TIMER) == {"CANCELLED"}
    kind, message = op.reports[-1]
    assert kind == {"ERROR"} and "deleted while labeling" in message
    assert object_names() == before


def test_esc_after_the_native_labeling_ended_still_cancels():
    """Esc while the run is summed up (the labels are done, the result not yet written) leaves the
    scene as it was."""
    scene = open_fixture("04_rig_with_markers")
    set_up_label(scene)
    before = object_names()
    op = HandDriven(bpy.context)
    op._worker.thread.start()
    op._worker.thread.join(timeout=60)
    assert op._worker.error is None  # the run itself finished
    assert op.modal(bpy.context, ESC) == {"RUNNING_MODAL"}
    assert op.modal(bpy.context, TIMER) == {"CANCELLED"}
    assert object_names() == before and scene.mocaplabel.result_collection is None
