"""Writes the shared test vectors under tests/fixtures/ that pytest and vitest both check.

Run: python -m rlanimate.fixtures   (deterministic: the same files every time)
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import torch
from scipy.signal import savgol_filter

from . import metrics, objective, quat
from .atomic import atomic_write
from .codec import default_codec, pose_from_action
from .description import description_from_local
from .fk import fk
from .metric_fixtures import metric_cases
from .mirror import Mirror
from .rig import load_rig

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures"
SEED = 20260101


def _round(x: object, digits: int = 12) -> object:
    if isinstance(x, float):
        return round(x, digits)
    if isinstance(x, list):
        return [_round(v, digits) for v in x]
    if isinstance(x, dict):
        return {k: _round(v, digits) for k, v in x.items()}
    return x


def _write(name: str, data: dict) -> None:
    FIXTURES.mkdir(parents=True, exist_ok=True)
    path = FIXTURES / name
    atomic_write(path, json.dumps(_round(data), separators=(",", ":")) + "\n")


def _random_quats(g: torch.Generator, n: int) -> torch.Tensor:
    return quat.normalize(torch.randn(n, 4, generator=g, dtype=torch.float64))


def kinematics_cases(g: torch.Generator) -> dict:
    rig = load_rig()
    codec = default_codec(rig)
    cases = []
    actions = [torch.zeros(45), torch.ones(45), torch.full((45,), 0.5)]
    actions += [torch.rand(45, generator=g, dtype=torch.float64) for _ in range(6)]
    for a in actions:
        local = pose_from_action(a.double(), rig, codec)
        cases.append({"kind": "action", "action": a.tolist(), "local": local})
    # Extreme poses: every joint at an arbitrary rotation, up to 180 degrees.
    for _ in range(6):
        cases.append({"kind": "random", "local": _random_quats(g, len(rig.joints))})
    out = []
    for c in cases:
        pose = fk(c["local"], rig.offsets, rig.parents)
        out.append(
            {
                **{k: v for k, v in c.items() if k != "local"},
                "local": c["local"].tolist(),
                "rotations": pose.rotations.tolist(),
                "positions": pose.positions.tolist(),
                "description": description_from_local(c["local"], rig).tolist(),
            }
        )
    return {"rigSha256": rig.sha256, "cases": out}


def codec_cases(g: torch.Generator) -> dict:
    rig = load_rig()
    codec = default_codec(rig)
    actions = [torch.zeros(45), torch.ones(45), torch.full((45,), 0.5)]
    actions += [torch.rand(45, generator=g, dtype=torch.float64) for _ in range(8)]
    decode = [{"action": a.tolist(), "rotations": codec.decode(a.double()).tolist()} for a in actions]
    # Encoding arbitrary rotations of the 15 joints (small and large deltas from neutral).
    encode = []
    for scale in (0.05, 0.5, 1.0, 2.5):
        v = torch.randn(15, 3, generator=g, dtype=torch.float64)
        v = v / v.norm(dim=-1, keepdim=True) * scale * torch.rand(15, 1, generator=g, dtype=torch.float64)
        rot = quat.mul(codec.neutral, quat.exp(v))
        encode.append({"rotations": rot.tolist(), "action": codec.encode(rot).tolist()})
    # The quaternion maps themselves, including the near-zero and near-pi branches.
    vecs = [
        [0.0, 0.0, 0.0],
        [1e-9, -2e-9, 0.0],
        [0.3, -0.2, 0.1],
        [0.0, math.pi - 1e-6, 0.0],
        [2.0, 1.0, -1.5],
    ]
    maps = [{"v": v, "q": quat.exp(torch.tensor(v, dtype=torch.float64)).tolist()} for v in vecs]
    return {"ranges": codec.ranges.tolist(), "decode": decode, "encode": encode, "expLog": maps}


def objective_cases() -> dict:
    """Objectives and the condition's cues for both behaviours; the targets run from nearer than
    the nearness cap (0.25 m from the shoulder) to 3 m, the lengths from 2 frames to twice
    TEMPO_FRAMES."""
    rig = load_rig()
    cases = []
    for target, arm, frames in (
        ([0.5, 0.4, 1.0], "left", 5),
        ([-1.5, 0.2, 2.0], "right", 4),
        ([0.0, 1.8, 0.3], "right", 3),
        ([2.0, -0.6, -0.5], "left", 2),
        ([0.35, 0.5, 0.15], "left", 90),
        ([-0.4, 1.2, 2.9], "right", 180),
    ):
        o = objective.point_objective(rig, target, arm, frames)
        cues = objective.point_cues(rig, target, arm, frames)
        cases.append(
            {
                "type": "point",
                "target": target,
                "arm": arm,
                "frames": frames,
                "objective": o.tolist(),
                "cues": cues.tolist(),
            }
        )
    for exaggeration, arm, frames in (
        (0.0, "left", 3),
        (0.35, "right", 4),
        (1.0, "left", 2),
        (0.6, "right", 135),
    ):
        o = objective.wave_objective(rig, exaggeration, arm, frames)
        cases.append(
            {
                "type": "wave",
                "exaggeration": exaggeration,
                "arm": arm,
                "frames": frames,
                "objective": o.tolist(),
                "cues": objective.wave_cues(frames).tolist(),
            }
        )
    shoulders = {a: objective.shoulder_rest_position(rig, a).tolist() for a in ("left", "right")}
    constants = {
        "nearM": objective.NEAR_M,
        "maxNearness": objective.MAX_NEARNESS,
        "tempoFrames": objective.TEMPO_FRAMES,
    }
    return {"shoulderRest": shoulders, "cueConstants": constants, "cases": cases}


def savgol_cases(rng: np.random.Generator) -> dict:
    x = rng.normal(size=(17, 2))
    return {
        "window": metrics.SG_WINDOW,
        "order": metrics.SG_ORDER,
        "coefficients": metrics.savgol_coefficients().tolist(),
        "input": x.tolist(),
        "filtered": savgol_filter(x, metrics.SG_WINDOW, metrics.SG_ORDER, axis=0, mode="interp").tolist(),
    }


def mirror_cases(g: torch.Generator) -> dict:
    """Poses and their mirror images; descriptions of both (the mirror of one is the other's)."""
    rig = load_rig()
    m = Mirror(rig)
    cases = []
    for scale in (0.0, 0.3, 1.0):
        noise = scale * torch.randn(len(rig.joints), 4, generator=g, dtype=torch.float64)
        local = quat.normalize(rig.neutral + noise)
        image = m.rotations(local)
        cases.append(
            {
                "local": local.tolist(),
                "mirrored": image.tolist(),
                "description": description_from_local(local, rig).tolist(),
                "mirroredDescription": description_from_local(image, rig).tolist(),
            }
        )
    return {"rigSha256": rig.sha256, "jointMap": m.joint_map, "cases": cases}


def main() -> None:
    g = torch.Generator().manual_seed(SEED)
    rng = np.random.default_rng(SEED)
    _write("kinematics.json", kinematics_cases(g))
    _write("codec.json", codec_cases(g))
    _write("objective.json", objective_cases())
    _write("metrics.json", metric_cases(rng))
    _write("savgol.json", savgol_cases(rng))
    _write("mirror.json", mirror_cases(torch.Generator().manual_seed(SEED)))
    print(f"wrote fixtures to {FIXTURES}")


if __name__ == "__main__":
    main()
