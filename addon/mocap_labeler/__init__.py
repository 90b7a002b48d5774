"""Mocap Labeler: labels unlabeled optical motion-capture markers in the scene
and fits a skeleton to them (3D View > Sidebar > Mocap, File > Import/Export,
and batch: `import mocap_labeler.batch as b; b.main()`).

This file only checks that the build fits this Blender and hands registration
to registration.py; nothing here imports the compiled module before the check.
"""

from __future__ import annotations

bl_info = {
    "name": "Mocap Labeler",
    "author": "Mocap Labeler developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D View > Sidebar > Mocap",
    "description": "Label unlabeled optical motion-capture markers and fit a skeleton to them",
    "category": "Animation",
}

import os  # noqa: E402

from . import build_check  # noqa: E402


def load_problem() -> str | None:
    """Why this copy cannot run here, in the user's words, or None."""
    problem = build_check.mismatch(build_check.read_build_info(os.path.dirname(__file__)))
    if problem:
        return problem
    try:
        from . import mocaplabel  # noqa: F401
    except ImportError as e:
        return (f"its compiled module does not load ({e}). Reinstall the add-on built for this "
                f"Blender's platform and Python.")
    return None


_problem = None


def register():
    global _problem
    _problem = load_problem()
    if _problem:
        from . import unavailable

        unavailable.register(__package__, _problem)
        return
    from . import registration

    registration.register()


def unregister():
    if _problem:
        from . import unavailable

        unavailable.unregister()
        return
    from . import registration

    registration.unregister()
