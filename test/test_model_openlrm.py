# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""OpenLRM v1.1 weight import: real key names/shapes (written independently here from lrm.md), packing rule."""

from __future__ import annotations

import json
import pickle

import pytest
import torch
from safetensors.torch import save_file

from tactile_field_ros.model.config import openlrm_v11_config_json
from tactile_field_ros.model.openlrm import expected_openlrm_shapes, load_openlrm
from tactile_field_ros.model.weights_io import read_tensor_file
from tactile_field_ros.types import ValidationError


def reference_keys(e: int, enc_layers: int, d: int, layers: int, dc: int, c: int, low: int, regs: int = 4,
                   patch: int = 14, pos: int = 1370) -> dict[str, tuple[int, ...]]:
    """The v1.1 state-dict layout as lrm.md §1.5 describes it (independent of our module code)."""
    k: dict[str, tuple[int, ...]] = {
        "encoder.model.cls_token": (1, 1, e), "encoder.model.pos_embed": (1, pos, e),
        "encoder.model.register_tokens": (1, regs, e), "encoder.model.patch_embed.proj.weight": (e, 3, patch, patch),
        "encoder.model.patch_embed.proj.bias": (e,), "encoder.model.norm.weight": (e,),
        "encoder.model.norm.bias": (e,),
    }
    for i in range(enc_layers):
        b = f"encoder.model.blocks.{i}."
        k.update({b + "norm1.weight": (e,), b + "norm1.bias": (e,), b + "attn.qkv.weight": (3 * e, e),
                  b + "attn.qkv.bias": (3 * e,), b + "attn.proj.weight": (e, e), b + "attn.proj.bias": (e,),
                  b + "ls1.gamma": (e,), b + "norm2.weight": (e,), b + "norm2.bias": (e,),
                  b + "mlp.fc1.weight": (4 * e, e), b + "mlp.fc1.bias": (4 * e,), b + "mlp.fc2.weight": (e, 4 * e),
                  b + "mlp.fc2.bias": (e,), b + "ls2.gamma": (e,)})
    k.update({"camera_embedder.mlp.0.weight": (dc, 16), "camera_embedder.mlp.0.bias": (dc,),
              "camera_embedder.mlp.2.weight": (dc, dc), "camera_embedder.mlp.2.bias": (dc,),
              "pos_embed": (1, 3 * low * low, d)})
    for i in range(layers):
        b = f"transformer.layers.{i}."
        for n in (1, 2, 3):
            k.update({f"{b}norm{n}.norm.weight": (d,), f"{b}norm{n}.norm.bias": (d,),
                      f"{b}norm{n}.mlp.1.weight": (2 * d, dc), f"{b}norm{n}.mlp.1.bias": (2 * d,)})
        if e == d:
            k[b + "cross_attn.in_proj_weight"] = (3 * d, d)
        else:
            k.update({b + "cross_attn.q_proj_weight": (d, d), b + "cross_attn.k_proj_weight": (d, e),
                      b + "cross_attn.v_proj_weight": (d, e)})
        k.update({b + "cross_attn.out_proj.weight": (d, d), b + "self_attn.in_proj_weight": (3 * d, d),
                  b + "self_attn.out_proj.weight": (d, d), b + "mlp.0.weight": (4 * d, d), b + "mlp.0.bias": (4 * d,),
                  b + "mlp.3.weight": (d, 4 * d), b + "mlp.3.bias": (d,)})
    k.update({"transformer.norm.weight": (d,), "transformer.norm.bias": (d,), "upsampler.weight": (d, c, 2, 2),
              "upsampler.bias": (c,)})
    for j, (o, i_) in zip((0, 2, 4, 6), ((64, 3 * c), (64, 64), (64, 64), (4, 64))):
        k[f"synthesizer.decoder.net.{j}.weight"] = (o, i_)
        k[f"synthesizer.decoder.net.{j}.bias"] = (o,)
    return k


FULL = {"small": (384, 12, 512, 12, 1024, 32), "base": (768, 12, 768, 12, 1024, 48),
        "large": (768, 12, 1024, 16, 1024, 80)}


@pytest.mark.parametrize("size", ["small", "base", "large"])
def test_full_size_key_list_matches_release_layout(size):
    e, el, d, layers, dc, c = FULL[size]
    want = reference_keys(e, el, d, layers, dc, c, low=32)
    got = expected_openlrm_shapes(openlrm_v11_config_json(size))  # meta device: nothing allocated
    assert got == want
    fp32_bytes = 4 * sum(torch.Size(s).numel() for s in want.values())
    assert fp32_bytes / 1e9 == pytest.approx({"small": 0.446, "base": 1.04, "large": 1.81}[size], abs=0.01)


