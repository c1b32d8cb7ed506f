"""Writes tests/fixtures/agent-tiny/ and agent-tiny-single-state/: tiny agents with seeded,
untrained weights exported to the ONNX contract, with the parity vectors the runtime tests replay
(torch's actions over 100 steps).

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

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures"
TINY = ModelConfig(task_size=8, behaviour_size=8, stochastic_size=4, hidden_size=16)


def main() -> None:
    rig = load_rig()
    codec = default_codec(rig)
    training = {
        "command": "python -m rlanimate.fixture_agent",
        "note": "untrained weights, for runtime tests",
        "meanFrames": {"point": 60, "wave": 80},
    }
    # The single-state ablation feeds back the real description: the runtime's other path.
    for variant, name in (("rlanimate", "agent-tiny"), ("single-state", "agent-tiny-single-state")):
        torch.manual_seed(5)
        config = TrainConfig(epochs=1, seed=5, model=TINY, variant=variant)
        out = FIXTURES / name
        export(Agent(TINY, variant), rig, codec, config, out, training, {}, fixture=out / "parity.json")
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
