"""bench/RESULTS.md, written only by the benches: each `--write-results` run
replaces its own section (between `<!-- results NAME -->` and
`<!-- /results -->`) with what it printed, headed by the date, the commit,
the command and the machine, and leaves the other sections as they are."""

from __future__ import annotations

import contextlib
import datetime
import io
import os
import pathlib
import platform
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "RESULTS.md"
HEAD = ("# Benchmark results\n\nWritten by the benches themselves (`--write-results`); never edited by hand. "
        "Each section says when, at which commit and on which machine it was measured.\n")


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        names = [line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    system = f"{platform.system()} {platform.release()}"
    return f"{cpu}, {os.cpu_count()} cores, {system}, Python {platform.python_version()}"


def commit() -> str:
    done = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return (done.stdout.strip() or "unknown") + (" with uncommitted changes" if dirty else "")


class _Tee(io.TextIOBase):
    def __init__(self, *streams):
        self.streams = streams

    def write(self, text):
        for s in self.streams:
            s.write(text)
        return len(text)

    def flush(self):
        for s in self.streams:
            s.flush()


@contextlib.contextmanager
def recorded(name: str, title: str, enabled: bool, fenced: bool = False):
    """Everything printed inside, also written as section `name` of RESULTS.md when enabled
    (in a code block when `fenced`: plain-text tables)."""
    if not enabled:
        yield
        return
    buffer = io.StringIO()
    real = sys.stdout
    sys.stdout = _Tee(real, buffer)
    try:
        yield
    finally:
        sys.stdout = real
    command = " ".join(["python", os.path.relpath(sys.argv[0], ROOT), *sys.argv[1:]])
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    printed = buffer.getvalue().strip()
    if fenced:
        printed = f"```\n{printed}\n```"
    body = f"## {title}\n\n{stamp}, commit {commit()}, `{command}`; {machine()}.\n\n{printed}\n"
    write_section(name, body)


def write_section(name: str, body: str) -> None:
    text = RESULTS.read_text(encoding="utf-8") if RESULTS.is_file() else HEAD
    block = f"<!-- results {name} -->\n{body}<!-- /results -->"
    pattern = re.compile(rf"<!-- results {re.escape(name)} -->\n.*?<!-- /results -->", re.S)
    text = pattern.sub(lambda _m: block, text) if pattern.search(text) else text.rstrip("\n") + f"\n\n{block}\n"
    tmp = RESULTS.with_suffix(".md.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(RESULTS)
