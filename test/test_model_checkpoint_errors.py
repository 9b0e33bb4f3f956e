# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Damaged checkpoints and impossible devices are refused in one line naming the file and key, tensor or device."""

from __future__ import annotations

import json
import re
import struct
from pathlib import Path

import pytest
import torch

from tactile_field_ros.model.checkpoint import load_checkpoint, load_optimizer_state, save_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.device import available_devices, resolve_device
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL
from tactile_field_ros.model.training import train
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.cli import main as cli_main
from tactile_field_ros_nodes.field_predictor import FieldPredictorNode, PredictorParams

MICRO = MICRO_MODEL
UNAVAILABLE_GPU = f"cuda:{torch.cuda.device_count() + 7}"


@pytest.fixture()
def checkpoint(tmp_path: Path) -> Path:
    """A real checkpoint of a micro network, with optimizer state; returns its stem."""
    torch.manual_seed(0)
    model = TactileLRM(MICRO)
    opt = torch.optim.Adam(model.parameters())
    sum(p.square().sum() for p in model.parameters()).backward()
    opt.step()
    save_checkpoint(tmp_path / "micro", model, train_state={"step": 1}, optimizer=opt)
    return tmp_path / "micro"


def _edit_json(stem: Path, edit) -> Path:
    js = stem.with_name(stem.name + ".json")
    meta = json.loads(js.read_text())
    js.write_text(json.dumps(edit(meta)))
    return js


def _one_line_error(stem: Path, match: str) -> str:
    with pytest.raises(ValidationError, match=match) as info:
        load_checkpoint(stem)
    text = str(info.value)
    assert "\n" not in text and str(stem.parent) in text
    return text


def test_the_checkpoint_loads_as_saved(checkpoint: Path) -> None:
    model, meta = load_checkpoint(checkpoint)
    want = TactileLRM(MICRO)
    assert [(k, v.shape) for k, v in model.state_dict().items()] == [(k, v.shape) for k, v in
                                                                     want.state_dict().items()]
    assert meta["train_state"] == {"step": 1}
    assert load_optimizer_state(checkpoint, torch.optim.Adam(model.parameters()))


def test_a_save_killed_half_way_leaves_the_previous_checkpoint_whole(checkpoint: Path, monkeypatch) -> None:
    """A run killed while it writes ``last`` must resume from the checkpoint before, weights and moments intact."""
    import tactile_field_ros.model.checkpoint as checkpoint_module

    before = {f.name: f.read_bytes() for f in checkpoint.parent.iterdir()}
    real_save = checkpoint_module.save_file

    def killed_in_the_optimizer_file(tensors, filename, metadata=None):
        if filename.endswith(".optim.safetensors.partial"):
            Path(filename).write_bytes(b"\x00" * 100)  # half a file, then the signal
            raise KeyboardInterrupt
        real_save(tensors, filename, metadata=metadata)

    monkeypatch.setattr(checkpoint_module, "save_file", killed_in_the_optimizer_file)
    model, _ = load_checkpoint(checkpoint)
    for p in model.parameters():
        torch.nn.init.zeros_(p)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(checkpoint, model, train_state={"step": 2}, optimizer=torch.optim.Adam(model.parameters()))
    assert {f.name: f.read_bytes() for f in checkpoint.parent.iterdir()} == before  # nothing torn, nothing left
    monkeypatch.setattr(checkpoint_module, "save_file", real_save)
    save_checkpoint(checkpoint, model, train_state={"step": 2}, optimizer=torch.optim.Adam(model.parameters()))
    assert sorted(f.name for f in checkpoint.parent.iterdir()) == sorted(before)  # renamed over, no temporaries
    saved, meta = load_checkpoint(checkpoint)
    assert meta["train_state"] == {"step": 2} and all(not p.any() for p in saved.parameters())


