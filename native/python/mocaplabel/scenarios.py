"""Test scenarios: perturb a labeled truth, then strip its labels into a raw take.

A *truth* is a (frames, markers, 3) float array in metres with NaN where a
marker is not seen, columns in marker-set order: a synthetic take's
``truth`` or ``truth_from_capture`` of a lab-labeled capture. Every
perturbation returns a new float32 array and leaves its input alone, so they
compose::

    rng = np.random.default_rng(7)
    t = random_gaps(add_noise(truth, 0.002, rng), 0.05, rng=rng)
    t = remove_markers(t, segment_markers(markerset, ["upperarm_l", "forearm_l", "hand_l"]), 300, 240)
    raw = make_raw(t, rng, ghosts=make_ghosts(t, 3, rng))

Beside these: ghost tracks that drift beside the body (``drifting_ghosts``) and
fixed reflections off the room (``static_reflections``), stacked along the
lanes axis for ``make_raw``; groups of markers hidden together
(``occlusions``); the take at half rate (``every_other_frame``) or from a
random frame in mid-motion (``start_mid_motion``); and, on a raw take,
trajectory swaps (``swap_fragments``) and cuts inside visible runs
(``cut_fragments``: a given number; ``cut_runs``: at random with a given mean
fragment length).

``make_raw`` gives what an optical system delivers before labeling: each
frame's points in shuffled slots, each continuous run of a marker a fragment
with its own id, plus the hidden truth label of every point for scoring.
Randomness always comes from ``rng`` (a numpy Generator, or a seed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._core import MarkerSet
from .capture import Capture

_UP = {"X": 0, "Y": 1, "Z": 2}


def _generator(rng) -> np.random.Generator:
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def _truth(truth) -> np.ndarray:
    out = np.array(truth, dtype=np.float32)          # always a copy
    if out.ndim != 3 or out.shape[2] != 3:
        raise ValueError(f"truth must have shape (frames, markers, 3), not {out.shape}")
    return out


def _present(truth: np.ndarray) -> np.ndarray:
    return np.isfinite(truth).all(axis=2)


def _check_share(share: float) -> None:
    if not 0.0 <= share < 1.0:
        raise ValueError("share must be in [0, 1)")


def _check_lengths(min_len: int, max_len: int) -> None:
    if not 1 <= min_len <= max_len:
        raise ValueError("need 1 <= min_len <= max_len")


def truth_from_capture(capture: Capture, markerset: MarkerSet) -> np.ndarray:
    """(frames, markers, 3) float32 of a labeled capture's columns in marker-set order.

    A sample with any non-finite coordinate becomes all NaN. ValueError names
    the markers the capture has no column for.
    """
    columns = capture.columns_of(markerset.marker_names)
    truth = capture.points[:, columns, :].astype(np.float32)
    truth[~_present(truth)] = np.nan
    return truth


def segment_markers(markerset: MarkerSet, segment_names) -> list[int]:
    """Indices of the markers sitting on any of the named segments (ValueError for unknown ones)."""
    known = list(markerset.segment_names)
    unknown = [s for s in segment_names if s not in known]
    if unknown:
        raise ValueError(f"unknown segment(s) {', '.join(unknown)} (known: {', '.join(known)})")
    wanted = {known.index(s) for s in segment_names}
    return [i for i, seg in enumerate(markerset.marker_segments) if seg in wanted]


def random_gaps(truth, share: float = 0.05, min_len: int = 1, max_len: int = 10, rng=None) -> np.ndarray:
    """Removes gaps (runs of frames of one marker) until ``share`` of the seen samples are gone.

    Gap lengths are uniform in [min_len, max_len] frames, at uniform random
    markers and start frames; gaps may overlap or touch earlier gaps, and only
    newly removed samples count, so the removed share equals ``share`` up to
    the last gap (which is cut to hit the target exactly).
    """
    _check_share(share)
    _check_lengths(min_len, max_len)
    out = _truth(truth)
    rng = _generator(rng)
    present = _present(out)
    frames, markers = present.shape
    target = int(round(share * present.sum()))
    removed = 0
    mean_len = 0.5 * (min_len + max_len)
    while removed < target:
        batch = max(1, int((target - removed) / mean_len))
        ms = rng.integers(0, markers, batch)
        starts = rng.integers(0, frames, batch)
        lengths = rng.integers(min_len, max_len + 1, batch)
        for m, f0, n in zip(ms, starts, lengths):
            run = present[f0:f0 + n, m]
            seen = np.flatnonzero(run)
            if seen.size > target - removed:                  # the last gap: stop at the target
                run = run[: seen[target - removed - 1] + 1]
                seen = np.flatnonzero(run)
            present[f0:f0 + run.size, m] = False
            removed += seen.size
            if removed >= target:
                break
    out[~present] = np.nan
    return out


def remove_markers(truth, marker_indices, start_frame: int, n_frames: int) -> np.ndarray:
    """Hides the given markers in frames [start_frame, start_frame + n_frames) (clipped to the take)."""
    out = _truth(truth)
    idx = np.asarray(list(marker_indices), dtype=np.int64)
    if idx.size and (idx.min() < 0 or idx.max() >= out.shape[1]):
        raise ValueError(f"marker index out of range for {out.shape[1]} markers")
    if start_frame < 0 or n_frames < 0:
        raise ValueError("start_frame and n_frames must not be negative")
    out[start_frame:start_frame + n_frames, idx] = np.nan
    return out


def add_noise(truth, sigma_m: float = 0.002, rng=None) -> np.ndarray:
    """Adds isotropic Gaussian noise (standard deviation ``sigma_m`` metres per axis) to seen samples."""
    if sigma_m < 0:
        raise ValueError("sigma_m must not be negative")
    out = _truth(truth)
    out += _generator(rng).normal(0.0, sigma_m, out.shape).astype(np.float32)   # NaN stays NaN
    return out


def rotate_about_up(truth, degrees: float, up_axis: str = "Z") -> np.ndarray:
    """Rotates the take about the vertical line through its centroid (mean of all seen samples).

    Positive angles turn counter-clockwise seen from above (right-handed about
    the up axis).
    """
    if up_axis not in _UP:
        raise ValueError(f"up_axis must be one of {', '.join(_UP)}")
    out = _truth(truth)
    present = _present(out)
    if not present.any():
        return out
    up = _UP[up_axis]
    a, b = (up + 1) % 3, (up + 2) % 3                  # (a, b, up) is a right-handed triple
    centre = out[present].astype(np.float64).mean(axis=0)
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    da, db = out[..., a] - centre[a], out[..., b] - centre[b]
    out[..., a] = centre[a] + c * da - s * db
    out[..., b] = centre[b] + s * da + c * db
    return out


def make_ghosts(truth, n_per_frame: float = 3.0, rng=None, near: float = 0.3,
                min_len: int = 2, max_len: int = 8, min_dist: float = 0.02) -> np.ndarray:
    """Ghost trajectories near the body: (frames, lanes, 3) float32, NaN where no ghost.

    Like stray reflections, ghosts come as short fragments of min_len..max_len
    frames. Each starts beside a marker seen at its first frame, at a random
    direction and a distance uniform in [min_dist, near] metres, and then
    either stays put (half of them: a reflection off the set) or rides along
    with that marker (the other half: a reflection off the suit); a riding
    ghost ends early where its marker is not seen. On average about
    ``n_per_frame`` ghosts are visible per frame. Lanes are only storage: a
    lane holds many ghosts one after the other, and ``make_raw`` gives each
    run its own fragment id.
    """
    if n_per_frame < 0 or not 0 < min_dist <= near:
        raise ValueError("need n_per_frame >= 0 and 0 < min_dist <= near")
    _check_lengths(min_len, max_len)
    truth = np.asarray(truth, dtype=np.float32)
    rng = _generator(rng)
    frames = truth.shape[0]
    present = _present(truth)
    # Ghost and pause lengths are drawn alike, so a lane is busy half the time.
    lanes = int(np.ceil(2 * n_per_frame))
    ghosts = np.full((frames, lanes, 3), np.nan, dtype=np.float32)
    if lanes == 0 or not present.any():
        return ghosts
    duty = n_per_frame / lanes * 2.0                 # < 1 when n_per_frame is fractional
    for lane in range(lanes):
        f = int(rng.integers(0, max_len + 1))
        while f < frames:
            n = int(rng.integers(min_len, max_len + 1))
            seen = np.flatnonzero(present[f])
            if seen.size and rng.random() < duty:
                m = int(rng.choice(seen))
                direction = rng.normal(size=3)
                direction /= np.linalg.norm(direction)
                shift = direction * rng.uniform(min_dist, near)
                span = slice(f, min(f + n, frames))
                if rng.random() < 0.5:
                    ghosts[span, lane] = truth[f, m] + shift
                else:
                    track = truth[span, m] + shift
                    ends = np.flatnonzero(~np.isfinite(track).all(axis=1))
                    if ends.size:
                        track[ends[0]:] = np.nan
                    ghosts[span, lane] = track
            f += n + int(rng.integers(min_len, max_len + 1))
    return ghosts


def _lane_runs(frames: int, n_per_frame: float, min_len: int, max_len: int, rng: np.random.Generator):
    """(lane, first, stop) of the runs of ghosts that keep on average ``n_per_frame`` visible per
    frame: ceil(2 n) lanes, each alternating a run and a pause of lengths uniform in
    [min_len, max_len] and kept with the share that gives the average. Each lane starts up to two
    runs before frame 0, so the first frames are as busy as the rest; runs are clipped to the
    take, and ``first`` is where the run was meant to start (negative when before frame 0)."""
    lanes = int(np.ceil(2 * n_per_frame))
    if lanes == 0:
        return 0, []
    duty = n_per_frame / lanes * 2.0
    out = []
    for lane in range(lanes):
        f = -int(rng.integers(0, 2 * max_len + 1))
        while f < frames:
            n = int(rng.integers(min_len, max_len + 1))
            keep = rng.random() < duty
            if keep and f + n > 0:
                out.append((lane, f, min(f + n, frames)))
            f += n + int(rng.integers(min_len, max_len + 1))
    return lanes, out


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def drifting_ghosts(truth, n_per_frame: float = 2.5, rng=None, min_dist: float = 0.04, max_dist: float = 0.20,
                    min_len: int = 3, max_len: int = 30, drift: float = 0.004) -> np.ndarray:
    """Ghost tracks beside the body that drift: (frames, lanes, 3) float32, NaN where no ghost.

    Each ghost lives min_len..max_len frames. It starts beside a marker seen at its first frame,
    at a random direction and a distance uniform in [min_dist, max_dist] metres, then follows
    that marker with an offset that random-walks (``drift`` metres standard deviation per axis
    and frame), kept between min_dist and max_dist from it: a reflection that slides over the
    suit, close enough to be taken for the marker. Where its marker is hidden the ghost holds
    the marker's last seen place (plus its drifting offset). On average about ``n_per_frame``
    ghosts are visible per frame; a lane holds many ghosts one after the other, and ``make_raw``
    gives each run its own fragment id.
    """
    if n_per_frame < 0 or not 0 < min_dist <= max_dist or drift < 0:
        raise ValueError("need n_per_frame >= 0, 0 < min_dist <= max_dist and drift >= 0")
    _check_lengths(min_len, max_len)
    truth = np.asarray(truth, dtype=np.float32)
    rng = _generator(rng)
    frames = truth.shape[0]
    present = _present(truth)
    lanes, runs = _lane_runs(frames, n_per_frame, min_len, max_len, rng)
    ghosts = np.full((frames, lanes, 3), np.nan, dtype=np.float32)
    for lane, first, stop in runs:
        start = max(first, 0)
        seen = np.flatnonzero(present[start])
        if not seen.size:
            continue
        m = int(rng.choice(seen))
        anchor = truth[start:stop, m].astype(np.float64)
        hidden = ~np.isfinite(anchor).all(axis=1)
        last = np.maximum.accumulate(np.where(hidden, 0, np.arange(anchor.shape[0])))
        anchor = anchor[last]                                  # the last seen place where hidden
        offset = np.empty_like(anchor)
        offset[0] = _unit(rng) * rng.uniform(min_dist, max_dist)
        steps = rng.normal(0.0, drift, anchor.shape)
        for k in range(1, anchor.shape[0]):
            o = offset[k - 1] + steps[k]
            offset[k] = o * np.clip(np.linalg.norm(o), min_dist, max_dist) / max(np.linalg.norm(o), 1e-12)
        ghosts[start:stop, lane] = anchor + offset
    return ghosts


def static_reflections(truth, n_per_frame: float = 0.5, rng=None, min_dist: float = 0.5, max_dist: float = 3.0,
                       min_len: int = 60, max_len: int = 600, up_axis: str = "Z") -> np.ndarray:
    """Reflections off the room, far from the body: (frames, lanes, 3) float32, NaN where none.

    Each is a fixed point, seen for a long run of min_len..max_len frames (clipped to the take),
    placed at a random direction and a distance uniform in [min_dist, max_dist] metres from the
    body's centre (the mean of the markers seen) at its first frame, never below the floor (the
    lowest seen sample along ``up_axis``: a direction pointing below it is turned upward). On
    average about ``n_per_frame`` are visible per frame.
    """
    if n_per_frame < 0 or not 0 < min_dist <= max_dist:
        raise ValueError("need n_per_frame >= 0 and 0 < min_dist <= max_dist")
    _check_lengths(min_len, max_len)
    if up_axis not in _UP:
        raise ValueError(f"up_axis must be one of {', '.join(_UP)}")
    truth = np.asarray(truth, dtype=np.float32)
    rng = _generator(rng)
    frames = truth.shape[0]
    present = _present(truth)
    lanes, runs = _lane_runs(frames, n_per_frame, min_len, max_len, rng)
    out = np.full((frames, lanes, 3), np.nan, dtype=np.float32)
    if not present.any():
        return out
    up = _UP[up_axis]
    floor = float(truth[present][:, up].min())
    for lane, first, stop in runs:
        start = max(first, 0)
        if not present[start].any():
            continue
        centre = truth[start][present[start]].astype(np.float64).mean(axis=0)
        direction = _unit(rng)
        distance = rng.uniform(min_dist, max_dist)
        if centre[up] + distance * direction[up] < floor:
            direction[up] = -direction[up]
        out[start:stop, lane] = centre + distance * direction
    return out


def occlusions(truth, share: float = 0.03, min_len: int = 10, max_len: int = 60, groups=None,
               rng=None) -> np.ndarray:
    """Hides groups of markers together, as a limb or a prop blocks the cameras' view of them,
    until ``share`` of the seen samples are gone (the last occlusion may pass it by its size).

    Each occlusion lasts uniform min_len..max_len frames, starting at a uniform random frame
    (ending inside the take) and at a random marker seen there. ``groups``: lists of marker
    indices (e.g. a segment's markers, ``segment_markers``): the occlusion hides the picked
    marker's group, or a random part of it of at least two markers (the whole group when it
    has fewer); None: the picked marker and its 1-4 nearest markers seen in that frame.
    """
    _check_share(share)
    _check_lengths(min_len, max_len)
    out = _truth(truth)
    rng = _generator(rng)
    present = _present(out)
    frames, markers = present.shape
    group_of = None
    if groups is not None:
        group_of = {}
        for g in groups:
            g = [int(i) for i in g]
            if any(not 0 <= i < markers for i in g):
                raise ValueError(f"marker index out of range for {markers} markers")
            for i in g:
                group_of[i] = g
    target = int(round(share * present.sum()))
    removed, tries = 0, 0
    while removed < target and tries < 100 * markers * frames:
        tries += 1
        n = min(int(rng.integers(min_len, max_len + 1)), frames)
        f0 = int(rng.integers(0, frames - n + 1))
        seen = np.flatnonzero(present[f0])
        if not seen.size:
            continue
        m = int(rng.choice(seen))
        if group_of is not None:
            group = np.asarray(group_of.get(m, [m]))
            k = int(rng.integers(min(2, group.size), group.size + 1))
            hide = np.union1d([m], rng.choice(group[group != m], k - 1, replace=False)) if k > 1 else np.array([m])
        else:
            near = seen[np.argsort(np.linalg.norm(out[f0, seen] - out[f0, m], axis=1), kind="stable")]
            hide = near[: 1 + int(rng.integers(1, 5))]
        removed += int(present[f0:f0 + n, hide].sum())
        present[f0:f0 + n, hide] = False
    out[~present] = np.nan
    return out


def every_other_frame(truth, start: int = 0) -> np.ndarray:
    """The take at half its rate: frames start, start + 2, ... (a copy)."""
    return _truth(truth)[start::2].copy()


def start_mid_motion(truth, rng=None, low: float = 0.25, high: float = 0.5) -> np.ndarray:
    """The take from a random frame between ``low`` and ``high`` of its length on (uniform, a
    copy): a labeler must then find a body in mid-motion, not in the pose the take starts in."""
    if not 0.0 <= low <= high < 1.0:
        raise ValueError("need 0 <= low <= high < 1")
    out = _truth(truth)
    frames = out.shape[0]
    first = int(_generator(rng).integers(int(np.floor(low * frames)), int(np.floor(high * frames)) + 1))
    return out[first:].copy()


@dataclass
class RawTake:
    """An unlabeled take in the padded form the labelers take.

    points: (frames, slots, 3) float32 metres, NaN for empty slots; a frame's
        points sit in the first slots in random order.
    fragments: (frames, slots) int32 fragment id of each point, -1 for empty
        slots. A fragment is one continuous run of one marker or ghost; ids are
        0..n_fragments-1 numbered by first frame (ties in random order), as raw
        systems number new trajectories.
    truth_labels: (frames, slots) int32 marker index of each point, -1 for
        ghosts and empty slots.
    fragment_truth: (n_fragments,) int32 marker index of each fragment, -1 for ghosts.
    """

    points: np.ndarray
    fragments: np.ndarray
    truth_labels: np.ndarray
    fragment_truth: np.ndarray

    @property
    def frames(self) -> int:
        return self.points.shape[0]

    @property
    def slots(self) -> int:
        return self.points.shape[1]

    @property
    def n_fragments(self) -> int:
        return int(self.fragment_truth.size)

    def as_capture(self, rate: float, up_axis: str = "Z", names: str = "*{}", rng=None) -> Capture:
        """One column per fragment, missing outside it, columns in random order.

        names: format of column k's name (``"*{}"`` gives ``*0, *1, ...``,
        ``"Unlabeled {}"`` the Qualisys/Motive style). ``meta`` carries
        ``fragment_ids`` and ``truth_markers`` (marker index or -1) per column.
        Memory is frames * n_fragments * 12 bytes: fine for tests, but for long
        takes with many fragments use the padded form.
        """
        order = _generator(rng).permutation(self.n_fragments)       # column k holds fragment order[k]
        column_of = np.empty(self.n_fragments, dtype=np.int64)
        column_of[order] = np.arange(self.n_fragments)
        points = np.full((self.frames, self.n_fragments, 3), np.nan, dtype=np.float32)
        f, slot = np.nonzero(self.fragments >= 0)
        points[f, column_of[self.fragments[f, slot]]] = self.points[f, slot]
        meta = {"source": "scenarios.make_raw", "fragment_ids": order.tolist(),
                "truth_markers": self.fragment_truth[order].tolist()}
        return Capture(points, [names.format(k) for k in range(self.n_fragments)], rate,
                       up_axis=up_axis, meta=meta)


def make_raw(truth, rng=None, ghosts=None) -> RawTake:
    """Strips the labels off a truth (and optional ghosts) into a shuffled padded take.

    ghosts: None, an (frames, lanes, 3) array from ``make_ghosts``, or a number
        n_per_frame to make ghosts with ``make_ghosts``'s defaults.
    """
    truth = np.asarray(truth, dtype=np.float32)
    if truth.ndim != 3 or truth.shape[2] != 3:
        raise ValueError(f"truth must have shape (frames, markers, 3), not {truth.shape}")
    rng = _generator(rng)
    markers = truth.shape[1]
    if ghosts is not None and np.ndim(ghosts) == 0:
        ghosts = make_ghosts(truth, float(ghosts), rng)
    tracks = truth
    if ghosts is not None:
        ghosts = np.asarray(ghosts, dtype=np.float32)
        if ghosts.ndim != 3 or ghosts.shape[0] != truth.shape[0] or ghosts.shape[2] != 3:
            raise ValueError(f"ghosts must have shape ({truth.shape[0]}, lanes, 3), not {ghosts.shape}")
        tracks = np.concatenate([truth, ghosts], axis=1)
    frames, columns = tracks.shape[:2]
    present = _present(tracks)

    # Runs: a run starts where a column is seen and was not seen the frame before.
    starts = present.copy()
    starts[1:] &= ~present[:-1]
    start_f, start_c = np.nonzero(starts)                           # ordered by frame, then column
    n_runs = start_f.size
    # Ids by first frame, ties broken at random so ids say nothing of the column.
    run_id = np.empty(n_runs, dtype=np.int32)
    run_id[np.lexsort((rng.random(n_runs), start_f))] = np.arange(n_runs, dtype=np.int32)
    # Each sample's run is the latest start at or before it in its column; runs
    # are numbered frame-major, so within a column that is the running maximum.
    run_at = np.full((frames, columns), -1, dtype=np.int64)
    run_at[start_f, start_c] = np.arange(n_runs)
    run_at = np.maximum.accumulate(run_at, axis=0)
    f, c = np.nonzero(present)
    sample_frag = run_id[run_at[f, c]]
    sample_truth = np.where(c < markers, c, -1).astype(np.int32)
    fragment_truth = np.full(n_runs, -1, dtype=np.int32)
    fragment_truth[run_id] = np.where(start_c < markers, start_c, -1)

    # Shuffle within each frame: sort by (frame, random key); slot = rank in frame.
    order = np.lexsort((rng.random(f.size), f))
    f, c, sample_frag, sample_truth = f[order], c[order], sample_frag[order], sample_truth[order]
    counts = np.bincount(f, minlength=frames)
    slots = int(counts.max()) if frames else 0
    slot = np.arange(f.size) - (np.cumsum(counts) - counts)[f]
    points = np.full((frames, slots, 3), np.nan, dtype=np.float32)
    fragments = np.full((frames, slots), -1, dtype=np.int32)
    labels = np.full((frames, slots), -1, dtype=np.int32)
    points[f, slot] = tracks[f, c]
    fragments[f, slot] = sample_frag
    labels[f, slot] = sample_truth
    return RawTake(points, fragments, labels, fragment_truth)


def swap_fragments(raw: RawTake, swaps: int = 10, rng=None) -> RawTake:
    """The raw take with ``swaps`` trajectory swaps, as a raw tracker makes them where two markers
    pass close: at a random frame a marker's fragment and the fragment of the marker nearest to it
    (both seen the frame before) exchange their ids from that frame on, so each fragment carries
    one marker and then the other. ``fragment_truth`` keeps each fragment's marker at its start;
    ``truth_labels`` (per point) stay right. ValueError when the take has too few markers seen
    together to swap.
    """
    rng = _generator(rng)
    fragments = raw.fragments.copy()
    done, tries = 0, 0
    while done < swaps:
        tries += 1
        if tries > 100 * max(swaps, 1):
            raise ValueError(f"found only {done} of {swaps} places to swap two fragments")
        t = int(rng.integers(1, raw.frames))
        mine = np.flatnonzero(raw.truth_labels[t] >= 0)
        if mine.size < 2:
            continue
        a = int(rng.choice(mine))
        others = mine[mine != a]
        b = int(others[np.argmin(np.linalg.norm(raw.points[t, others] - raw.points[t, a], axis=1))])
        fa, fb = fragments[t, a], fragments[t, b]
        if not (np.isin(fa, fragments[t - 1]) and np.isin(fb, fragments[t - 1])):
            continue  # a swap is mid-fragment: both must have been tracked into this frame
        later = fragments[t:]
        is_a, is_b = later == fa, later == fb
        later[is_a], later[is_b] = fb, fa
        done += 1
    return RawTake(raw.points, fragments, raw.truth_labels, raw.fragment_truth)


def cut_fragments(raw: RawTake, cuts: int = 20, rng=None) -> RawTake:
    """The raw take with ``cuts`` fragments cut in two inside a visible run, as a raw tracker does
    when it loses a trajectory's identity for a moment: at a random frame a fragment seen the frame
    before continues under a new id (n_fragments, n_fragments + 1, ...). ``fragment_truth`` grows to
    match; ``truth_labels`` stay right. Fewer cuts where the take has too few places for them.
    """
    rng = _generator(rng)
    fragments = raw.fragments.copy()
    truth = list(raw.fragment_truth)
    for _ in range(cuts):
        for _try in range(100):
            if raw.frames < 2:
                break
            t = int(rng.integers(1, raw.frames))
            ids = fragments[t][fragments[t] >= 0]
            ids = ids[np.isin(ids, fragments[t - 1])]
            if ids.size:
                old = int(rng.choice(ids))
                later = fragments[t:]
                later[later == old] = len(truth)
                truth.append(truth[old])
                break
    return RawTake(raw.points, fragments, raw.truth_labels, np.asarray(truth, dtype=np.int32))


def cut_runs(raw: RawTake, mean_length: float = 150.0, rng=None) -> RawTake:
    """The raw take with every marker fragment cut at random inside its visible run, as a raw
    tracker loses identities: after each frame of a marker's fragment it continues under a new id
    with probability 1 / ``mean_length``, so pieces have geometric lengths of mean ``mean_length``
    frames (shorter where the run itself ends first). Ghost fragments stay whole. Every fragment,
    old and new, is then numbered anew by first frame (ties in random order), as ``make_raw``
    numbers them; ``points`` and ``truth_labels`` stay as they are.
    """
    if not mean_length >= 1.0:
        raise ValueError("mean_length must be at least 1 frame")
    rng = _generator(rng)
    f, s = np.nonzero(raw.fragments >= 0)
    old = raw.fragments[f, s].astype(np.int64)
    order = np.lexsort((f, old))                    # each fragment's samples in frame order
    f, s, old = f[order], s[order], old[order]
    first = np.ones(f.size, dtype=bool)
    first[1:] = old[1:] != old[:-1]
    is_marker = raw.truth_labels[f, s] >= 0
    cut = ~first & is_marker & (rng.random(f.size) < 1.0 / mean_length)
    piece = np.cumsum(first | cut) - 1              # piece index of each sample
    pieces = int(piece[-1]) + 1 if piece.size else 0
    starts = np.flatnonzero(first | cut)
    start_frame, piece_truth = f[starts], raw.truth_labels[f[starts], s[starts]]
    new_id = np.empty(pieces, dtype=np.int32)
    new_id[np.lexsort((rng.random(pieces), start_frame))] = np.arange(pieces, dtype=np.int32)
    fragments = np.full_like(raw.fragments, -1)
    fragments[f, s] = new_id[piece]
    fragment_truth = np.empty(pieces, dtype=np.int32)
    fragment_truth[new_id] = piece_truth
    return RawTake(raw.points, fragments, raw.truth_labels, fragment_truth)


# ---- The scenario families of bench/accuracy.py and the stage tests, defined once. ----

SCENARIOS = ["clean", "gaps1", "gaps2", "gaps5", "gaps10", "gaps20", "cuts150", "cuts20", "occlusion", "ghosts",
             "noise", "rot", "halfrate", "midstart", "arm", "lost", "swaps", "all"]
GAP_SHARES = {"gaps1": 0.01, "gaps2": 0.02, "gaps5": 0.05, "gaps10": 0.10, "gaps20": 0.20}
CUT_MEANS = {"cuts150": 150.0, "cuts20": 20.0}
OCCLUDED_SHARE = 0.03  # half by segment groups, half by nearest-marker groups
NEAR_GHOSTS, FAR_GHOSTS = 2.5, 0.5  # per frame: drifting tracks beside the body, fixed reflections far off
ARM_SECONDS = 2.0  # "arm": the arm's segments gone this long
LOST_SECONDS = 0.5  # "lost": every marker gone this long


def scenario_ghosts(truth, up_axis: str = "Z", rng=None) -> np.ndarray:
    """The ghosts of scenario "ghosts": drifting tracks beside the body and fixed reflections far off."""
    rng = _generator(rng)
    near = drifting_ghosts(truth, NEAR_GHOSTS, rng)
    far = static_reflections(truth, FAR_GHOSTS, rng, up_axis=up_axis)
    return np.concatenate([near, far], axis=1)


@dataclass
class ScenarioDraw:
    """One draw of a scenario: ``whole`` the truth after the scenario's changes of frames and
    pose (half rate, start, turn) but before anything is hidden or moved, ``perturbed`` after,
    the raw take, ``present`` its occupied slots and ``window`` (markers, first frame back) of
    "arm"/"lost" (else None)."""

    whole: np.ndarray
    perturbed: np.ndarray
    raw: RawTake
    present: np.ndarray
    window: tuple | None


def scenario_draw(name: str, truth, rate: float, up_axis: str, markerset: MarkerSet, arm_segments,
                  rng=None) -> ScenarioDraw:
    """The raw take of one draw of scenario ``name`` (SCENARIOS; bench/accuracy.py says what
    each does) of a labeled truth; ``arm_segments`` are the segments "arm" hides."""
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario '{name}' (known: {', '.join(SCENARIOS)})")
    rng = _generator(rng)
    if name == "halfrate":
        truth, rate = every_other_frame(truth), rate / 2.0
    elif name == "midstart":
        truth = start_mid_motion(truth, rng)
    elif name in ("rot", "all"):
        truth = rotate_about_up(truth, float(rng.uniform(0.0, 360.0)), up_axis)
    whole, perturbed, ghosts, window = truth, truth, None, None
    if name in GAP_SHARES or name == "all":
        perturbed = random_gaps(perturbed, GAP_SHARES.get(name, 0.05), 1, 10, rng=rng)
    if name == "occlusion":
        groups = [segment_markers(markerset, [s]) for s in markerset.segment_names]
        perturbed = occlusions(perturbed, OCCLUDED_SHARE / 2, 10, 60, groups=[g for g in groups if g], rng=rng)
        perturbed = occlusions(perturbed, OCCLUDED_SHARE / 2, 10, 60, rng=rng)
    if name in ("noise", "all"):
        perturbed = add_noise(perturbed, 0.002, rng)
    if name in ("ghosts", "all"):
        ghosts = scenario_ghosts(perturbed, up_axis, rng)
    if name in ("arm", "lost"):
        n = int(round((ARM_SECONDS if name == "arm" else LOST_SECONDS) * rate))
        start = max(0, (truth.shape[0] - n) // 3)
        gone = segment_markers(markerset, arm_segments) if name == "arm" else list(range(truth.shape[1]))
        perturbed = remove_markers(perturbed, gone, start, n)
        window = (gone, start + n)
    raw = make_raw(perturbed, rng, ghosts=ghosts)
    if name in CUT_MEANS or name == "all":
        raw = cut_runs(raw, CUT_MEANS.get(name, 150.0), rng)
    if name == "swaps":
        raw = swap_fragments(raw, max(3, round(truth.shape[0] / rate)), rng)
    return ScenarioDraw(whole, perturbed, raw, np.isfinite(raw.points).all(axis=2), window)
