"""A capture as the bpy-free layer passes it around: trajectories in columns."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Capture:
    """Marker trajectories of one take.

    points: (frames, columns, 3) float32 in metres, NaN where a column has no
        sample. A column is one trajectory: a labeled marker, or for raw data a
        fragment with any name.
    labels: one name per column.
    rate: samples per second.
    first_frame: number of the first frame in the source file.
    residuals: optional (frames, columns) float32 metres, as in C3D: negative = missing,
        0 = filled (never measured), > 0 a measured sample's fit error (for a labeled take:
        how far the point is from where the labeled body puts that marker).
    up_axis: "Y" or "Z", as the file gives it.
    confidence: optional (frames, columns) float32 in [0, 1]: how sure the labeling is of
        each sample's label (0 where none).
    meta: what the source file said beyond the points ("format", "source", "units",
        "descriptions", "screen": C3D (X_SCREEN, Y_SCREEN), "c3d_parameters": the source
        parameters a C3D writer carries through).
    """

    points: np.ndarray
    labels: list[str]
    rate: float
    first_frame: int = 1
    residuals: np.ndarray | None = None
    up_axis: str = "Z"
    meta: dict = field(default_factory=dict)
    confidence: np.ndarray | None = None

    def __post_init__(self):
        self.points = np.ascontiguousarray(self.points, dtype=np.float32)
        if self.points.ndim != 3 or self.points.shape[2] != 3:
            raise ValueError("points must have shape (frames, columns, 3)")
        if len(self.labels) != self.points.shape[1]:
            raise ValueError(f"{len(self.labels)} labels for {self.points.shape[1]} columns")
        if not self.rate > 0:
            raise ValueError("rate must be positive")
        if self.up_axis not in ("Y", "Z"):
            raise ValueError("up_axis must be 'Y' or 'Z'")
        for name in ("residuals", "confidence"):
            values = getattr(self, name)
            if values is not None:
                values = np.ascontiguousarray(values, dtype=np.float32)
                if values.shape != self.points.shape[:2]:
                    raise ValueError(f"{name} must have shape (frames, columns) = {self.points.shape[:2]}, "
                                     f"not {values.shape}")
                setattr(self, name, values)

    @property
    def frames(self) -> int:
        return self.points.shape[0]

    @property
    def columns(self) -> int:
        return self.points.shape[1]

    def present(self) -> np.ndarray:
        """(frames, columns) bool: where a sample exists."""
        return np.isfinite(self.points).all(axis=2)

    def missing_share(self) -> float:
        """Share of (frame, column) samples that are missing."""
        return 1.0 - float(self.present().mean()) if self.points.size else 0.0

    def column(self, label: str) -> int:
        """Index of the first column with that label; KeyError when none."""
        try:
            return self.labels.index(label)
        except ValueError:
            raise KeyError(label) from None

    def columns_of(self, names) -> list[int]:
        """Column index of each name, in the order given; ValueError names every missing one.

        Names are looked up among the labels, or, when the labels do not hold
        them all once each and the point descriptions do (C3D POINT:DESCRIPTIONS;
        Motion Analysis labels a medial and a lateral knee marker both RKNE and
        tells them apart there), among the descriptions."""
        columns, missing, doubled = _find_each(self.labels, names)
        if not missing and not doubled:
            return columns
        descriptions = self.meta.get("descriptions") or []
        if len(descriptions) == self.columns:
            by_description, missing_there, doubled_there = _find_each(list(descriptions), names)
            if not missing_there and not doubled_there:
                return by_description
        problems = []
        if missing:
            problems.append(f"the capture has no trajectory for: {', '.join(missing)}")
        if doubled:
            problems.append(f"the capture has more than one trajectory labeled: {', '.join(doubled)}")
        raise ValueError("; ".join(problems))

def _find_each(names_here: list[str], wanted) -> tuple[list[int], list[str], list[str]]:
    """(the column of each wanted name, the wanted names absent, those there more than once)."""
    counts: dict[str, int] = {}
    for name in names_here:
        counts[name] = counts.get(name, 0) + 1
    columns, missing, doubled = [], [], []
    for name in wanted:
        count = counts.get(name, 0)
        if count == 1:
            columns.append(names_here.index(name))
        else:
            (missing if count == 0 else doubled).append(name)
    return columns, missing, doubled
