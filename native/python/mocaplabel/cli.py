"""The command-line labeler: ``mocaplabel <command> ...`` (the installed command) or
``python -m mocaplabel <command> ...``.

Commands: info, convert, label, strip (make a scored test copy of a labeled
file) and demo. Bad input (a missing file, a wrong format, a marker set that
does not fit the template) prints one line and exits with status 2; no
traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np

from . import _core, review
from .assemble import labeled_capture
from .corrections import load as load_corrections
from .io import FORMATS, describe, read_capture, write_capture, write_json
from .labeling import DEFAULT_METHOD, METHODS, label_points, make_params
from .markerset import load_markerset
from .progress_bar import ProgressBar
from .subject import measure_subject
from .template import model_from_capture, model_from_markerset_file

EXIT_BAD_INPUT = 2


class BadInput(Exception):
    """Input the user must fix; printed as one line, exit status 2."""


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    try:
        return args.run(args) or 0
    except BrokenPipeError:
        # The reader of our output went away (e.g. `| head`): not an error of the input.
        sys.stdout = open(os.devnull, "w")
        return 0
    except (BadInput, _core.MocapError, ValueError, OSError, KeyError) as e:
        if isinstance(e, _core.Cancelled):
            print("mocaplabel: cancelled", file=sys.stderr)
            return 130
        message = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"mocaplabel: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("\nmocaplabel: interrupted", file=sys.stderr)
        return 130


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mocaplabel",
        description="Label optical motion-capture markers. Formats: " + ", ".join(FORMATS) + ".",
    )
    sub = parser.add_subparsers(metavar="command")

    p = sub.add_parser("info", help="rate, frames, points, labels and missing samples of a capture")
    p.add_argument("file")
    p.add_argument("--rate", type=float, help="rate in Hz for formats that do not store it (PC2)")
    p.set_defaults(run=run_info)

    p = sub.add_parser("convert", help="convert between " + ", ".join(FORMATS))
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--z-up", action="store_true", help="turn a Y-up capture Z-up: (x, y, z) -> (x, -z, y)")
    p.add_argument("--rate", type=float, help="rate in Hz for inputs that do not store it (PC2)")
    p.add_argument("--units", choices=("mm", "m"), help="length unit of a C3D or TRC output (default: the input's)")
    p.set_defaults(run=run_convert)

    p = sub.add_parser("label", help="label an unlabeled capture")
    p.add_argument("input", help="unlabeled capture: one column per trajectory or fragment, any names")
    p.add_argument("-o", "--output", required=True, help="labeled capture to write")
    p.add_argument("--template", required=True,
                   help="a labeled static trial of the subject, or a marker-set JSON with rest_positions")
    p.add_argument("--markerset", help="marker-set JSON (needed unless --template is one)")
    p.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD, help=f"default {DEFAULT_METHOD}")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="a parameter of the method (repeatable)")
    p.add_argument("--fill", action="store_true", help="fill gaps (flagged as filled: residual 0)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--z-up", action="store_true", help="turn Y-up input and template Z-up first")
    p.add_argument("--rate", type=float, help="rate in Hz for inputs that do not store it (PC2)")
    p.add_argument("--score", metavar="KEY.json", help="answer key from 'strip': print the labeling's accuracy")
    p.add_argument("--corrections", metavar="FIX.json",
                   help="corrections to hold: a JSON list of {frame, column, label} (docs/corrections.md)")
    p.add_argument("--subject", metavar="FILE.json",
                   help="write the subject's marker distances as the labeled take measures them, beside the "
                        "template's (docs/formats.md)")
    p.set_defaults(run=run_label)

    p = sub.add_parser("strip", help="write a stripped, shuffled, fragmented copy of a labeled capture and its key")
    p.add_argument("input", help="a labeled capture")
    p.add_argument("output")
    p.add_argument("--key", required=True, metavar="KEY.json", help="answer key to write")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--gaps", type=float, default=0.0, metavar="SHARE",
                   help="share of samples to hide in random gaps, which cut trajectories into fragments")
    p.add_argument("--markerset", help="keep only this set's markers (default: every column)")
    p.set_defaults(run=run_strip)

    p = sub.add_parser("batch", help="label every take under folders, files or globs on a Dask cluster "
                       "(docs/batch.md)")
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="folders (searched recursively), files or globs")
    p.add_argument("-o", "--output", required=True, metavar="OUTDIR",
                   help="where the labeled takes go, with their relative paths, and summary.csv/.html")
    p.add_argument("--template", required=True, help="as for label: a labeled static capture or a marker-set JSON")
    p.add_argument("--markerset", help="marker-set JSON (needed unless --template is one)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://HOST:PORT); default: a local cluster on this machine")
    p.add_argument("--workers", type=int, help="worker processes of the local cluster (default: one per core)")
    p.add_argument("--pattern", action="append", metavar="GLOB",
                   help="file names to take from folders (repeatable; default: *.c3d and *.trc)")
    p.add_argument("--format", choices=("c3d", "trc"), help="output format (default: each input's)")
    p.add_argument("--force", action="store_true", help="label again takes an earlier run finished")
    p.add_argument("--blend", action="store_true", help="also write a labeled .blend per take with the Blender "
                   "add-on, where the workers have Blender")
    p.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD, help=f"default {DEFAULT_METHOD}")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE", help="a parameter of the method")
    p.add_argument("--fill", action="store_true", help="fill gaps (flagged as filled: residual 0)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--z-up", action="store_true", help="turn Y-up takes and template Z-up first")
    p.add_argument("--rate", type=float, help="rate in Hz for inputs that do not store it (PC2)")
    p.set_defaults(run=run_batch)

    p = sub.add_parser("demo", help="label the embedded synthetic sample and print the accuracy")
    p.set_defaults(run=run_demo)
    return parser


def run_batch(args) -> int:
    """Exit status 1 when any take failed (each is in the summary with its error)."""
    from .batch import run as batch_run  # noqa: PLC0415 (imports Dask)
    from .batch.label_take import LabelOptions  # noqa: PLC0415
    from .batch.takes import DEFAULT_PATTERNS, find_takes  # noqa: PLC0415

    params = parse_params(args.param)
    make_params(args.method, params)  # a wrong parameter fails here, not on every worker
    for path in (args.template, args.markerset):
        if path and not os.path.isfile(path):
            raise BadInput(f"no such file: {path}")
    takes = find_takes(args.inputs, args.output, args.pattern or DEFAULT_PATTERNS, args.format)
    if not takes:
        raise BadInput(f"no takes matching {', '.join(args.pattern or DEFAULT_PATTERNS)} under "
                       f"{', '.join(args.inputs)}")
    options = LabelOptions(os.path.abspath(args.template),
                           os.path.abspath(args.markerset) if args.markerset else None, args.method,
                           tuple(sorted(params.items())), args.fill, args.seed, args.z_up, args.rate)
    rows = batch_run.run(takes, options, args.output, scheduler=args.scheduler, workers=args.workers,
                         force=args.force, blend=args.blend)
    failed = [r for r in rows if r.get("status") != "ok"]
    print(f"{len(rows) - len(failed)} of {len(rows)} takes labeled; summary: "
          f"{os.path.join(os.path.abspath(args.output), 'summary.html')}")
    for row in failed:
        print(f"mocaplabel: failed: {row['path']}: {row.get('error', '')}", file=sys.stderr)
    return 1 if failed else 0


def run_info(args) -> int:
    capture = read_capture(args.file, rate=args.rate)
    print(f"file:    {args.file} ({capture.meta.get('format', '?').upper()})")
    print(describe(capture))
    return 0


def run_convert(args) -> int:
    capture = read_capture(args.input, z_up=args.z_up, rate=args.rate)
    write_capture(args.output, capture, units=args.units)
    print(f"{args.input} -> {args.output}: {capture.frames} frames, {capture.columns} points", file=sys.stderr)
    return 0


def parse_params(pairs: list[str]) -> dict:
    params = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise BadInput(f"--param needs KEY=VALUE, not '{pair}'")
        params[key.strip()] = value.strip()
    return params


def load_model(args, up_axis: str):
    """The skeleton model from --template (and --markerset), in the input's frame."""
    if args.template.lower().endswith(".json"):
        return model_from_markerset_file(args.template)
    if not args.markerset:
        raise BadInput("--markerset is needed when the template is a capture")
    markers = load_markerset(args.markerset)
    static = read_capture(args.template, z_up=args.z_up, rate=args.rate)
    if static.up_axis != up_axis:
        raise BadInput(f"the template is {static.up_axis}-up but the input is {up_axis}-up; pass --z-up")
    try:
        return model_from_capture(markers, static)
    except ValueError as e:
        raise BadInput(f"template {args.template} does not fit marker set {args.markerset}: {e}") from None


