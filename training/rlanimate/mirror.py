"""Left-right mirroring through the X = 0 plane, valid because the canonical rig is symmetric
(rig_build.py builds each side from the other with x negated). The same map as rig/pose.ts's
mirrorPose; both are checked against tests/fixtures/mirror.json.

Training uses it to double its episodes: a pointing or waving episode with one arm, mirrored, is
an episode with the other arm (see train.py).
"""

from __future__ import annotations

import torch

from .clips import Clip
from .rig import Rig


def mirror_map(names: list[str]) -> list[int]:
    """Index of each name's mirror image (Left <-> Right, left <-> right), itself for the rest."""
    index = {n: i for i, n in enumerate(names)}

    def image(name: str) -> str:
        for a, b in (("Left", "Right"), ("Right", "Left"), ("left", "right"), ("right", "left")):
            if name.startswith(a):
                return b + name[len(a) :]
        return name

    try:
        return [index[image(n)] for n in names]
    except KeyError as e:
        raise ValueError(f"{e.args[0]!r} has no mirror image among {names}") from None


def mirror_rotations(rotations: torch.Tensor, joint_map: list[int]) -> torch.Tensor:
    """Local rotations [..., J, 4] (w, x, y, z): joints swap sides, each becomes (w, x, -y, -z)."""
    out = rotations[..., joint_map, :].clone()
    out[..., 2:] = -out[..., 2:]
    return out


def mirror_vectors(vectors: torch.Tensor, slot_map: list[int]) -> torch.Tensor:
    """Vectors [..., S * 3] in slots that swap sides by `slot_map`, x negated."""
    v = vectors.reshape(*vectors.shape[:-1], -1, 3)[..., slot_map, :].clone()
    v[..., 0] = -v[..., 0]
    return v.reshape(vectors.shape)


class Mirror:
    """Mirrors poses, actions and descriptions of one rig."""

    def __init__(self, rig: Rig):
        self.joint_map = mirror_map(rig.joints)
        action_names = [rig.joints[j] for j in rig.action_joints]
        self.action_map = mirror_map(action_names)
        # Description slots: four effectors, then the ten joints.
        slot_names = [rig.joints[j] for j in rig.effector_joints] + [
            rig.joints[j] for j in rig.description_joints
        ]
        effectors = len(rig.effector_joints)
        effector_map = mirror_map(slot_names[:effectors])
        joint_map = [effectors + k for k in mirror_map(slot_names[effectors:])]
        self.description_map = effector_map + joint_map

    def rotations(self, rotations: torch.Tensor) -> torch.Tensor:
        """A whole pose [..., J, 4]."""
        return mirror_rotations(rotations, self.joint_map)

    def action_rotations(self, rotations: torch.Tensor) -> torch.Tensor:
        """The action joints' rotations [..., K, 4]."""
        return mirror_rotations(rotations, self.action_map)

    def description(self, description: torch.Tensor) -> torch.Tensor:
        """Descriptions [..., 42]: effector directions and joint positions, sides swapped."""
        return mirror_vectors(description, self.description_map)

    def clip(self, clip: Clip) -> Clip:
        label = dict(clip.label)
        label["arm"] = "right" if clip.label["arm"] == "left" else "left"
        if clip.type == "point":
            x, y, z = clip.label["target"]
            label["target"] = [-x, y, z]
        return Clip(clip.name + "-mirror", label, self.rotations(clip.rotations), dict(clip.provenance))
