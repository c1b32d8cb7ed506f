"""The hand shapes the runtime blends in (docs/contract.md, "agent.json"): the fingers are not in
the action, so each behaviour's mean finger pose is taken from its training clips (the middle third of each
clip, where the gesture is held) and recorded in agent.json. The runtime weights it by the
gesture's progress t/N: up over the first quarter, down over the last (smoothstep).
"""

from __future__ import annotations

import torch

from .clips import Clip
from .rig import Rig

WINDOW = (1 / 3, 2 / 3)


def finger_joints(rig: Rig, side: str) -> list[int]:
    """The hand's joints outside the action (the index base is in it; its children are not)."""
    action = set(int(j) for j in rig.action_joints)
    return [
        j
        for j, name in enumerate(rig.joints)
        if name.startswith(f"{side}Hand") and name != f"{side}Hand" and j not in action
    ]


def _mean_rotation(q: torch.Tensor, reference: torch.Tensor) -> torch.Tensor:
    """Sign-aligned, normalised mean of quaternions [N, 4] (close to each other here)."""
    sign = torch.where((q * reference).sum(-1, keepdim=True) < 0, -1.0, 1.0)
    m = (q * sign).mean(0)
    return m / m.norm()


def hand_shapes_of(clips: list[Clip], rig: Rig) -> dict:
    out: dict = {"window": list(WINDOW), "weight": "smoothstep(t/N / 0.25) * smoothstep((1 - t/N) / 0.25)"}
    joints = {arm: finger_joints(rig, side) for arm, side in (("left", "Left"), ("right", "Right"))}
    out["joints"] = {arm: [rig.joints[j] for j in js] for arm, js in joints.items()}
    for kind in ("point", "wave"):
        out[kind] = {}
        for arm, js in joints.items():
            frames = []
            for clip in clips:
                if clip.type != kind or clip.label["arm"] != arm:
                    continue
                lo, hi = (
                    int(WINDOW[0] * clip.frames),
                    max(int(WINDOW[1] * clip.frames), int(WINDOW[0] * clip.frames) + 1),
                )
                frames.append(clip.rotations[lo:hi, js])
            if not frames:
                out[kind][arm] = rig.neutral[js].tolist()
                continue
            q = torch.cat(frames)
            out[kind][arm] = [
                [round(float(v), 6) for v in _mean_rotation(q[:, k], rig.neutral[j])]
                for k, j in enumerate(js)
            ]
    return out


def _smoothstep(x: torch.Tensor) -> torch.Tensor:
    x = x.clamp(0.0, 1.0)
    return x * x * (3 - 2 * x)


def shape_weight(progress: torch.Tensor) -> torch.Tensor:
    """How much of the shape shows at progress t/N (agent/handShape.ts's handShapeWeight)."""
    return _smoothstep(progress / 0.25) * _smoothstep((1 - progress) / 0.25)


def finger_rotations(shapes: dict, rig: Rig, kind: str, arm: str, joints: list[int]) -> torch.Tensor:
    """The shape's rotations [len(joints), 4] of the given joints of the gesturing hand."""
    names = shapes["joints"][arm]
    rows = shapes[kind][arm]
    return torch.tensor([rows[names.index(rig.joints[j])] for j in joints], dtype=torch.float64)
