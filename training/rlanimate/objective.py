"""The 6-dim objective o = [type, arm, a1, a2, a3, t/N] (the paper's Table 1)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import torch

from .fk import fk
from .rig import Rig

Arm = Literal["left", "right"]


def shoulder_rest_position(rig: Rig, arm: Arm) -> torch.Tensor:
    """Where the pointing arm's shoulder joint sits in the neutral pose (root frame)."""
    return fk(rig.neutral, rig.offsets, rig.parents).positions[rig.pointing_arm[arm]]


def _check_arm(arm: str) -> None:
    if arm not in ("left", "right"):
        raise ValueError(f"arm must be 'left' or 'right', not {arm!r}")


def _check_frames(frames: int) -> None:
    if not isinstance(frames, int) or frames < 1:
        raise ValueError(f"frames must be a positive integer, not {frames!r}")


def point_direction(rig: Rig, target: Sequence[float], arm: Arm) -> torch.Tensor:
    """Unit vector from the pointing shoulder's rest position to the target (root frame)."""
    _check_arm(arm)
    t = torch.as_tensor(target, dtype=torch.float64)
    if t.shape != (3,) or not torch.isfinite(t).all():
        raise ValueError(f"target must be three finite numbers, not {list(target)!r}")
    d = t - shoulder_rest_position(rig, arm)
    n = float(d.norm())
    if n < 1e-3:
        raise ValueError("target is at the shoulder: no direction to point in")
    return d / n


def progress(frames: int) -> torch.Tensor:
    """t/N for t = 1..N."""
    _check_frames(frames)
    return torch.arange(1, frames + 1, dtype=torch.float64) / frames


def point_objective(rig: Rig, target: Sequence[float], arm: Arm, frames: int) -> torch.Tensor:
    direction = point_direction(rig, target, arm)
    return _objective(rig, "point", arm, direction, frames)


def wave_objective(rig: Rig, exaggeration: float, arm: Arm, frames: int) -> torch.Tensor:
    _check_arm(arm)
    if (
        not (isinstance(exaggeration, (int, float)) and math.isfinite(exaggeration))
        or not 0.0 <= exaggeration <= 1.0
    ):
        raise ValueError(f"exaggeration must be a number in [0, 1], not {exaggeration!r}")
    attrs = torch.full((3,), float(exaggeration), dtype=torch.float64)
    return _objective(rig, "wave", arm, attrs, frames)


def _objective(rig: Rig, kind: str, arm: Arm, attrs: torch.Tensor, frames: int) -> torch.Tensor:
    t = progress(frames)
    head = torch.tensor([rig.type_code[kind], rig.arm_code[arm]], dtype=torch.float64)
    return torch.cat((head.expand(frames, 2), attrs.expand(frames, 3), t[:, None]), dim=-1)


# The cues beside the objective (docs/contract.md, "Condition"): how near a pointing target is,
# which the paper's unit vector drops, and how fast the gesture runs, which the step size of t/N
# tells only from the second step on.
NEAR_M = 0.5  # nearness = NEAR_M / distance from the shoulder's rest position
MAX_NEARNESS = 2.0  # targets nearer than 0.25 m read as 0.25 m
TEMPO_FRAMES = 90  # tempo = ln(N / TEMPO_FRAMES)


def nearness(rig: Rig, target: Sequence[float], arm: Arm) -> float:
    t = torch.as_tensor(target, dtype=torch.float64)
    distance = float((t - shoulder_rest_position(rig, arm)).norm())
    return min(MAX_NEARNESS, NEAR_M / max(distance, 1e-9))


def tempo(frames: int) -> float:
    _check_frames(frames)
    return math.log(frames / TEMPO_FRAMES)


def point_cues(rig: Rig, target: Sequence[float], arm: Arm, frames: int) -> torch.Tensor:
    point_direction(rig, target, arm)  # the same checks as the objective
    return torch.tensor([nearness(rig, target, arm), tempo(frames)], dtype=torch.float64)


def wave_cues(frames: int) -> torch.Tensor:
    return torch.tensor([0.0, tempo(frames)], dtype=torch.float64)
