"""The action codec: 45 numbers in [0, 1] to and from local rotations of the 15 action joints.

Each action joint's local rotation is q = neutral * exp(v), v the scaled axis-angle (log map)
of its delta from the neutral rotation, in the joint's neutral frame. Each component of v maps
linearly from its range [lo, hi] onto [0, 1], the support of the Beta distribution.

The log map is one-to-one only for |v| < pi, so `check_ranges` requires every corner of the
range box to stay below pi in norm; then encode(decode(a)) == a for every a in [0, 1]^45.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from . import quat
from .rig import Rig

MAX_CORNER_NORM = math.pi - 1e-3


@dataclass(frozen=True)
class ActionCodec:
    joints: list[int]  # rig indices of the action joints
    neutral: torch.Tensor  # [K, 4]
    ranges: torch.Tensor  # [K * 3, 2]

    @property
    def size(self) -> int:
        return 3 * len(self.joints)

    def decode(self, action: torch.Tensor) -> torch.Tensor:
        """[..., 3K] in [0, 1] -> local rotations [..., K, 4] of the action joints."""
        lo, hi = self._bounds(action)
        v = (lo + action * (hi - lo)).reshape(*action.shape[:-1], -1, 3)
        return quat.mul(self.neutral.to(action.dtype), quat.exp(v))

    def encode(self, rotations: torch.Tensor) -> torch.Tensor:
        """Local rotations [..., K, 4] of the action joints -> [..., 3K] (not clamped)."""
        delta = quat.mul(quat.inv(self.neutral.to(rotations.dtype)), rotations)
        v = quat.log(delta).reshape(*rotations.shape[:-2], -1)
        lo, hi = self._bounds(v)
        return (v - lo) / (hi - lo)

    def _bounds(self, like: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        r = self.ranges.to(like.dtype)
        return r[:, 0], r[:, 1]


def check_ranges(ranges: torch.Tensor) -> None:
    """Raise ValueError when a range is empty or its box reaches past the log map's domain."""
    r = ranges.reshape(-1, 3, 2)
    if not torch.isfinite(r).all():
        raise ValueError("action ranges must be finite numbers")
    if (r[..., 1] <= r[..., 0]).any():
        bad = int((r[..., 1] <= r[..., 0]).any(-1).nonzero()[0])
        raise ValueError(f"action range of joint {bad} has hi <= lo")
    corner = r.abs().amax(-1).norm(dim=-1)
    if (corner > MAX_CORNER_NORM).any():
        bad = int((corner > MAX_CORNER_NORM).nonzero()[0])
        raise ValueError(
            f"action ranges of joint {bad} reach {float(corner[bad]):.3f} rad; "
            f"the log map needs every corner below pi"
        )


def default_codec(rig: Rig) -> ActionCodec:
    check_ranges(rig.default_ranges)
    return ActionCodec(rig.action_joints, rig.neutral[rig.action_joints], rig.default_ranges)


def pose_from_action(action: torch.Tensor, rig: Rig, codec: ActionCodec) -> torch.Tensor:
    """Full local pose [..., J, 4]: decoded action joints, neutral rotation everywhere else."""
    batch = action.shape[:-1]
    pose = rig.neutral.to(action.dtype).expand(*batch, -1, -1).clone()
    pose[..., codec.joints, :] = codec.decode(action)
    return pose
