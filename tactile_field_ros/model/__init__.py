# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The LRM-style tactile-field prediction network, its losses, training and checkpoints."""
