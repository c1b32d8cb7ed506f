"""Algorithm 1: collect an episode per behaviour through the FK environment, store it in the
buffer, then T updates on C chunks of length L with L1 + L2 + L3 (eq. 4 to 7).

Run: python -m rlanimate.train --data data/procedural --out runs/NAME [--variant V] [--mode M]
     [--epochs N] [--seed S] [--resume]
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import sys
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import torch
import torch.nn.functional as F
from tqdm import tqdm

from . import metrics
from .agent_io import agent_step
from .buffer import Episode, EpisodeBuffer
from .clips import Clip, Dataset, clip_actions, clip_objective, clip_positions, load_dataset
from .codec import ActionCodec, fitted_codec
from .config import DRAWS, MODES, VARIANTS, ModelConfig, TrainConfig
from .environment import FKEnvironment
from .evaluation import evaluate_clips
from .mirror import Mirror
from .models import Agent, BehaviourState
from .rig import Rig, load_rig

CHECKPOINT = "checkpoint.pt"
SIZES = {
    "full": ModelConfig(task_size=128, behaviour_size=128, stochastic_size=16, hidden_size=256),
    "compact": ModelConfig(),
    "tiny": ModelConfig(task_size=16, behaviour_size=16, stochastic_size=4, hidden_size=32),
}


def kl_divergence(q_mean, q_std, p_mean, p_std) -> torch.Tensor:
    """KL(q || p) of diagonal Gaussians, summed over the last axis."""
    return (torch.log(p_std / q_std) + (q_std**2 + (q_mean - p_mean) ** 2) / (2 * p_std**2) - 0.5).sum(-1)


def beta_nll(alpha: torch.Tensor, beta: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    x = x.clamp(1e-3, 1 - 1e-3)
    log_b = torch.lgamma(alpha) + torch.lgamma(beta) - torch.lgamma(alpha + beta)
    return -((alpha - 1) * torch.log(x) + (beta - 1) * torch.log1p(-x) - log_b)


# Wrist and index base of each side among the 10 description joints, in the metrics' order.
_WRISTS = [side + metrics.WRIST for side in metrics.SIDE.values()]
_INDEXES = [side + metrics.INDEX for side in metrics.SIDE.values()]


def pose_losses(
    env: FKEnvironment, actions: torch.Tensor, positions: torch.Tensor, delta: float, aim_delta: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """Two Huber losses (each in units of its delta) between the poses FK gives for actions
    [C, L, 45] and the clips' joint positions [C, L, 30], over all C * L poses in one FK pass:
    on the joint positions (metres), and on the hands' directions (wrist to index base, unit
    vectors), which the pointing error measures and a position loss weighs as a centimetre."""
    got = env.describe(actions.reshape(-1, actions.shape[-1]))[:, 12:].reshape(-1, 10, 3)
    want = positions.reshape(got.shape)
    pos = F.huber_loss(got, want, delta=delta) / delta

    def hands(x: torch.Tensor) -> torch.Tensor:
        return F.normalize(x[:, _INDEXES] - x[:, _WRISTS], dim=-1)

    aim = F.huber_loss(hands(got), hands(want), delta=aim_delta) / aim_delta
    return pos, aim


@dataclass
class TrainingClips:
    """The clips a run learns from, as tensors, with the codec fitted on them."""

    rig: Rig
    codec: ActionCodec
    dataset: Dataset
    by_type: dict[str, list[int]]
    objective: list[torch.Tensor]
    motion: list[torch.Tensor]
    positions: list[torch.Tensor]  # [F, 30] reference joint positions
    mirrored: TrainingClips | None = None  # the same clips mirrored, index for index


def prepare(dataset: Dataset, rig: Rig, mode: str, mirror: bool = False) -> TrainingClips:
    clips = [c for c in dataset.train if mode == "both" or c.type == mode]
    if not clips:
        raise ValueError(f"the dataset at {dataset.root} has no training clips for mode {mode!r}")
    mirrors = Mirror(rig)
    images = [mirrors.clip(c) for c in clips] if mirror else []
    # The codec's ranges cover the mirrored poses too, so their actions stay inside [0, 1].
    codec = fitted_codec(rig, torch.cat([c.rotations[:, rig.action_joints] for c in clips + images]))

    def tensors(source: list[Clip], data: Dataset) -> TrainingClips:
        return TrainingClips(
            rig=rig,
            codec=codec,
            dataset=data,
            by_type={t: [i for i, c in enumerate(source) if c.type == t] for t in ("point", "wave")},
            objective=[clip_objective(rig, c).float() for c in source],
            motion=[clip_actions(c, codec).float().clamp(0, 1) for c in source],
            positions=[clip_positions(c, rig).float().flatten(1) for c in source],
        )

    out = tensors(clips, replace(dataset, train=clips))
    if mirror:
        out.mirrored = tensors(images, replace(dataset, train=images))
    return out


@dataclass
class History:
    losses: list[dict] = field(default_factory=list)  # one per epoch: mean losses
    scores: list[dict] = field(default_factory=list)  # one per evaluated epoch
    episodes: int = 0
    wall_s: float = 0.0


class Trainer:
    def __init__(self, config: TrainConfig, data: TrainingClips):
        self.config = config
        self.data = data
        torch.manual_seed(config.seed)
        self.generator = torch.Generator().manual_seed(config.seed)
        self.agent = Agent(config.model, config.variant)
        self.env = FKEnvironment(data.rig, data.codec)
        self.optimizer = torch.optim.Adam(self.agent.parameters(), lr=config.learning_rate)
        # The weights evaluation and export use: a moving average of the agent's (see config).
        self.averaged = copy.deepcopy(self.agent) if config.ema_decay > 0 else None
        self.updates = 0
        total = config.epochs * config.updates_per_epoch
        decay = (
            (lambda k: 0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * min(k, total) / total)))
            if config.lr_decay
            else (lambda k: 1.0)
        )
        self.scheduler = torch.optim.lr_scheduler.LambdaLR(self.optimizer, decay)
        self.buffer = EpisodeBuffer()
        self.mirror = Mirror(data.rig) if config.mirror else None
        self.draw_queue: dict[str, list[int]] = {}
        self.epoch = 0
        self.history = History()
        self.meta: dict = {}

    # -- Algorithm 1, lines 4-15 -------------------------------------------------------------
    def draw_clips(self) -> list[int]:
        if self.config.mode == "both":
            kinds = ["point", "wave"]
        else:
            kinds = [self.config.mode]
        return [self.draw_clip(k) for k in kinds]

    def draw_clip(self, kind: str) -> int:
        clips = self.data.by_type[kind]
        if self.config.draw == "random":
            return clips[int(torch.randint(len(clips), (1,), generator=self.generator))]
        queue = self.draw_queue.setdefault(kind, [])
        if not queue:
            queue.extend(clips[i] for i in torch.randperm(len(clips), generator=self.generator).tolist())
        return queue.pop(0)

    def jittered(self, objective: torch.Tensor, index: int) -> torch.Tensor:
        """A waving clip's objective with its exaggeration moved by a draw in +-wave_jitter."""
        if self.config.wave_jitter <= 0 or index not in self.data.by_type["wave"]:
            return objective
        u = (float(torch.rand(1, generator=self.generator)) * 2 - 1) * self.config.wave_jitter
        out = objective.clone()
        out[:, 2:5] = (out[:, 2:5] + u).clamp(0, 1)
        return out

    def mirrored(self, episode: Episode, index: int) -> Episode:
        """The episode with the other arm: the mirror of the agent's actions and descriptions,
        paired with the mirrored clip's objective and motion. Its stored recurrent states are
        the original's, never used: burn-in recomputes every chunk's start state."""
        image, codec, mirror = self.data.mirrored, self.data.codec, self.mirror
        assert image is not None and mirror is not None
        rotations = mirror.action_rotations(codec.decode(episode.action.double()))
        objective = image.objective[index]
        if index in self.data.by_type["wave"]:
            # The episode's own exaggeration, which wave_jitter may have moved.
            objective = torch.cat((objective[:, :2], episode.objective[:, 2:5], objective[:, 5:]), -1)
        return Episode(
            image.dataset.train[index].name,
            objective,
            codec.encode(rotations).float().clamp(0, 1),
            mirror.description(episode.real),
            image.motion[index],
            episode.start,
            image.positions[index],
        )

    @torch.no_grad()
    def rollout(self, index: int) -> Episode:
        objective, motion = self.jittered(self.data.objective[index], index), self.data.motion[index]
        agent, env = self.agent, self.env
        state = agent.behaviour.initial_state(1)
        a, d = env.neutral_action[None], env.neutral_description[None]
        starts, actions, reals = [], [], []
        for t in range(objective.shape[0]):
            starts.append(state)
            noise = torch.randn(1, self.config.model.stochastic_size, generator=self.generator)
            out = agent_step(agent, env, state, objective[t][None], a, d, noise)
            state, a, d = out.step.state, out.action, out.real
            actions.append(a[0])
            reals.append(d[0])
        start = BehaviourState(*(torch.cat([getattr(s, n) for s in starts]) for n in BehaviourState._fields))
        return Episode(
            self.data.dataset.train[index].name,
            objective,
            torch.stack(actions),
            torch.stack(reals),
            motion,
            start,
            self.data.positions[index],
        )

    # -- Algorithm 1, lines 16-20 ------------------------------------------------------------
    def update(self) -> dict[str, float]:
        c = self.config
        chunk = self.buffer.sample(
            c.chunks, c.chunk_length, self.generator, self.env.neutral_action, self.env.neutral_description
        )
        agent, env = self.agent, self.env
        supervised = c.variant == "supervised"
        if c.burn_in:
            state, a_prev, d_prev = self.burn_in(chunk, supervised)
        else:
            state = chunk.start
            a_prev = chunk.motion_prev if supervised else chunk.action_prev
            d_prev = chunk.real_prev
        l3 = kl = nll = pos = aim = torch.zeros(())
        actions: list[torch.Tensor] = []
        length = chunk.objective.shape[1]
        # d_t depends on the objective alone: one portrayal call for the whole chunk (L1 uses it too).
        portrayed = agent.portrayal(chunk.objective)
        for t in range(length):
            noise = torch.randn(chunk.objective.shape[0], c.model.stochastic_size, generator=self.generator)
            out = agent_step(
                agent,
                env,
                state,
                chunk.objective[:, t],
                a_prev,
                d_prev,
                noise,
                describe=c.variant == "single-state",
                portrayed=portrayed[:, t],
            )
            m = chunk.motion[:, t]
            l3 = l3 + F.huber_loss(out.action, m, delta=c.huber_delta, reduction="mean") / c.huber_delta
            nll = nll + beta_nll(out.beta.alpha, out.beta.beta, m).mean()
            step_kl = kl_divergence(
                out.step.posterior.mean, out.step.posterior.std, out.step.prior.mean, out.step.prior.std
            ).mean()
            kl = kl + torch.clamp(step_kl, min=c.kl_free_nats)
            actions.append(out.action)
            state = out.step.state
            # Teacher forcing for the supervised ablation; the agent's own actions otherwise, so
            # L3's gradient flows back through the rollout (and through d_t into the portrayal).
            a_prev = m if supervised else out.action
            d_prev = out.real
        l3, kl, nll = l3 / length, kl / length, nll / length
        if not supervised and (c.position_weight > 0 or c.aim_weight > 0):
            # L3 on the poses' joint positions and hand directions too, backpropagated through
            # FK: the metrics are in positions, where an action error near the shoulder moves
            # the whole arm. The loop never feeds these poses back, so one FK pass suffices.
            pos, aim = pose_losses(
                env, torch.stack(actions, 1), chunk.motion_positions, c.position_delta, c.aim_delta
            )
        l1 = F.mse_loss(portrayed, chunk.real)
        if supervised:
            loss = l3 + c.beta_nll_weight * nll
        else:
            loss = (
                c.description_weight * l1
                + c.kl_weight * kl
                + l3
                + c.beta_nll_weight * nll
                + c.position_weight * pos
                + c.aim_weight * aim
            )
        self.optimizer.zero_grad()
        loss.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(agent.parameters(), c.grad_clip)
        self.optimizer.step()
        self.scheduler.step()
        self.updates += 1
        self.average()
        return {
            k: float(v.detach())
            for k, v in (
                ("loss", loss),
                ("L1", l1),
                ("L2", kl),
                ("L3", l3),
                ("nll", nll),
                ("pos", pos),
                ("aim", aim),
                ("grad_norm", grad_norm),
            )
        }

    @torch.no_grad()
    def average(self) -> None:
        if self.averaged is None:
            return
        # A shorter horizon over the first updates, so the average does not start at random weights.
        decay = min(self.config.ema_decay, (1 + self.updates) / (10 + self.updates))
        for avg, live in zip(self.averaged.parameters(), self.agent.parameters(), strict=True):
            avg.lerp_(live, 1.0 - decay)

    @property
    def final_agent(self) -> Agent:
        """The agent to evaluate and export."""
        return self.averaged if self.averaged is not None else self.agent

    @torch.no_grad()
    def burn_in(self, chunk, supervised: bool) -> tuple[BehaviourState, torch.Tensor, torch.Tensor]:
        """The state each chunk starts from, recomputed by the current model from rest over the
        episode's first k steps (states stored at rollout time go stale as the model learns)."""
        agent, env = self.agent, self.env
        n = chunk.offset.shape[0]
        state = agent.behaviour.initial_state(n)
        a = env.neutral_action.expand(n, -1)
        d = env.neutral_description.expand(n, -1)
        zero = torch.zeros(n, self.config.model.stochastic_size)
        single_state = self.config.variant == "single-state"
        portrayed = None if single_state else agent.portrayal(chunk.prefix_objective)
        for t in range(chunk.prefix_objective.shape[1]):
            live = (chunk.offset > t)[:, None]
            if not bool(live.any()):
                break
            out = agent_step(
                agent,
                env,
                state,
                chunk.prefix_objective[:, t],
                a,
                d,
                zero,
                describe=single_state,
                portrayed=None if portrayed is None else portrayed[:, t],
            )
            state = BehaviourState(
                *(torch.where(live, new, old) for new, old in zip(out.step.state, state, strict=True))
            )
            a = torch.where(live, chunk.prefix_motion[:, t] if supervised else out.action, a)
            d = torch.where(live, out.real, d)
        return state, a, d

    def run_epoch(self) -> dict[str, float]:
        for index in self.draw_clips():
            # The supervised ablation stores the same episodes but learns from the clip alone.
            episode = self.rollout(index)
            self.buffer.add(episode)
            if self.mirror is not None:
                self.buffer.add(self.mirrored(episode, index))
            self.history.episodes += 1
        totals: dict[str, float] = {}
        for _ in range(self.config.updates_per_epoch):
            for k, v in self.update().items():
                totals[k] = totals.get(k, 0.0) + v / self.config.updates_per_epoch
        self.epoch += 1
        self.history.losses.append(totals)
        return totals

    # -- checkpoints -------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {
            "config": self.config.to_dict(),
            "epoch": self.epoch,
            "agent": self.agent.state_dict(),
            "averaged": self.averaged.state_dict() if self.averaged is not None else None,
            "updates": self.updates,
            "optimizer": self.optimizer.state_dict(),
            "scheduler": self.scheduler.state_dict(),
            "generator": self.generator.get_state(),
            "torch_rng": torch.get_rng_state(),
            "buffer": self.buffer.episodes,
            "draw_queue": self.draw_queue,
            "history": asdict(self.history),
            "codec_ranges": self.data.codec.ranges,
            "meta": self.meta,
        }

    def load_state_dict(self, state: dict) -> None:
        self.epoch = state["epoch"]
        self.agent.load_state_dict(state["agent"])
        if self.averaged is not None:
            self.averaged.load_state_dict(state["averaged"])
        self.updates = state.get("updates", 0)
        self.optimizer.load_state_dict(state["optimizer"])
        self.scheduler.load_state_dict(state["scheduler"])
        self.generator.set_state(state["generator"])
        torch.set_rng_state(state["torch_rng"])
        self.buffer.episodes = state["buffer"]
        self.draw_queue = state.get("draw_queue", {})
        self.history = History(**state["history"])

    def save(self, out: Path) -> None:
        out.mkdir(parents=True, exist_ok=True)
        tmp = out / (CHECKPOINT + ".tmp")
        torch.save(self.state_dict(), tmp)
        os.replace(tmp, out / CHECKPOINT)


