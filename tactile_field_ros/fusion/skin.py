# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The skin grid G = {u_j} of paper eq. 2: where each pressure-map cell sits on the sensor's gel.

Points are in the ``gelsight_skin`` frame: origin at the centre of the sensing area, x along the
pressure map's columns, y along its rows (row 0 at the most negative y), z the outward skin normal, so
the skin surface is z = 0. Defaults are the GelSight Mini: a 24 x 32 pressure map over its
18.6 mm x 14.3 mm sensing area (the long side along the 32 columns).
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.sensors import gelsight_mini
from tactile_field_ros.validation import ValidationError

# One source for the Mini's numbers: the simulator, the estimator and fusion all read gelsight_mini.
GELSIGHT_MINI_ROWS = gelsight_mini.GRID_ROWS
GELSIGHT_MINI_COLS = gelsight_mini.GRID_COLS
GELSIGHT_MINI_WIDTH_M = gelsight_mini.SENSING_WIDTH_M  # along the columns (x)
GELSIGHT_MINI_HEIGHT_M = gelsight_mini.SENSING_HEIGHT_M  # along the rows (y)


def skin_grid_points(
    rows: int = GELSIGHT_MINI_ROWS,
    cols: int = GELSIGHT_MINI_COLS,
    width_m: float = GELSIGHT_MINI_WIDTH_M,
    height_m: float = GELSIGHT_MINI_HEIGHT_M,
) -> np.ndarray:
    """(rows * cols, 3) cell-centre points in metres, in row-major order of the pressure map.

    Cell (r, c) sits at x = (c + 0.5) * width / cols - width / 2, y = (r + 0.5) * height / rows -
    height / 2, z = 0, so ``values.ravel()`` of a PressureMap lines up with these points.
    """
    for name, value in (("rows", rows), ("cols", cols)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
            raise ValidationError(f"skin grid {name}: must be an integer >= 1, got {value!r}")
    for name, value in (("width_m", width_m), ("height_m", height_m)):
        if not (np.isfinite(value) and value > 0):
            raise ValidationError(f"skin grid {name}: must be finite and > 0, got {value!r}")
    x = (np.arange(cols) + 0.5) * (width_m / cols) - width_m / 2.0
    y = (np.arange(rows) + 0.5) * (height_m / rows) - height_m / 2.0
    yy, xx = np.meshgrid(y, x, indexing="ij")
    return np.stack([xx.ravel(), yy.ravel(), np.zeros(rows * cols)], axis=1)
