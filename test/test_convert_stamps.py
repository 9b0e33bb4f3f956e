# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""builtin_interfaces/Time <-> integer nanoseconds."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.types import ValidationError
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.stamps import MAX_STAMP_NS, header_msg, read_header, stamp_msg, stamp_ns


@pytest.mark.parametrize("ns", [0, 1, 999_999_999, 1_000_000_000, 1_638_821_672_836_230_505, MAX_STAMP_NS])
def test_exact_round_trip(ns):
    msg = stamp_msg(ns)
    assert (msg.sec, msg.nanosec) == divmod(ns, 1_000_000_000)
    back = ts.deserialize(ts.serialize(msg, "builtin_interfaces/msg/Time"), "builtin_interfaces/msg/Time")
    assert stamp_ns(back) == ns


def test_numpy_integers_are_accepted():
    assert stamp_ns(stamp_msg(np.int64(1_500_000_000))) == 1_500_000_000


def test_bad_stamps_are_refused():
    with pytest.raises(ValidationError, match="negative"):
        stamp_msg(-1)
    with pytest.raises(ValidationError, match="overflows"):
        stamp_msg(MAX_STAMP_NS + 1)
    with pytest.raises(ValidationError, match="integer nanoseconds"):
        stamp_msg(1.5)
    with pytest.raises(ValidationError, match="integer nanoseconds"):
        stamp_msg(True)
    with pytest.raises(ValidationError, match="sec: -3 is negative"):
        stamp_ns(make("builtin_interfaces/msg/Time", sec=-3, nanosec=0))
    with pytest.raises(ValidationError, match="nanosec: 1000000000"):
        stamp_ns(make("builtin_interfaces/msg/Time", sec=0, nanosec=1_000_000_000))


def test_header_helpers():
    assert read_header(header_msg(2_000_000_003, "world")) == (2_000_000_003, "world")
