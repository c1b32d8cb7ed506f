"""A training run on disk: `checkpoint.pt` in the run's folder, written atomically, and the
trained agent rebuilt from it for evaluation, the report and export."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch

from .atomic import atomic_write
from .codec import ActionCodec
from .config import TrainConfig
from .models import Agent
from .rig import Rig, load_rig

CHECKPOINT = "checkpoint.pt"


def save_checkpoint(state: dict, run: Path) -> None:
    run.mkdir(parents=True, exist_ok=True)

    def write(tmp: Path) -> None:
        torch.save(state, tmp)

    atomic_write(run / CHECKPOINT, write)


def load_checkpoint(path: Path) -> dict:
    try:
        return torch.load(path, weights_only=False)
    except Exception as e:  # noqa: BLE001 - any unreadable checkpoint gets the same clear message
        raise ValueError(f"{path}: not a readable checkpoint ({e})") from None


@dataclass
class TrainedRun:
    """What a run's checkpoint holds, ready to use."""

    path: Path
    agent: Agent  # the averaged weights where the run kept them, else the last
    rig: Rig
    codec: ActionCodec
    config: TrainConfig
    styles: list[str]
    style_types: dict[str, str]  # the gesture each style shows
    hand_shapes: dict
    stance: torch.Tensor  # [J, 4] the rest pose recorded for the runtime
    training: dict  # what the manifest records of the training
    history: dict


def load_run(run: Path) -> TrainedRun:
    state = load_checkpoint(Path(run) / CHECKPOINT)
    config = TrainConfig.from_dict(state["config"])
    rig = load_rig()
    codec = ActionCodec(rig.action_joints, rig.neutral[rig.action_joints], state["codec_ranges"])
    agent = Agent(config.model, config.variant, state["styles"])
    agent.load_state_dict(state.get("averaged") or state["agent"])
    agent.eval()
    history = state["history"]
    training = {
        **state.get("meta", {}),
        "run": str(run),
        "config": config.to_dict(),
        "seed": config.seed,
        "epochs": state["epoch"],
        "sampleEpisodes": history["episodes"],
        "wallTimeS": round(history["wall_s"], 1),
        "lossHistory": history["losses"][-1:],
    }
    return TrainedRun(
        Path(run),
        agent,
        rig,
        codec,
        config,
        state["styles"],
        state["style_types"],
        state["hand_shapes"],
        state["stance"],
        training,
        history,
    )
