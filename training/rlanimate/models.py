"""The three models of the paper's Figure 2, one module each, with named results.

Each step t reads the paper's objective o_t and the gesture's condition c (constant over the
gesture: its style, the pose it starts from, and two cues; see objective.py and docs/contract.md):

x_t = [o_t, c, clock_t]  (clock: features of t/N and of the time in seconds, below)
x_t --Portrayal--> d_t                               self-description of the next ideal pose
h_t = f1(h_{t-1}, x_t)                               task state, deterministic (GRU)
g_t = f2(h_t, z_{t-1}, a_{t-1})                      behaviour state, deterministic part (GRU)
p(z_t | g_t), q(z_t | g_t, d_t)                      behaviour state, Gaussian part
a_t ~ Beta(alpha, beta) = Animation(h_t, g_t, z_t, s)  the pose, 45 numbers in [0, 1], about the start s

a_{-1} is the start pose, so the first step already knows where the body is.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import torch
import torch.nn.functional as F
from torch import nn

from .ablation import ablation as ablation_of
from .config import ModelConfig
from .objective import TEMPO_FRAMES
from .sizes import ACTION_SIZE, CUE_SIZE, DESCRIPTION_SIZE, FPS, OBJECTIVE_SIZE


def mlp(inputs: int, hidden: int, outputs: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Linear(inputs, hidden), nn.ELU(), nn.Linear(hidden, hidden), nn.ELU(), nn.Linear(hidden, outputs)
    )


def condition_size(config: ModelConfig) -> int:
    """Width of c: the style vector, the start pose (an action) and the cues."""
    return config.style_size + ACTION_SIZE + CUE_SIZE


# The gesture's clock, expanded inside the models: harmonics of the progress t/N and
# oscillations at fixed rates in seconds. A network fits a slow ramp long before it fits the
# sharp onsets and the 2-3 Hz swings of real clips (spectral bias); given these features it can
# place both from the first updates. t = (t/N) * N with N = TEMPO_FRAMES * exp(tempo).
HARMONICS = 8
RATES_HZ = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
CLOCK_SIZE = 2 * (HARMONICS + len(RATES_HZ))


def clock(objective: torch.Tensor, condition: torch.Tensor, style_size: int) -> torch.Tensor:
    """[..., CLOCK_SIZE] from the objective's t/N and the condition's tempo cue."""
    progress = objective[..., 5:6]
    tempo = condition[..., style_size + ACTION_SIZE + 1 : style_size + ACTION_SIZE + 2]
    seconds = progress * (TEMPO_FRAMES / FPS) * torch.exp(tempo)
    k = torch.arange(1, HARMONICS + 1, dtype=objective.dtype)
    rates = torch.tensor(RATES_HZ, dtype=objective.dtype)
    angles = torch.cat((math.pi * k * progress, 2 * math.pi * rates * seconds), -1)
    return torch.cat((torch.sin(angles), torch.cos(angles)), -1)


def step_input(objective: torch.Tensor, condition: torch.Tensor, style_size: int) -> torch.Tensor:
    """x_t = [o_t, c, clock_t]: what the portrayal model and f1 read."""
    return torch.cat((objective, condition, clock(objective, condition, style_size)), -1)


def step_input_size(config: ModelConfig) -> int:
    return OBJECTIVE_SIZE + condition_size(config) + CLOCK_SIZE


class PortrayalModel(nn.Module):
    """p(d | o, c): the mean description for an objective and condition (a Gaussian of fixed std)."""

    def __init__(self, config: ModelConfig):
        super().__init__()
        self.style_size = config.style_size
        self.net = mlp(step_input_size(config), config.hidden_size, DESCRIPTION_SIZE)

    def forward(self, objective: torch.Tensor, condition: torch.Tensor) -> torch.Tensor:
        return self.net(step_input(objective, condition, self.style_size))


class Gaussian(NamedTuple):
    mean: torch.Tensor
    std: torch.Tensor


class BehaviourState(NamedTuple):
    h: torch.Tensor  # task state
    g: torch.Tensor  # deterministic behaviour state
    z: torch.Tensor  # stochastic behaviour state (a posterior sample, or its mean)


class BehaviourStep(NamedTuple):
    state: BehaviourState
    prior: Gaussian
    posterior: Gaussian


class TaskGRU(nn.GRU):
    """f1: a GRU over x_t alone, so a whole chunk's task states come from one fused call
    (`sequence`), and a rollout's from `step`. The same gates and weights as a GRUCell."""

    def __init__(self, inputs: int, size: int):
        super().__init__(inputs, size, batch_first=True)

    def step(self, x: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        """h_t [B, H] from x_t [B, X] and h_{t-1}."""
        return super().forward(x[:, None], h[None])[1][0]

    def sequence(self, x: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        """h_1..h_L [B, L, H] from x_1..x_L [B, L, X] and h_0."""
        return super().forward(x, h[None])[0]


class BehaviourModel(nn.Module):
    """The latent dynamics: task GRU f1, behaviour GRU f2, and the prior and posterior of z.

    With `single_dynamics`, f1 is dropped and [o_t, c] goes straight into f2: one latent space
    with deterministic and stochastic parts (the paper's "single dynamics space")."""

    def __init__(self, config: ModelConfig, single_dynamics: bool = False):
        super().__init__()
        self.config = config
        self.single_dynamics = single_dynamics
        task_input = step_input_size(config)
        self.f1 = None if single_dynamics else TaskGRU(task_input, config.task_size)
        f2_in = (task_input if single_dynamics else config.task_size) + config.stochastic_size + ACTION_SIZE
        self.f2_in = nn.Sequential(nn.Linear(f2_in, config.behaviour_size), nn.ELU())
        self.f2 = nn.GRUCell(config.behaviour_size, config.behaviour_size)
        self.prior = mlp(config.behaviour_size, config.hidden_size, 2 * config.stochastic_size)
        self.posterior = mlp(
            config.behaviour_size + DESCRIPTION_SIZE, config.hidden_size, 2 * config.stochastic_size
        )

    @property
    def task_size(self) -> int:
        return 0 if self.single_dynamics else self.config.task_size

    def initial_state(self, batch: int, dtype=torch.float32) -> BehaviourState:
        c = self.config
        zeros = lambda n: torch.zeros(batch, n, dtype=dtype)  # noqa: E731
        return BehaviourState(zeros(self.task_size), zeros(c.behaviour_size), zeros(c.stochastic_size))

    def _gaussian(self, raw: torch.Tensor) -> Gaussian:
        mean, std = raw.chunk(2, dim=-1)
        return Gaussian(mean, F.softplus(std) + self.config.min_std)

    def forward(
        self,
        previous: BehaviourState,
        objective: torch.Tensor,
        condition: torch.Tensor,
        description: torch.Tensor,
        action_prev: torch.Tensor,
        noise: torch.Tensor | None = None,
        task_input: torch.Tensor | None = None,
    ) -> BehaviourStep:
        """One step t: (state_{t-1}, o_t, c, d_t, a_{t-1}) -> state_t. `noise` scales the
        posterior std (None draws it; zeros give the mean); `task_input` is x_t where the caller
        computed it for many steps at once."""
        if task_input is None:
            task_input = step_input(objective, condition, self.config.style_size)
        h = previous.h if self.f1 is None else self.f1.step(task_input, previous.h)
        g, posterior, z = self.dynamics(h, task_input, previous, description, action_prev, noise)
        return BehaviourStep(BehaviourState(h, g, z), self.prior_of(g), posterior)

    def dynamics(
        self,
        h: torch.Tensor,
        task_input: torch.Tensor,
        previous: BehaviourState,
        description: torch.Tensor,
        action_prev: torch.Tensor,
        noise: torch.Tensor | None,
    ) -> tuple[torch.Tensor, Gaussian, torch.Tensor]:
        """g_t, the posterior q(z_t | g_t, d_t) and z_t, given h_t (the part of a step that
        depends on the agent's own previous action)."""
        f2_task = task_input if self.f1 is None else h
        g = self.f2(self.f2_in(torch.cat((f2_task, previous.z, action_prev), -1)), previous.g)
        posterior = self._gaussian(self.posterior(torch.cat((g, description), -1)))
        if noise is None:
            noise = torch.randn_like(posterior.mean)
        return g, posterior, posterior.mean + posterior.std * noise

    def prior_of(self, g: torch.Tensor) -> Gaussian:
        """p(z_t | g_t); L2 needs it, a rollout does not."""
        return self._gaussian(self.prior(g))


class BetaParams(NamedTuple):
    alpha: torch.Tensor
    beta: torch.Tensor

    @property
    def mean(self) -> torch.Tensor:
        return self.alpha / (self.alpha + self.beta)


class AnimationModel(nn.Module):
    """p(a | h, b, s): a Beta per action component, about the start pose s.

    The mean is sigmoid(gate * logit(s) + delta), with gate = sigmoid(q) and delta, q and k the
    network's outputs, and the concentration KAPPA_MIN + softplus(k); alpha = mean * kappa,
    beta = (1 - mean) * kappa. Where the gate is open the output holds the stance the character
    stands in, so a gesture leaves from it and returns to it without the network having to
    reproduce it; where it closes (the stroke, the hold) the pose is the network's own, whatever
    the stance (the paper's head, alpha and beta = softplus(.) + 1, is the gate always closed)."""

    KAPPA_MIN = 20.0  # keeps alpha and beta above 1 for means within about [0.05, 0.95]
    EDGE = 0.01  # the start's action is clamped to [EDGE, 1 - EDGE] before its logit

    def __init__(self, config: ModelConfig, single_dynamics: bool = False):
        super().__init__()
        task = 0 if single_dynamics else config.task_size
        self.net = mlp(
            task + config.behaviour_size + config.stochastic_size, config.hidden_size, 3 * ACTION_SIZE
        )

    def concentrations(self, state: BehaviourState, start: torch.Tensor) -> torch.Tensor:
        """alpha then beta, side by side [.., 2A]: one tensor, so an exported graph needs no split."""
        raw = self.net(torch.cat(state, -1))
        delta, k, q = (
            raw[..., :ACTION_SIZE],
            raw[..., ACTION_SIZE : 2 * ACTION_SIZE],
            raw[..., 2 * ACTION_SIZE :],
        )
        s = start.clamp(self.EDGE, 1 - self.EDGE)
        mean = torch.sigmoid(torch.sigmoid(q) * (torch.log(s) - torch.log1p(-s)) + delta)
        kappa = self.KAPPA_MIN + F.softplus(k)
        return torch.cat((mean * kappa, (1 - mean) * kappa), -1)

    def forward(self, state: BehaviourState, start: torch.Tensor) -> BetaParams:
        alpha, beta = self.concentrations(state, start).chunk(2, dim=-1)
        return BetaParams(alpha, beta)


class StyleTable(nn.Module):
    """One learned vector per training style (the near-copy group a clip comes from), shared by
    its mirrored, re-aimed and re-scaled copies: an auto-decoder's latent codes."""

    def __init__(self, names: list[str], size: int):
        super().__init__()
        self.names = list(names)
        self.vectors = nn.Parameter(torch.randn(len(names), size))

    def forward(self, ids: torch.Tensor) -> torch.Tensor:
        return self.vectors[ids]


class Agent(nn.Module):
    """The three models together (and the style table), for one variant of the ablations."""

    def __init__(self, config: ModelConfig, variant: str = "rlanimate", styles: list[str] | None = None):
        super().__init__()
        self.config = config
        self.variant = variant
        self.ablation = ablation_of(variant)
        single_dynamics = not self.ablation.task_state
        self.portrayal = PortrayalModel(config)
        self.behaviour = BehaviourModel(config, single_dynamics)
        self.animation = AnimationModel(config, single_dynamics)
        self.styles = StyleTable(styles or ["default"], config.style_size) if config.style_size else None

    def condition(self, style_ids: torch.Tensor, start: torch.Tensor, cues: torch.Tensor) -> torch.Tensor:
        """c [B, C] from style indices [B], start actions [B, 45] and cues [B, 2]."""
        parts = [start, cues]
        if self.styles is not None:
            parts.insert(0, self.styles(style_ids))
        return torch.cat(parts, -1)

    def start_in(self, condition: torch.Tensor) -> torch.Tensor:
        """The start pose [B, 45] inside a condition."""
        s = self.config.style_size
        return condition[..., s : s + ACTION_SIZE]
