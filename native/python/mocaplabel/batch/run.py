"""A batch's takes handed to a Dask cluster: a local one (one worker process per core) or the one
at --scheduler, whose workers run `dask worker` from the same installed package. A worker lost
mid-run does not lose takes (the scheduler runs its tasks elsewhere); a take that fails is a row
of the summary with its error and does not stop the others."""

from __future__ import annotations

import logging
import os
import sys
import time

from ..progress_bar import ProgressBar
from . import summary
from .label_take import LabelOptions, label_take
from .takes import TakeSpec, is_done

MISSING_EXTRA = ("mocaplabel batch needs Dask: install the package with its batch extra "
                 "(pip install 'mocaplabel[batch]'; `make build` does)")


def _client(scheduler: str | None, workers: int | None):
    """(client, cluster or None): connected to `scheduler`, or to a new local cluster."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ValueError(MISSING_EXTRA) from None
    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except OSError as e:
            raise ValueError(f"no Dask scheduler answers at {scheduler}: {e}") from None
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster), cluster


def run(takes: list[TakeSpec], options: LabelOptions, outdir: str, scheduler: str | None = None,
        workers: int | None = None, force: bool = False, blend: bool = False, out=sys.stdout) -> list[dict]:
    """Labels every take not done already (takes.is_done; all with `force`), writing the summary
    after each; returns the rows in the takes' order."""
    previous = summary.read_rows(outdir)
    rows: dict[str, dict] = {}
    todo = []
    for take in takes:
        if not force and is_done(take, previous):
            rows[take.relative] = previous[take.relative]
        else:
            todo.append(take)
    ordered = lambda: [rows[t.relative] for t in takes if t.relative in rows]  # noqa: E731
    kept = len(rows)
    print(f"{len(takes)} takes: {kept} done already (kept; --force labels them again), {len(todo)} to label",
          file=out)
    if not todo:
        summary.write(outdir, ordered())
        return ordered()
    client, cluster = _client(scheduler, workers)
    bar = ProgressBar(f"labeling {len(todo)} takes")
    try:
        from distributed import as_completed

        where = scheduler or f"a local cluster of {len(client.scheduler_info()['workers'])} workers"
        print(f"on {where}", file=out)
        futures = {client.submit(label_take, take, options, blend, pure=False): take for take in todo}
        done = 0
        start = time.monotonic()
        for future in as_completed(futures):
            take = futures[future]
            try:
                row = future.result()
            except Exception as e:  # the task itself was lost (its workers kept dying): a failed row
                row = {"path": take.relative, "output": take.output, "status": "error",
                       "error": f"{type(e).__name__}: {e}", "worker": "", "seconds": ""}
            rows[take.relative] = row
            done += 1
            bar(done, len(todo))
            summary.write(outdir, ordered())
            state = "ok" if row["status"] == "ok" else f"FAILED: {row['error']}"
            share = f", {100 * row['labeled_share']:.1f} % labeled" if row["status"] == "ok" else ""
            print(f"[{done}/{len(todo)}] {take.relative}: {state}{share} ({row.get('seconds', '')} s on "
                  f"{row.get('worker', '?')})", file=out, flush=True)
        print(f"{len(todo)} takes in {time.monotonic() - start:.1f} s", file=out)
    finally:
        bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    return ordered()