def write_tiny_release(tmp_path, *, e: int, d: int, seed: int = 0, legacy_bin: bool = False,
                       with_mask_token: bool = True):
    """A v1.1-style folder at tiny widths: config.json with real keys, weights with real names and shapes."""
    cfg = {"camera_embed_dim": 24, "rendering_samples_per_ray": 8, "transformer_dim": d, "transformer_layers": 2,
           "transformer_heads": 2, "triplane_low_res": 4, "triplane_high_res": 8, "triplane_dim": 6,
           "encoder_type": "dinov2", "encoder_model_name": "dinov2_vits14_reg", "encoder_feat_dim": 384,
           "encoder_freeze": False}
    g = torch.Generator().manual_seed(seed)
    # encoder at its real (vits14) width is big; keep two of its twelve blocks by overriding depth below
    shapes = reference_keys(e, 12, d, 2, 24, 6, low=4)
    state = {k: torch.randn(s, generator=g) * 0.05 for k, s in shapes.items()}
    if with_mask_token:
        state["encoder.model.mask_token"] = torch.zeros(1, e)
    (tmp_path / "config.json").write_text(json.dumps(cfg))
    if legacy_bin:
        torch.save(state, tmp_path / "pytorch_model.bin")
    else:
        save_file(state, str(tmp_path / "model.safetensors"))
    return state


def test_import_tiny_width_checkpoint_with_real_names(tmp_path):
    state = write_tiny_release(tmp_path, e=384, d=32)
    model = load_openlrm(tmp_path, image_size=28)
    sd = model.state_dict()
    assert "encoder.model.mask_token" not in sd
    for key, t in state.items():
        if key != "encoder.model.mask_token":
            assert torch.equal(sd[key], t), key
    # cross-attention E=384 != D=32: unpacked q/k/v (torch's _qkv_same_embed_dim rule)
    assert model.transformer.layers[0].cross_attn.k_proj_weight.shape == (32, 384)
    with torch.no_grad():
        planes = model.forward_planes(torch.rand(1, 3, 28, 28), torch.randn(1, 16))
    assert planes.shape == (1, 3, 6, 8, 8) and torch.isfinite(planes).all()


def test_packed_checkpoint_with_unpackable_widths_is_refused(tmp_path):
    state = write_tiny_release(tmp_path, e=384, d=32)
    # a packed in_proj where E != D (impossible for torch): split into three [D, D] blocks, refused by shape
    path = tmp_path / "model.safetensors"
    for i in range(2):
        b = f"transformer.layers.{i}.cross_attn."
        state[b + "in_proj_weight"] = torch.cat([state.pop(b + "q_proj_weight"), torch.zeros(64, 32)])
        state.pop(b + "k_proj_weight"), state.pop(b + "v_proj_weight")
    save_file(state, str(path))
    with pytest.raises(ValidationError, match="shape"):
        load_openlrm(tmp_path, image_size=28)


def test_packed_layout_when_widths_equal(tmp_path):
    # E == D (as OpenLRM-base): torch packs the cross-attention; a checkpoint with separate q/k/v is packed
    from tactile_field_ros.model.config import get_config
    from tactile_field_ros.model.network import TactileLRM
    from tactile_field_ros.model.openlrm import adapt_openlrm_state

    cfg = get_config({"preset": "tiny", "image_size": 16, "encoder_dim": 32, "encoder_layers": 1,
                      "encoder_heads": 2, "camera_dim": 8, "transformer_dim": 32, "transformer_layers": 1,
                      "transformer_heads": 2, "triplane_low_res": 2, "triplane_dim": 4, "decoder_hidden": 8})
    model = TactileLRM(cfg)
    sd = model.state_dict()
    assert "transformer.layers.0.cross_attn.in_proj_weight" in sd
    split = dict(sd)
    q, k, v = split.pop("transformer.layers.0.cross_attn.in_proj_weight").chunk(3)
    split.update({"transformer.layers.0.cross_attn.q_proj_weight": q,
                  "transformer.layers.0.cross_attn.k_proj_weight": k,
                  "transformer.layers.0.cross_attn.v_proj_weight": v})
    adapted = adapt_openlrm_state(split, model)
    assert torch.equal(adapted["transformer.layers.0.cross_attn.in_proj_weight"],
                       sd["transformer.layers.0.cross_attn.in_proj_weight"])


def test_legacy_bin_is_loaded_weights_only(tmp_path):
    state = write_tiny_release(tmp_path, e=384, d=32, legacy_bin=True)
    model = load_openlrm(tmp_path, image_size=28)
    assert torch.equal(model.state_dict()["upsampler.weight"], state["upsampler.weight"])


class _Payload:
    def __reduce__(self):
        return (print, ("unpickled!",))


def test_loading_never_unpickles(tmp_path):
    bad = tmp_path / "pytorch_model.bin"
    with bad.open("wb") as f:
        pickle.dump({"x": _Payload()}, f)
    with pytest.raises(ValidationError, match="weights_only"):
        read_tensor_file(bad)
    other = tmp_path / "model.pkl"
    other.write_bytes(b"\x80\x04N.")
    with pytest.raises(ValidationError, match="unsupported format"):
        read_tensor_file(other)
    broken = tmp_path / "model.safetensors"
    broken.write_bytes(b"not a safetensors file")
    with pytest.raises(ValidationError, match="safetensors"):
        read_tensor_file(broken)


def test_missing_or_wrong_keys_are_named(tmp_path):
    state = write_tiny_release(tmp_path, e=384, d=32)
    state.pop("upsampler.bias")
    state["upsampler.weight"] = torch.zeros(32, 7, 2, 2)
    save_file(state, str(tmp_path / "model.safetensors"))
    with pytest.raises(ValidationError, match="upsampler.bias"):
        load_openlrm(tmp_path, image_size=28)
