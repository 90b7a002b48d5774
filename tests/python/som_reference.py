"""A small NumPy reading of the SOM labeler (Weber, Ben Amor, Alexander 2008),
written from the method's description, independently of the C++ code, so the
tests can compare the two point for point. Slow on purpose: plain loops."""

from __future__ import annotations

import itertools

import numpy as np

MASK = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15


def mix64(z: int) -> int:
    """splitmix64's finalizer."""
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


class SplitMix64:
    def __init__(self, state: int):
        self.state = state & MASK

    def next(self) -> int:
        self.state = (self.state + GOLDEN) & MASK
        return mix64(self.state)


def frame_stream(seed: int, frame: int) -> SplitMix64:
    return SplitMix64(mix64((mix64(seed & MASK) + frame) & MASK))


def shuffled(n: int, rng: SplitMix64) -> list[int]:
    """Fisher-Yates from the back over range(n)."""
    items = list(range(n))
    for i in range(n, 1, -1):
        j = rng.next() % i
        items[i - 1], items[j] = items[j], items[i - 1]
    return items


def geometric_median(pts: np.ndarray) -> np.ndarray:
    """Weiszfeld's iteration from the mean (200 steps at most, or a step below 1e-10 m)."""
    y = pts.mean(axis=0)
    for _ in range(200):
        d = np.linalg.norm(pts - y, axis=1)
        keep = d >= 1e-12
        if not keep.any():
            break
        w = 1.0 / d[keep]
        nxt = (pts[keep] * w[:, None]).sum(axis=0) / w.sum()
        step = np.linalg.norm(nxt - y)
        y = nxt
        if step < 1e-10:
            break
    return y


def principal_frame(pts: np.ndarray):
    """Geometric median, principal axes (columns) ordered by extent, and the extents."""
    centre = geometric_median(pts)
    c = pts - centre
    _, vecs = np.linalg.eigh(c.T @ c / len(pts))
    vecs = vecs[:, ::-1].copy()
    for k in range(3):
        if vecs[np.argmax(np.abs(vecs[:, k])), k] < 0:
            vecs[:, k] *= -1
    proj = c @ vecs
    extent = proj.max(axis=0) - proj.min(axis=0)
    order = np.argsort(-extent, kind="stable")
    return centre, vecs[:, order], extent[order]


def mean_nearest(a: np.ndarray, b: np.ndarray) -> float:
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return float(d.min(axis=1).mean() + d.min(axis=0).mean())


def initialise(rest: np.ndarray, cloud: np.ndarray) -> np.ndarray:
    """PCA alignment of the model onto the cloud: the best fit over the axis pairings and
    the four proper sign flips of each."""
    cc, vc, ec = principal_frame(cloud)
    cm, vm, em = principal_frame(rest)
    local = (rest - cm) @ vm
    best, best_fit = None, np.inf
    for pairing in itertools.permutations(range(3)):  # lexicographic, the extent order first
        c = ec[list(pairing)]
        valid = (c > 1e-9) & (em > 1e-9)
        scale = np.where(valid, c / np.where(valid, em, 1.0), 0.0)
        scale[~valid] = scale[valid].mean() if valid.any() else 1.0
        to_cloud = vc[:, list(pairing)]
        handed = np.linalg.det(to_cloud) * np.linalg.det(vm)
        for bits in range(8):
            flip = np.array([-1.0 if bits & (1 << k) else 1.0 for k in range(3)])
            if np.prod(flip) * handed < 0:
                continue
            cand = (local * (scale * flip)) @ to_cloud.T + cc
            fit = mean_nearest(cloud, cand)
            if fit < best_fit:
                best, best_fit = cand, fit
    return best


def depth_order(parents) -> list[int]:
    depth = []
    for m in range(len(parents)):
        d, p = 0, parents[m]
        while p >= 0:
            d, p = d + 1, parents[p]
        depth.append(d)
    return sorted(range(len(parents)), key=lambda m: depth[m])


def preserve_lengths(neurons, parents, rest_lengths, order, symmetric=False):
    """The child to its rest distance from the parent; symmetric: both move half way."""
    for m in order:
        p = parents[m]
        if p < 0:
            continue
        v = neurons[m] - neurons[p]
        n = np.linalg.norm(v)
        if not n > 0:
            continue
        if symmetric:
            half = 0.5 * (n - rest_lengths[m]) / n * v
            neurons[m] -= half
            neurons[p] += half
        else:
            neurons[m] = neurons[p] + v * (rest_lengths[m] / n)


def present(neurons, x, eps, sigma, lpm) -> int:
    """Eq. 1 for one point, the winner's position taken before anything moves."""
    b = int(np.argmin(np.sum((neurons - x) ** 2, axis=1)))
    h = np.exp(-np.sum((neurons[b] - neurons) ** 2, axis=1) / (2 * sigma * sigma))
    rate = eps * lpm * h
    rate[b] = eps
    neurons += rate[:, None] * (x - neurons)
    return b


def adapt(neurons, cloud, parents, rest_lengths, order, eps, sigma, lpm, max_iterations, tolerance, rng,
          symmetric=False) -> int:
    if len(cloud) == 0:
        return 0
    for it in range(1, max_iterations + 1):
        before = neurons.copy()
        preserve_lengths(neurons, parents, rest_lengths, order, symmetric)
        for k in shuffled(len(cloud), rng):
            present(neurons, cloud[k], eps, sigma, lpm)
        if np.linalg.norm(neurons - before, axis=1).max() < tolerance:
            return it
    return max_iterations


def label(model, points, epsilon=0.049, sigma=0.03, lpm=0.4, max_iterations=50, tolerance=1e-4, seed=0,
          symmetric_lengths=False):
    """Returns (labels (F,P) int32, confidence (F,P), positions (F,M,3), iterations (F,))."""
    points = np.asarray(points, dtype=np.float32)
    rest = np.asarray(model.rest, dtype=np.float64)
    parents, lengths = list(model.marker_parents), list(model.rest_lengths)
    order = depth_order(parents)
    F, P, _ = points.shape
    present_mask = np.isfinite(points).all(axis=2)
    labels = np.full((F, P), -1, np.int32)
    conf = np.zeros((F, P), np.float32)
    positions = np.zeros((F, len(rest), 3), np.float32)
    iterations = np.zeros(F, np.int32)
    neurons = initialise(rest, points[0][present_mask[0]].astype(np.float64))
    for f in range(F):
        cloud = points[f][present_mask[f]].astype(np.float64)
        iterations[f] = adapt(neurons, cloud, parents, lengths, order, epsilon, sigma, lpm, max_iterations,
                              tolerance, frame_stream(seed, f), symmetric_lengths)
        positions[f] = neurons
        for s in np.flatnonzero(present_mask[f]):
            d2 = np.sum((neurons - points[f, s].astype(np.float64)) ** 2, axis=1)
            b = int(np.argmin(d2))
            labels[f, s] = b
            conf[f, s] = np.exp(-d2[b] / (2 * sigma * sigma))
    return labels, conf, positions, iterations


def error(labels, positions, iterations, points, max_iterations):
    """Eq. 2 per frame (NaN without labeled points) and the mean of the rest."""
    per_frame = np.full(len(points), np.nan)
    for f in range(len(points)):
        ok = (labels[f] >= 0) & np.isfinite(points[f]).all(axis=1)
        if ok.any():
            d = np.linalg.norm(points[f][ok].astype(np.float64) - positions[f][labels[f][ok]], axis=1)
            per_frame[f] = np.sqrt((iterations[f] / max_iterations) ** 2 + d.mean())
    return per_frame, float(np.nanmean(per_frame))
