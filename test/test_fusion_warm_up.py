# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A fusion node that publishes fields while streaming compiles the field's loops when it starts.

Otherwise the first field pays numba's JIT inside a contact callback and a live node loses the frames
that arrive meanwhile. Each case runs in a fresh interpreter: compiled loops are per process.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

PROBE = """
import inspect, re
import numpy as np
from tactile_field_ros.fusion import _kernels as kern, field
from tactile_field_ros_nodes.tactile_fusion import FusionParams, TactileFusionNode

# the loops the field code dispatches from Python (their own callees compile inside them)
loops = [getattr(kern, n) for n in sorted(set(re.findall(r"kern\\.(\\w+)\\(", inspect.getsource(field))))]
assert loops and not any(f.signatures for f in loops), "compiled before the node started"
node = TactileFusionNode(FusionParams(grid_size=8, field_every_n_frames={every}),
                         sigma=lambda p: np.ones(len(p)), bbox=(np.zeros(3), np.ones(3)))
node.on_start()
print(sum(bool(f.signatures) for f in loops), len(loops))
"""


@pytest.mark.parametrize(("every", "compiled"), [(5, True), (0, False)])
def test_on_start_compiles_the_field_loops_only_when_streaming_fields(every: int, compiled: bool) -> None:
    proc = subprocess.run([sys.executable, "-c", PROBE.format(every=every)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    done, total = map(int, proc.stdout.split())
    assert done == (total if compiled else 0), proc.stdout
