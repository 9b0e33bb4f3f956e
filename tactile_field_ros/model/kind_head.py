# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The object's kind (plant / light / heavy) read from the image's CLS token, and fed to the transformer.

A part's level follows from what the part is *within an object of a kind*: a reader of colour and place told
the kind ranks held-out parts far better than one not told it (weights/EVALUATION.md, "What the images show
of a part's level"), and a field-only loss does not teach an encoder trained from scratch the kind of a
design it has not seen. So the network gets the kind as its own supervised output (cross-entropy on the
dataset's kind labels) and every triplane token is conditioned on the kind it read: the softmax of the
logits, embedded, is added to the camera embedding that modulates each transformer block. The
conditioning uses the network's own reading, never the label, so inference needs nothing but the image.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from tactile_field_ros.kinds import KINDS

#: the class of a sample whose kind is not one of KINDS (or unknown): left out of the kind loss
UNKNOWN_KIND = -1


def kind_index(kind: object) -> int:
    """The class index of a dataset's kind name; ``UNKNOWN_KIND`` for any other value."""
    return KINDS.index(kind) if isinstance(kind, str) and kind in KINDS else UNKNOWN_KIND


class KindHead(nn.Module):
    """CLS token -> kind logits; kind probabilities -> a conditioning vector of the camera embedding's width."""

    def __init__(self, token_dim: int, condition_dim: int) -> None:
        super().__init__()
        self.classifier = nn.Linear(token_dim, len(KINDS))
        # zero at init: a fresh kind head leaves the transformer's conditioning as it was
        self.embed = nn.Linear(len(KINDS), condition_dim, bias=False)
        nn.init.zeros_(self.embed.weight)

    def forward(self, image_tokens: torch.Tensor) -> torch.Tensor:
        """(N, 1 + P, E) image tokens -> (N, len(KINDS)) kind logits, from the CLS token."""
        return self.classifier(image_tokens[:, 0])

    def condition(self, logits: torch.Tensor) -> torch.Tensor:
        """(N, len(KINDS)) logits -> (N, condition_dim): the embedded kind probabilities."""
        return self.embed(logits.softmax(-1).to(self.embed.weight.dtype))


def kind_loss(logits: torch.Tensor, labels: torch.Tensor) -> torch.Tensor:
    """Cross-entropy of the kind logits over the samples whose kind is known; 0 when none is.

    A real capture's kind may be unlabelled (``UNKNOWN_KIND``): it still trains the field, not the kind.
    """
    known = labels != UNKNOWN_KIND
    if not bool(known.any()):
        return logits.sum() * 0.0  # keeps the graph (DDP needs every parameter used)
    return F.cross_entropy(logits[known].float(), labels[known].long())
