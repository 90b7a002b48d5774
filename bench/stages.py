"""What each stage of the robust pipeline is worth: the accuracy matrix with one stage switched off.

    .venv/bin/python bench/stages.py [--seeds 4] [--jobs N] [--stages chain_check,...] [--write-results]

Runs bench/accuracy.py's robust matrix (every take, scenario and template it has; the synthetic
take left out, as it is long and has one template) once with the defaults and once per stage
switch (RobustParams: docs/labeling.md lists the stages each one runs) set to false, on the same
draws. Per switch it prints how many judged cells meet their target (against the defaults'), how
many cells lose or gain more than 0.05 points of markers right and the points lost and gained in
all, how many cells' ghosts labeled change, and the cells that lose most. A switch whose stage
neither loses nor gains anywhere is a stage the bench cannot tell from nothing; one that gains
as much as it loses is judged by principle, not by this table (docs/labeling.md).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import time

from mocaplabel import labeling

import accuracy
import results_file

SWITCHES = labeling.stage_switches()  # the switches of RobustParams that turn stages off
CHANGED = 0.0005  # a cell changed: more than 0.05 points of markers right or of ghosts labeled


def matrix(seeds: int, jobs: int, param: str | None) -> dict:
    """The robust cells of one accuracy run: {(row, template, scenario): result row}, and the
    number of judged cells that meet their target."""
    argv = ["--methods", "robust", "--no-synthetic", "--seeds", str(seeds), "--jobs", str(jobs)]
    if param:
        argv += ["--param", f"{param}=false"]
    accuracy.RESULTS.clear()
    with contextlib.redirect_stdout(io.StringIO()):
        accuracy.main(argv)
    cells = {(r["row"], r["template"], r["scenario"]): r for r in accuracy.RESULTS if r["method"] == "robust"}
    judged = [r for r in cells.values() if accuracy.target_markers(r["template"], r["scenario"]) is not None
              or r["ghosts"] is not None or r["back"] is not None]
    return {"cells": cells, "met": sum(not accuracy.misses(r) for r in judged), "judged": len(judged)}


def compare(base: dict, off: dict) -> dict:
    worse, better, ghosts = [], [], 0
    for key, b in base["cells"].items():
        o = off["cells"].get(key)
        if o is None:
            continue
        delta = o["markers"] - b["markers"]
        if delta < -CHANGED:
            worse.append((delta, key))
        elif delta > CHANGED:
            better.append((delta, key))
        if b["ghosts"] is not None and o["ghosts"] is not None and abs(o["ghosts"] - b["ghosts"]) > CHANGED:
            ghosts += 1
    return {"worse": sorted(worse), "better": better, "ghosts": ghosts, "met": off["met"]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=4, help="draws per cell (default 4)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--stages", default=",".join(SWITCHES), help=f"switches to try (default: {','.join(SWITCHES)})")
    parser.add_argument("--write-results", action="store_true", help="also write the table into bench/RESULTS.md")
    args = parser.parse_args(argv)
    switches = accuracy.parse_list(args.stages, SWITCHES, "stage switch")
    with results_file.recorded("stages", "What each stage is worth (bench/stages.py)", args.write_results):
        wall = time.perf_counter()
        base = matrix(args.seeds, args.jobs, None)
        if not base["cells"]:
            print("no labeled takes: nothing to measure")
            return 0
        print(f"The robust matrix of bench/accuracy.py without the synthetic take, worst of {args.seeds} draws per "
              f"cell, {len(base['cells'])} cells; with every stage: {base['met']} of {base['judged']} judged cells "
              f"meet their target.\n")
        print("| switched off | cells meeting target | cells worse | points lost | cells better | points gained "
              "| ghost cells changed | most lost |")
        print("|---|---|---|---|---|---|---|---|")
        for switch in switches:
            c = compare(base, matrix(args.seeds, args.jobs, switch))
            lost = -sum(d for d, _ in c["worse"]) * 100
            gained = sum(d for d, _ in c["better"]) * 100
            most = "; ".join(f"{row} {template} {scenario} {100 * d:+.1f}" for d, (row, template, scenario)
                             in c["worse"][:3])
            print(f"| `{switch}` | {c['met']} ({c['met'] - base['met']:+d}) | {len(c['worse'])} | {lost:.1f} "
                  f"| {len(c['better'])} | {gained:.1f} | {c['ghosts']} | {most} |")
            sys.stdout.flush()
        print(f"\nwall time {time.perf_counter() - wall:.0f} s ({args.jobs} processes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
