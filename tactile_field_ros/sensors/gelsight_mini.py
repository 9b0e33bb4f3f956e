# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""GelSight Mini geometry: sensing area, image size and the skin grid the pressure map lives on.

One module holds these numbers so that the simulator, the pressure estimator and tactile fusion all
place the 24x32 pressure cells (FEATS' output grid) at the same points of the gel.

The ``gelsight_skin`` frame sits at the centre of the undeformed gel surface: z is the outward normal
(it points from the gel towards the object being touched), x runs along the 32 columns and y along the
24 rows, so a pressure map ``values[r, c]`` and a 240x320 tactile image ``image[i, j]`` are both laid out
with rows along +y and columns along +x. That makes it the optical frame of the sensor's internal camera
looking out through the gel (REP-103: x right, y down, z forward).
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.validation import ValidationError

#: Frame of the gel surface (see module docstring).
SKIN_FRAME = "gelsight_skin"
#: Sensing area of the Mini along x (columns) and y (rows), metres (GelSight Mini spec: 18.6 x 14.3 mm).
SENSING_WIDTH_M = 0.0186
SENSING_HEIGHT_M = 0.0143
#: Pressure grid of the FEATS network: rows (along y) x columns (along x).
GRID_ROWS = 24
GRID_COLS = 32
#: Tactile image as the Mini driver delivers it after crop and resize (rows x columns).
IMAGE_HEIGHT = 240
IMAGE_WIDTH = 320
#: Frame rate of the Mini's UVC stream.
FRAME_RATE_HZ = 25.0


def cell_centres(count: int, extent: float) -> np.ndarray:
    """Centres of ``count`` equal cells spanning ``[-extent/2, extent/2]``."""
    return -extent / 2.0 + (np.arange(count) + 0.5) * (extent / count)


def skin_grid_points(rows: int = GRID_ROWS, cols: int = GRID_COLS, width_m: float = SENSING_WIDTH_M,
                     height_m: float = SENSING_HEIGHT_M) -> np.ndarray:
    """Centres of the pressure cells on the undeformed gel (paper eq. 2), (rows*cols, 3) metres, ``gelsight_skin``.

    Point ``r * cols + c`` is the centre of cell (row r, column c), so ``values.reshape(-1)`` of a
    (rows, cols) pressure map pairs with these points in order. z is 0 (the gel surface). The
    defaults are the Mini's; other sizes serve other sensors (and tests).
    """
    for name, value in (("rows", rows), ("cols", cols)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
            raise ValidationError(f"skin grid {name}: must be an integer >= 1, got {value!r}")
    for name, value in (("width_m", width_m), ("height_m", height_m)):
        if not (np.isfinite(value) and value > 0):
            raise ValidationError(f"skin grid {name}: must be finite and > 0, got {value!r}")
    ys = cell_centres(rows, height_m)
    xs = cell_centres(cols, width_m)
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    return np.stack([xx.ravel(), yy.ravel(), np.zeros(rows * cols)], axis=1)


def cell_area_m2(rows: int = GRID_ROWS, cols: int = GRID_COLS) -> float:
    """Area of one pressure cell in square metres (force = pressure x this area, summed)."""
    return (SENSING_WIDTH_M / cols) * (SENSING_HEIGHT_M / rows)
