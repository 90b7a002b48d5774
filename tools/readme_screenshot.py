"""The README's picture: Debian's Blender in a real window on a virtual screen
(Xvfb), showing the scene `make demo` labeled (build/demo/labeled.blend), saved
as docs/images/labeled_take.png.

    make demo && .venv/bin/python tools/readme_screenshot.py [OUT.png]

Run outside Blender it starts `xvfb-run blender` on itself; inside Blender
(with the window drawn) it frames the labeled markers and the fitted skeleton
in mid-walk, takes the screenshot and quits.
"""

from __future__ import annotations

import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENE = ROOT / "build" / "demo" / "labeled.blend"
OUT = ROOT / "docs" / "images" / "labeled_take.png"
SCREEN = "1600x900x24"


def outside(argv: list[str]) -> int:
    out = pathlib.Path(argv[0]).resolve() if argv else OUT
    if not SCENE.is_file():
        print(f"{SCENE} is missing: run `make demo` first", file=sys.stderr)
        return 1
    for tool in ("xvfb-run", "blender"):
        if not shutil.which(tool):
            print(f"{tool} is not installed (apt install xvfb blender)", file=sys.stderr)
            return 1
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = ["xvfb-run", "-a", "-s", f"-screen 0 {SCREEN}", "blender", "--factory-startup", "--window-geometry",
           "0", "0", *SCREEN.split("x")[:2], str(SCENE), "--python", __file__, "--", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if done.returncode != 0 or not out.is_file():
        print(done.stdout[-2000:], done.stderr[-2000:], file=sys.stderr)
        return 1
    print(out)
    return 0


def inside() -> None:
    import bpy

    out = sys.argv[sys.argv.index("--") + 1]
    scene = bpy.context.scene
    scene.frame_set((scene.frame_start + scene.frame_end) // 2)
    labeled = [ob for ob in scene.objects if ob.users_collection and
               any(c.name.endswith(" labeled") for c in ob.users_collection)]
    skeleton = [ob for ob in scene.objects if ob.type == "ARMATURE" and ob.name.endswith(" skeleton")]

    def shoot():
        window = bpy.context.window_manager.windows[0]
        screen = window.screen
        area = max((a for a in screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
        region = next(r for r in area.regions if r.type == "WINDOW")
        space = area.spaces.active
        space.shading.type = "SOLID"
        space.overlay.show_relationship_lines = False
        for ob in labeled:  # the markers as small balls, seen at this size (not saved)
            ob.empty_display_type, ob.empty_display_size = "SPHERE", 0.012
        for ob in scene.objects:
            ob.select_set(ob in labeled or ob in skeleton)
        with bpy.context.temp_override(window=window, area=area, region=region):
            bpy.ops.view3d.view_axis(type="FRONT")
            bpy.ops.view3d.view_orbit(angle=0.6, type="ORBITLEFT")
            bpy.ops.view3d.view_selected()
        for ob in scene.objects:
            ob.select_set(False)
        bpy.app.timers.register(lambda: save(window), first_interval=1.0)

    def save(window):
        with bpy.context.temp_override(window=window):
            bpy.ops.screen.screenshot(filepath=out)
        bpy.ops.wm.quit_blender()

    bpy.app.timers.register(shoot, first_interval=2.0)


if __name__ == "__main__":
    try:
        import bpy  # noqa: F401
    except ImportError:
        sys.exit(outside(sys.argv[1:]))
    inside()
