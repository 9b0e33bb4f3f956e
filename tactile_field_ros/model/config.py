# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Size knobs of the LRM-family network and the named presets (``tiny``, OpenLRM v1.1 ``small/base/large``).

One dataclass drives every part so that a CPU-sized model and the released OpenLRM checkpoints share one
code path: the OpenLRM presets reproduce the v1.1 shapes exactly (see ``openlrm.py``), ``tiny`` keeps the
same layer types at widths that train on two CPU cores.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from tactile_field_ros.types import ValidationError

# Where the triplanes sit (camera.object_to_network): "source" re-poses every input camera to OpenLRM's
# canonical one, "object" keeps the object frame and feeds the network the real camera pose.
NETWORK_FRAMES = ("source", "object")


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_finite_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


#: What each annotation of ModelConfig accepts (a config read from JSON may hold anything): check, wording.
_FIELD_KINDS = {
    "int": (_is_int, "an integer"),
    "float": (_is_finite_number, "a finite number"),
    "str": (lambda value: isinstance(value, str), "a string"),
    "bool": (lambda value: isinstance(value, bool), "true or false"),
    "dict[str, Any]": (lambda value: isinstance(value, dict), "a mapping"),
}


@dataclass(frozen=True)
class ModelConfig:
    """Every width, depth and rendering knob of :class:`~tactile_field_ros.model.network.TactileLRM`."""

    name: str = "custom"
    # image encoder: DINOv2-style ViT (CLS + patch tokens out; register tokens dropped)
    image_size: int = 64
    patch_size: int = 8
    encoder_dim: int = 128
    encoder_layers: int = 4
    encoder_heads: int = 4
    encoder_registers: int = 0
    encoder_pos_grid: int = 0  # side of the stored pos_embed grid; 0 = image_size // patch_size
    encoder_layerscale_init: float = 1.0
    # camera embedding: 16-d OpenLRM camera -> Linear, SiLU, Linear
    camera_dim: int = 128
    # triplane transformer (cross-attn -> self-attn -> MLP, ModLN with the camera)
    transformer_dim: int = 128
    transformer_layers: int = 4
    transformer_heads: int = 4
    triplane_low_res: int = 16
    triplane_dim: int = 32
    # the deconvolution's factor from token grid to planes (kernel = stride); OpenLRM's is 2. A larger one gives
    # finer planes for the same number of transformer tokens (the transformer's cost stays put)
    triplane_upsample: int = 2
    # camera-projection prior on the cross-attention (projection_bias.py), in patch units; 0 = off (OpenLRM)
    cross_attn_projection_sigma: float = 0.0
    # the frame of the triplanes (NETWORK_FRAMES); "source" is OpenLRM's and loads its checkpoints
    network_frame: str = "source"
    # pixel-aligned image features added to the decoder (pixel_features.py); False = OpenLRM's triplane decoder
    pixel_features: bool = False
    # the object's kind read from the CLS token, supervised, and conditioning the transformer (kind_head.py);
    # False = OpenLRM's network
    kind_head: bool = False
    # OSG-style triplane decoder: 4 linear layers, output (sigma, rgb)
    decoder_hidden: int = 64
    decoder_layers: int = 4
    # volume rendering / tactile field
    samples_per_ray: int = 32  # half stratified, half importance (OpenLRM)
    gamma: float = 100.0  # tactile field S = sigma / gamma (paper eq. 7)
    density_bias: float = -1.0  # sigma = softplus(raw + density_bias), OpenLRM's "bias -1"
    raw_sigma_scale: float = 1.0  # raw sigma multiplier before the activation (1.0 = OpenLRM)
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            accepts, wanted = _FIELD_KINDS[f.type]
            value = getattr(self, f.name)
            if not accepts(value):
                raise ValidationError(f"model config {f.name}: expected {wanted}, got {type(value).__name__} "
                                      f"{value!r}")
        positive = [
            "image_size", "patch_size", "encoder_dim", "encoder_layers", "encoder_heads", "camera_dim",
            "transformer_dim", "transformer_layers", "transformer_heads", "triplane_low_res", "triplane_dim",
            "triplane_upsample",
            "decoder_hidden", "decoder_layers", "samples_per_ray",
        ]
        for key in positive:
            value = getattr(self, key)
            if not isinstance(value, int) or isinstance(value, bool) or value <= 0:
                raise ValidationError(f"model config {key}: must be a positive integer, got {value!r}")
        if self.image_size % self.patch_size:
            raise ValidationError(
                f"model config image_size: {self.image_size} is not a multiple of patch_size {self.patch_size}"
            )
        for key, dim, heads in (
            ("encoder_heads", self.encoder_dim, self.encoder_heads),
            ("transformer_heads", self.transformer_dim, self.transformer_heads),
        ):
            if dim % heads:
                raise ValidationError(f"model config {key}: {heads} heads do not divide width {dim}")
        if self.decoder_layers < 2:
            raise ValidationError(f"model config decoder_layers: need at least 2, got {self.decoder_layers}")
        if self.samples_per_ray < 2:
            raise ValidationError(f"model config samples_per_ray: need at least 2, got {self.samples_per_ray}")
        if self.encoder_registers < 0 or self.encoder_pos_grid < 0:
            raise ValidationError("model config encoder_registers/encoder_pos_grid: must be >= 0")
        sigma = self.cross_attn_projection_sigma
        if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or not sigma >= 0 or sigma == float("inf"):
            raise ValidationError(f"model config cross_attn_projection_sigma: must be a finite number >= 0, got "
                                  f"{sigma!r}")
        if self.network_frame not in NETWORK_FRAMES:
            raise ValidationError(f"model config network_frame: expected one of {NETWORK_FRAMES}, got "
                                  f"{self.network_frame!r}")
        if not self.gamma > 0:
            raise ValidationError(f"model config gamma: must be > 0, got {self.gamma}")

    @property
    def triplane_high_res(self) -> int:
        """Resolution after the deconvolution upsampler (x2 in OpenLRM)."""
        return self.triplane_upsample * self.triplane_low_res

    @property
    def patch_grid(self) -> int:
        """Side of the patch-token grid of the encoder at ``image_size``."""
        return self.image_size // self.patch_size

    @property
    def stored_pos_grid(self) -> int:
        """Side of the grid the encoder's pos_embed is stored at (interpolated when it differs)."""
        return self.encoder_pos_grid or self.patch_grid

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (round-trips through :meth:`from_dict`)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ModelConfig:
        """Build from a dict, refusing unknown keys by name (a typo must not silently become a default)."""
        if not isinstance(data, dict):
            raise ValidationError(f"model config: expected a mapping, got {type(data).__name__}")
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(map(str, set(data) - known))
        if unknown:
            raise ValidationError(f"model config: unknown keys {unknown}")
        return cls(**data)

    def replace(self, **changes: Any) -> ModelConfig:
        """Copy with some knobs changed (validated again)."""
        return dataclasses.replace(self, **changes)