def load_checkpoint(path: Path) -> dict:
    try:
        return torch.load(path, weights_only=False)
    except Exception as e:  # noqa: BLE001 - any unreadable checkpoint gets the same clear message
        raise ValueError(f"{path}: not a readable checkpoint ({e})") from None


def train(
    data_dir: Path,
    out: Path,
    config: TrainConfig,
    resume: bool = False,
    eval_every: int = 1,
    progress: bool = True,
    command: list[str] | None = None,
    stop_after: int | None = None,
) -> Trainer:
    """Runs (or with `resume`, continues) a training run in `out`. `stop_after` ends this call
    after that many epochs in all, as an interruption would (for tests of --resume)."""
    if config.threads != torch.get_num_threads():
        torch.set_num_threads(config.threads)
    rig = load_rig()
    dataset = load_dataset(data_dir, rig)
    data = prepare(dataset, rig, config.mode, mirror=config.mirror)
    trainer = Trainer(config, data)
    trainer.meta = {
        "command": "python -m rlanimate.train " + " ".join(command or []),
        "data": str(data_dir),
        "source": dataset.index.get("source"),
        "datasetSeed": dataset.index.get("seed"),
        "meanFrames": {
            t: sum(data.objective[i].shape[0] for i in ids) / len(ids)
            for t, ids in data.by_type.items()
            if ids
        },
    }
    ckpt = out / CHECKPOINT
    if resume:
        if not ckpt.exists():
            raise ValueError(f"--resume: no checkpoint at {ckpt}")
        state = load_checkpoint(ckpt)
        saved = TrainConfig.from_dict(state["config"])
        if saved != config:
            raise ValueError(
                f"--resume: {ckpt} was trained with another configuration; start a new --out instead"
            )
        trainer.load_state_dict(state)
    elif ckpt.exists():
        raise ValueError(f"{out} already holds a run; pass --resume to continue it or choose another --out")
    bar = tqdm(
        total=config.epochs,
        initial=trainer.epoch,
        disable=not progress,
        file=sys.stderr,
        desc=f"{config.variant}/{config.mode}",
    )
    last = config.epochs if stop_after is None else min(config.epochs, stop_after)
    while trainer.epoch < last:
        started = time.perf_counter()
        losses = trainer.run_epoch()
        trainer.history.wall_s += time.perf_counter() - started
        if eval_every and (trainer.epoch % eval_every == 0 or trainer.epoch == config.epochs):
            scores = {
                split: evaluate_clips(trainer.final_agent, trainer.env, rig, clips, config.mode).means
                for split, clips in (("test", dataset.test), ("seen", dataset.seen))
            }
            trainer.history.scores.append({"epoch": trainer.epoch, **scores})
        trainer.save(out)
        bar.set_postfix({k: f"{v:.4f}" for k, v in losses.items() if k != "nll"})
        bar.update(1)
    bar.close()
    return trainer


