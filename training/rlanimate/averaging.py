"""Polyak averaging of the weights over the updates: evaluation and export use the average, so
scores drift less from epoch to epoch than the last weights'."""

from __future__ import annotations

import copy

import torch
from torch import nn


class WeightAverage:
    def __init__(self, model: nn.Module, decay: float):
        self.decay = decay
        self.model = copy.deepcopy(model)
        self.updates = 0

    @torch.no_grad()
    def update(self, live: nn.Module) -> None:
        self.updates += 1
        # A shorter horizon over the first updates, so the average does not start at random weights.
        decay = min(self.decay, (1 + self.updates) / (10 + self.updates))
        for avg, new in zip(self.model.parameters(), live.parameters(), strict=True):
            avg.lerp_(new, 1.0 - decay)