@pytest.mark.parametrize("edit, match", [
    (lambda meta: [meta], r"micro\.json: expected a JSON object at the top level, got a list"),
    (lambda meta: {k: v for k, v in meta.items() if k != "model"}, r"micro\.json: missing key 'model'"),
    (lambda meta: {**meta, "model": [1, 2]}, r"micro\.json: key 'model': expected an object, got a list"),
    (lambda meta: {**meta, "model": {**meta["model"], "gamma": "100"}},
     r"micro\.json: key 'model': model config gamma: expected a finite number, got str '100'"),
    (lambda meta: {**meta, "model": {**meta["model"], "encoder_layers": 1.5}},
     r"model config encoder_layers: expected an integer, got float 1.5"),
    (lambda meta: {**meta, "model": {**meta["model"], "density_bias": float("nan")}},
     r"model config density_bias: expected a finite number, got float nan"),
    (lambda meta: {**meta, "train_state": "step 5"}, r"micro\.json: key 'train_state': expected an object"),
], ids=["list", "no-model", "model-list", "gamma-string", "layers-float", "bias-nan", "train-state"])
def test_json_structure_errors_name_the_file_and_key(checkpoint: Path, edit, match: str) -> None:
    _edit_json(checkpoint, edit)
    _one_line_error(checkpoint, match)


@pytest.mark.parametrize("text", [b'{"format": \xff', b"[" * 100_000], ids=["not-utf8", "nested-too-deep"])
def test_json_that_does_not_parse_is_named(checkpoint: Path, text: bytes) -> None:
    checkpoint.with_name("micro.json").write_bytes(text)
    _one_line_error(checkpoint, r"micro\.json: not valid JSON")


def test_a_weights_header_nested_too_deep_is_named(checkpoint: Path) -> None:
    header = b"[" * 100_000
    checkpoint.with_name("micro.safetensors").write_bytes(struct.pack("<Q", len(header)) + header)
    _one_line_error(checkpoint, r"micro\.safetensors: damaged header \(not JSON")


def test_optimizer_state_of_the_wrong_shape_is_named(checkpoint: Path) -> None:
    _edit_json(checkpoint, lambda meta: {**meta, "optimizer": {"param_groups": 3}})
    model, _ = load_checkpoint(checkpoint)
    with pytest.raises(ValidationError, match=r"micro\.optim\.safetensors: key 'optimizer.param_groups'"):
        load_optimizer_state(checkpoint, torch.optim.Adam(model.parameters()))


def _safetensors_layout(path: Path) -> tuple[int, dict]:
    """(start of the data section, header) as the safetensors format defines them."""
    raw = path.read_bytes()
    (n,) = struct.unpack("<Q", raw[:8])
    return 8 + n, json.loads(raw[8:8 + n])


