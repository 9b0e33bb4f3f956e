# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The one place a torch device name from a user (parameter, config, ``--device``) is checked.

torch accepts ``cuda:7`` on a one-GPU machine and fails only at the first tensor moved there, deep in
loading or training; ``quantum`` fails with torch's list of every device type it was built for. Both
are refused here at start, with the devices this machine has.
"""

from __future__ import annotations

import torch

from tactile_field_ros.validation import ValidationError

#: Resolves to cuda where a GPU is present, else cpu.
AUTO = "auto"


def available_devices() -> list[str]:
    """Device names that work on this machine, as they are written in a parameter."""
    names = ["cpu"] + [f"cuda:{i}" for i in range(torch.cuda.device_count())]
    if torch.backends.mps.is_available():
        names.append("mps")
    return names


def resolve_device(name: object, what: str = "device") -> torch.device:
    """``name`` ('cpu', 'cuda', 'cuda:N', 'mps', 'auto' or a torch.device) -> a device that exists here.

    ``what`` names the setting in the error (e.g. ``parameter 'device'``).
    """
    if isinstance(name, torch.device):
        name = str(name)
    if not isinstance(name, str):
        raise ValidationError(f"{what}: expected a device name, got {type(name).__name__} {name!r}; "
                              f"{_available_text()}")
    if name == AUTO:
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        device = torch.device(name)
    except RuntimeError:
        device = None
    if device is None or not _exists(device):
        raise ValidationError(f"{what}: {name!r} is not a device of this machine; {_available_text()}")
    return device


def _available_text() -> str:
    return f"available: {', '.join(available_devices())} (or {AUTO!r})"


def _exists(device: torch.device) -> bool:
    if device.type == "cpu":
        return device.index in (None, 0)
    if device.type == "cuda":
        count = torch.cuda.device_count() if torch.cuda.is_available() else 0
        return count > 0 and (device.index is None or device.index < count)
    if device.type == "mps":
        return torch.backends.mps.is_available() and device.index in (None, 0)
    return False
