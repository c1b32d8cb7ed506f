"""The action codec: 45 numbers in [0, 1] to and from local rotations of the 15 action joints.

Each action joint's local rotation is q = neutral * exp(v), v the scaled axis-angle (log map)
of its delta from the neutral rotation, in the joint's neutral frame. Each component of v maps
linearly from its range [lo, hi] onto [0, 1], the support of the Beta distribution.

The log map is one-to-one only for |v| < pi: encode(decode(a)) == a holds wherever the decoded
delta is shorter than pi, which covers every pose in the training data (a joint never turns
half a revolution from neutral). `check_ranges` keeps every component inside (-pi, pi); corners
of a joint's box may reach past pi, where decode still gives a valid rotation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from . import quat
from .rig import Rig

MAX_COMPONENT = math.pi - 1e-3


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
    """Raise ValueError when a range is not finite, empty, or reaches past (-pi, pi)."""
    r = ranges.reshape(-1, 3, 2)
    if not torch.isfinite(r).all():
        raise ValueError("action ranges must be finite numbers")
    if (r[..., 1] <= r[..., 0]).any():
        bad = int((r[..., 1] <= r[..., 0]).any(-1).nonzero()[0])
        raise ValueError(f"action range of joint {bad} has hi <= lo")
    if (r.abs() > MAX_COMPONENT).any():
        bad = int((r.abs() > MAX_COMPONENT).flatten(1).any(-1).nonzero()[0])
        raise ValueError(f"action ranges of joint {bad} reach past pi, outside the log map's domain")


def default_codec(rig: Rig) -> ActionCodec:
    check_ranges(rig.default_ranges)
    return ActionCodec(rig.action_joints, rig.neutral[rig.action_joints], rig.default_ranges)


def pose_from_action(action: torch.Tensor, rig: Rig, codec: ActionCodec) -> torch.Tensor:
    """Full local pose [..., J, 4]: decoded action joints, neutral rotation everywhere else."""
    batch = action.shape[:-1]
    pose = rig.neutral.to(action.dtype).expand(*batch, -1, -1).clone()
    pose[..., codec.joints, :] = codec.decode(action)
    return pose


def log_deltas(rotations: torch.Tensor, neutral: torch.Tensor) -> torch.Tensor:
    """Log-map deltas [..., K * 3] of action-joint rotations [..., K, 4] from their neutral."""
    v = quat.log(quat.mul(quat.inv(neutral.to(rotations.dtype)), rotations))
    return v.reshape(*rotations.shape[:-2], -1)


def measure_ranges(deltas: torch.Tensor, margin: float = 0.1, min_width: float = 0.2) -> torch.Tensor:
    """Per-component ranges [K * 3, 2] covering the deltas [N, K * 3] measured on training data,
    widened by `margin` of their span (plus 0.02 rad) on each side and to at least `min_width`,
    and kept inside (-pi, pi)."""
    lo = deltas.amin(0)
    hi = deltas.amax(0)
    pad = margin * (hi - lo) + 0.02
    lo, hi = lo - pad, hi + pad
    short = (hi - lo) < min_width
    centre = 0.5 * (lo + hi)
    lo = torch.where(short, centre - min_width / 2, lo).clamp(min=-MAX_COMPONENT)
    hi = torch.where(short, centre + min_width / 2, hi).clamp(max=MAX_COMPONENT)
    return torch.stack((lo, hi), -1)


def fitted_codec(rig: Rig, rotations: torch.Tensor) -> ActionCodec:
    """A codec whose ranges fit action-joint rotations [N, K, 4] gathered from training clips."""
    neutral = rig.neutral[rig.action_joints]
    ranges = measure_ranges(log_deltas(rotations, neutral))
    check_ranges(ranges)
    return ActionCodec(rig.action_joints, neutral, ranges)
