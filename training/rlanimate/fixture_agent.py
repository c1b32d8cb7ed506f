"""Writes tests/fixtures/agent-tiny/ and agent-tiny-single-state/: tiny agents with seeded,
untrained weights exported to the ONNX contract, with the parity vectors the runtime tests replay
(torch's actions over 100 steps).

Run: python -m rlanimate.fixture_agent
"""

from __future__ import annotations

from pathlib import Path

import torch

from .checkpoint import TrainedRun
from .codec import default_codec
from .config import SIZES, TrainConfig
from .export import export
from .hand_shapes import hand_shapes_of
from .models import Agent
from .rig import load_rig

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures"
STYLES = {"tiny-point-a": "point", "tiny-point-b": "point", "tiny-wave": "wave"}


def main() -> None:
    rig = load_rig()
    codec = default_codec(rig)
    training = {
        "command": "python -m rlanimate.fixture_agent",
        "note": "Untrained weights, for runtime tests",
        "meanFrames": {"point": 60, "wave": 80},
    }
    # The single-state ablation feeds back the real description: the runtime's other path.
    for variant, name in (("rlanimate", "agent-tiny"), ("single-state", "agent-tiny-single-state")):
        torch.manual_seed(5)
        config = TrainConfig(epochs=1, seed=5, model=SIZES["tiny"], variant=variant)
        agent = Agent(config.model, variant, list(STYLES))
        run = TrainedRun(
            path=Path(name),
            agent=agent,
            rig=rig,
            codec=codec,
            config=config,
            styles=list(STYLES),
            style_types=STYLES,
            hand_shapes=hand_shapes_of([], rig),
            stance=rig.neutral.clone(),
            training=training,
            history={"scores": []},
        )
        out = FIXTURES / name
        export(run, out, {}, fixture=out / "parity.json")
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
