"""Labeling in batch, through Blender in background mode:

    blender -b --factory-startup [SCENE.blend] \\
        --python-expr "import mocap_labeler.batch as b; b.main()" -- \\
        label (INPUT.c3d|INPUT.trc | --source NAME) -o OUT.blend \\
        (--rig ARMATURE | --template STATIC --markerset SET.json) \\
        [--method robust|som] [--param KEY=VALUE ...] [--seed N] [--no-armature] \\
        [--corrections FIX.json] [--export LABELED.trc|.c3d] [--scene SCENE.blend]

    blender -b --factory-startup --python-expr "..." -- \\
        make-rig STATIC.c3d|.trc --markerset SET.json -o RIG.blend [--name NAME] [--frame ROW]

`make-rig` writes a template rig: an armature with one bone per segment of the marker set, built
from the labeled static capture, with one marker empty per marker of the set on its bones (the
static's other markers are left out and named); `label --scene RIG.blend --rig NAME` then labels
against it. `label` prints `mocap_labeler: warning: ...` lines on stderr when the result is poor
(mocaplabel.review) and still exits 0.

or, with Blender as a Python module (bpy, no `blender` program), the same
arguments as a list: `import bpy, mocap_labeler.batch as b; b.main(["label", ...])`
(`--scene` opens the scene there, as `blender SCENE.blend` does).

Enables the add-on when it is not enabled yet, labels, writes OUT.blend
atomically (a temporary copy renamed over the target, so a failed run never
leaves half a file) and exits 0, or exits non-zero with the reason on stderr.
`run_command(argv)` does the same and returns the exit status instead.
"""

from __future__ import annotations

import argparse
import os
import sys

EXIT_OK = 0
EXIT_FAILED = 1  # the inputs were understood but labeling or writing failed
EXIT_USAGE = 2  # the command line itself is wrong (argparse's convention)

ADDON = __name__.rpartition(".")[0] or "mocap_labeler"


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse would print and exit by itself
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="mocap_labeler.batch", description="Label unlabeled motion-capture markers "
                     "(arguments after Blender's '--').")
    commands = parser.add_subparsers(dest="command", metavar="label|make-rig")
    label = commands.add_parser("label", help="label a take and save the result as a .blend")
    label.add_argument("input", nargs="?", help="unlabeled capture file (.c3d or .trc)")
    label.add_argument("--source", help="object or collection of the opened scene holding the "
                                        "unlabeled markers (instead of INPUT)")
    label.add_argument("-o", "--output", required=True, help="the .blend to write")
    label.add_argument("--rig", help="template armature of the scene, with marker empties on its bones")
    label.add_argument("--template", help="labeled static capture (.c3d/.trc), or a marker-set "
                                          ".json with rest_positions")
    label.add_argument("--markerset", help="marker-set .json (with --template STATIC)")
    label.add_argument("--method", choices=("robust", "som"), default="robust")
    label.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                       help="a parameter of the method (repeatable)")
    label.add_argument("--seed", type=int, default=0)
    label.add_argument("--corrections", metavar="FIX.json",
                       help="corrections to hold: a JSON list of {frame, column, label} (docs/corrections.md)")
    label.add_argument("--no-armature", action="store_true", help="write only the labeled empties")
    label.add_argument("--export", help="also write the labeled markers to this .c3d or .trc")
    label.add_argument("--scene", help="open this .blend first (what `blender -b SCENE.blend` does)")
    rig = commands.add_parser("make-rig", help="make a template rig from a labeled static capture")
    rig.add_argument("static", help="labeled static capture (.c3d or .trc)")
    rig.add_argument("--markerset", required=True, help="marker-set .json: which markers, on which segments")
    rig.add_argument("-o", "--output", required=True, help="the .blend to write")
    rig.add_argument("--name", help="the rig's name (default: the marker set's name + ' rig')")
    rig.add_argument("--frame", type=int, help="row of the static capture to build from (default: its fullest)")
    return parser


def parse_args(argv: list[str]) -> argparse.Namespace:
    args = build_parser().parse_args(argv)
    if args.command not in ("label", "make-rig"):
        raise UsageError("the commands are 'label' and 'make-rig'")
    if not args.output.lower().endswith(".blend"):
        raise UsageError(f"the output must be a .blend file, not '{args.output}'")
    if args.command == "make-rig":
        return args
    if bool(args.input) == bool(args.source):
        raise UsageError("give either an INPUT file or --source NAME, not both or neither")
    if bool(args.rig) == bool(args.template):
        raise UsageError("give either --rig ARMATURE or --template STATIC [--markerset SET.json]")
    if args.export and os.path.splitext(args.export)[1].lower() not in (".c3d", ".trc"):
        raise UsageError(f"--export writes .c3d or .trc, not '{args.export}'")
    params = {}
    for item in args.param:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise UsageError(f"--param needs KEY=VALUE, not '{item}'")
        params[key.strip()] = value.strip()
    args.params = params
    return args


def script_args(argv: list[str]) -> list[str]:
    """Blender's own arguments end at '--'."""
    return argv[argv.index("--") + 1:] if "--" in argv else []


def ensure_enabled() -> None:
    """Enables the add-on in this session when the user has not (factory startup)."""
    import addon_utils
    import bpy

    if ADDON not in bpy.context.preferences.addons:
        # `import mocap_labeler.batch` already imported the package: tell addon_utils
        # it is current, or it reloads it and says "module changed on disk".
        package = sys.modules.get(ADDON)
        if package is not None and getattr(package, "__file__", None):
            package.__time__ = os.path.getmtime(package.__file__)
        addon_utils.enable(ADDON, default_set=True, handle_error=_raise)
    if ADDON not in bpy.context.preferences.addons:
        raise RuntimeError(f"the add-on '{ADDON}' could not be enabled")


