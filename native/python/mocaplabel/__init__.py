"""Mocap Labeler's core: label unlabeled optical motion-capture markers.

The compiled part is ``mocaplabel._core``; this package adds the bpy-free
Python layer (marker-set files, captures, templates, the CLI). Imports inside
the package are relative so that it also works vendored inside the add-on.
"""

from . import _core
from ._core import Cancelled, FileFormatError, Labeling, MarkerSet, MocapError, SkeletonModel
from .capture import Capture
from .markerset import load_markerset, markerset_from_dict
from .template import model_from_capture, model_from_markerset_file

__version__ = _core.__version__

__all__ = [
    "Cancelled",
    "Capture",
    "FileFormatError",
    "Labeling",
    "MarkerSet",
    "MocapError",
    "SkeletonModel",
    "load_markerset",
    "markerset_from_dict",
    "model_from_capture",
    "model_from_markerset_file",
]
