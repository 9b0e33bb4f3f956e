# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""IoU / Chamfer / F1 of superlevel sets over tau (paper eqs. 8-15), reports and plots."""
