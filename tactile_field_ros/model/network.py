# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""TactileLRM: the LRM-family network whose density doubles as the tactile field (paper §III-B).

image -> ViT tokens; camera -> embedding; learned triplane tokens -> modulated transformer (cross-attention
to the image) -> x2 deconvolution -> triplanes; decoder -> raw sigma, rgb. The density is
sigma = softplus(raw + density_bias) (OpenLRM's activation); the tactile field is S = sigma / gamma (paper
eq. 7), and rendering uses gamma * S = sigma as density, so the photometric loss and the field loss act on
the same quantity. Module names equal OpenLRM v1.1's, so its ``model.safetensors`` loads key for key.
"""

from __future__ import annotations

from functools import partial

import torch
import torch.nn.functional as F
from torch import nn

from tactile_field_ros.model.camera import CameraEmbedder, pixel_rays
from tactile_field_ros.model.config import ModelConfig, get_config
from tactile_field_ros.model.kind_head import KindHead
from tactile_field_ros.model.pixel_features import PixelAlignedFeatures, PixelContext
from tactile_field_ros.model.projection_bias import cross_attention_bias
from tactile_field_ros.model.renderer import render_rays
from tactile_field_ros.model.transformer import TriplaneTransformer
from tactile_field_ros.model.triplane import Synthesizer, decode_points, raw_sigma_on_grid
from tactile_field_ros.model.vit import ImageEncoder


class TactileLRM(nn.Module):
    """Image (+ camera) -> triplanes -> tactile field / colour; see the module docstring."""

    def __init__(self, config: ModelConfig | str | dict) -> None:
        super().__init__()
        cfg = get_config(config)
        self.config = cfg
        self.encoder = ImageEncoder(image_size=cfg.image_size, patch=cfg.patch_size, dim=cfg.encoder_dim,
                                    layers=cfg.encoder_layers, heads=cfg.encoder_heads,
                                    registers=cfg.encoder_registers, pos_grid=cfg.stored_pos_grid,
                                    ls_init=cfg.encoder_layerscale_init)
        self.camera_embedder = CameraEmbedder(cfg.camera_dim)
        n_tokens = 3 * cfg.triplane_low_res ** 2
        self.pos_embed = nn.Parameter(torch.randn(1, n_tokens, cfg.transformer_dim) * cfg.transformer_dim ** -0.5)
        self.transformer = TriplaneTransformer(cfg.transformer_dim, cfg.transformer_layers, cfg.transformer_heads,
                                               cfg.encoder_dim, cfg.camera_dim)
        self.upsampler = nn.ConvTranspose2d(cfg.transformer_dim, cfg.triplane_dim, kernel_size=cfg.triplane_upsample,
                                            stride=cfg.triplane_upsample)
        self.synthesizer = Synthesizer(cfg.triplane_dim, cfg.decoder_hidden, cfg.decoder_layers)
        # pixel-aligned image features for the decoder (pixel_features.py); absent in OpenLRM presets
        self.pixel_features = PixelAlignedFeatures(cfg.encoder_dim, cfg.decoder_hidden) if cfg.pixel_features else None
        # the object's kind from the CLS token, conditioning the transformer (kind_head.py); absent in OpenLRM presets
        self.kind_head = KindHead(cfg.encoder_dim, cfg.camera_dim) if cfg.kind_head else None

    # --- image -> triplanes -------------------------------------------------------------------------------
    def encode_image(self, image: torch.Tensor) -> torch.Tensor:
        """(N, 3, H, W) in [0, 1] -> image tokens (N, 1 + P, E)."""
        return self.encoder(image)

    def kind_logits(self, image_tokens: torch.Tensor) -> torch.Tensor | None:
        """(N, len(KINDS)) logits of the object's kind read from the image (None for a model without a kind head)."""
        return None if self.kind_head is None else self.kind_head(image_tokens)

    def triplane_tokens(self, image_tokens: torch.Tensor, camera: torch.Tensor,
                        kind_logits: torch.Tensor | None = None) -> torch.Tensor:
        """Transformer over the learned tokens, conditioned on the image, the 16-d camera and the kind read.

        ``kind_logits`` are this image's own (``kind_logits``), passed when the caller has them already.
        """
        cond = self.camera_embedder(camera)
        if self.kind_head is not None:
            logits = self.kind_logits(image_tokens) if kind_logits is None else kind_logits
            cond = cond + self.kind_head.condition(logits).to(cond.dtype)
        x = self.pos_embed.expand(image_tokens.shape[0], -1, -1)
        bias = None
        sigma = self.config.cross_attn_projection_sigma
        if sigma > 0:  # the camera-projection prior (projection_bias.py); off for OpenLRM presets
            grid = round((image_tokens.shape[1] - 1) ** 0.5)
            if grid * grid != image_tokens.shape[1] - 1:
                raise ValueError(f"cross_attn_projection_sigma: {image_tokens.shape[1] - 1} patch tokens are not "
                                 "a square grid (register tokens must be dropped by the encoder)")
            bias = cross_attention_bias(camera.float(), self.config.triplane_low_res, grid, sigma)
        return self.transformer(x, image_tokens, cond, bias)

    def upsample(self, tokens: torch.Tensor) -> torch.Tensor:
        """(N, 3*h*w, D) plane-major tokens -> planes (N, 3, C, u*h, u*w), u = ``triplane_upsample`` (2)."""
        n, _, d = tokens.shape
        r = self.config.triplane_low_res
        x = tokens.reshape(n, 3, r, r, d).permute(0, 1, 4, 2, 3).reshape(n * 3, d, r, r)
        x = self.upsampler(x)
        return x.reshape(n, 3, *x.shape[1:])

    def forward_planes(self, image: torch.Tensor, camera: torch.Tensor) -> torch.Tensor:
        """Image (N, 3, H, W) and normalized 16-d camera (N, 16) -> triplanes (N, 3, C, u*r, u*r)."""
        return self.upsample(self.triplane_tokens(self.encode_image(image), camera))

    def pixel_context(self, image: torch.Tensor, image_tokens: torch.Tensor, camera: torch.Tensor
                      ) -> PixelContext | None:
        """What the decoder reads from the source image per point (None for a model without pixel features)."""
        if self.pixel_features is None:
            return None
        return self.pixel_features.context(image, image_tokens, camera)

    def _reads_pixels(self, pixels: PixelContext | None) -> bool:
        """Whether this query adds pixel features; a mismatch is a caller's bug, raised rather than ignored.

        A model with pixel features queried without them would silently decode another field.
        """
        if self.pixel_features is None:
            if pixels is not None:
                raise ValueError("pixels given to a model without pixel_features")
            return False
        if pixels is None:
            raise ValueError("this model reads pixel-aligned features: pass pixels=model.pixel_context(...)")
        return True

    def _pixel_hidden(self, pixels: PixelContext | None, points: torch.Tensor) -> torch.Tensor | None:
        return self.pixel_features(pixels, points) if self._reads_pixels(pixels) else None

    # --- triplanes -> field / colour ----------------------------------------------------------------------
    def _activate(self, raw: torch.Tensor) -> torch.Tensor:
        return F.softplus(raw * self.config.raw_sigma_scale + self.config.density_bias)

    def density_and_color(self, planes: torch.Tensor, points: torch.Tensor, pixels: PixelContext | None = None
                          ) -> tuple[torch.Tensor, torch.Tensor]:
        """Density sigma (N, M) = gamma * S and rgb (N, M, 3) at points (N, M, 3) of the network frame."""
        raw, rgb = decode_points(self.synthesizer.decoder, planes, points,
                                 extra_hidden=self._pixel_hidden(pixels, points))
        return self._activate(raw), rgb

    def tactile_field(self, planes: torch.Tensor, points: torch.Tensor, pixels: PixelContext | None = None
                      ) -> torch.Tensor:
        """Predicted tactile field S(x) = sigma(x) / gamma (paper eq. 7) at points (N, M, 3); 0 outside the box."""
        raw, _ = decode_points(self.synthesizer.decoder, planes, points, sigma_only=True,
                               extra_hidden=self._pixel_hidden(pixels, points))
        field = self._activate(raw) / self.config.gamma
        inside = (points.abs() <= 1.0).all(-1)
        return torch.where(inside, field, torch.zeros_like(field))

    def tactile_field_grid(self, planes: torch.Tensor, shape: tuple[int, int, int],
                           pixels: PixelContext | None = None) -> torch.Tensor:
        """S on the (D, H, W) voxel-centre grid of the network frame, for planes[0], exactly.

        The triplane part is evaluated separably; a model's pixel part is read per voxel.
        """
        extra = None
        if self._reads_pixels(pixels):
            extra = partial(self.pixel_features, PixelContext(pixels.maps[:1], pixels.camera[:1]))
        raw = raw_sigma_on_grid(self.synthesizer.decoder, planes[:1], shape, extra_hidden=extra)
        return self._activate(raw) / self.config.gamma

    def render(self, planes: torch.Tensor, c2w: torch.Tensor, intrinsics: torch.Tensor, resolution: int,
               top: int = 0, left: int = 0, size: int | None = None, bg_color: torch.Tensor | None = None,
               deterministic: bool = False, pixels: PixelContext | None = None) -> dict[str, torch.Tensor]:
        """Render a size x size crop of a view imagined at ``resolution`` px: rgb (N, 3, size, size), opacity.

        ``c2w`` (N, 4, 4) are OpenCV camera-to-network-frame poses, ``intrinsics`` (N, 3, 3) normalized;
        ``pixels`` is the source image's context for a model with ``pixel_features`` (``pixel_context``).
        """
        size = resolution if size is None else size
        o, d = pixel_rays(c2w.to(planes.dtype), intrinsics.to(planes.dtype), resolution, top, left, size)
        if bg_color is None:
            bg_color = torch.ones(planes.shape[0], 3, device=planes.device, dtype=planes.dtype)
        out = render_rays(lambda p: self.density_and_color(planes, p, pixels), o, d, self.config.samples_per_ray,
                          bg_color, deterministic=deterministic)
        n = planes.shape[0]
        return {"rgb": out["rgb"].reshape(n, size, size, 3).permute(0, 3, 1, 2),
                "opacity": out["opacity"].reshape(n, size, size)}

    def forward(self, image: torch.Tensor, camera: torch.Tensor, points: torch.Tensor | None = None,
                ray_origins: torch.Tensor | None = None, ray_dirs: torch.Tensor | None = None,
                bg_color: torch.Tensor | None = None, deterministic: bool = False,
                kind_images: torch.Tensor | None = None) -> dict[str, torch.Tensor]:
        """One call for training (so DDP sees a single forward): planes, field at points, rendered rays.

        ``points`` (N, M, 3) network-frame query points -> ``field`` (N, M) = S; ``ray_origins``/``ray_dirs``
        (N, R, 3) -> ``rgb`` (N, R, 3) and ``opacity`` (N, R); a model with a kind head also returns its
        ``kind_logits`` (N, len(KINDS)), and for ``kind_images`` (K, 3, H, W), more images read for the kind
        loss only, their ``extra_kind_logits`` (K, len(KINDS)).
        """
        if kind_images is not None and self.kind_head is None:
            raise ValueError("kind_images given to a model without a kind head")
        if self.trunk_frozen():  # paper's fine-tuning: no graph (and no memory) for the frozen trunk
            with torch.no_grad():
                image_tokens = self.encode_image(image)
                kind_logits = self.kind_logits(image_tokens)
                tokens = self.triplane_tokens(image_tokens, camera, kind_logits)
        else:
            image_tokens = self.encode_image(image)
            kind_logits = self.kind_logits(image_tokens)
            tokens = self.triplane_tokens(image_tokens, camera, kind_logits)
        planes = self.upsample(tokens)
        pixels = self.pixel_context(image, image_tokens, camera)
        out: dict[str, torch.Tensor] = {"planes": planes}
        if kind_logits is not None:
            out["kind_logits"] = kind_logits
        if kind_images is not None:
            out["extra_kind_logits"] = self.kind_logits(self.encode_image(kind_images))
        if points is not None:
            out["field"] = self.tactile_field(planes, points, pixels)
        if ray_origins is not None and ray_dirs is not None:
            if bg_color is None:
                bg_color = torch.ones(planes.shape[0], 3, device=planes.device, dtype=planes.dtype)
            out.update(render_rays(lambda p: self.density_and_color(planes, p, pixels), ray_origins.to(planes.dtype),
                                   ray_dirs.to(planes.dtype), self.config.samples_per_ray, bg_color,
                                   deterministic=deterministic))
        return out

    def trunk_frozen(self) -> bool:
        """True when encoder, camera embedding, triplane tokens, transformer and kind head have requires_grad False."""
        trunk = [self.encoder, self.camera_embedder, self.transformer]
        if self.kind_head is not None:  # it conditions the transformer: trainable, it needs the trunk's graph
            trunk.append(self.kind_head)
        return not self.pos_embed.requires_grad and not any(p.requires_grad for m in trunk for p in m.parameters())

    def num_parameters(self) -> int:
        """Parameter count (works on the meta device too)."""
        return sum(p.numel() for p in self.parameters())
