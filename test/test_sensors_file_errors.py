# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""GelSight calibration and U-Net weight files: a damaged file is refused, a bug is not hidden as one.

A file safetensors cannot read (empty, cut off, garbage) is a ValidationError naming it: bad input,
one line. Anything else raised while loading is not the file's fault and must keep its type, so the
command line and the hosts report it as the bug it is rather than as a damaged file.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tactile_field_ros.sensors import calibration, learned
from tactile_field_ros.sensors.calibration import GelSightCalibration
from tactile_field_ros.sensors.unet import FeatsUNet
from tactile_field_ros.validation import ValidationError

DAMAGED = {"empty": b"", "garbage": b"\x07" * 64, "cut_off_header": (200).to_bytes(8, "little") + b'{"a":'}


@pytest.fixture
def unet_weights(tmp_path: Path) -> Path:
    cfg = learned.UNetConfig()
    return learned.save_model(FeatsUNet(cfg.channels), cfg, tmp_path / "unet.safetensors")


@pytest.mark.parametrize("content", sorted(DAMAGED))
def test_a_damaged_calibration_is_refused_naming_the_file(tmp_path: Path, content: str) -> None:
    path = tmp_path / "calib.safetensors"
    path.write_bytes(DAMAGED[content])
    with pytest.raises(ValidationError, match=f"GelSight calibration {path}: not a valid safetensors file"):
        GelSightCalibration.load(path)


@pytest.mark.parametrize("content", sorted(DAMAGED))
def test_damaged_unet_weights_are_refused_naming_the_file(unet_weights: Path, content: str) -> None:
    unet_weights.write_bytes(DAMAGED[content])
    with pytest.raises(ValidationError, match=f"U-Net weights {unet_weights}: not a valid safetensors file"):
        learned.load_model(unet_weights)


def _bug(*args: object, **kwargs: object) -> None:
    raise TypeError("a programming error inside the loader")


def test_a_bug_while_loading_a_calibration_keeps_its_type(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "calib.safetensors"
    path.write_bytes(DAMAGED["garbage"])
    monkeypatch.setattr(calibration, "safe_open", _bug)
    with pytest.raises(TypeError, match="a programming error"):
        GelSightCalibration.load(path)


def test_a_bug_while_loading_unet_weights_keeps_its_type(unet_weights: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(learned, "load_file", _bug)
    with pytest.raises(TypeError, match="a programming error"):
        learned.load_model(unet_weights)
