"""The canonical rig, read from the JSON file that the TypeScript library reads too."""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import torch

from . import quat

RIG_PATH = Path(__file__).resolve().parents[2] / "rig" / "canonical-rig.json"


@dataclass(frozen=True)
class Rig:
    joints: list[str]
    parents: list[int]
    offsets: torch.Tensor  # [J, 3], float64, metres, world axes of the T-pose
    neutral: torch.Tensor  # [J, 4] local rotations [w, x, y, z]
    action_joints: list[int]  # indices into `joints`
    description_joints: list[int]
    effector_joints: list[int]
    effector_axes: torch.Tensor  # [4, 3]
    default_ranges: torch.Tensor  # [len(action_joints) * 3, 2]
    pointing_arm: dict[str, int]
    type_code: dict[str, float]
    arm_code: dict[str, float]
    fps: int
    root_height: float
    sha256: str

    def index(self, name: str) -> int:
        try:
            return self.joints.index(name)
        except ValueError:
            raise KeyError(f"rig has no joint named {name!r}") from None

    def subset(self, keep: list[int]) -> tuple[Rig, list[int]]:
        """The rig cut down to the joints `keep` and their ancestors, in rig order, with every
        index remapped; and the rig index of each of its joints. FK over it gives the same
        positions for those joints (the others keep their neutral rotation)."""
        needed: set[int] = set()
        for j in keep:
            while j >= 0 and j not in needed:
                needed.add(j)
                j = self.parents[j]
        joints = sorted(needed)
        at = {j: k for k, j in enumerate(joints)}

        def inside(indices: list[int]) -> list[int]:
            return [at[j] for j in indices if j in at]

        sub = replace(
            self,
            joints=[self.joints[j] for j in joints],
            parents=[at[self.parents[j]] if self.parents[j] >= 0 else -1 for j in joints],
            offsets=self.offsets[joints],
            neutral=self.neutral[joints],
            action_joints=inside(self.action_joints),
            description_joints=inside(self.description_joints),
            effector_joints=inside(self.effector_joints),
            pointing_arm={k: at[v] for k, v in self.pointing_arm.items() if v in at},
        )
        return sub, joints


_SHA_LINE = re.compile(rb'\n "sha256": "[0-9a-f]{64}",')


def rig_hash(raw: bytes) -> str:
    """sha256 of the rig file less its own "sha256" line, line endings normalised (as rig.ts)."""
    return hashlib.sha256(_SHA_LINE.sub(b"", raw.replace(b"\r\n", b"\n"), count=1)).hexdigest()


def parse_rig(raw: bytes) -> Rig:
    data = json.loads(raw)
    digest = rig_hash(raw)
    if data.get("sha256") != digest:
        raise ValueError(
            "rig file does not match its sha256: regenerate it with python -m rlanimate.rig_build"
        )
    joints: list[str] = data["joints"]
    index = {n: i for i, n in enumerate(joints)}
    parents: list[int] = data["parents"]
    for i, p in enumerate(parents):
        if not -1 <= p < i:
            raise ValueError(f"rig joint {joints[i]!r}: parent {p} must precede it")
    return Rig(
        joints=joints,
        parents=parents,
        offsets=torch.tensor(data["offsets"], dtype=torch.float64),
        neutral=quat.normalize(torch.tensor(data["neutral"], dtype=torch.float64)),
        action_joints=[index[n] for n in data["actionJoints"]],
        description_joints=[index[n] for n in data["descriptionJoints"]],
        effector_joints=[index[e["joint"]] for e in data["effectors"]],
        effector_axes=torch.tensor([e["axis"] for e in data["effectors"]], dtype=torch.float64),
        default_ranges=torch.tensor(data["defaultRanges"], dtype=torch.float64).reshape(-1, 2),
        pointing_arm={k: index[v] for k, v in data["pointingArm"].items()},
        type_code=data["objective"]["typeCode"],
        arm_code=data["objective"]["armCode"],
        fps=int(data["fps"]),
        root_height=float(data["rootHeight"]),
        sha256=digest,
    )


@lru_cache(maxsize=1)
def load_rig(path: Path = RIG_PATH) -> Rig:
    return parse_rig(path.read_bytes())