def prepare_from_checkpoint(state: dict, run: Path) -> tuple[Agent, Rig, ActionCodec, TrainConfig, dict]:
    """The trained agent, its rig and codec, its config and what the manifest records of its
    training, rebuilt from a checkpoint."""
    config = TrainConfig.from_dict(state["config"])
    rig = load_rig()
    neutral = rig.neutral[rig.action_joints]
    codec = ActionCodec(rig.action_joints, neutral, state["codec_ranges"])
    agent = Agent(config.model, config.variant)
    # The averaged weights where the run kept them (config.ema_decay), else the last ones.
    agent.load_state_dict(state.get("averaged") or state["agent"])
    history = History(**state["history"])
    meta = state.get("meta", {})
    training = {
        **meta,
        "run": str(run),
        "config": config.to_dict(),
        "seed": config.seed,
        "epochs": state["epoch"],
        "sampleEpisodes": history.episodes,
        "wallTimeS": round(history.wall_s, 1),
        "lossHistory": history.losses[-1:] if history.losses else [],
    }
    return agent, rig, codec, config, training


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--variant", choices=VARIANTS, default="rlanimate")
    p.add_argument("--mode", choices=MODES, default="both")
    p.add_argument("--epochs", type=int)
    p.add_argument("--updates", type=int, help="T, model updates per epoch")
    p.add_argument("--chunks", type=int, help="C")
    p.add_argument("--chunk-length", type=int, help="L")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--lr", type=float, help="Adam learning rate")
    p.add_argument("--threads", type=int, help="torch CPU threads")
    p.add_argument("--position-weight", type=float, help="weight of L3 on joint positions through FK")
    p.add_argument("--aim-weight", type=float, help="weight of L3 on the hands' directions through FK")
    p.add_argument(
        "--lr-decay",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="cosine learning-rate decay to 5%% over the run (default on)",
    )
    p.add_argument(
        "--no-mirror",
        dest="mirror",
        action="store_false",
        default=None,
        help="do not add each episode's mirror image (the other arm) to the buffer",
    )
    p.add_argument(
        "--ema-decay", type=float, help="decay of the weights' moving average (0: the last weights)"
    )
    p.add_argument(
        "--wave-jitter",
        type=float,
        help="how far each waving episode's exaggeration is moved at random in its objective (default 0)",
    )
    p.add_argument("--draw", choices=DRAWS, help="how each epoch's clips are drawn (default shuffled)")
    p.add_argument(
        "--size",
        choices=tuple(SIZES),
        default="compact",
        help="model sizes: full (h, g 128; MLPs 256), compact (h, g 64; MLPs 128: a quarter of the "
        "arithmetic per step, for many agents a frame), tiny (smoke runs)",
    )
    p.add_argument("--eval-every", type=int, default=1)
    p.add_argument("--resume", action="store_true")
    args = p.parse_args(argv)
    default_epochs = 100 if args.mode == "both" else 50
    model = SIZES[args.size]
    overrides = {
        k: v
        for k, v in (
            ("updates_per_epoch", args.updates),
            ("chunks", args.chunks),
            ("chunk_length", args.chunk_length),
            ("learning_rate", args.lr),
            ("threads", args.threads),
            ("position_weight", args.position_weight),
            ("aim_weight", args.aim_weight),
            ("lr_decay", args.lr_decay),
            ("mirror", args.mirror),
            ("wave_jitter", args.wave_jitter),
            ("draw", args.draw),
            ("ema_decay", args.ema_decay),
        )
        if v is not None
    }
    try:
        config = TrainConfig(
            variant=args.variant,
            mode=args.mode,
            epochs=args.epochs or default_epochs,
            seed=args.seed,
            model=model,
            **overrides,
        )
        trainer = train(
            args.data,
            args.out,
            config,
            resume=args.resume,
            eval_every=args.eval_every,
            command=argv if argv is not None else sys.argv[1:],
        )
    except ValueError as e:
        print(f"rlanimate.train: {e}", file=sys.stderr)
        return 2
    last = trainer.history.scores[-1] if trainer.history.scores else {}
    print(
        json.dumps(
            {
                "epochs": trainer.epoch,
                "episodes": trainer.history.episodes,
                "wall_s": round(trainer.history.wall_s, 1),
                **last,
            }
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
