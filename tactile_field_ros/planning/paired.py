# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Paired success of two methods over the same planning trials, and whether their difference is chance.

Every method plans the same problems (start, goal and planner seed come from the trial index), so two
success rates are two views of paired trials. Only the trials where exactly one method succeeds tell the
methods apart; under "no difference" each of those is a fair coin (McNemar's exact test). Table II cells of
20-60 trials differ by a few trials, and this says whether such a gap is evidence or noise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

from scipy.stats import binomtest

from tactile_field_ros.planning.trials import TrialResult

__all__ = ["PairedSuccess", "paired_success"]


@dataclass(frozen=True)
class PairedSuccess:
    """Counts of paired trials by which of the two methods succeeded, and the exact two-sided p-value."""

    both: int
    only_method: int
    only_reference: int
    neither: int
    p_value: float

    @property
    def trials(self) -> int:
        """Every paired trial, whoever succeeded."""
        return self.both + self.only_method + self.only_reference + self.neither

    def as_dict(self) -> dict[str, float | int]:
        """The counts, the p-value and the trial count, as table2.json keeps them."""
        return {**asdict(self), "trials": self.trials}


def paired_success(method: Sequence[TrialResult], reference: Sequence[TrialResult]) -> PairedSuccess:
    """Pair trials by problem; raises ValueError when the two lists are not the same problems in order.

    Unpaired lists are a caller's mistake (another seed, trial count or kind), not a result to report.
    """
    if len(method) != len(reference):
        raise ValueError(f"paired trials: {len(method)} against {len(reference)} trials")
    for a, b in zip(method, reference):
        if (a.trial, a.start, a.goal) != (b.trial, b.start, b.goal):
            raise ValueError(f"paired trials: trial {a.trial} {a.start}->{a.goal} against "
                             f"trial {b.trial} {b.start}->{b.goal}")
    both = sum(a.success and b.success for a, b in zip(method, reference))
    only_method = sum(a.success and not b.success for a, b in zip(method, reference))
    only_reference = sum(b.success and not a.success for a, b in zip(method, reference))
    discordant = only_method + only_reference
    p_value = binomtest(only_method, discordant, 0.5).pvalue if discordant else 1.0
    return PairedSuccess(both, only_method, only_reference, len(method) - both - only_method - only_reference,
                         float(p_value))
