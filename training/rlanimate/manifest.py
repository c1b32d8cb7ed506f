"""agent.json, the manifest beside the ONNX files (docs/contract.md, "agent.json"), and the
model card (README.md) written from it."""

from __future__ import annotations

import hashlib
from pathlib import Path

from .checkpoint import TrainedRun
from .objective import MAX_NEARNESS, NEAR_M, TEMPO_FRAMES
from .onnx_files import OPSET, sizes_of
from .sizes import ACTION_SIZE, CUE_SIZE, DESCRIPTION_SIZE, OBJECTIVE_SIZE

FORMAT_VERSION = 2


def sha256_of(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def model_entry(model_dir: Path, name: str, spec: dict) -> dict:
    return {
        "file": f"{name}.onnx",
        "sha256": sha256_of(model_dir / f"{name}.onnx"),
        "opset": OPSET,
        "inputs": [{"name": k, "shape": ["B", n]} for k, n in spec["inputs"].items()],
        "outputs": [{"name": k, "shape": ["B", n]} for k, n in spec["outputs"].items()],
    }


def styles_entry(run: TrainedRun, clips_by_style: dict[str, list[dict]]) -> list[dict]:
    """Each training style: its name, the gesture it shows, its vector and the clips it came from."""
    vectors = run.agent.styles.vectors.detach() if run.agent.styles is not None else None
    out = []
    for k, name in enumerate(run.styles):
        clips = clips_by_style.get(name, [])
        out.append(
            {
                "name": name,
                "type": run.style_types[name],
                "vector": [round(float(v), 7) for v in vectors[k]] if vectors is not None else [],
                "clips": clips,
            }
        )
    return out


def manifest(
    run: TrainedRun,
    model_dir: Path,
    spec: dict,
    styles: list[dict],
    default_styles: dict[str, str],
    evaluation: dict,
) -> dict:
    agent, rig, codec, config = run.agent, run.rig, run.codec, run.config
    s = sizes_of(agent)
    return {
        "format": "rlanimate-agent",
        "formatVersion": FORMAT_VERSION,
        "rigSha256": rig.sha256,
        "fps": rig.fps,
        "variant": config.variant,
        "mode": config.mode,
        "posteriorInput": config.ablation.posterior_input,
        "sizes": {
            "objective": OBJECTIVE_SIZE,
            "description": DESCRIPTION_SIZE,
            "action": ACTION_SIZE,
            "h": s["h"],
            "g": s["g"],
            "z": s["z"],
            "condition": s["condition"],
            "style": s["style"],
        },
        "encodings": {
            "objective": "[type, arm, a1, a2, a3, t/N]; t = 1..N",
            "typeCode": rig.type_code,
            "armCode": rig.arm_code,
            "point": "unit vector from the pointing arm's shoulder rest position to the target, root frame",
            "wave": "exaggeration in [0, 1], three times",
            "description": "eye and index effector unit vectors (12), then Shoulder, Arm, ForeArm, Hand, HandIndex1 positions per side (30)",
            "action": "per joint: neutral * exp(v), v = lo + a (hi - lo) per component",
        },
        "condition": {
            "layout": [
                {"name": "style", "size": s["style"]},
                {"name": "start", "size": ACTION_SIZE},
                {"name": "cues", "size": CUE_SIZE},
            ],
            "cues": {
                "nearness": f"min({MAX_NEARNESS}, {NEAR_M} / distance from the pointing shoulder's rest position to the target); 0 for a wave",
                "tempo": f"ln(N / {TEMPO_FRAMES})",
                "nearM": NEAR_M,
                "maxNearness": MAX_NEARNESS,
                "tempoFrames": TEMPO_FRAMES,
            },
            "start": "the pose the gesture starts from, as an action (clamped to [0, 1]); the animation model's Beta is centred on it",
        },
        "codec": {
            "joints": [rig.joints[j] for j in codec.joints],
            "neutral": codec.neutral.tolist(),
            "ranges": codec.ranges.tolist(),
        },
        "restPose": [[round(float(v), 7) for v in q] for q in run.stance],
        "styles": styles,
        "defaultStyles": default_styles,
        "handShapes": run.hand_shapes,
        "models": {
            name: model_entry(model_dir, name, spec[name]) for name in ("portrayal", "behaviour", "animation")
        },
        "training": run.training,
        "evaluation": evaluation,
    }
