"""Writes tests/fixtures/agent-tiny/: a tiny agent with seeded, untrained weights exported to the
ONNX contract, with the parity vectors the runtime tests replay (torch's actions over 100 steps).

Run: python -m rlanimate.fixture_agent
"""

from __future__ import annotations

from pathlib import Path

import torch

from .codec import default_codec
from .config import ModelConfig, TrainConfig
from .export import export
from .models import Agent
from .rig import load_rig

OUT = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "agent-tiny"
TINY = ModelConfig(task_size=8, behaviour_size=8, stochastic_size=4, hidden_size=16)


def main() -> None:
    torch.manual_seed(5)
    rig = load_rig()
    codec = default_codec(rig)
    config = TrainConfig(epochs=1, seed=5, model=TINY)
    agent = Agent(TINY, "rlanimate")
    training = {
        "command": "python -m rlanimate.fixture_agent",
        "note": "untrained weights, for runtime tests",
        "meanFrames": {"point": 60, "wave": 80},
    }
    export(agent, rig, codec, config, OUT, training, {}, fixture=OUT / "parity.json")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
