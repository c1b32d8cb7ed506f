"""Scoring an agent on clips: generate the portrayal of each clip's objective and compare its
joint positions with the clip's (DESIGN.md sections 6 and 7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from . import metrics
from .agent_io import generate
from .clips import Clip, clip_objective, clip_positions
from .description import joint_positions
from .environment import FKEnvironment
from .models import Agent
from .rig import Rig


@dataclass
class ClipResult:
    name: str
    type: str
    arm: str
    score: float
    smoothness: float
    jerk: float
    pointing_error_deg: float | None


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
            errors = [c.pointing_error_deg for c in rows if c.pointing_error_deg is not None]
            if errors:
                out[kind]["pointing_error_deg_median"] = float(np.median(errors))
        return out


def resample(x: np.ndarray, frames: int) -> np.ndarray:
    """Linear resampling along time of [F, ...] to `frames` frames."""
    src = np.linspace(0.0, 1.0, x.shape[0])
    dst = np.linspace(0.0, 1.0, frames)
    flat = x.reshape(x.shape[0], -1)
    return np.stack([np.interp(dst, src, flat[:, k]) for k in range(flat.shape[1])], -1).reshape(
        frames, *x.shape[1:]
    )


def portray(
    agent: Agent, env: FKEnvironment, rig: Rig, clips: list[Clip], frames: list[int]
) -> list[np.ndarray]:
    """Generated joint positions [N_i, 10, 3] for each clip's objective at N_i frames, batched."""
    longest = max(frames)
    objectives = []
    for clip, n in zip(clips, frames, strict=True):
        o = clip_objective(rig, clip, n).float()
        objectives.append(torch.cat((o, o[-1:].expand(longest - n, -1))))
    _, real = generate(agent.eval(), env, torch.stack(objectives))
    agent.train()
    return [joint_positions(real[i, :n]).double().numpy() for i, n in enumerate(frames)]


def evaluate_clips(
    agent: Agent, env: FKEnvironment, rig: Rig, clips: list[Clip], mode: str = "both", scale: float = 1.0
) -> EvalResult:
    clips = [c for c in clips if mode == "both" or c.type == mode]
    if not clips:
        return EvalResult([])
    frames = [max(metrics.SG_WINDOW, round(c.frames * scale)) for c in clips]
    generated = portray(agent, env, rig, clips, frames)
    results = []
    for clip, gen, n in zip(clips, generated, frames, strict=True):
        ref = clip_positions(clip, rig).numpy()
        if n != clip.frames:
            ref = resample(ref, n)
        error = None
        if clip.type == "point":
            error = metrics.pointing_error_deg(gen, np.asarray(clip.label["target"]), clip.label["arm"])
        results.append(
            ClipResult(
                clip.name,
                clip.type,
                clip.label["arm"],
                metrics.score(gen, ref),
                metrics.smoothness(gen, ref),
                metrics.wrist_jerk(gen),
                error,
            )
        )
    return EvalResult(results)
