"""mocaplabel batch with real processes: a local cluster, and a `dask scheduler` with two `dask
worker` processes on 127.0.0.1 of which one is killed while takes are running; broken takes among
good ones; a rerun that skips what is done."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from mocaplabel import scenarios, synthetic
from mocaplabel.batch import summary, takes
from mocaplabel.io import read_capture, write_capture

pytest.importorskip("distributed")

BIN = pathlib.Path(sys.executable).parent


def write_archive(folder: pathlib.Path, count: int, frames: int = 300):
    """`count` raw synthetic takes in folder/day1 and folder/day2/session, their truths by relative
    path, and a template."""
    truths = {}
    for i in range(count):
        take = synthetic.make_take("full", frames=frames, rate=60.0, tpose_frames=0, seed=i)
        relative = f"day{1 + i % 2}/{'session/' if i % 2 else ''}take{i:02d}.c3d"
        path = folder / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        raw = scenarios.make_raw(scenarios.random_gaps(take.truth, 0.02, rng=i), rng=i)
        write_capture(str(path), raw.as_capture(60.0, rng=3))
        truths[relative] = take.truth
    template = folder.parent / "template.json"
    synthetic.write_markerset_json(str(template), "full")
    return truths, template


def share_right(output, truth) -> float:
    labeled = read_capture(str(output))
    markers = truth.shape[1]
    seen = labeled.present()[:, :markers]
    err = np.linalg.norm(labeled.points[:, :markers][seen] - truth[seen], axis=1)
    return float((err < 1e-3).mean())


def batch(*args, timeout=300, **kw):
    return subprocess.run([str(BIN / "mocaplabel"), "batch", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, **kw)


def rows_of(outdir):
    return summary.read_rows(str(outdir))


def test_local_cluster_labels_an_archive_reports_a_broken_take_and_resumes(tmp_path):
    archive = tmp_path / "archive"
    truths, template = write_archive(archive, 6)
    (archive / "day1" / "broken.c3d").write_bytes(b"not a c3d file")
    inputs = {p: p.read_bytes() for p in archive.rglob("*.c3d")}
    out = tmp_path / "out"
    done = batch(archive, "-o", out, "--template", template)  # the default: one worker per core
    assert done.returncode == 1, done.stderr  # one take failed
    assert "mocaplabel: failed: day1/broken.c3d" in done.stderr
    rows = rows_of(out)
    assert set(rows) == set(truths) | {"day1/broken.c3d"}
    assert rows["day1/broken.c3d"]["status"] == "error" and "broken.c3d" in rows["day1/broken.c3d"]["error"]
    for relative, truth in truths.items():
        assert rows[relative]["status"] == "ok" and rows[relative]["frames"] == 300
        assert share_right(out / relative, truth) > 0.95, relative
    csv = (out / "summary.csv").read_text().splitlines()
    assert csv[0].startswith("path,output,frames,markers,labeled_share") and len(csv) == 8
    page = (out / "summary.html").read_text()
    assert page.count("<svg") == 6 and "1 failed" in page
    # a rerun keeps what is done and tries the broken take again
    stamps = {r: (out / r).stat().st_mtime_ns for r in truths}
    again = batch(archive, "-o", out, "--template", template, "--workers", "1")
    assert again.returncode == 1 and "6 done already" in again.stdout
    assert {r: (out / r).stat().st_mtime_ns for r in truths} == stamps
    # an input changed since is labeled again; --force labels them all
    os.utime(archive / "day1/take00.c3d")
    again = batch(archive, "-o", out, "--template", template, "--workers", "1", "--pattern", "take*.c3d")
    assert again.returncode == 0 and "5 done already" in again.stdout
    forced = batch(archive, "-o", out, "--template", template, "--workers", "1", "--pattern", "take*.c3d",
                   "--force", "--format", "trc")
    assert forced.returncode == 0 and "0 done already" in forced.stdout
    assert all((out / r).with_suffix(".trc").is_file() for r in truths)
    assert {p: p.read_bytes() for p in archive.rglob("*.c3d")} == inputs  # inputs never written


def test_bad_command_lines_name_what_is_wrong(tmp_path):
    truths, template = write_archive(tmp_path / "a", 1, frames=60)
    r = batch(tmp_path / "nothing", "-o", tmp_path / "out", "--template", template)
    assert r.returncode == 2 and "no such file or folder" in r.stderr
    r = batch(tmp_path / "a", "-o", tmp_path / "out", "--template", template, "--param", "nope=1")
    assert r.returncode == 2 and "unknown parameter 'nope'" in r.stderr
    r = batch(tmp_path / "a", "-o", tmp_path / "out", "--template", template, "--scheduler", "tcp://127.0.0.1:9")
    assert r.returncode == 2 and "no Dask scheduler answers at tcp://127.0.0.1:9" in r.stderr


def test_find_takes_keeps_relative_paths_and_finds_corrections_beside(tmp_path):
    (tmp_path / "in" / "x").mkdir(parents=True)
    for name in ("x/a.c3d", "b.TRC", "notes.txt", "x/a.corrections.json"):
        (tmp_path / "in" / name).write_text("")
    found = takes.find_takes([str(tmp_path / "in")], str(tmp_path / "out"))
    assert [t.relative for t in found] == ["b.TRC", "x/a.c3d"]
    assert found[0].output == str(tmp_path / "out" / "b.trc")
    assert found[1].corrections == str(tmp_path / "in" / "x" / "a.corrections.json")
    with pytest.raises(ValueError, match="would both be written"):
        (tmp_path / "in" / "b.c3d").write_text("")
        takes.find_takes([str(tmp_path / "in")], str(tmp_path / "out"), out_format="c3d")


def start(*args, **kw):
    return subprocess.Popen([str(BIN / "dask"), *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, **kw)


def wait_for(predicate, seconds, what):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f"gave up waiting for {what}")


def test_a_scheduler_and_two_workers_one_killed_while_takes_run(tmp_path):
    """A dozen takes on a `dask scheduler` with two `dask worker` processes; one worker is killed
    once takes are running: every output is there and right, a summary row per take."""
    archive = tmp_path / "archive"
    truths, template = write_archive(archive, 12, frames=1200)
    info = tmp_path / "scheduler.json"
    procs = [start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(info))]
    try:
        wait_for(info.is_file, 60, "the scheduler")
        address = json.loads(info.read_text())["address"]
        for name in ("w1", "w2"):
            procs.append(start("worker", "--scheduler-file", str(info), "--nthreads", "1", "--nworkers", "1",
                               "--no-dashboard", "--name", name, "--death-timeout", "60"))
        wait_for(lambda: subprocess.run([sys.executable, "-c", f"""
