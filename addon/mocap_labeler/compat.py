"""Every difference between the Blender versions the add-on supports (3.4 to 5.x)
lives here, so the rest of the add-on never tests versions.

Prefer feature tests (hasattr) over version numbers: they keep working on
versions nobody has tried yet.
"""

from __future__ import annotations


def status_text_set(context, text: str | None) -> None:
    """The status-bar text while a long job runs (None clears it); a no-op
    where the context has no workspace (background mode)."""
    workspace = getattr(context, "workspace", None)
    if workspace is not None and hasattr(workspace, "status_text_set"):
        workspace.status_text_set(text)
