# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The paper's three object kinds, in the one order every part of the package shares.

The synthetic world draws objects of these kinds, the planning scenes mimic them, datasets label their
objects with them, and the network's kind head uses their positions as its class indices (a checkpoint's
kind logits are read by position, so the order must not change).
"""

KINDS: tuple[str, ...] = ("plant", "light", "heavy")
