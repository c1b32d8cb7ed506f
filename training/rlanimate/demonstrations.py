"""The clips as Algorithm 1 imitates them, and the augmentations training draws from them.

A demonstration is one clip turned into what an episode needs: the objective sequence o_t it
portrays with its condition (style, start pose, cues) and the motion m_t, with the reference's
joint positions and visible fingers for L3's pose terms.

Augmentations work on a clip's rotations, so every derived tensor comes from the same code:
- `restarted`: the clip begun (and ended) from another stance: the difference between the two
  first frames is applied in full at rest and faded out as the hand travels towards the gesture
  (the clip's own timing, style and apex stay);
- `resampled`: the clip at another length (per-joint slerp between neighbouring frames), so the
  duration the user picks (0.4x to 1.5x) is one the agent has seen;
- mirroring (mirror.py), for the other arm.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F

from . import quat
from .clips import Clip, clip_cues, clip_fingertips, clip_objective, clip_positions
from .codec import ActionCodec
from .environment import FKEnvironment
from .hand_shapes import finger_rotations, shape_weight
from .rig import Rig

# The hand has left its stance once the index base has travelled this fraction of its farthest.
REACH_BLEND = 0.5
# The point's hold: the frames where the index base is within this fraction of its farthest.
HOLD_BAND = 0.9
TASK_ARM_IMITATION = 0.2
# A clip whose provenance has this key set is a task episode: its timing, style and start, a
# target no clip was aimed at, and no motion to imitate (later augmentations keep the key).
TASK = "task"


@dataclass
class Demonstration:
    name: str
    kind: str  # "point" or "wave"
    arm: str
    style: int  # row of the style table
    objective: torch.Tensor  # [F, 6]
    cues: torch.Tensor  # [2]
    start: torch.Tensor  # [45] the first pose as an action: a_{-1}
    motion: torch.Tensor  # [F, 45] m_t
    positions: torch.Tensor  # [F, 30] the reference's metric joints
    fingers: torch.Tensor  # [F, 2, 3] the reference's visible fingers, unit vectors
    shape: torch.Tensor  # [F, 4, 4] the finger rotations the runtime shows on the agent
    target: torch.Tensor  # [3] the pointing target (root frame); zeros for a wave
    hold: torch.Tensor  # [F] 1 at the frames of the point's hold (HOLD_BAND), 0 elsewhere
    reference: float  # 1 where m_t is a motion to imitate, 0 for a task episode (no reference)
    # L3's weight per action component [45] and per metric joint [10]: 1 for a reference; for a
    # task episode, the clip's stance and style on the rest of the body, and only a light pull
    # (TASK_ARM_IMITATION) on the gesturing arm, which the task terms aim.
    imitate: torch.Tensor
    imitate_joints: torch.Tensor

    @property
    def frames(self) -> int:
        return self.objective.shape[0]


def display_fingers(
    rig: Rig, env: FKEnvironment, shapes: dict | None, kind: str, arm: str, frames: int
) -> torch.Tensor:
    """[F, 4, 4]: per frame, Index2 and Index3 of the left then right hand as the runtime shows
    them: the gesturing hand blended towards the behaviour's hand shape by progress, the other
    neutral."""
    neutral = rig.neutral[[j for side in env.finger_joints for j in side]]
    out = neutral.expand(frames, -1, -1).clone()
    if shapes is None:
        return out.float()
    side = 0 if arm == "left" else 1
    joints = env.finger_joints[side]
    shape = finger_rotations(shapes, rig, kind, arm, joints)
    weight = shape_weight(torch.arange(1, frames + 1, dtype=torch.float64) / frames)
    slots = slice(2 * side, 2 * side + 2)
    out[:, slots] = quat.slerp(
        neutral[slots].expand(frames, -1, -1), shape.expand(frames, -1, -1), weight[:, None]
    )
    return out.float()


def demonstration(
    clip: Clip, rig: Rig, codec: ActionCodec, env: FKEnvironment, style: int, shapes: dict | None
) -> Demonstration:
    motion = codec.encode(clip.rotations[:, codec.joints]).float().clamp(0, 1)
    positions = clip_positions(clip, rig)
    tips = clip_fingertips(clip, rig)
    base = positions[:, [4, 9]]
    arm = clip.label["arm"]
    task = bool(clip.provenance.get(TASK))
    return Demonstration(
        name=clip.name,
        kind=clip.type,
        arm=arm,
        style=style,
        objective=clip_objective(rig, clip).float(),
        cues=clip_cues(rig, clip).float(),
        start=motion[0].clone(),
        motion=motion,
        positions=positions.flatten(1).float(),
        fingers=F.normalize(tips - base, dim=-1).float(),
        shape=display_fingers(rig, env, shapes, clip.type, arm, clip.frames),
        target=torch.tensor(clip.label["target"] if clip.type == "point" else [0.0, 0.0, 0.0]).float(),
        hold=(reach_profile(clip, rig) >= HOLD_BAND).float()
        if clip.type == "point"
        else torch.zeros(clip.frames),
        reference=0.0 if task else 1.0,
        imitate=_arm_weights(rig.joints, [rig.joints[j] for j in codec.joints], arm, task, 3),
        imitate_joints=_arm_weights(
            rig.joints, [rig.joints[j] for j in rig.description_joints], arm, task, 1
        ),
    )


def _arm_weights(_: list[str], names: list[str], arm: str, task: bool, per: int) -> torch.Tensor:
    """Per joint of `names` (`per` numbers each): TASK_ARM_IMITATION on the gesturing arm's joints
    of a task episode, 1 elsewhere."""
    side = "Left" if arm == "left" else "Right"
    w = [TASK_ARM_IMITATION if task and n.startswith(side) else 1.0 for n in names]
    return torch.tensor(w, dtype=torch.float32).repeat_interleave(per)


def reach_profile(clip: Clip, rig: Rig) -> torch.Tensor:
    """[F]: how far the gesturing index base has travelled from its first position, over its
    farthest (0 at rest, 1 at the farthest)."""
    side = 0 if clip.label["arm"] == "left" else 5
    p = clip_positions(clip, rig)[:, side + 4]
    reach = (p - p[0]).norm(dim=-1)
    return reach / reach.max().clamp_min(1e-6)


def restarted(clip: Clip, rig: Rig, stance: torch.Tensor, name: str) -> Clip:
    """The clip begun and ended from `stance` (local rotations [J, 4]) instead of its own first
    frame: delta = first^-1 * stance per joint, applied fully at rest and faded out by the
    time the hand has travelled REACH_BLEND of its way."""
    x = (reach_profile(clip, rig) / REACH_BLEND).clamp(0, 1)
    weight = 1 - x * x * (3 - 2 * x)
    first = clip.rotations[0]
    delta = quat.mul(quat.inv(first), stance.to(first.dtype))
    frames = clip.rotations.shape[0]
    step = quat.exp(weight[:, None, None] * quat.log(delta).expand(frames, -1, -1))
    rotations = quat.normalize(quat.mul(clip.rotations, step))
    return Clip(name, dict(clip.label), rotations, {**clip.provenance, "augmentation": "restart"})


def resampled(clip: Clip, frames: int, name: str) -> Clip:
    """The clip at `frames` frames: each new frame at the same fraction of the clip, slerped
    between the two nearest of the original."""
    if frames < 2:
        raise ValueError(f"a clip needs at least 2 frames, not {frames}")
    source = clip.rotations
    at = torch.linspace(0, source.shape[0] - 1, frames, dtype=torch.float64)
    lo = at.floor().long().clamp(max=source.shape[0] - 1)
    hi = (lo + 1).clamp(max=source.shape[0] - 1)
    s = (at - lo)[:, None]
    a, b = source[lo], source[hi]
    # Shorter arc: flip b where it lies on the other hemisphere.
    b = torch.where(((a * b).sum(-1, keepdim=True) < 0), -b, b)
    rotations = quat.normalize(quat.slerp(a, b, s.expand(-1, source.shape[1])))
    label = {**clip.label, "frames": frames}
    return Clip(name, label, rotations, {**clip.provenance, "augmentation": f"resampled to {frames}"})
