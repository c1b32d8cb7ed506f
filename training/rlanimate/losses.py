"""The loss of Algorithm 1 line 18 on a batch of chunks: L1 + L2 + L3 (eq. 4 to 7) and the
terms beyond the paper, each returned by name.

- L1 (eq. 5): MSE between the real descriptions d' in the buffer and the portrayal E[p(d|o)].
- L2 (eq. 6): KL(posterior || prior) of the behaviour state, at least `kl_free_nats` per step.
- L3 (eq. 7): Huber between the clip's motion m_t and the agent's actions, backpropagated
  through the rollout (the agent's own actions feed the next step) into the portrayal model.
- beyond the paper: L3 also on the poses FK reaches, on the ten metric joints (`position`) and
  on the gesturing hand's visible finger (`finger`, base to tip with the hand shape the runtime
  shows, weighted as it shows); the Beta's negative log-likelihood (`beta_nll`, which fits its
  concentration where L3 fits only its mean); and the style vectors' squared norm (`style`),
  which keeps the style table a compact space.
"""

from __future__ import annotations

from typing import NamedTuple

import torch
import torch.nn.functional as F

from .buffer import Chunk
from .config import TrainConfig
from .environment import FKEnvironment
from .hand_shapes import shape_weight
from .models import Agent, BehaviourState, step_input


class Losses(NamedTuple):
    total: torch.Tensor
    description: torch.Tensor  # L1
    kl: torch.Tensor  # L2
    imitation: torch.Tensor  # L3
    beta_nll: torch.Tensor
    position: torch.Tensor
    finger: torch.Tensor
    style: torch.Tensor

    def numbers(self) -> dict[str, float]:
        return {k: float(v.detach()) for k, v in self._asdict().items()}


def kl_divergence(q_mean, q_std, p_mean, p_std) -> torch.Tensor:
    """KL(q || p) of diagonal Gaussians, summed over the last axis."""
    return (torch.log(p_std / q_std) + (q_std**2 + (q_mean - p_mean) ** 2) / (2 * p_std**2) - 0.5).sum(-1)


