"""Scoring an agent on clips (docs/contract.md, "Metrics"): each clip's objective is portrayed
from the clip's own first pose, in a style chosen for it, and the joint positions compared with
the clip's. A clip of the training styles is portrayed in its own style; any other in the style
of the training clip nearest it by objective (no look at the reference). The full comparison
with baselines is `rlanimate eval --baselines`; this one follows training and feeds Figure 4."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from . import metrics
from .clips import Clip, clip_cues, clip_objective, clip_positions, style_group
from .codec import ActionCodec
from .demonstrations import display_fingers
from .description import joint_positions
from .environment import FKEnvironment
from .mirror import Mirror
from .models import Agent
from .objective import point_direction
from .rig import Rig
from .rollout import portray


@dataclass
class ClipResult:
    name: str
    type: str
    arm: str
    style: str
    score: float
    smoothness: float
    jerk: float
    finger_error_deg: float | None


@dataclass
class EvalResult:
    clips: list[ClipResult]

    @property
    def means(self) -> dict[str, dict[str, float]]:
        out: dict[str, dict[str, float]] = {}
        for kind in ("wave", "point", "both"):
            rows = [c for c in self.clips if kind == "both" or c.type == kind]
            if not rows:
                continue
            out[kind] = {
                "score": float(np.mean([c.score for c in rows])),
                "smoothness": float(np.mean([c.smoothness for c in rows])),
                "jerk": float(np.mean([c.jerk for c in rows])),
                "clips": len(rows),
            }
            errors = [c.finger_error_deg for c in rows if c.finger_error_deg is not None]
            if errors:
                out[kind]["finger_error_deg_median"] = float(np.median(errors))
        return out


def resample(x: np.ndarray, frames: int) -> np.ndarray:
    """Linear resampling along time of [F, ...] to `frames` frames."""
    src = np.linspace(0.0, 1.0, x.shape[0])
    dst = np.linspace(0.0, 1.0, frames)
    flat = x.reshape(x.shape[0], -1)
    return np.stack([np.interp(dst, src, flat[:, k]) for k in range(flat.shape[1])], -1).reshape(
        frames, *x.shape[1:]
    )


def nearest_by_objective(rig: Rig, clip: Clip, candidates: list[Clip]) -> Clip:
    """The candidate of the same kind and arm whose objective is nearest: the smallest angle
    between pointing directions, or the nearest exaggeration."""
    same = [c for c in candidates if c.type == clip.type and c.label["arm"] == clip.label["arm"]]
    if not same:
        raise ValueError(
            f"no training clip to take a style from for {clip.name} ({clip.type}, {clip.label['arm']})"
        )
    if clip.type == "point":
        want = point_direction(rig, clip.label["target"], clip.label["arm"])
        return max(same, key=lambda c: float(point_direction(rig, c.label["target"], c.label["arm"]) @ want))
    e = float(clip.label["exaggeration"])
    return min(same, key=lambda c: abs(float(c.label["exaggeration"]) - e))


@dataclass
class Portrayer:
    """An agent with what it needs to portray clips: its environment, style names, hand shapes
    and the training clips (for the nearest-objective style)."""

    agent: Agent
    rig: Rig
    codec: ActionCodec
    styles: list[str]
    shapes: dict | None
    training: list[Clip]

    def __post_init__(self) -> None:
        self.env = FKEnvironment(self.rig, self.codec)
        mirror = Mirror(self.rig)
        self.candidates = self.training + [mirror.clip(c) for c in self.training]

    def style_for(self, clip: Clip) -> int:
        group = style_group(clip)
        if group in self.styles:
            return self.styles.index(group)
        return self.styles.index(style_group(nearest_by_objective(self.rig, clip, self.candidates)))

    def portray(
        self, clips: list[Clip], frames: list[int], styles: list[int]
    ) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Joint positions [N_i, 10, 3] and fingertips [N_i, 2, 3] of each clip's objective at
        N_i frames, from the clip's first pose, batched."""
        longest = max(frames)
        objectives = []
        for clip, n in zip(clips, frames, strict=True):
            o = clip_objective(self.rig, clip, n).float()
            objectives.append(torch.cat((o, o[-1:].expand(longest - n, -1))))
        start = (
            self.codec.encode(torch.stack([c.rotations[0, self.codec.joints] for c in clips]))
            .float()
            .clamp(0, 1)
        )
        cues = torch.stack([clip_cues(self.rig, c, n) for c, n in zip(clips, frames, strict=True)]).float()
        condition = self.agent.condition(torch.tensor(styles), start, cues)
        actions, real = portray(self.agent.eval(), self.env, torch.stack(objectives), condition, start)
        positions, tips = [], []
        for i, (clip, n) in enumerate(zip(clips, frames, strict=True)):
            positions.append(joint_positions(real[i, :n]).double().numpy())
            shape = display_fingers(self.rig, self.env, self.shapes, clip.type, clip.label["arm"], n)
            tips.append(self.env.fingertips(actions[i, :n], shape).double().numpy())
        return positions, tips


def evaluate_clips(
    who: Portrayer, clips: list[Clip], mode: str = "both", scale: float = 1.0, styles: list[int] | None = None
) -> EvalResult:
    clips = [c for c in clips if mode == "both" or c.type == mode]
    if not clips:
        return EvalResult([])
    frames = [max(metrics.SG_WINDOW, round(c.frames * scale)) for c in clips]
    chosen = styles or [who.style_for(c) for c in clips]
    generated, tips = who.portray(clips, frames, chosen)
    results = []
    for clip, gen, tip, n, style in zip(clips, generated, tips, frames, chosen, strict=True):
        ref = clip_positions(clip, who.rig).numpy()
        if n != clip.frames:
            ref = resample(ref, n)
        error = None
        if clip.type == "point":
            error = metrics.finger_error_deg(gen, tip, np.asarray(clip.label["target"]), clip.label["arm"])
        results.append(
            ClipResult(
                clip.name,
                clip.type,
                clip.label["arm"],
                who.styles[style],
                metrics.score(gen, ref),
                metrics.smoothness(gen, ref),
                metrics.wrist_jerk(gen),
                error,
            )
        )
    return EvalResult(results)
