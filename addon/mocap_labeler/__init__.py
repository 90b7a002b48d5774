"""Mocap Labeler add-on (placeholder registration until the add-on shell lands)."""

bl_info = {
    "name": "Mocap Labeler",
    "author": "Mocap Labeler developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D View > Sidebar > Mocap",
    "description": "Label unlabeled optical motion-capture markers and fit a skeleton to them",
    "category": "Animation",
}


def register():
    pass


def unregister():
    pass
