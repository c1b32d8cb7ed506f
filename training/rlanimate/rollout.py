"""The recurrence of Algorithm 1's inner loop, written once: `recurrent_step` is step t (lines
10-13), and every caller runs it: collection (`rollout_episodes`), the burn-in and the chunk
losses of an update (losses.py), evaluation (`portray`) and the export's parity check.

Step t reads x_t = [o_t, c, clock_t], the task state h_t = f1(h_{t-1}, x_t), the posterior's
input (d_t, or d'_{t-1} for the single-state ablation) and the carry of step t-1 (the behaviour
state and a_{t-1}). f1 reads only x_t, so a caller that knows a whole sequence of x_t computes
its task states in one call (`task_states`); `agent_step` computes them one step at a time."""

from __future__ import annotations

from typing import NamedTuple

import torch

from .environment import FKEnvironment
from .models import Agent, BehaviourState, BetaParams, Gaussian, step_input


class Carry(NamedTuple):
    """What step t reads of step t-1."""

    state: BehaviourState  # h_{t-1}, g_{t-1}, z_{t-1}
    action: torch.Tensor  # a_{t-1}, [B, 45] (the clip's motion under teacher forcing)
    real: torch.Tensor  # d'_{t-1}, [B, 42]; kept current only where the posterior reads it


class Step(NamedTuple):
    carry: Carry  # what step t+1 reads
    posterior: Gaussian  # q(z_t | g_t, .)
    beta: BetaParams  # p(a_t | h_t, b_t)
    action: torch.Tensor  # a_t, the Beta mean [B, 45]


def initial_carry(agent: Agent, env: FKEnvironment, start: torch.Tensor) -> Carry:
    """h_0 = g_0 = z_0 = 0 and a_{-1} the start pose [B, 45]."""
    return Carry(agent.behaviour.initial_state(start.shape[0]), start, env.describe(start))


def task_states(agent: Agent, x: torch.Tensor, h0: torch.Tensor) -> torch.Tensor:
    """h_1..h_L [B, L, H] from x_1..x_L [B, L, X] in one call (h_0 repeated where the ablation
    has no f1)."""
    f1 = agent.behaviour.f1
    if f1 is None:
        return h0[:, None].expand(-1, x.shape[1], -1)
    return f1.sequence(x, h0)


def recurrent_step(
    agent: Agent,
    env: FKEnvironment,
    carry: Carry,
    x: torch.Tensor,
    h: torch.Tensor,
    portrayed: torch.Tensor | None,
    start: torch.Tensor,
    noise: torch.Tensor | None,
    motion: torch.Tensor | None = None,
) -> Step:
    """Step t of the recurrence, given x_t, h_t and d_t (`portrayed`; unused where the posterior
    reads d'_{t-1}): g_t, the posterior and z_t, then the Beta over a_t about the start pose.
    `noise` scales the posterior's std (zeros: its mean; None: a draw). Under teacher forcing
    (the supervised ablation) the next step reads `motion`, the clip's a_t."""
    ablation = agent.ablation
    description = portrayed if ablation.portrayal_posterior else carry.real
    g, posterior, z = agent.behaviour.dynamics(h, x, carry.state, description, carry.action, noise)
    state = BehaviourState(h, g, z)
    beta = agent.animation(state, start)
    action = beta.mean
    fed = motion if not ablation.own_actions and motion is not None else action
    real = carry.real if ablation.portrayal_posterior else env.describe(action)
    return Step(Carry(state, fed, real), posterior, beta, action)


def agent_step(
    agent: Agent,
    env: FKEnvironment,
    carry: Carry,
    objective: torch.Tensor,
    condition: torch.Tensor,
    noise: torch.Tensor | None,
) -> Step:
    """Step t from o_t [B, 6] and c [B, C] alone, as the runtime steps: x_t, h_t and d_t for this
    step only, then `recurrent_step`."""
    x = step_input(objective, condition, agent.config.style_size)
    f1 = agent.behaviour.f1
    h = carry.state.h if f1 is None else f1.step(x, carry.state.h)
    portrayed = agent.portrayal(objective, condition) if agent.ablation.portrayal_posterior else None
    return recurrent_step(agent, env, carry, x, h, portrayed, agent.start_in(condition), noise)


class Sequence(NamedTuple):
    """What a rollout over whole sequences needs at each step, computed for all steps at once."""

    x: torch.Tensor  # [B, L, X]
    h: torch.Tensor  # [B, L, H]
    portrayed: torch.Tensor  # [B, L, 42]


def sequence_inputs(
    agent: Agent, objectives: torch.Tensor, condition: torch.Tensor, h0: torch.Tensor
) -> Sequence:
    """x_t, h_t and d_t for objective sequences [B, L, 6] under conditions [B, C]: each depends
    on o and c alone, so one call each."""
    conditions = condition[:, None].expand(-1, objectives.shape[1], -1)
    x = step_input(objectives, conditions, agent.config.style_size)
    return Sequence(x, task_states(agent, x, h0), agent.portrayal(objectives, conditions))


def unroll(
    agent: Agent,
    env: FKEnvironment,
    carry: Carry,
    inputs: Sequence,
    start: torch.Tensor,
    noise: torch.Tensor,
    motion: torch.Tensor | None = None,
) -> tuple[Carry, list[Step]]:
    """`recurrent_step` over every step of `inputs` from `carry`; noise [B, L, Z], motion
    [B, L, 45] for teacher forcing. With gradients where the caller has them on."""
    steps = []
    for t in range(inputs.x.shape[1]):
        step = recurrent_step(
            agent,
            env,
            carry,
            inputs.x[:, t],
            inputs.h[:, t],
            inputs.portrayed[:, t],
            start,
            noise[:, t],
            None if motion is None else motion[:, t],
        )
        carry = step.carry
        steps.append(step)
    return carry, steps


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
    carry = initial_carry(agent, env, start)
    z = agent.config.stochastic_size
    noise = (
        torch.zeros(batch, frames, z)
        if noise_scale == 0
        else noise_scale * torch.stack([torch.randn(batch, z, generator=generator) for _ in range(frames)], 1)
    )
    inputs = sequence_inputs(agent, objectives, condition, carry.state.h)
    _, steps = unroll(agent, env, carry, inputs, agent.start_in(condition), noise)
    actions = torch.stack([s.action for s in steps], 1)
    return actions, env.describe(actions.reshape(-1, actions.shape[-1])).reshape(batch, frames, -1)