def test_a_cut_off_weights_file_names_the_tensor_it_cuts(checkpoint: Path) -> None:
    weights = checkpoint.with_name("micro.safetensors")
    data_start, header = _safetensors_layout(weights)
    entries = {k: v for k, v in header.items() if k != "__metadata__"}
    name, entry = max(entries.items(), key=lambda item: item[1]["data_offsets"][1] - item[1]["data_offsets"][0])
    begin, end = entry["data_offsets"]
    raw = weights.read_bytes()
    weights.write_bytes(raw[:data_start + (begin + end) // 2])
    first_cut = min((k for k, v in entries.items() if v["data_offsets"][1] > (begin + end) // 2),
                    key=lambda k: entries[k]["data_offsets"][0])
    assert first_cut == name
    _one_line_error(checkpoint, rf"micro\.safetensors: tensor '{name}': truncated")
    weights.write_bytes(raw[:data_start - 10])
    _one_line_error(checkpoint, r"micro\.safetensors: truncated or damaged: the header claims")
    weights.write_bytes(raw[:5])
    _one_line_error(checkpoint, r"micro\.safetensors: truncated: 5 bytes")


def test_a_header_length_of_2_to_the_63_is_never_allocated(checkpoint: Path) -> None:
    weights = checkpoint.with_name("micro.safetensors")
    weights.write_bytes(struct.pack("<Q", 2**63) + b"{}")
    _one_line_error(checkpoint, "the header claims 9223372036854775808 bytes, 2 follow")


def test_weights_of_other_shapes_than_the_config_name_the_first_mismatched_tensor(checkpoint: Path) -> None:
    _edit_json(checkpoint, lambda meta: {**meta, "model": {**meta["model"], "decoder_hidden": 24}})
    saved = TactileLRM(MICRO).state_dict()
    wanted = TactileLRM(get_config({**MICRO, "decoder_hidden": 24})).state_dict()
    first = next(k for k in wanted if wanted[k].shape != saved[k].shape)
    text = _one_line_error(checkpoint, re.escape(f"micro.safetensors: tensor '{first}' has shape "
                                                 f"{list(saved[first].shape)}, the model config needs"))
    assert str(list(wanted[first].shape)) in text


def test_a_config_claiming_huge_widths_is_refused_before_anything_is_allocated(checkpoint: Path) -> None:
    # About 10^12 parameters: building this network for real would need terabytes.
    _edit_json(checkpoint, lambda meta: {**meta, "model": {**meta["model"], "transformer_dim": 2**19,
                                                           "camera_dim": 2**19}})
    # allocating it would raise (or be killed) long before the one-line shape refusal could come out
    _one_line_error(checkpoint, r"micro\.safetensors: tensor '.*' has shape")


def test_a_missing_tensor_is_named(checkpoint: Path) -> None:
    from safetensors.torch import load_file, save_file

    weights = checkpoint.with_name("micro.safetensors")
    state = load_file(str(weights))
    dropped = next(iter(TactileLRM(MICRO).state_dict()))
    del state[dropped]
    save_file(state, str(weights))
    _one_line_error(checkpoint, rf"tensor '{dropped}' is missing \(1 of \d+ tensors differ")


@pytest.mark.parametrize("name", ["quantum", UNAVAILABLE_GPU, "cuda:x", "meta", "CPU", 0])
def test_devices_this_machine_lacks_are_refused_listing_those_it_has(name: object) -> None:
    with pytest.raises(ValidationError, match="available: cpu") as info:
        resolve_device(name, "parameter 'device'")
    assert str(info.value).startswith("parameter 'device': ")
    assert ", ".join(available_devices()) in str(info.value)


def test_devices_this_machine_has_are_accepted() -> None:
    assert resolve_device("cpu") == torch.device("cpu")
    assert resolve_device(torch.device("cpu")) == torch.device("cpu")
    assert resolve_device("auto").type == ("cuda" if torch.cuda.is_available() else "cpu")
    for name in available_devices():
        assert resolve_device(name) == torch.device(name)


def test_field_predictor_refuses_an_unavailable_device_at_start() -> None:
    with pytest.raises(ValidationError, match=rf"device: '{UNAVAILABLE_GPU}' is not a device of this machine"):
        FieldPredictorNode(PredictorParams(device=UNAVAILABLE_GPU))
    with pytest.raises(ValidationError, match="'quantum'.*available: cpu"):
        FieldPredictorNode(PredictorParams(device="quantum"))


def test_train_refuses_an_unavailable_device_before_any_work(tmp_path: Path) -> None:
    cfg = {"dataset": str(tmp_path / "no-dataset"), "out_dir": str(tmp_path / "run"), "model": MICRO,
           "device": "quantum"}
    with pytest.raises(ValidationError, match="train config device: 'quantum' is not a device"):
        train(cfg)
    assert not (tmp_path / "run").exists()


def test_train_cli_device_option_is_refused_in_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = tmp_path / "train.json"
    config.write_text(json.dumps({"dataset": "no-dataset", "out_dir": "run", "model": MICRO}))
    code = cli_main(["train", str(config), "--device", UNAVAILABLE_GPU])
    err = capsys.readouterr().err.strip()
    assert code != 0 and "\n" not in err and "Traceback" not in err
    assert f"'{UNAVAILABLE_GPU}' is not a device of this machine; available: cpu" in err


def test_rclpy_field_predictor_refuses_an_unavailable_device_in_one_line(ros2_install: dict[str, str]) -> None:
    from ros2_support import run_bounded

    done = run_bounded(["ros2", "run", "tactile_field_ros", "field_predictor", "--ros-args", "-p",
                        "device:=quantum"], ros2_install, timeout_s=120)
    assert done.returncode not in (0, None), done.output[-2000:]
    assert "Traceback" not in done.output, done.output[-2000:]
    assert "'quantum' is not a device of this machine; available: cpu" in done.output


@pytest.mark.parametrize("spec", [{"preset": "tiny", 5: 1, "zz": 2}, {5: 1, "zz": 2}])
def test_unknown_config_keys_of_mixed_types_are_named(spec: dict) -> None:
    with pytest.raises(ValidationError, match=r"unknown keys \['5', 'zz'\]"):
        get_config(spec)
