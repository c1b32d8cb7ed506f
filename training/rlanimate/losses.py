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
- the task terms (`task_terms`), on every episode, with or without a motion to imitate: the
  visible finger on the target at the hold (`aim`), the hold steady (`steady`), the hands out of
  the torso and head and a waving hand clear of the face (`body`).
"""

from __future__ import annotations

from typing import NamedTuple

import torch
import torch.nn.functional as F

from .body import limb_gaps
from .buffer import Chunk
from .config import TrainConfig
from .environment import FKEnvironment
from .hand_shapes import shape_weight
from .models import Agent, BehaviourState
from .rollout import Carry, initial_carry, recurrent_step, sequence_inputs, unroll


class Losses(NamedTuple):
    total: torch.Tensor
    description: torch.Tensor  # L1
    kl: torch.Tensor  # L2
    imitation: torch.Tensor  # L3
    beta_nll: torch.Tensor
    position: torch.Tensor
    finger: torch.Tensor
    style: torch.Tensor
    aim: torch.Tensor
    steady: torch.Tensor
    body: torch.Tensor

    def numbers(self) -> dict[str, float]:
        return {k: float(v.detach()) for k, v in self._asdict().items()}


def kl_divergence(q_mean, q_std, p_mean, p_std) -> torch.Tensor:
    """KL(q || p) of diagonal Gaussians, summed over the last axis."""
    return (torch.log(p_std / q_std) + (q_std**2 + (q_mean - p_mean) ** 2) / (2 * p_std**2) - 0.5).sum(-1)


def beta_nll(alpha: torch.Tensor, beta: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    x = x.clamp(1e-3, 1 - 1e-3)
    log_b = torch.lgamma(alpha) + torch.lgamma(beta) - torch.lgamma(alpha + beta)
    return -((alpha - 1) * torch.log(x) + (beta - 1) * torch.log1p(-x) - log_b)


class TaskTerms(NamedTuple):
    aim: torch.Tensor
    steady: torch.Tensor
    body: torch.Tensor


def pose_terms(
    env: FKEnvironment, actions: torch.Tensor, chunk: Chunk, config: TrainConfig
) -> tuple[torch.Tensor, torch.Tensor, TaskTerms]:
    """In one FK pass over all C * L poses of actions [C, L, 45]: the Huber losses (each in
    units of its delta) between the poses FK gives and the clip's, on the metric joints' positions
    and on the gesturing hand's visible finger, weighted by how much of the hand shape shows
    (reference chunks only); and the task terms (`task_terms`)."""
    flat = actions.reshape(-1, actions.shape[-1])
    reference = (chunk.mask * chunk.reference[:, None]).reshape(-1)
    got, fingers, points = env.body(flat, chunk.shape.reshape(-1, 4, 4))
    want = chunk.positions.reshape(got.shape)
    joints = chunk.imitate_joints.repeat_interleave(actions.shape[1], 0) * chunk.mask.reshape(-1, 1)
    miss = F.huber_loss(got, want, delta=config.position_delta, reduction="none").mean(2)
    position = (miss * joints).sum() / joints.sum().clamp_min(1) / config.position_delta
    off = F.huber_loss(
        fingers, chunk.fingers.reshape(fingers.shape), delta=config.finger_delta, reduction="none"
    )
    weight = shape_weight(chunk.objective[..., 5].reshape(-1))[:, None] * chunk.gesturing.repeat_interleave(
        actions.shape[1], 0
    )
    weight = weight * reference[:, None]
    finger = (off.sum(-1) * weight).sum() / (3 * weight.sum()).clamp_min(1e-6) / config.finger_delta
    return position, finger, task_terms(fingers, points, chunk, config)


def task_terms(
    fingers: torch.Tensor, points: dict[str, torch.Tensor], chunk: Chunk, config: TrainConfig
) -> TaskTerms:
    """What the task asks of every episode, reference or not, in units of each term's delta:
    - aim: the gesturing hand's visible finger (base to tip) on the target at the point's hold,
      as the chord between the finger and the direction from its base to the target;
    - steady: the fingertip's travel from one step to the next within the hold;
    - body: each arm's capsules kept `body_margin_m` clear of the torso and the head (body.py),
      and a waving hand `face_clearance_m` clear of the head."""
    c, length = chunk.mask.shape
    mask = chunk.mask.reshape(-1)
    side = chunk.gesturing.argmax(-1).repeat_interleave(length)  # 0 left, 1 right
    rows = torch.arange(side.shape[0])
    base, tip = points["base"][rows, side], points["tip"][rows, side]
    pointing = (chunk.objective[..., 0].reshape(-1) == 1.0).float()
    hold = chunk.hold.reshape(-1) * mask * pointing
    target = chunk.target.repeat_interleave(length, 0)
    chord = (fingers[rows, side] - F.normalize(target - base, dim=-1)).norm(dim=-1)
    aim_miss = F.huber_loss(chord, torch.zeros_like(chord), delta=config.aim_delta, reduction="none")
    aim = (aim_miss * hold).sum() / hold.sum().clamp_min(1) / config.aim_delta
    tips = tip.reshape(c, length, 3)
    held = chunk.hold[:, 1:] * chunk.hold[:, :-1] * chunk.mask[:, 1:] * pointing.reshape(c, length)[:, 1:]
    travel = (tips[:, 1:] - tips[:, :-1]).norm(dim=-1)
    steady_miss = F.huber_loss(travel, torch.zeros_like(travel), delta=config.steady_delta, reduction="none")
    steady = (steady_miss * held).sum() / held.sum().clamp_min(1) / config.steady_delta
    gaps = limb_gaps(points)
    head_margin = torch.where(pointing.bool(), config.body_margin_m, config.face_clearance_m)[:, None]
    # Only the gesturing arm is held clear of the face; both arms out of the torso and head.
    face = F.one_hot(side, 2).float() * head_margin + (1 - F.one_hot(side, 2).float()) * config.body_margin_m
    overlap = F.relu(config.body_margin_m - gaps["torso"]) + F.relu(face - gaps["head"])
    body_miss = F.huber_loss(overlap, torch.zeros_like(overlap), delta=config.body_delta, reduction="none")
    body = (body_miss.sum(-1) * mask).sum() / mask.sum().clamp_min(1) / config.body_delta
    return TaskTerms(aim, steady, body)


@torch.no_grad()
def burn_in(agent: Agent, env: FKEnvironment, chunk: Chunk, condition: torch.Tensor) -> Carry:
    """The carry each chunk starts from, recomputed by the current model from the episode's
    start pose over its first k steps (states stored at rollout time go stale as it learns).
    The prefixes' x_t, h_t and d_t come from one call each; the steps run longest offset first,
    so step t computes only the rows still burning in."""
    n = chunk.offset.shape[0]
    order = torch.argsort(chunk.offset, descending=True)
    offsets = chunk.offset[order]
    cond = condition[order]
    carry = initial_carry(agent, env, chunk.start[order].clone())
    steps = int(offsets[0]) if n else 0
    if steps == 0:
        return initial_carry(agent, env, chunk.start.clone())
    inputs = sequence_inputs(agent, chunk.prefix_objective[order, :steps], cond, carry.state.h)
    motion = chunk.prefix_motion[order, :steps]
    start = agent.start_in(cond)
    zero = torch.zeros(n, agent.config.stochastic_size)
    for t in range(steps):
        live = int((offsets > t).sum())
        rows = slice(0, live)
        head = Carry(
            BehaviourState(*(part[rows] for part in carry.state)), carry.action[rows], carry.real[rows]
        )
        step = recurrent_step(
            agent,
            env,
            head,
            inputs.x[rows, t],
            inputs.h[rows, t],
            inputs.portrayed[rows, t],
            start[rows],
            zero[rows],
            motion[rows, t],
        )
        carry = Carry(
            BehaviourState(
                *(_set_rows(a, b, live) for a, b in zip(carry.state, step.carry.state, strict=True))
            ),
            _set_rows(carry.action, step.carry.action, live),
            _set_rows(carry.real, step.carry.real, live),
        )
    # Each row's carry is that of its own last burn-in step: rows stop updating once done.
    back = torch.argsort(order)
    return Carry(BehaviourState(*(part[back] for part in carry.state)), carry.action[back], carry.real[back])


def _set_rows(whole: torch.Tensor, head: torch.Tensor, live: int) -> torch.Tensor:
    """`whole` with its first `live` rows replaced by `head` (a copy: autograd-safe)."""
    return torch.cat((head, whole[live:])) if live < whole.shape[0] else head


def chunk_losses(
    agent: Agent, env: FKEnvironment, chunk: Chunk, config: TrainConfig, generator: torch.Generator
) -> Losses:
    ablation = config.ablation
    condition = agent.condition(chunk.style, chunk.start, chunk.cues)
    # The burn-in sees the condition without gradient; the chunk's steps carry it.
    carry = burn_in(agent, env, chunk, condition.detach())
    # x_t, h_t and d_t depend on the objective and condition alone: one call each for the chunk.
    inputs = sequence_inputs(agent, chunk.objective, condition, carry.state.h)
    portrayed = inputs.portrayed
    zero = torch.zeros(())
    behaviour = agent.behaviour
    length = chunk.objective.shape[1]
    noise = torch.stack(
        [
            torch.randn(chunk.objective.shape[0], config.model.stochastic_size, generator=generator)
            for _ in range(length)
        ],
        1,
    )
    # The agent's own actions feed the next step (teacher forcing only in the supervised
    # ablation), so L3's gradient flows back through the rollout and through d_t into the
    # portrayal model.
    _, rolled = unroll(agent, env, carry, inputs, agent.start_in(condition), noise, chunk.motion)
    actions = [s.action for s in rolled]
    alphas = [s.beta.alpha for s in rolled]
    betas = [s.beta.beta for s in rolled]
    posteriors = [s.posterior for s in rolled]
    gs = [s.carry.state.g for s in rolled]
    supervised = not ablation.model_losses
    priors = behaviour.prior_of(torch.stack(gs, 1))
    # The per-step terms over all steps at once, [C, L], padding masked out.
    mask, steps = chunk.mask, chunk.mask.sum()
    action = torch.stack(actions, 1)
    # L3 by each chunk's weights per action component (a task episode's gesturing arm is the
    # task terms'); the Beta's likelihood on the chunks with a motion to imitate.
    weights = mask[..., None] * chunk.imitate[:, None]
    huber = F.huber_loss(action, chunk.motion, delta=config.huber_delta, reduction="none")
    imitation = (huber * weights).sum() / weights.sum().clamp_min(1e-6) / config.huber_delta
    reference = mask * chunk.reference[:, None]
    nll = (
        beta_nll(torch.stack(alphas, 1), torch.stack(betas, 1), chunk.motion).mean(-1) * reference
    ).sum() / reference.sum().clamp_min(1)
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
    task = TaskTerms(zero, zero, zero)
    uses_poses = config.position_weight > 0 or config.finger_weight > 0 or has_task_terms(config)
    if not supervised and uses_poses:
        position, finger, task = pose_terms(env, action, chunk, config)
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
            + config.aim_weight * task.aim
            + config.steady_weight * task.steady
            + config.body_weight * task.body
        )
    return Losses(total, description, kl, imitation, nll, position, finger, style, *task)


def has_task_terms(config: TrainConfig) -> bool:
    return config.aim_weight > 0 or config.steady_weight > 0 or config.body_weight > 0
