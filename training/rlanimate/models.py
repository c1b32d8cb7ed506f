"""The three models of the paper's Figure 2, one module each, with named results.

objective o_t --Portrayal--> d_t (self-description of the next ideal pose)
h_t = f1(h_{t-1}, o_t)                               task state, deterministic (GRU)
g_t = f2(h_t, z_{t-1}, a_{t-1})                      behaviour state, deterministic part (GRU)
p(z_t | g_t), q(z_t | g_t, d_t)                      behaviour state, Gaussian part
a_t ~ Beta(alpha, beta) = Animation(h_t, g_t, z_t)   the pose, 45 numbers in [0, 1]
"""

from __future__ import annotations

from typing import NamedTuple

import torch
import torch.nn.functional as F
from torch import nn

from .config import ModelConfig

OBJECTIVE_SIZE = 6
DESCRIPTION_SIZE = 42
ACTION_SIZE = 45


def mlp(inputs: int, hidden: int, outputs: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Linear(inputs, hidden), nn.ELU(), nn.Linear(hidden, hidden), nn.ELU(), nn.Linear(hidden, outputs)
    )


class PortrayalModel(nn.Module):
    """p(d | o): the mean description for an objective (a Gaussian of fixed std)."""

    def __init__(self, config: ModelConfig):
        super().__init__()
        self.net = mlp(OBJECTIVE_SIZE, config.hidden_size, DESCRIPTION_SIZE)

    def forward(self, objective: torch.Tensor) -> torch.Tensor:
        return self.net(objective)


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


class BehaviourModel(nn.Module):
    """The latent dynamics: task GRU f1, behaviour GRU f2, and the prior and posterior of z.

    With `single_dynamics`, f1 is dropped and the objective goes straight into f2: one latent
    space with deterministic and stochastic parts (the paper's "single dynamics space")."""

    def __init__(
        self, config: ModelConfig, single_dynamics: bool = False, posterior_input: int = DESCRIPTION_SIZE
    ):
        super().__init__()
        self.config = config
        self.single_dynamics = single_dynamics
        task = 0 if single_dynamics else config.task_size
        self.f1 = None if single_dynamics else nn.GRUCell(OBJECTIVE_SIZE, config.task_size)
        f2_in = (OBJECTIVE_SIZE if single_dynamics else task) + config.stochastic_size + ACTION_SIZE
        self.f2_in = nn.Sequential(nn.Linear(f2_in, config.behaviour_size), nn.ELU())
        self.f2 = nn.GRUCell(config.behaviour_size, config.behaviour_size)
        self.prior = mlp(config.behaviour_size, config.hidden_size, 2 * config.stochastic_size)
        self.posterior = mlp(
            config.behaviour_size + posterior_input, config.hidden_size, 2 * config.stochastic_size
        )

    def initial_state(self, batch: int, dtype=torch.float32) -> BehaviourState:
        c = self.config
        zeros = lambda n: torch.zeros(batch, n, dtype=dtype)  # noqa: E731
        return BehaviourState(
            zeros(0 if self.single_dynamics else c.task_size),
            zeros(c.behaviour_size),
            zeros(c.stochastic_size),
        )

    def _gaussian(self, raw: torch.Tensor) -> Gaussian:
        mean, std = raw.chunk(2, dim=-1)
        return Gaussian(mean, F.softplus(std) + self.config.min_std)

    def forward(
        self,
        previous: BehaviourState,
        objective: torch.Tensor,
        description: torch.Tensor,
        action_prev: torch.Tensor,
        noise: torch.Tensor | None = None,
    ) -> BehaviourStep:
        """One step t: (state_{t-1}, o_t, d_t, a_{t-1}) -> state_t. `noise` scales the posterior
        std (None draws it; zeros give the mean)."""
        if self.f1 is None:
            h = previous.h
            f2_task = objective
        else:
            h = self.f1(objective, previous.h)
            f2_task = h
        g = self.f2(self.f2_in(torch.cat((f2_task, previous.z, action_prev), -1)), previous.g)
        prior = self._gaussian(self.prior(g))
        posterior = self._gaussian(self.posterior(torch.cat((g, description), -1)))
        if noise is None:
            noise = torch.randn_like(posterior.mean)
        z = posterior.mean + posterior.std * noise
        return BehaviourStep(BehaviourState(h, g, z), prior, posterior)


class BetaParams(NamedTuple):
    alpha: torch.Tensor
    beta: torch.Tensor

    @property
    def mean(self) -> torch.Tensor:
        return self.alpha / (self.alpha + self.beta)


class AnimationModel(nn.Module):
    """p(a | h, b): a Beta per action component, alpha and beta = softplus(.) + 1."""

    def __init__(self, config: ModelConfig, single_dynamics: bool = False):
        super().__init__()
        task = 0 if single_dynamics else config.task_size
        self.net = mlp(
            task + config.behaviour_size + config.stochastic_size, config.hidden_size, 2 * ACTION_SIZE
        )

    def concentrations(self, state: BehaviourState) -> torch.Tensor:
        """alpha then beta, side by side [.., 2A]: one tensor, so an exported graph needs no split."""
        return F.softplus(self.net(torch.cat(state, -1))) + 1.0

    def forward(self, state: BehaviourState) -> BetaParams:
        alpha, beta = self.concentrations(state).chunk(2, dim=-1)
        return BetaParams(alpha, beta)


class Agent(nn.Module):
    """The three models together, for one variant of the paper's ablations."""

    def __init__(self, config: ModelConfig, variant: str = "rlanimate"):
        super().__init__()
        self.variant = variant
        single_dynamics = variant == "single-dynamics"
        self.portrayal = PortrayalModel(config)
        self.behaviour = BehaviourModel(config, single_dynamics)
        self.animation = AnimationModel(config, single_dynamics)

    def posterior_input(
        self, objective: torch.Tensor, real_prev: torch.Tensor, portrayed: torch.Tensor | None = None
    ) -> torch.Tensor:
        """What the posterior is conditioned on: the portrayal model's self-description d_t
        (`portrayed` where the caller computed it for many steps at once), or for the
        single-state ablation the real description d'_{t-1} of the pose already reached."""
        if self.variant == "single-state":
            return real_prev
        return self.portrayal(objective) if portrayed is None else portrayed
