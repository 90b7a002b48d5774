"""Small captures made by the tests' own code, for the format tests."""

import numpy as np

import mocaplabel


def small_capture(frames=7, columns=4, seed=3, units="m", up_axis="Z", residuals=True):
    """A capture with a missing pattern, distinct floats and (optionally) residuals."""
    rng = np.random.default_rng(seed)
    points = rng.uniform(-2.0, 2.0, (frames, columns, 3)).astype(np.float32)
    missing = rng.random((frames, columns)) < 0.2
    missing[0, 0] = True
    points[missing] = np.nan
    res = None
    if residuals:
        # Multiples of the C3D writer's finest step (0.1 mm) within its byte, so they survive it.
        res = (rng.integers(1, 101, (frames, columns)) * 1e-4).astype(np.float32)
        res[missing] = -1.0
    return mocaplabel.Capture(points, [f"M{k}" for k in range(columns)], rate=120.0, first_frame=23,
                              residuals=res, up_axis=up_axis, meta={"units": units})
