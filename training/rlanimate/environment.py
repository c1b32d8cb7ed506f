"""The environment of Algorithm 1: forward kinematics on the canonical rig. An action (45
numbers in [0, 1]) is decoded to the 15 joints' rotations, and the environment answers with the
real description d' of the pose it reaches, and with the visible index fingers (base to tip)
once the hand shape the runtime shows is applied. Differentiable, batched, float32 by default.

FK runs over the rig cut down to the joints these need (Rig.subset), with the package's own
fk() and description()."""

from __future__ import annotations

import torch
import torch.nn.functional as F

from .codec import ActionCodec
from .description import description
from .fk import fk
from .rig import Rig

SIDES = ("Left", "Right")


class FKEnvironment:
    def __init__(self, rig: Rig, codec: ActionCodec, dtype: torch.dtype = torch.float32):
        self.codec = codec
        tips = [rig.index(f"{side}HandIndex4") for side in SIDES]
        head = [rig.index("Head"), rig.index("HeadTop_End")]
        self.rig, joints = rig.subset(rig.description_joints + rig.effector_joints + tips + head)
        at = {j: k for k, j in enumerate(joints)}
        self.head_slots = [at[j] for j in head]
        self.limb_slots = {
            part: [at[rig.index(f"{side}{joint}")] for side in SIDES]
            for part, joint in (("elbow", "ForeArm"), ("wrist", "Hand"), ("collar", "Shoulder"))
        }
        self.action_slots = [at[j] for j in codec.joints]
        self.base_slots = [at[rig.index(f"{side}HandIndex1")] for side in SIDES]
        self.tip_slots = [at[j] for j in tips]
        # The finger joints between base and tip, whose hand-shape rotations bend the finger.
        self.finger_joints = [[rig.index(f"{side}HandIndex{k}") for k in (2, 3)] for side in SIDES]
        self.finger_slots = [at[j] for side in self.finger_joints for j in side]
        self.offsets = self.rig.offsets.to(dtype)
        self.neutral = self.rig.neutral.to(dtype)
        self.neutral_action = codec.encode(rig.neutral[codec.joints]).to(dtype)
        self.neutral_description = self.describe(self.neutral_action[None])[0]

    def local(self, action: torch.Tensor, fingers: torch.Tensor | None = None) -> torch.Tensor:
        """Local rotations [B, J', 4] of the cut-down rig: the decoded action, the finger
        rotations [B, 4, 4] (left Index2, Index3, right Index2, Index3) where given, neutral
        elsewhere."""
        local = self.neutral.expand(action.shape[0], -1, -1).clone()
        local[:, self.action_slots] = self.codec.decode(action).to(local.dtype)
        if fingers is not None:
            local[:, self.finger_slots] = fingers.to(local.dtype)
        return local

    def describe(self, action: torch.Tensor) -> torch.Tensor:
        """Actions [B, 45] -> real descriptions d' [B, 42]."""
        return description(fk(self.local(action), self.offsets, self.rig.parents), self.rig)

    def joints_and_fingers(
        self, action: torch.Tensor, fingers: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """In one FK pass: the metric joints' positions [B, 10, 3] (the description's last 30
        numbers) and the visible fingers [B, 2, 3]."""
        pose = fk(self.local(action, fingers), self.offsets, self.rig.parents)
        p = pose.positions
        joints = p[:, self.rig.description_joints]
        return joints, F.normalize(p[:, self.tip_slots] - p[:, self.base_slots], dim=-1)

    def body(
        self, action: torch.Tensor, fingers: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, dict[str, torch.Tensor]]:
        """In one FK pass: the metric joints [B, 10, 3], the visible fingers [B, 2, 3], and the
        points body.py's capsules are made of (elbows, wrists, index bases, fingertips [B, 2, 3];
        hips, neck, head, head top [B, 3])."""
        p = fk(self.local(action, fingers), self.offsets, self.rig.parents).positions
        base, tip = p[:, self.base_slots], p[:, self.tip_slots]
        collars = p[:, self.limb_slots["collar"]]
        points = {
            "elbow": p[:, self.limb_slots["elbow"]],
            "wrist": p[:, self.limb_slots["wrist"]],
            "base": base,
            "tip": tip,
            "hips": torch.zeros_like(collars[:, 0]),
            "neck": collars.mean(1),
            "head": p[:, self.head_slots[0]],
            "head_top": p[:, self.head_slots[1]],
        }
        return p[:, self.rig.description_joints], F.normalize(tip - base, dim=-1), points

    def fingertips(self, action: torch.Tensor, fingers: torch.Tensor | None = None) -> torch.Tensor:
        """The index fingertips' positions [B, 2, 3] (left, right)."""
        return fk(self.local(action, fingers), self.offsets, self.rig.parents).positions[:, self.tip_slots]

    def fingers(self, action: torch.Tensor, fingers: torch.Tensor | None = None) -> torch.Tensor:
        """The visible index fingers [B, 2, 3] (left, right): unit vectors from base to tip."""
        pose = fk(self.local(action, fingers), self.offsets, self.rig.parents)
        return F.normalize(pose.positions[:, self.tip_slots] - pose.positions[:, self.base_slots], dim=-1)