def beta_nll(alpha: torch.Tensor, beta: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    x = x.clamp(1e-3, 1 - 1e-3)
    log_b = torch.lgamma(alpha) + torch.lgamma(beta) - torch.lgamma(alpha + beta)
    return -((alpha - 1) * torch.log(x) + (beta - 1) * torch.log1p(-x) - log_b)


def pose_terms(
    env: FKEnvironment, actions: torch.Tensor, chunk: Chunk, config: TrainConfig
) -> tuple[torch.Tensor, torch.Tensor]:
    """Huber losses (each in units of its delta) between the poses FK gives for actions
    [C, L, 45] and the clip's, over all C * L poses in one FK pass: on the metric joints'
    positions, and on the gesturing hand's visible finger, weighted by how much of the hand
    shape shows."""
    flat = actions.reshape(-1, actions.shape[-1])
    mask = chunk.mask.reshape(-1)
    got, fingers = env.joints_and_fingers(flat, chunk.shape.reshape(-1, 4, 4))
    want = chunk.positions.reshape(got.shape)
    miss = F.huber_loss(got, want, delta=config.position_delta, reduction="none").mean((1, 2))
    position = (miss * mask).sum() / mask.sum() / config.position_delta
    off = F.huber_loss(
        fingers, chunk.fingers.reshape(fingers.shape), delta=config.finger_delta, reduction="none"
    )
    weight = shape_weight(chunk.objective[..., 5].reshape(-1))[:, None] * chunk.gesturing.repeat_interleave(
        actions.shape[1], 0
    )
    weight = weight * mask[:, None]
    finger = (off.sum(-1) * weight).sum() / (3 * weight.sum()).clamp_min(1e-6) / config.finger_delta
    return position, finger


@torch.no_grad()
def burn_in(
    agent: Agent, env: FKEnvironment, chunk: Chunk, condition: torch.Tensor, config: TrainConfig
) -> tuple[BehaviourState, torch.Tensor, torch.Tensor]:
    """The state each chunk starts from, recomputed by the current model from the episode's
    start pose over its first k steps (states stored at rollout time go stale as it learns).
    f1's task states come from one call over the prefixes; the rest runs longest offset first,
    so step t computes only the rows still burning in."""
    n = chunk.offset.shape[0]
    order = torch.argsort(chunk.offset, descending=True)
    offsets = chunk.offset[order]
    cond = condition[order]
    behaviour = agent.behaviour
    state = behaviour.initial_state(n)
    a = chunk.start[order].clone()
    d = env.describe(a)
    steps = int(offsets[0]) if n else 0
    if steps == 0:
        return state, chunk.start.clone(), d
    single_state = config.variant == "single-state"
    supervised = config.variant == "supervised"
    objective = chunk.prefix_objective[order, :steps]
    motion = chunk.prefix_motion[order, :steps]
    x = step_input(objective, cond[:, None].expand(-1, steps, -1), config.model.style_size)
    hs = None if behaviour.f1 is None else behaviour.f1.sequence(x, state.h)
    portrayed = None if single_state else agent.portrayal(objective, cond[:, None].expand(-1, steps, -1))
    start = agent.start_in(cond)
    g, z = state.g, state.z
    zero = torch.zeros(n, config.model.stochastic_size)
    for t in range(steps):
        live = int((offsets > t).sum())
        h = state.h[:live] if hs is None else hs[:live, t]
        previous = BehaviourState(h, g[:live], z[:live])
        description = d[:live] if single_state else portrayed[:live, t]
        g_t, _, z_t = behaviour.dynamics(h, x[:live, t], previous, description, a[:live], zero[:live])
        action = agent.animation(BehaviourState(h, g_t, z_t), start[:live]).mean
        g, z = g.clone(), z.clone()
        g[:live], z[:live] = g_t, z_t
        a[:live] = motion[:live, t] if supervised else action
        if single_state:
            d[:live] = env.describe(action)
    h = state.h if hs is None else hs[torch.arange(n), (offsets - 1).clamp(min=0)]
    h = torch.where((offsets > 0)[:, None], h, state.h)
    back = torch.argsort(order)
    return BehaviourState(h[back], g[back], z[back]), a[back], d[back]


def chunk_losses(
    agent: Agent, env: FKEnvironment, chunk: Chunk, config: TrainConfig, generator: torch.Generator
) -> Losses:
    supervised = config.variant == "supervised"
    condition = agent.condition(chunk.style, chunk.start, chunk.cues)
    # The burn-in sees the condition without gradient; the chunk's steps carry it.
    state, a_prev, d_prev = burn_in(agent, env, chunk, condition.detach(), config)
    length = chunk.objective.shape[1]
    steps_condition = condition[:, None].expand(-1, length, -1)
    # d_t and x_t depend on the objective and condition alone: one call for the whole chunk.
    portrayed = agent.portrayal(chunk.objective, steps_condition)
    task_inputs = step_input(chunk.objective, steps_condition, config.model.style_size)
    zero = torch.zeros(())
    behaviour = agent.behaviour
    # f1 reads only x_t: the chunk's task states in one call.
    hs = None if behaviour.f1 is None else behaviour.f1.sequence(task_inputs, state.h)
    start = agent.start_in(condition)
    single_state = config.variant == "single-state"
    actions, alphas, betas, posteriors, gs = [], [], [], [], []
    for t in range(length):
        noise = torch.randn(chunk.objective.shape[0], config.model.stochastic_size, generator=generator)
        h = state.h if hs is None else hs[:, t]
        description = d_prev if single_state else portrayed[:, t]
        g, posterior, z = behaviour.dynamics(h, task_inputs[:, t], state, description, a_prev, noise)
        state = BehaviourState(h, g, z)
        beta = agent.animation(state, start)
        action = beta.mean
        actions.append(action)
        alphas.append(beta.alpha)
        betas.append(beta.beta)
        posteriors.append(posterior)
        gs.append(g)
        # Teacher forcing for the supervised ablation; the agent's own actions otherwise, so
        # L3's gradient flows back through the rollout (and through d_t into the portrayal).
        a_prev = chunk.motion[:, t] if supervised else action
        if single_state:
            d_prev = env.describe(action)
    priors = behaviour.prior_of(torch.stack(gs, 1))
    # The per-step terms over all steps at once, [C, L], padding masked out.
    mask, steps = chunk.mask, chunk.mask.sum()
    action = torch.stack(actions, 1)
    huber = F.huber_loss(action, chunk.motion, delta=config.huber_delta, reduction="none").mean(-1)
    imitation = (huber * mask).sum() / steps / config.huber_delta
    nll = (
        beta_nll(torch.stack(alphas, 1), torch.stack(betas, 1), chunk.motion).mean(-1) * mask
    ).sum() / steps
    step_kl = kl_divergence(
        torch.stack([q.mean for q in posteriors], 1),
        torch.stack([q.std for q in posteriors], 1),
        priors.mean,
        priors.std,
    )
    # Free nats per step, on the step's mean over its chunks (PlaNet's).
    live = mask.sum(0)
    per_step = (step_kl * mask).sum(0) / live.clamp_min(1)
    kl = (torch.clamp(per_step, min=config.kl_free_nats) * live).sum() / steps
    position = finger = zero
    if not supervised and (config.position_weight > 0 or config.finger_weight > 0):
        position, finger = pose_terms(env, action, chunk, config)
    description = ((portrayed - chunk.real) ** 2).mean(-1).mul(chunk.mask).sum() / steps
    style = (agent.styles.vectors**2).sum(-1).mean() if agent.styles is not None else zero
    if supervised:
        total = imitation + config.beta_nll_weight * nll
    else:
        total = (
            config.description_weight * description
            + config.kl_weight * kl
            + imitation
            + config.beta_nll_weight * nll
            + config.position_weight * position
            + config.finger_weight * finger
            + config.style_weight * style
        )
    return Losses(total, description, kl, imitation, nll, position, finger, style)
