"""The 42-dim description d of a pose (the paper's Table 2; docs/contract.md, "Encodings")."""

from __future__ import annotations

import torch

from . import quat
from .fk import Pose, fk
from .rig import Rig


def description(pose: Pose, rig: Rig) -> torch.Tensor:
    """[..., 42]: effector unit vectors (eyes, index fingers; 12), then joint positions (30)."""
    rot = pose.rotations[..., rig.effector_joints, :]
    effectors = quat.mul_vec(rot, rig.effector_axes.to(rot.dtype).expand(*rot.shape[:-1], 3))
    joints = pose.positions[..., rig.description_joints, :]
    return torch.cat((effectors.flatten(-2), joints.flatten(-2)), dim=-1)


def description_from_local(local_rotations: torch.Tensor, rig: Rig) -> torch.Tensor:
    return description(fk(local_rotations, rig.offsets, rig.parents), rig)


def joint_positions(desc: torch.Tensor) -> torch.Tensor:
    """The 10 joint positions [..., 10, 3] inside a description."""
    return desc[..., 12:].reshape(*desc.shape[:-1], 10, 3)