from distributed import Client
c = Client("{address}", timeout=5); import sys; sys.exit(len(c.scheduler_info()["workers"]) < 2)"""]).returncode == 0,
                 60, "two workers")
        out = tmp_path / "out"
        run = subprocess.Popen([str(BIN / "mocaplabel"), "batch", str(archive), "-o", str(out), "--template",
                                str(template), "--scheduler", address], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
        wait_for(lambda: len(rows_of(out)) >= 1 or run.poll() is not None, 120, "the first take")
        os.killpg(procs[1].pid, signal.SIGKILL)  # worker w1, with whatever it is running
        stdout, stderr = run.communicate(timeout=300)
        assert run.returncode == 0, stderr
        rows = rows_of(out)
        assert set(rows) == set(truths) and all(r["status"] == "ok" for r in rows.values())
        for relative, truth in truths.items():
            assert share_right(out / relative, truth) > 0.95, relative
        assert len((out / "summary.csv").read_text().splitlines()) == 13
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def blender_with_our_python():
    """Debian's `blender` when its Python is this one (the add-on staged from this environment's
    package loads there), else None."""
    import shutil

    blender = shutil.which("blender")
    if blender is None:
        return None
    done = subprocess.run([blender, "-b", "--factory-startup", "--python-expr",
                           "import sys; print('PY', *sys.version_info[:2])"], capture_output=True, text=True,
                          timeout=120)
    ours = f"PY {sys.version_info[0]} {sys.version_info[1]}"
    return blender if ours in done.stdout else None


def test_blend_writes_a_labeled_blend_per_take_where_blender_is(tmp_path):
    blender = blender_with_our_python()
    if blender is None:
        pytest.skip("no Blender running this Python here")
    root = pathlib.Path(__file__).resolve().parents[2]
    sys.path.insert(0, str(root))
    sys.path.insert(0, str(root / "tools"))
    import build_addon
    from mocaplabel import __file__ as package_init

    folder, _info = build_addon.stage(pathlib.Path(package_init).parent, tmp_path / "stage")
    addons = tmp_path / "user" / "addons"
    addons.mkdir(parents=True)
    folder.rename(addons / folder.name)
    archive = tmp_path / "archive"
    truths, template = write_archive(archive, 2, frames=120)
    out = tmp_path / "out"
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(tmp_path / "user"), MOCAPLABEL_BLENDER=blender)
    done = batch(archive, "-o", out, "--template", template, "--workers", "1", "--blend", env=env)
    assert done.returncode == 0, done.stderr + done.stdout
    rows = rows_of(out)
    for relative in truths:
        blend = (out / relative).with_suffix(".blend")
        assert rows[relative]["blend"] == str(blend) and blend.is_file()
    # no Blender: the takes are labeled, the .blend skipped and said so
    env = dict(os.environ, PATH="/nonexistent", MOCAPLABEL_BLENDER="")
    done = batch(archive, "-o", tmp_path / "out2", "--template", template, "--workers", "1", "--blend", env=env)
    assert done.returncode == 0, done.stderr
    assert all(r["blend"].startswith("skipped: no Blender") for r in rows_of(tmp_path / "out2").values())
