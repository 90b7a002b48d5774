"""One take of a batch: read, labeled, written atomically, summed up as a summary row. Runs on a
Dask worker (or in this process); raises nothing: a take that fails is a row with its error."""

from __future__ import annotations

import dataclasses
import os
import resource
import socket
import time
import traceback

import numpy as np

# The summary's columns, in order (docs/batch.md says what each holds).
COLUMNS = ("path", "output", "frames", "markers", "labeled_share", "mean_confidence", "doubtful_stretches",
           "subject_scale", "seconds", "worker", "worker_peak_mib", "status", "error", "blend")
# Points of the per-take plot (share labeled over time).
PLOT_POINTS = 200


@dataclasses.dataclass(frozen=True)
class LabelOptions:
    """What every take of a batch is labeled with: `label`'s options."""

    template: str
    markerset: str | None = None
    method: str = "robust"
    params: tuple = ()  # (key, value) pairs
    fill: bool = False
    seed: int = 0
    z_up: bool = False
    rate: float | None = None


def worker_name() -> str:
    """The Dask worker's address when on one, else host:pid."""
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"


def load_template(options: LabelOptions, up_axis: str):
    from ..io import read_capture
    from ..markerset import load_markerset
    from ..template import model_from_capture, model_from_markerset_file

    if options.template.lower().endswith(".json"):
        return model_from_markerset_file(options.template)
    if not options.markerset:
        raise ValueError("--markerset is needed when the template is a capture")
    static = read_capture(options.template, z_up=options.z_up, rate=options.rate)
    if static.up_axis != up_axis:
        raise ValueError(f"the template is {static.up_axis}-up but the take is {up_axis}-up; pass --z-up")
    return model_from_capture(load_markerset(options.markerset), static)


def label_take(take, options: LabelOptions, blend: bool = False) -> dict:
    """Labels one take (a takes.TakeSpec) and writes its output (and with `blend` a labeled
    .blend beside it, blend.py); its summary row, with ``plot`` (share of markers labeled per
    frame, at most PLOT_POINTS values) beside it."""
    start = time.perf_counter()
    row = {"path": take.relative, "output": take.output, "worker": worker_name(), "status": "error", "error": "",
           "blend": ""}
    try:
        row.update(_label(take, options))
        row["status"] = "ok"
        if blend:
            from .blend import write_blend

            row["blend"] = write_blend(take, options)
    except Exception as e:  # a broken take is a row, never the end of the batch
        message = str(e).strip() or type(e).__name__
        row["error"] = message if not isinstance(e, (AssertionError, TypeError, AttributeError)) else \
            f"{message} ({traceback.format_exc(limit=1).strip().splitlines()[-1]})"
    row["seconds"] = round(time.perf_counter() - start, 3)
    row["worker_peak_mib"] = round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)  # Linux: KiB
    return row


def _label(take, options: LabelOptions) -> dict:
    from ..assemble import labeled_capture
    from ..corrections import load as load_corrections
    from ..io import read_capture, write_capture
    from ..labeling import label_points
    from ..review import doubtful_stretches, fit_errors, marker_seen
    from ..subject import measure_subject

    capture = read_capture(take.path, z_up=options.z_up, rate=options.rate)
    model = load_template(options, capture.up_axis)
    present = capture.present()
    fragments = np.where(present, np.arange(capture.columns, dtype=np.int32)[None, :], -1).astype(np.int32)
    fixes = load_corrections(take.corrections, capture.labels) if take.corrections else []
    labeling = label_points(model, capture.points, method=options.method, params=dict(options.params),
                            fragments=fragments, up_axis=capture.up_axis, seed=options.seed, corrections=fixes)
    out = labeled_capture(capture, model, labeling, fill=options.fill)
    os.makedirs(os.path.dirname(take.output), exist_ok=True)
    write_capture(take.output, out)  # atomic: a temporary file renamed over the output
    names = list(model.marker_set.marker_names)
    markers = len(names)
    labels, confidence = np.asarray(labeling.labels), np.asarray(labeling.confidence)
    labeled = (labels >= 0) & present
    seen = marker_seen(labels, present, markers)
    per_frame = seen.mean(axis=1) if markers else np.zeros(capture.frames)
    fit = fit_errors(out, markers)
    stretches = doubtful_stretches(names, labels, confidence, present, fit)
    subject = measure_subject(model, capture.points, labels)
    return {"frames": capture.frames, "markers": markers, "labeled_share": round(float(seen.mean()), 5),
            "mean_confidence": round(float(confidence[labeled].mean()), 5) if labeled.any() else 0.0,
            "doubtful_stretches": len(stretches),
            "subject_scale": round(float(subject.scale), 4) if np.isfinite(subject.scale) else "",
            "plot": _downsample(per_frame)}


def _downsample(values: np.ndarray) -> list[float]:
    if len(values) <= PLOT_POINTS:
        return [round(float(v), 4) for v in values]
    edges = np.linspace(0, len(values), PLOT_POINTS + 1).astype(int)
    return [round(float(values[a:b].mean()), 4) for a, b in zip(edges[:-1], edges[1:])]
