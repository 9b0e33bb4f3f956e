# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``python -m tactile_field_ros_nodes.cli`` runs the ``tactile-field`` tool."""

import sys

from tactile_field_ros_nodes.cli import main

sys.exit(main())
