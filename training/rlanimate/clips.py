"""Reads clips and datasets written by `rlanimate dataset` (src/data/clip.ts) into tensors."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import torch

from . import objective, quat
from .codec import ActionCodec
from .description import description_from_local, joint_positions
from .fk import fk
from .rig import Rig


class ClipError(ValueError):
    """A clip that cannot be used; the message names the file and the problem."""


@dataclass(frozen=True)
class Clip:
    name: str
    label: dict
    rotations: torch.Tensor  # [F, J, 4] local rotations
    provenance: dict = field(default_factory=dict)

    @property
    def frames(self) -> int:
        return self.rotations.shape[0]

    @property
    def type(self) -> str:
        return self.label["type"]


def style_group(clip: Clip) -> str:
    """The style a clip shows: the near-copy group of the source animation it was imported from,
    shared by its mirrored, re-aimed and re-scaled copies (the clip format's provenance.styleGroup)."""
    return str(clip.provenance.get("styleGroup") or "default")


def load_clip(path: Path, rig: Rig) -> Clip:
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ClipError(f"{path}: cannot read clip ({e})") from None
    if data.get("format") != "rlanimate-clip":
        raise ClipError(f"{path}: not an rlanimate clip")
    if data.get("rigSha256") != rig.sha256:
        raise ClipError(f"{path}: made for another rig")
    label = data.get("label") or {}
    if label.get("type") not in ("point", "wave"):
        raise ClipError(f"{path}: unknown gesture type {label.get('type')!r}")
    rot = torch.tensor(data["rotations"], dtype=torch.float64)
    if rot.ndim != 3 or rot.shape[1:] != (len(rig.joints), 4) or rot.shape[0] < 1:
        raise ClipError(f"{path}: rotations must be [frames][{len(rig.joints)}][4], got {list(rot.shape)}")
    if not torch.isfinite(rot).all():
        raise ClipError(f"{path}: rotations hold NaN or Infinity")
    return Clip(data.get("name", Path(path).stem), label, quat.normalize(rot), data.get("provenance") or {})


@dataclass(frozen=True)
class Dataset:
    root: Path
    train: list[Clip]
    test: list[Clip]
    seen: list[Clip]
    index: dict


def load_dataset(root: Path, rig: Rig) -> Dataset:
    root = Path(root)
    try:
        index = json.loads((root / "index.json").read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ClipError(f"{root}: no readable index.json ({e}); build one with `rlanimate dataset`") from None
    cache: dict[str, Clip] = {}

    def get(rel: str) -> Clip:
        if rel not in cache:
            cache[rel] = load_clip(root / rel, rig)
        return cache[rel]

    return Dataset(
        root,
        [get(p) for p in index["train"]],
        [get(p) for p in index["test"]],
        [get(p) for p in index["seen"]],
        index,
    )


def clip_objective(rig: Rig, clip: Clip, frames: int | None = None) -> torch.Tensor:
    """The objective sequence [N, 6] the clip portrays (N defaults to the clip's length)."""
    n = frames or clip.frames
    if clip.type == "point":
        return objective.point_objective(rig, clip.label["target"], clip.label["arm"], n)
    return objective.wave_objective(rig, float(clip.label["exaggeration"]), clip.label["arm"], n)


def clip_actions(clip: Clip, codec: ActionCodec) -> torch.Tensor:
    """The clip's poses in action space [F, 45] (the motion m_t of Algorithm 1)."""
    return codec.encode(clip.rotations[:, codec.joints, :])


def clip_positions(clip: Clip, rig: Rig) -> torch.Tensor:
    """The 10 description joints' positions [F, 10, 3], the reference for the metrics."""
    return joint_positions(description_from_local(clip.rotations, rig))


def clip_cues(rig: Rig, clip: Clip, frames: int | None = None) -> torch.Tensor:
    """The cues [2] beside the clip's objective (objective.py): nearness and tempo."""
    n = frames or clip.frames
    if clip.type == "point":
        return objective.point_cues(rig, clip.label["target"], clip.label["arm"], n)
    return objective.wave_cues(n)


def clip_fingertips(clip: Clip, rig: Rig) -> torch.Tensor:
    """The index fingertips' positions [F, 2, 3] (left, right) with the clip's own fingers."""
    tips = [rig.index(f"{side}HandIndex4") for side in ("Left", "Right")]
    return fk(clip.rotations, rig.offsets, rig.parents).positions[:, tips]
