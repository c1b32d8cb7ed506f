"""The recurrence is written once (rollout.recurrent_step): every caller (collection, the
update's burn-in and chunk losses, evaluation's portrayal, the export's parity rollout) must give
what stepping `agent_step` one step at a time gives on the same inputs, in every variant."""

import pytest
import torch
from test_training import TINY, tiny

from rlanimate import train as train_mod
from rlanimate.ablation import ABLATIONS
from rlanimate.config import TrainConfig
from rlanimate.losses import burn_in, chunk_losses
from rlanimate.models import Agent
from rlanimate.parity import parity_rollout
from rlanimate.rollout import agent_step, initial_carry, portray

VARIANTS = ["rlanimate", "single-state", "single-dynamics", "supervised"]


def stepped(agent, env, objectives, condition, start, noise, motion=None):
    """The reference: agent_step one step at a time; [B, L, 45] actions and the final carry."""
    carry = initial_carry(agent, env, start)
    actions = []
    with torch.no_grad():
        for t in range(objectives.shape[1]):
            step = agent_step(agent, env, carry, objectives[:, t], condition, noise[:, t])
            fed = step.action if motion is None or agent.ablation.own_actions else motion[:, t]
            carry = step.carry._replace(action=fed)
            actions.append(step.action)
    return torch.stack(actions, 1), carry


@pytest.fixture(scope="module", params=VARIANTS)
def run(request, procedural_dataset, tmp_path_factory):
    variant = request.param
    trainer = train_mod.train(
        procedural_dataset,
        tmp_path_factory.mktemp(variant) / "run",
        tiny(variant=variant, epochs=1),
        progress=False,
        eval_every=0,
    )
    return trainer


def test_every_variant_is_one_ablation_of_flags():
    assert set(ABLATIONS) == set(VARIANTS)
    assert len({ABLATIONS[v] for v in VARIANTS}) == len(VARIANTS)
    with pytest.raises(ValueError, match="variant must be one of"):
        TrainConfig(variant="no-such")


def test_collection_rollout_is_the_stepped_recurrence(run):
    trainer = run
    draws = [trainer.practice.draw("point"), trainer.practice.draw("wave")]
    state = trainer.generator.get_state()
    episodes = trainer.rollout(draws)
    # The same noise the rollout drew, step by step.
    trainer.generator.set_state(state)
    frames = max(d.demo.frames for d in draws)
    z = TINY.stochastic_size
    noise = torch.stack([torch.randn(2, z, generator=trainer.generator) for _ in range(frames)], 1)
    agent, env = trainer.agent, trainer.env
    demos = [d.demo for d in draws]
    condition = agent.condition(
        torch.tensor([d.style for d in demos]),
        torch.stack([d.start for d in demos]),
        torch.stack([d.cues for d in demos]),
    )
    objectives = torch.stack(
        [torch.cat((d.objective, d.objective[-1:].expand(frames - d.frames, -1))) for d in demos]
    )
    want, _ = stepped(agent, env, objectives, condition, agent.start_in(condition), noise)
    for i, ep in enumerate(episodes):
        torch.testing.assert_close(ep.action, want[i, : ep.frames], atol=1e-5, rtol=0)


def test_burn_in_is_the_stepped_recurrence_from_each_start_pose(run):
    trainer = run
    chunk = trainer.buffer.sample(4, 6, torch.Generator().manual_seed(3))
    agent, env = trainer.agent, trainer.env
    condition = agent.condition(chunk.style, chunk.start, chunk.cues).detach()
    carry = burn_in(agent, env, chunk, condition)
    assert int(chunk.offset.max()) > 0
    for i in range(4):
        k = int(chunk.offset[i])
        if k == 0:
            torch.testing.assert_close(carry.action[i], chunk.start[i])
            continue
        noise = torch.zeros(1, k, TINY.stochastic_size)
        motion = chunk.prefix_motion[i : i + 1, :k]
        _, want = stepped(
            agent,
            env,
            chunk.prefix_objective[i : i + 1, :k],
            condition[i : i + 1],
            chunk.start[i : i + 1],
            noise,
            motion,
        )
        for got, ref in zip(carry.state, want.state, strict=True):
            torch.testing.assert_close(got[i], ref[0], atol=1e-5, rtol=0)
        torch.testing.assert_close(carry.action[i], want.action[0], atol=1e-5, rtol=0)


def test_chunk_losses_imitate_through_the_stepped_recurrence(run):
    """The chunk's L3 is recomputed from the stepped recurrence (burn-in carry, the same noise)."""
    trainer = run
    chunk = trainer.buffer.sample(3, 5, torch.Generator().manual_seed(4))
    agent, env, config = trainer.agent, trainer.env, trainer.config
    g = torch.Generator().manual_seed(9)
    with torch.no_grad():
        got = chunk_losses(agent, env, chunk, config, g)
    condition = agent.condition(chunk.style, chunk.start, chunk.cues)
    carry = burn_in(agent, env, chunk, condition)
    g = torch.Generator().manual_seed(9)
    length = chunk.objective.shape[1]
    noise = torch.stack([torch.randn(3, TINY.stochastic_size, generator=g) for _ in range(length)], 1)
    actions = []
    with torch.no_grad():
        for t in range(length):
            step = agent_step(agent, env, carry, chunk.objective[:, t], condition, noise[:, t])
            fed = step.action if agent.ablation.own_actions else chunk.motion[:, t]
            carry = step.carry._replace(action=fed)
            actions.append(step.action)
    action = torch.stack(actions, 1)
    huber = torch.nn.functional.huber_loss(action, chunk.motion, delta=config.huber_delta, reduction="none")
    want = (huber.mean(-1) * chunk.mask).sum() / chunk.mask.sum() / config.huber_delta
    torch.testing.assert_close(got.imitation, want, atol=1e-5, rtol=1e-5)


def test_portrayal_is_the_stepped_recurrence(run):
    trainer = run
    agent, env = trainer.agent, trainer.env
    demo = trainer.practice.draw("point").demo
    condition = agent.condition(torch.tensor([demo.style]), demo.start[None], demo.cues[None])
    actions, _ = portray(agent, env, demo.objective[None], condition, demo.start[None])
    noise = torch.zeros(1, demo.frames, TINY.stochastic_size)
    want, _ = stepped(agent, env, demo.objective[None], condition, demo.start[None], noise)
    torch.testing.assert_close(actions, want, atol=1e-5, rtol=0)


def test_parity_rollout_is_the_stepped_recurrence(run):
    trainer = run
    agent, env = trainer.agent, trainer.env
    vectors = parity_rollout(agent, env, 12, seed=2)
    objectives = torch.tensor(vectors["objectives"])[None]
    conditions = torch.tensor(vectors["conditions"])
    noise = torch.tensor(vectors["noise"])[None]
    # Two halves, each with its own condition: stepped with the condition of each step.
    s = agent.config.style_size
    carry = initial_carry(agent, env, conditions[:1, s : s + 45])
    with torch.no_grad():
        for t in range(12):
            step = agent_step(agent, env, carry, objectives[:, t], conditions[t : t + 1], noise[:, t])
            carry = step.carry
            torch.testing.assert_close(step.action[0], torch.tensor(vectors["actions"][t]), atol=1e-5, rtol=0)


def test_an_agent_reads_its_variant_once(run):
    agent: Agent = run.agent
    assert agent.ablation == ABLATIONS[run.config.variant]
    assert (agent.behaviour.f1 is None) == (not agent.ablation.task_state)
