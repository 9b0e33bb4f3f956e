# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Topic names in recordings: fully qualified, as rosbag2 writes them.

Why: ``ros2 bag record`` stores ``/tactile/predicted_field``; recordings this package wrote before
stored ``tactile/predicted_field``. A relative stored (or asked-for) name means the same topic in
the root namespace, so both kinds of file read the same. The full ROS 2 name rules (namespaces,
``~``, remapping) live in ``tactile_field_ros_nodes.names``; this is the one rule a recording needs.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["root_qualified", "root_qualified_set"]


def root_qualified(name: str) -> str:
    """``name`` fully qualified in the root namespace ('a/b' -> '/a/b'; '/a/b' unchanged)."""
    return name if name.startswith("/") else "/" + name


def root_qualified_set(names: Iterable[str]) -> set[str]:
    """The root-qualified form of each name (for matching a topic filter against stored names)."""
    return {root_qualified(n) for n in names}