# DINOv2 backbones used by OpenLRM v1.1 (Meta's hub names): width, depth, heads, patch, registers.
DINOV2_BACKBONES: dict[str, dict[str, int]] = {
    "dinov2_vits14_reg": {"encoder_dim": 384, "encoder_layers": 12, "encoder_heads": 6},
    "dinov2_vitb14_reg": {"encoder_dim": 768, "encoder_layers": 12, "encoder_heads": 12},
    "dinov2_vitl14_reg": {"encoder_dim": 1024, "encoder_layers": 24, "encoder_heads": 16},
}

# OpenLRM v1.1 source resolution per transformer width (not in config.json; from the model card / infer configs).
OPENLRM_SOURCE_SIZE = {512: 224, 768: 336, 1024: 448}


def from_openlrm_config(cfg: dict[str, Any], *, name: str = "openlrm", image_size: int | None = None) -> ModelConfig:
    """Map an OpenLRM v1.1 ``config.json`` (the ``ModelLRM`` kwargs) to a :class:`ModelConfig`."""
    required = [
        "camera_embed_dim", "rendering_samples_per_ray", "transformer_dim", "transformer_layers",
        "transformer_heads", "triplane_low_res", "triplane_high_res", "triplane_dim", "encoder_type",
        "encoder_model_name", "encoder_feat_dim",
    ]
    missing = [k for k in required if k not in cfg]
    if missing:
        raise ValidationError(f"OpenLRM config.json: missing keys {missing}")
    if cfg["encoder_type"] != "dinov2":
        raise ValidationError(f"OpenLRM config.json encoder_type: only 'dinov2' (v1.1) is supported, got "
                              f"{cfg['encoder_type']!r}")
    backbone = DINOV2_BACKBONES.get(cfg["encoder_model_name"])
    if backbone is None:
        raise ValidationError(f"OpenLRM config.json encoder_model_name: unknown {cfg['encoder_model_name']!r}, "
                              f"known {sorted(DINOV2_BACKBONES)}")
    if backbone["encoder_dim"] != cfg["encoder_feat_dim"]:
        raise ValidationError(f"OpenLRM config.json encoder_feat_dim: {cfg['encoder_feat_dim']} does not match "
                              f"{cfg['encoder_model_name']} width {backbone['encoder_dim']}")
    if cfg["triplane_high_res"] != 2 * cfg["triplane_low_res"]:
        raise ValidationError("OpenLRM config.json triplane_high_res: must be 2 x triplane_low_res (x2 deconv)")
    size = image_size or OPENLRM_SOURCE_SIZE.get(int(cfg["transformer_dim"]), 224)
    return ModelConfig(
        name=name,
        image_size=size,
        patch_size=14,
        encoder_registers=4,
        encoder_pos_grid=37,  # DINOv2 stores pos_embed for 518 px = 37 x 37 patches
        encoder_layerscale_init=1e-5,
        camera_dim=int(cfg["camera_embed_dim"]),
        transformer_dim=int(cfg["transformer_dim"]),
        transformer_layers=int(cfg["transformer_layers"]),
        transformer_heads=int(cfg["transformer_heads"]),
        triplane_low_res=int(cfg["triplane_low_res"]),
        triplane_dim=int(cfg["triplane_dim"]),
        decoder_hidden=64,
        decoder_layers=4,
        samples_per_ray=int(cfg["rendering_samples_per_ray"]),
        **backbone,
    )


