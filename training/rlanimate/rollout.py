"""Running an agent: one step of Algorithm 1's inner loop, and whole portrayals from a start
pose (rollouts at collection, burn-in at update, evaluation and export checks)."""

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
    condition: torch.Tensor,
    action_prev: torch.Tensor,
    real_prev: torch.Tensor,
    noise: torch.Tensor,
    describe: bool = True,
    portrayed: torch.Tensor | None = None,
    task_input: torch.Tensor | None = None,
) -> StepOutput:
    """Lines 10-13: update h_t from o_t, infer the behaviour posterior from the self-description
    d_t, generate a_t, collect d'_t. `portrayed` is d_t where the caller computed the portrayal
    for many steps at once (and `task_input` x_t); without `describe` the environment is not
    asked (d'_t unused)."""
    posterior_input = agent.posterior_input(objective, condition, real_prev, portrayed)
    step = agent.behaviour(state, objective, condition, posterior_input, action_prev, noise, task_input)
    beta = agent.animation(step.state, agent.start_in(condition))
    action = beta.mean
    real = env.describe(action) if describe else real_prev
    return StepOutput(step, beta, action, real)


@torch.no_grad()
def portray(
    agent: Agent,
    env: FKEnvironment,
    objectives: torch.Tensor,
    condition: torch.Tensor,
    start: torch.Tensor,
    noise_scale: float = 0.0,
    generator: torch.Generator | None = None,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Runs the agent over objective sequences [B, N, 6] with conditions [B, C] from start
    poses [B, 45]; returns actions [B, N, 45] and real descriptions [B, N, 42]. Zero noise gives
    the deterministic portrayal."""
    batch, frames, _ = objectives.shape
    state = agent.behaviour.initial_state(batch)
    a, d = start, env.describe(start)
    actions, reals = [], []
    z = agent.behaviour.config.stochastic_size
    for t in range(frames):
        noise = (
            torch.zeros(batch, z)
            if noise_scale == 0
            else noise_scale * torch.randn(batch, z, generator=generator)
        )
        out = agent_step(agent, env, state, objectives[:, t], condition, a, d, noise)
        state, a, d = out.step.state, out.action, out.real
        actions.append(a)
        reals.append(d)
    return torch.stack(actions, 1), torch.stack(reals, 1)