def _raise(error):
    raise error


def save_atomically(path: str) -> None:
    """Writes the open file to path through a temporary copy renamed over it."""
    import bpy

    path = os.path.abspath(path)
    folder = os.path.dirname(path)
    if not os.path.isdir(folder):
        raise FileNotFoundError(2, "no such folder", folder)
    tmp = os.path.join(folder, f".{os.path.basename(path)}.{os.getpid()}.tmp.blend")
    try:
        result = bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True)
        if "FINISHED" not in result or not os.path.isfile(tmp):
            raise OSError(f"Blender could not write {tmp}")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def warn(message: str) -> None:
    print(f"mocap_labeler: warning: {message}", file=sys.stderr)


def load_corrections(path: str, take) -> list[tuple]:
    """A corrections file as LabelJob takes them: (row, column name, label)."""
    from .mocaplabel import corrections

    names = list(take.capture.labels)
    return [(row, names[column], label) for row, column, label in corrections.load(path, names)]


def make_rig(args: argparse.Namespace, log=print) -> None:
    """The make-rig command (raises on failure)."""
    import bpy

    from . import pipeline, rig_template
    from .mocaplabel import load_markerset

    bpy.ops.wm.read_homefile(use_empty=True)
    ensure_enabled()
    scene = bpy.context.scene
    markerset = load_markerset(args.markerset)
    static = pipeline.read_capture_file(args.static)
    frame = args.frame if args.frame is not None else rig_template.fullest_row(static, markerset)
    rig = rig_template.create_rig_from_markers(scene, static, markerset, frame, name=args.name)
    empties, left_out = rig_template.create_marker_template(scene, static, rig, frame, markerset=markerset)
    log(f"mocap_labeler: rig '{rig.name}': {len(rig.data.bones)} bones, {len(empties)} markers of "
        f"{markerset.name} from row {frame} of {os.path.basename(args.static)}")
    if left_out:
        log(f"mocap_labeler: left out (not in the marker set): {', '.join(left_out)}")
    save_atomically(args.output)
    log(f"mocap_labeler: saved {os.path.abspath(args.output)}")


def run(args: argparse.Namespace, log=print) -> None:
    """The label command (raises on failure)."""
    import bpy

    from . import axes, labeled_export, ops_label, pipeline, scene_sources

    if args.command == "make-rig":
        make_rig(args, log)
        return

    if args.scene:
        if not os.path.isfile(args.scene):
            raise FileNotFoundError(2, "no such scene", args.scene)
        bpy.ops.wm.open_mainfile(filepath=os.path.abspath(args.scene))
        ensure_enabled()
    if args.input and not bpy.data.filepath:
        # No scene was opened: label into an empty file, not the factory cube.
        bpy.ops.wm.read_homefile(use_empty=True)
        ensure_enabled()  # in case the home file's preferences left it out
    scene = bpy.context.scene
    source = None
    if args.source:
        source = scene_sources.find_source(scene, args.source)
        take = pipeline.take_from_source(scene, source)
    else:
        # A file starts the timeline at the capture's own rate, as File > Import does.
        take = pipeline.take_from_file(scene, args.input, fit_scene=True)
    rig = None
    if args.rig:
        rig = bpy.data.objects.get(args.rig)
        if rig is None or rig.type != "ARMATURE":
            raise ValueError(f"the scene has no armature named '{args.rig}'")
    model = pipeline.template_model(rig=rig, template=args.template or "", markerset=args.markerset or "")
    fixes = load_corrections(args.corrections, take) if args.corrections else []
    job = pipeline.LabelJob(take, model, rig=rig, method=args.method, params=args.params, seed=args.seed,
                            corrections=fixes)
    job.source = source
    job.run()
    scene.mocaplabel.make_armature = not args.no_armature
    result = ops_label.write_result(bpy.context, job)
    log(f"mocap_labeler: {result.summary}")
    log(f"mocap_labeler: {result.subject.summary()}")
    for message in result.warnings:
        warn(message)
    if args.export:
        labeled = result.markers_only()
        up_axis = take.capture.meta.get("file_up_axis", "Z")
        # The native writers write atomically themselves (temporary file, then rename).
        labeled_export.write_labeled(args.export, axes.capture_to_file_axes(labeled, up_axis))
        log(f"mocap_labeler: labeled markers written to {os.path.abspath(args.export)}")
    save_atomically(args.output)
    log(f"mocap_labeler: saved {os.path.abspath(args.output)}")


def run_command(argv: list[str]) -> int:
    """The batch command on its own arguments (without Blender's); its exit status."""
    code = EXIT_OK
    try:
        args = parse_args(argv)
        ensure_enabled()
        from .errors import USER_ERRORS, user_message

        try:
            run(args)
        except USER_ERRORS as e:
            print(f"mocap_labeler: error: {user_message(e)}", file=sys.stderr)
            code = EXIT_FAILED
    except UsageError as e:
        print(f"mocap_labeler: usage error: {e}\n{build_parser().format_usage()}", file=sys.stderr, end="")
        code = EXIT_USAGE
    except Exception as e:  # a bug: still say why and fail, never exit 0
        import traceback

        traceback.print_exc()
        print(f"mocap_labeler: internal error: {e}", file=sys.stderr)
        code = EXIT_FAILED
    sys.stdout.flush()
    sys.stderr.flush()
    return code


def main(argv: list[str] | None = None) -> None:
    """Entry point of the batch command; always ends the process with sys.exit.
    Without `argv`, the arguments after Blender's '--'."""
    sys.exit(run_command(script_args(sys.argv) if argv is None else list(argv)))