def openlrm_v11_config_json(size: str) -> dict[str, Any]:
    """The ``config.json`` content of the released ``openlrm-obj-<size>-1.1`` models (HF model pages)."""
    table = {
        "small": (12, 512, 8, 32, "dinov2_vits14_reg", 384, 96),
        "base": (12, 768, 12, 48, "dinov2_vitb14_reg", 768, 96),
        "large": (16, 1024, 16, 80, "dinov2_vitb14_reg", 768, 128),
    }
    if size not in table:
        raise ValidationError(f"OpenLRM size: expected one of {sorted(table)}, got {size!r}")
    layers, dim, heads, tri_dim, enc, enc_dim, samples = table[size]
    return {
        "camera_embed_dim": 1024,
        "rendering_samples_per_ray": samples,
        "transformer_dim": dim,
        "transformer_layers": layers,
        "transformer_heads": heads,
        "triplane_low_res": 32,
        "triplane_high_res": 64,
        "triplane_dim": tri_dim,
        "encoder_type": "dinov2",
        "encoder_model_name": enc,
        "encoder_feat_dim": enc_dim,
        "encoder_freeze": False,
    }


# tiny: 64 px input, patch 8 (64 tokens + CLS), 4+4 layers at width 128, 3x16x16 tokens -> 3x32x32x32 planes,
# 16+16 samples per ray; about 2 M parameters so that training on two CPU cores makes progress in minutes.
# raw_sigma_scale = gamma puts the decoder's raw output on the tactile scale (S ~ raw for raw > 0.05): trained
# from scratch, a plain softplus(raw - 1) / 100 would need raw ~ 60 for S = 0.6, hundreds of Adam steps away.
TINY = ModelConfig(
    name="tiny",
    image_size=64,
    patch_size=8,
    encoder_dim=128,
    encoder_layers=4,
    encoder_heads=4,
    camera_dim=128,
    transformer_dim=128,
    transformer_layers=4,
    transformer_heads=4,
    triplane_low_res=16,
    triplane_dim=32,
    decoder_hidden=32,
    decoder_layers=4,
    samples_per_ray=32,
    raw_sigma_scale=100.0,
)

PRESETS: dict[str, ModelConfig] = {
    "tiny": TINY,
    **{size: from_openlrm_config(openlrm_v11_config_json(size), name=size) for size in ("small", "base", "large")},
}


def get_config(spec: str | dict[str, Any] | ModelConfig) -> ModelConfig:
    """Resolve a preset name, a dict (optionally ``{"preset": name, ...overrides}``) or a config."""
    if isinstance(spec, ModelConfig):
        return spec
    if isinstance(spec, str):
        if spec not in PRESETS:
            raise ValidationError(f"model config: unknown preset {spec!r}, known {sorted(PRESETS)}")
        return PRESETS[spec]
    if isinstance(spec, dict):
        spec = dict(spec)
        preset = spec.pop("preset", None)
        if preset is None:
            return ModelConfig.from_dict(spec)
        base = get_config(str(preset))
        known = {f.name for f in dataclasses.fields(ModelConfig)}
        unknown = sorted(map(str, set(spec) - known))
        if unknown:
            raise ValidationError(f"model config: unknown keys {unknown}")
        return base.replace(**spec)
    raise ValidationError(f"model config: expected a preset name, dict or ModelConfig, got {type(spec).__name__}")