def run_label(args) -> int:
    params = parse_params(args.param)
    capture = read_capture(args.input, z_up=args.z_up, rate=args.rate)
    model = load_model(args, capture.up_axis)
    present = capture.present()
    # Each column of a raw capture is one trajectory: its index is the fragment id.
    fragments = np.where(present, np.arange(capture.columns, dtype=np.int32)[None, :], -1).astype(np.int32)
    fixes = load_corrections(args.corrections, capture.labels) if args.corrections else []
    bar = ProgressBar(f"labeling {capture.frames} frames")
    start = time.monotonic()
    try:
        labeling = label_points(model, capture.points, method=args.method, params=params, fragments=fragments,
                                up_axis=capture.up_axis, seed=args.seed, progress=bar, corrections=fixes)
    finally:
        bar.close()
    seconds = time.monotonic() - start
    out = labeled_capture(capture, model, labeling, fill=args.fill)
    write_capture(args.output, out)
    points = int(present.sum())
    labeled = int(((np.asarray(labeling.labels) >= 0) & present).sum())
    share = labeled / points if points else float("nan")
    print(f"labeled {capture.frames} frames, {model.marker_set.marker_count} markers: {100 * share:.1f} % of "
          f"{points} points labeled in {seconds:.1f} s -> {args.output}")
    subject = measure_subject(model, capture.points, labeling.labels)
    print(subject.summary())
    fit = review.fit_errors(out, model.marker_set.marker_count)
    for message in review.assess(labeling.labels, labeling.confidence, present, fit):
        print(f"mocaplabel: warning: {message}", file=sys.stderr)
    if args.subject:
        write_json(args.subject, subject.as_dict())
    if args.score:
        score = score_against_key(capture, model, np.asarray(labeling.labels), args.score)
        print(f"accuracy: {100 * score.marker_accuracy:.2f} % of marker samples labeled right "
              f"({score.summary()})")
    return 0


