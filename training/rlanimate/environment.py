"""The environment of Algorithm 1: forward kinematics on the canonical rig. An action (45
numbers in [0, 1]) is decoded to the 15 joints' rotations, and the environment answers with the
real description d' of the pose it reaches. Differentiable, batched, float32 by default."""

from __future__ import annotations

import torch

from . import quat
from .codec import ActionCodec
from .rig import Rig


class FKEnvironment:
    def __init__(self, rig: Rig, codec: ActionCodec, dtype: torch.dtype = torch.float32):
        self.codec = codec
        # Only the joints the description depends on (and their ancestors) need FK.
        needed = set(rig.description_joints) | set(rig.effector_joints)
        for j in list(needed):
            p = rig.parents[j]
            while p >= 0:
                needed.add(p)
                p = rig.parents[p]
        self.joints = sorted(needed)
        where = {j: k for k, j in enumerate(self.joints)}
        self.parents = [where[rig.parents[j]] if rig.parents[j] >= 0 else -1 for j in self.joints]
        self.offsets = rig.offsets[self.joints].to(dtype)
        self.neutral = rig.neutral[self.joints].to(dtype)
        action_at = {j: k for k, j in enumerate(codec.joints)}
        self.action_slots = [(where[j], action_at[j]) for j in self.joints if j in action_at]
        self.description_slots = [where[j] for j in rig.description_joints]
        self.effector_slots = [where[j] for j in rig.effector_joints]
        self.effector_axes = rig.effector_axes.to(dtype)
        self.neutral_action = codec.encode(rig.neutral[codec.joints]).to(dtype)
        self.neutral_description = self.describe(self.neutral_action[None])[0]

    def describe(self, action: torch.Tensor) -> torch.Tensor:
        """Actions [B, 45] -> real descriptions d' [B, 42]."""
        decoded = self.codec.decode(action)  # [B, 15, 4]
        local = [self.neutral[k].expand(action.shape[0], 4) for k in range(len(self.joints))]
        for slot, a in self.action_slots:
            local[slot] = decoded[:, a]
        rot: list[torch.Tensor] = []
        pos: list[torch.Tensor] = []
        for k, p in enumerate(self.parents):
            if p < 0:
                rot.append(local[k])
                pos.append(torch.zeros_like(local[k][:, :3]))
            else:
                rot.append(quat.mul(rot[p], local[k]))
                pos.append(pos[p] + quat.mul_vec(rot[p], self.offsets[k]))
        eff = [quat.mul_vec(rot[s], self.effector_axes[e]) for e, s in enumerate(self.effector_slots)]
        joints = [pos[s] for s in self.description_slots]
        return torch.cat(eff + joints, -1)
