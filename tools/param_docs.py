"""Writes each labeler's parameter table into the docs from the native table
(mocaplabel.labeling.params_markdown), between the markers

    <!-- params METHOD -->
    ...
    <!-- /params -->

Usage: .venv/bin/python tools/param_docs.py [--check]
  --check   write nothing; exit 1 naming the pages whose tables differ
tests/python/test_params.py fails when a page and the native table disagree.
"""

from __future__ import annotations

import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = {"robust": ROOT / "docs" / "labeling.md", "som": ROOT / "docs" / "som.md"}


def region(method: str) -> re.Pattern:
    return re.compile(rf"(<!-- params {method} -->\n)(.*?)(<!-- /params -->)", re.S)


def documented_table(method: str) -> str | None:
    """The table a page carries for `method`, or None without the markers."""
    match = region(method).search(PAGES[method].read_text(encoding="utf-8"))
    return match.group(2) if match else None


def main(argv: list[str]) -> int:
    from mocaplabel.labeling import params_markdown

    stale = []
    for method, page in PAGES.items():
        text = page.read_text(encoding="utf-8")
        if not region(method).search(text):
            raise SystemExit(f"{page} has no <!-- params {method} --> ... <!-- /params --> region")
        fresh = region(method).sub(lambda m: m.group(1) + params_markdown(method) + m.group(3), text)
        if fresh != text:
            stale.append(str(page.relative_to(ROOT)))
            if "--check" not in argv:
                page.write_text(fresh, encoding="utf-8")
    if stale:
        print(("stale: " if "--check" in argv else "rewrote: ") + ", ".join(stale))
    return 1 if stale and "--check" in argv else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