def run_strip(args) -> int:
    from . import scenarios  # noqa: PLC0415 (only this command needs it)

    capture = read_capture(args.input)
    if args.markerset:
        markers = load_markerset(args.markerset)
        names = list(markers.marker_names)
        truth = scenarios.truth_from_capture(capture, markers)
    else:
        names = list(capture.labels)
        truth = capture.points.copy()
    if not 0.0 <= args.gaps < 1.0:
        raise BadInput("--gaps must be a share in [0, 1)")
    rng = np.random.default_rng(args.seed)
    if args.gaps > 0:
        truth = scenarios.random_gaps(truth, args.gaps, rng=rng)
    raw = scenarios.make_raw(truth, rng)
    stripped = raw.as_capture(capture.rate, up_axis=capture.up_axis, names="*{}", rng=rng)
    stripped.first_frame = capture.first_frame
    stripped.meta["units"] = capture.meta.get("units", "mm")
    # What the file says beside the points (events, subjects, screen axes) stays with the take.
    stripped.meta.update({k: capture.meta[k] for k in ("screen", "c3d_parameters") if k in capture.meta})
    seen = stripped.present()
    columns = []
    for k, marker in enumerate(stripped.meta["truth_markers"]):
        frames = np.flatnonzero(seen[:, k])
        columns.append({
            "column": stripped.labels[k],
            "marker": names[marker] if marker >= 0 else None,
            "first_frame": int(capture.first_frame + frames[0]) if frames.size else None,
            "last_frame": int(capture.first_frame + frames[-1]) if frames.size else None,
        })
    key = {"source": args.input, "frames": capture.frames, "first_frame": capture.first_frame,
           "markers": names, "columns": columns}
    write_capture(args.output, stripped)
    write_json(args.key, key)
    print(f"{args.input} -> {args.output}: {len(columns)} fragments of {len(names)} markers over "
          f"{capture.frames} frames; key -> {args.key}")
    return 0


def score_against_key(capture, model, labels: np.ndarray, key_path: str):
    """Scores labels of `capture` (a stripped file) against its answer key."""
    from . import scoring  # noqa: PLC0415

    try:
        with open(key_path, encoding="utf-8") as f:
            key = json.load(f)
        columns = {c["column"]: c["marker"] for c in key["columns"]}
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise BadInput(f"{key_path}: not an answer key written by 'strip' ({e})") from None
    index = {name: i for i, name in enumerate(model.marker_set.marker_names)}
    truth_of_column = np.full(capture.columns, -1, np.int32)
    for c, name in enumerate(capture.labels):
        if name not in columns:
            raise BadInput(f"{key_path}: the key has no entry for column '{name}' of the input")
        marker = columns[name]
        # A marker the model does not have is a point that should stay unlabeled.
        truth_of_column[c] = index.get(marker, -1) if marker is not None else -1
    present = capture.present()
    truth = np.where(present, truth_of_column[None, :], -1).astype(np.int32)
    return scoring.score(labels, truth, present=present, markers=model.marker_set.marker_count)


def run_demo(args) -> int:
    from . import demo  # noqa: PLC0415  (imported on use: it builds synthetic takes)

    return demo.main([]) or 0
