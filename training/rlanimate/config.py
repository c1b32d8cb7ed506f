"""Training configuration: model sizes, Algorithm 1's schedule and the loss settings."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Literal

Variant = Literal["rlanimate", "single-state", "single-dynamics", "supervised"]
Mode = Literal["point", "wave", "both"]
VARIANTS: tuple[str, ...] = ("rlanimate", "single-state", "single-dynamics", "supervised")
MODES: tuple[str, ...] = ("point", "wave", "both")
DRAWS: tuple[str, ...] = ("shuffled", "random")
# What runs saved before a setting existed did: they resume and report as they ran.
LEGACY = {"mirror": False, "draw": "random", "ema_decay": 0.0, "aim_weight": 0.0}


@dataclass(frozen=True)
class ModelConfig:
    # The shipped agent's sizes ("compact" in train.py's --size): a quarter of the arithmetic of
    # "full" per step, so 64 agents step within 2 ms, and it held out better in our runs.
    task_size: int = 64  # h, the deterministic task state (f1)
    behaviour_size: int = 64  # g, the deterministic part of the behaviour state (f2)
    stochastic_size: int = 16  # z, the Gaussian part of the behaviour state
    hidden_size: int = 128  # MLP width of the portrayal, prior, posterior and animation heads
    min_std: float = 0.1


@dataclass(frozen=True)
class TrainConfig:
    variant: str = "rlanimate"
    mode: str = "both"
    epochs: int = 100  # one episode per behaviour per epoch: 200 sample episodes for both
    updates_per_epoch: int = 60  # T
    chunks: int = 16  # C
    chunk_length: int = 40  # L
    learning_rate: float = 1e-3
    grad_clip: float = 5.0  # total gradient norm; the norms are heavy-tailed (median ~1, p99 ~30)
    huber_delta: float = 0.05  # L3, in action units ([0, 1] per component)
    kl_free_nats: float = 1.0  # L2 is max(free nats, KL) per step (PlaNet's free nats)
    kl_weight: float = 1.0
    description_weight: float = 10.0  # L1 weight (descriptions are in metres)
    beta_nll_weight: float = 0.001  # fits the Beta's concentration; L3 only fits its mean
    # L3 also on the poses FK reaches, one batched FK pass per update (train.pose_losses): on the
    # joint positions, which the score measures, and on the hands' directions (wrist to index),
    # which the pointing error measures. 0 turns a term off (the paper has neither).
    position_weight: float = 3.0
    position_delta: float = 0.01  # Huber threshold of the position term, metres
    aim_weight: float = 0.5  # over four seeds, better held out than 0.1 (docs/README.md)
    aim_delta: float = 0.02  # Huber threshold of the direction term, on unit vectors (about 1.1 degrees)
    burn_in: bool = True  # re-run each chunk's prefix with the current model to get its start state
    lr_decay: bool = True  # cosine decay of the learning rate to 5% over the run (late epochs settle)
    # Each episode also enters the buffer mirrored (the other arm): twice the clips' coverage of
    # targets and exaggerations per arm at no extra sample episodes (train.py, mirror.py).
    mirror: bool = True
    # Each waving episode's exaggeration is moved by a uniform draw in +-wave_jitter (clamped to
    # [0, 1]) in its objective, its motion unchanged. Held-out waves lie outside the training
    # exaggerations; at 0.1 the held-out score varies less by seed (docs/README.md). Off by
    # default: the shipped agent was trained without it, and its recorded command must rebuild it.
    wave_jitter: float = 0.0
    # "shuffled": each clip of a behaviour once per pass, in a new random order each pass;
    # "random": clips drawn with replacement (some are never drawn in 100 epochs).
    draw: str = "shuffled"
    # Evaluation and export use an exponential moving average of the weights over the updates
    # (Polyak averaging; 0 = the last weights): scores then drift less from epoch to epoch.
    ema_decay: float = 0.997
    seed: int = 1
    threads: int = 1  # the compact model trains faster on one torch thread (760 s) than on two (1046 s)
    model: ModelConfig = ModelConfig()

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise ValueError(f"variant must be one of {', '.join(VARIANTS)}, not {self.variant!r}")
        if not 0.0 <= self.ema_decay < 1.0:
            raise ValueError(f"ema_decay must be in [0, 1), not {self.ema_decay}")
        if not 0.0 <= self.wave_jitter <= 0.5:
            raise ValueError(f"wave_jitter must be in [0, 0.5], not {self.wave_jitter}")
        if self.draw not in DRAWS:
            raise ValueError(f"draw must be one of {', '.join(DRAWS)}, not {self.draw!r}")
        if self.mirror and not self.burn_in:
            raise ValueError("mirror needs burn_in: a mirrored episode has no stored recurrent states")
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, not {self.mode!r}")
        for f in ("epochs", "updates_per_epoch", "chunks", "chunk_length"):
            if getattr(self, f) < 1:
                raise ValueError(f"{f} must be at least 1, not {getattr(self, f)}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> TrainConfig:
        known = {f.name for f in fields(cls)}
        args = {k: v for k, v in {**LEGACY, **data}.items() if k in known and k != "model"}
        return cls(**args, model=ModelConfig(**data.get("model", {})))
