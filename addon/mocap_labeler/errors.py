"""Which exceptions are the user's problem (bad input, a file that is not what
it claims, a cancelled run) and how to say them in one sentence."""

from __future__ import annotations

from .mocaplabel import Cancelled, MocapError

# Raised for bad input by the scene layer and the core; anything else is a bug
# and keeps its traceback.
USER_ERRORS = (ValueError, MocapError, OSError, KeyError, ReferenceError)


# The last error told to the user, for the problem report (preferences.py).
LAST_MESSAGE = {"text": ""}


def user_message(error: BaseException) -> str:
    """The error as a sentence for the report bar or stderr (kept as the last one told)."""
    LAST_MESSAGE["text"] = _sentence(error)
    return LAST_MESSAGE["text"]


def _sentence(error: BaseException) -> str:
    if isinstance(error, Cancelled):
        return "labeling cancelled"
    if isinstance(error, FileNotFoundError):
        return f"file not found: {error.filename or error}"
    if isinstance(error, OSError) and error.filename:
        return f"{error.filename}: {error.strerror or error}"
    if isinstance(error, ReferenceError):
        # bpy raises it for data removed while a run still held it (the rig, the source).
        return "an object or collection the run uses was deleted meanwhile; nothing was written"
    if isinstance(error, KeyError):
        return f"not found: {error.args[0] if error.args else error}"
    text = str(error).strip() or type(error).__name__
    return text[0].upper() + text[1:] if text else text
