# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""MCAP recordings as rosbag2 writes them: recorder, tolerant reader, recover, info.

Why a subpackage: writing, reading, schema decoding and repair are separate jobs with
separate failure modes; each lives in its own small module.
"""

from .errors import RecordingError, UnsupportedEncodingError, UnsupportedSchemaError
from .info import BagInfo, bag_info, format_info
from .reader import BagCursor, DecodedMessage, McapRecording, RecordedMessage, TopicSummary, open_recording
from .recover import RecoverReport, recover
from .writer import COMPRESSIONS, OBJECT_METADATA_NAME, McapRecorder

__all__ = [
    "COMPRESSIONS", "OBJECT_METADATA_NAME", "BagCursor", "BagInfo", "DecodedMessage", "McapRecorder",
    "McapRecording", "RecordedMessage", "RecordingError", "RecoverReport", "TopicSummary",
    "UnsupportedEncodingError", "UnsupportedSchemaError", "bag_info", "format_info", "open_recording", "recover",
]
