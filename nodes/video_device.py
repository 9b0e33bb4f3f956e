# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Open a UVC / V4L2 camera with OpenCV without OpenCV's own warnings when it is not there.

Why: a node that cannot open its device refuses to start with one line naming the parameter
(``device_index``); OpenCV would print two more lines of its own backends' probing first.
"""

from __future__ import annotations

from typing import Any


def open_video_device(index: int) -> Any:
    """``cv2.VideoCapture(index)``, with OpenCV's log quiet to errors while it probes; check ``isOpened()``."""
    import cv2

    logging = cv2.utils.logging
    level = logging.getLogLevel()
    logging.setLogLevel(logging.LOG_LEVEL_ERROR)
    try:
        return cv2.VideoCapture(index)
    finally:
        logging.setLogLevel(level)
