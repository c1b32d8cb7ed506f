"""Training configuration: model sizes, Algorithm 1's schedule, the loss settings and the
augmentations. A recipe file (training/recipes/*.toml) names the values that differ from these
defaults; a run records the recipe it was trained with."""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

from .ablation import ABLATIONS, Ablation

MODES: tuple[str, ...] = ("point", "wave", "both")
RECIPES = Path(__file__).resolve().parents[1] / "recipes"


@dataclass(frozen=True)
class ModelConfig:
    task_size: int = 64  # h, the deterministic task state (f1)
    behaviour_size: int = 64  # g, the deterministic part of the behaviour state (f2)
    stochastic_size: int = 16  # z, the Gaussian part of the behaviour state
    hidden_size: int = 128  # MLP width of the portrayal, prior, posterior and animation heads
    style_size: int = 8  # the style vector in the condition; 0 drops the style input
    min_std: float = 0.1


SIZES = {
    "compact": ModelConfig(),
    "full": ModelConfig(task_size=128, behaviour_size=128, hidden_size=256),
    "tiny": ModelConfig(task_size=8, behaviour_size=8, stochastic_size=4, hidden_size=16, style_size=2),
}


@dataclass(frozen=True)
class TrainConfig:
    variant: str = "rlanimate"
    mode: str = "both"
    epochs: int = 100
    draws: int = 1  # sample episodes per behaviour per epoch (the paper's: 1, 200 in 100 epochs)
    updates_per_epoch: int = 60  # T
    chunks: int = 16  # C
    chunk_length: int = 40  # L
    learning_rate: float = 1e-3
    lr_decay: bool = True  # cosine decay of the learning rate to 5% over the run
    grad_clip: float = 5.0  # total gradient norm; the norms are heavy-tailed
    huber_delta: float = 0.05  # L3, in action units ([0, 1] per component)
    kl_free_nats: float = 1.0  # L2 is max(free nats, KL) per step (PlaNet's free nats)
    kl_weight: float = 1.0
    description_weight: float = 10.0  # L1 weight (descriptions are in metres)
    beta_nll_weight: float = 0.001  # fits the Beta's concentration; L3 only fits its mean
    # L3 on the poses FK reaches: the metric joints (metres) and the visible finger (unit vectors).
    position_weight: float = 3.0
    position_delta: float = 0.01
    finger_weight: float = 0.5
    finger_delta: float = 0.02  # about 1.1 degrees
    style_weight: float = 0.001  # on the style vectors' squared norm
    # The task terms (losses.py `task_terms`): the visible finger on the target at the hold, the
    # hold steady, the hands out of the torso and head (and, waving, clear of the face). A share
    # of pointing draws are task episodes: a target no clip was aimed at, and no motion to imitate.
    task_probability: float = 0.0
    aim_weight: float = 0.0
    aim_delta: float = 0.035  # the finger's chord to the target's direction, about 2 degrees
    steady_weight: float = 0.0
    steady_delta: float = 0.002  # metres a step of the fingertip over the hold
    body_weight: float = 0.0
    body_delta: float = 0.01  # metres of overlap
    body_margin_m: float = 0.01  # the gap kept between a hand and the torso or head
    face_clearance_m: float = 0.10  # the gap kept between a waving hand and the head
    style_lr_scale: float = 10.0  # the style table's learning rate over the rest's
    # Each episode also enters the buffer mirrored (the other arm), at no extra sample episode.
    mirror: bool = True
    # Augmentations of each drawn clip, each with its probability: a pointing clip re-aimed at a
    # target drawn anywhere a person could point (reaim.py: azimuth +-80, elevation -30..60
    # degrees, 0.4..3 m), so the agent sees near and far targets the clips do not hold; begun from
    # another training clip's stance; played at another length (a factor from `resample_range`).
    reaim_probability: float = 0.5
    restart_probability: float = 0.5
    resample_probability: float = 0.5
    resample_range: tuple[float, float] = (0.4, 1.5)
    # Evaluation and export use an exponential moving average of the weights (0: the last ones).
    ema_decay: float = 0.997
    seed: int = 1
    threads: int = 1
    model: ModelConfig = ModelConfig()

    def __post_init__(self) -> None:
        if self.variant not in ABLATIONS:
            raise ValueError(f"variant must be one of {', '.join(ABLATIONS)}, not {self.variant!r}")
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, not {self.mode!r}")
        if not 0.0 <= self.ema_decay < 1.0:
            raise ValueError(f"ema_decay must be in [0, 1), not {self.ema_decay}")
        for f in ("reaim_probability", "restart_probability", "resample_probability", "task_probability"):
            if not 0.0 <= getattr(self, f) <= 1.0:
                raise ValueError(f"{f} must be in [0, 1], not {getattr(self, f)}")
        lo, hi = self.resample_range
        if not 0.1 <= lo <= hi <= 4.0:
            raise ValueError(f"resample_range must be 0.1 <= lo <= hi <= 4, not {self.resample_range}")
        for f in ("epochs", "draws", "updates_per_epoch", "chunks", "chunk_length"):
            if getattr(self, f) < 1:
                raise ValueError(f"{f} must be at least 1, not {getattr(self, f)}")

    @property
    def ablation(self) -> Ablation:
        """What this run's variant turns off."""
        return ABLATIONS[self.variant]

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> TrainConfig:
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"unknown training settings: {', '.join(unknown)}")
        args = {k: v for k, v in data.items() if k != "model"}
        if "resample_range" in args:
            args["resample_range"] = tuple(args["resample_range"])
        model = data.get("model", {})
        if isinstance(model, str):
            if model not in SIZES:
                raise ValueError(f"model size must be one of {', '.join(SIZES)}, not {model!r}")
            model_config = SIZES[model]
        else:
            model_known = {f.name for f in fields(ModelConfig)}
            bad = sorted(set(model) - model_known)
            if bad:
                raise ValueError(f"unknown model settings: {', '.join(bad)}")
            model_config = replace(SIZES["compact"], **model)
        return cls(**args, model=model_config)


def load_recipe(path: Path) -> TrainConfig:
    """A recipe file: TOML with TrainConfig's fields (and [model] with ModelConfig's, or
    `model = "tiny"`)."""
    path = Path(path)
    if not path.exists() and (RECIPES / f"{path}.toml").exists():
        path = RECIPES / f"{path}.toml"
    try:
        data = tomllib.loads(path.read_text())
    except OSError as e:
        raise ValueError(f"{path}: cannot read the recipe ({e.strerror})") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not a TOML recipe ({e})") from None
    try:
        return TrainConfig.from_dict(data)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: {e}") from None
