"""Forward kinematics over a parents array (the root sits at the origin)."""

from __future__ import annotations

from typing import NamedTuple

import torch

from . import quat


class Pose(NamedTuple):
    rotations: torch.Tensor  # [..., J, 4] global rotations
    positions: torch.Tensor  # [..., J, 3] global positions in the root frame


def fk(local_rotations: torch.Tensor, offsets: torch.Tensor, parents: list[int]) -> Pose:
    """Global rotations and positions from local rotations [..., J, 4] and T-pose offsets [J, 3].

    Offsets are in world axes of the normalised (identity-rest) rig, so a joint's position is
    its parent's position plus the parent's global rotation applied to the offset.
    """
    offsets = offsets.to(local_rotations.dtype)
    rotations: list[torch.Tensor] = []
    positions: list[torch.Tensor] = []
    for j, p in enumerate(parents):
        local = local_rotations[..., j, :]
        if p < 0:
            rotations.append(local)
            positions.append(torch.zeros_like(local[..., :3]))
        else:
            rotations.append(quat.mul(rotations[p], local))
            positions.append(positions[p] + quat.mul_vec(rotations[p], offsets[j]))
    return Pose(torch.stack(rotations, dim=-2), torch.stack(positions, dim=-2))
