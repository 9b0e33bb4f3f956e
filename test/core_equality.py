# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Equality of core objects after a round trip, as the converter tests need it.

Exact for every field but metric bounds (float64 through float32 lattice centres: 1e-6) and poses
(quaternions through float64 message fields: 1e-12); a list compares element by element.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactile_field_ros.geometry import Pose


def assert_same_core(a: Any, b: Any) -> None:
    """Assert that ``b`` is the core object ``a`` (or list of them) came back as."""
    if isinstance(a, list):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            assert_same_core(x, y)
        return
    assert type(a) is type(b)
    for name in a.__dataclass_fields__:
        x, y = getattr(a, name), getattr(b, name)
        if isinstance(x, Pose):
            assert x.approx_equal(y, atol=1e-12)
        elif isinstance(x, np.ndarray):
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-6 if name.startswith("bounds") else 0)
        else:
            assert x == y, name
