"""Running an agent: the per-step loop shared by rollouts, chunk updates and evaluation."""

from __future__ import annotations

from typing import NamedTuple

import torch

from .environment import FKEnvironment
from .models import Agent, BehaviourState, BehaviourStep, BetaParams


class StepOutput(NamedTuple):
    step: BehaviourStep
    beta: BetaParams
    action: torch.Tensor  # the Beta mean, [B, 45]
    real: torch.Tensor  # d'_t, [B, 42]


def agent_step(
    agent: Agent,
    env: FKEnvironment,
    state: BehaviourState,
    objective: torch.Tensor,
    action_prev: torch.Tensor,
    real_prev: torch.Tensor,
    noise: torch.Tensor,
    describe: bool = True,
    portrayed: torch.Tensor | None = None,
) -> StepOutput:
    """One step of Algorithm 1's inner loop (lines 10-13): update h_t from o_t, infer the
    behaviour posterior from the self-description d_t, generate a_t, collect d'_t.
    `portrayed` is d_t where the caller computed the portrayal for many steps at once."""
    posterior_input = agent.posterior_input(objective, real_prev, portrayed)
    step = agent.behaviour(state, objective, posterior_input, action_prev, noise)
    beta = agent.animation(step.state)
    action = beta.mean
    real = env.describe(action) if describe else real_prev
    return StepOutput(step, beta, action, real)


@torch.no_grad()
def generate(
    agent: Agent,
    env: FKEnvironment,
    objectives: torch.Tensor,
    noise_scale: float = 0.0,
    generator: torch.Generator | None = None,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Runs the agent over objective sequences [B, N, 6] from rest; returns actions [B, N, 45]
    and real descriptions [B, N, 42]. Zero noise gives the deterministic portrayal."""
    batch, frames, _ = objectives.shape
    state = agent.behaviour.initial_state(batch)
    a = env.neutral_action.expand(batch, -1)
    d = env.neutral_description.expand(batch, -1)
    actions, reals = [], []
    z = agent.behaviour.config.stochastic_size
    for t in range(frames):
        noise = (
            torch.zeros(batch, z)
            if noise_scale == 0
            else noise_scale * torch.randn(batch, z, generator=generator)
        )
        out = agent_step(agent, env, state, objectives[:, t], a, d, noise)
        state, a, d = out.step.state, out.action, out.real
        actions.append(a)
        reals.append(d)
    return torch.stack(actions, 1), torch.stack(reals, 1)
