"""A one-line progress bar on stderr, drawn only when stderr is a terminal."""

from __future__ import annotations

import sys
import time


class ProgressBar:
    """Callable as a labeling progress callback: bar(done, total)."""

    def __init__(self, label: str, stream=None, width: int = 30):
        self.stream = stream or sys.stderr
        self.enabled = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.label = label
        self.width = width
        self.start = time.monotonic()

    def __call__(self, done: int, total: int):
        if self.enabled and total > 0:
            share = min(max(done / total, 0.0), 1.0)
            filled = int(round(share * self.width))
            bar = "#" * filled + "-" * (self.width - filled)
            elapsed = time.monotonic() - self.start
            self.stream.write(f"\r{self.label} [{bar}] {100 * share:5.1f} % {elapsed:6.1f} s")
            self.stream.flush()
        return True

    def close(self):
        if self.enabled:
            self.stream.write("\r" + " " * (len(self.label) + self.width + 24) + "\r")
            self.stream.flush()
