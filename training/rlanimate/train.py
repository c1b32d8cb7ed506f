"""Algorithm 1: each epoch, collect an episode per behaviour through the FK environment into the
buffer (lines 4-15), then T updates on C chunks of length L with the loss of eq. 4 (lines 16-20).

Run: python -m rlanimate.train --data data/mixamo --out runs/NAME [--recipe shipped]
     [--seed S] [--epochs N] [--eval-every K] [--resume]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import torch
from tqdm import tqdm

from .averaging import WeightAverage
from .buffer import Episode, EpisodeBuffer
from .checkpoint import CHECKPOINT, load_checkpoint, save_checkpoint
from .clips import Dataset, load_dataset
from .config import RECIPES, TrainConfig, load_recipe
from .evaluation import Portrayer, evaluate_clips
from .losses import chunk_losses
from .models import Agent
from .practice import Draw, Practice
from .rig import load_rig
from .rollout import initial_carry, sequence_inputs, unroll


@dataclass
class History:
    losses: list[dict] = field(default_factory=list)  # one per epoch: mean losses
    scores: list[dict] = field(default_factory=list)  # one per evaluated epoch
    episodes: int = 0
    wall_s: float = 0.0


class Trainer:
    def __init__(self, config: TrainConfig, practice: Practice):
        self.config = config
        self.practice = practice
        self.env = practice.env
        torch.manual_seed(config.seed)
        self.generator = practice.generator
        self.agent = Agent(config.model, config.variant, practice.styles)
        # The style table learns faster: each of its rows sees only its own style's chunks.
        style = [p for n, p in self.agent.named_parameters() if n.startswith("styles.")]
        rest = [p for n, p in self.agent.named_parameters() if not n.startswith("styles.")]
        self.optimizer = torch.optim.Adam(
            [{"params": rest}, {"params": style, "lr": config.learning_rate * config.style_lr_scale}],
            lr=config.learning_rate,
        )
        self.average = WeightAverage(self.agent, config.ema_decay) if config.ema_decay > 0 else None
        total = config.epochs * config.updates_per_epoch

        def cosine(k: int) -> float:
            return (
                0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * min(k, total) / total))
                if config.lr_decay
                else 1.0
            )

        self.scheduler = torch.optim.lr_scheduler.LambdaLR(self.optimizer, cosine)
        self.buffer = EpisodeBuffer()
        self.epoch = 0
        self.history = History()
        self.meta: dict = {}

    @property
    def final_agent(self) -> Agent:
        """The agent to evaluate and export: the averaged weights where the run keeps them."""
        return self.average.model if self.average is not None else self.agent

    # -- lines 4-15: collect ---------------------------------------------------------------
    @torch.no_grad()
    def rollout(self, draws: list[Draw]) -> list[Episode]:
        """Rolls the agent out on several demonstrations at once (shorter ones padded with their
        last objective), each from its own start pose, by the one recurrence (rollout.py)."""
        agent, env = self.agent, self.env
        demos = [d.demo for d in draws]
        frames = max(d.frames for d in demos)
        condition = agent.condition(
            torch.tensor([d.style for d in demos]),
            torch.stack([d.start for d in demos]),
            torch.stack([d.cues for d in demos]),
        )
        objective = torch.stack(
            [torch.cat((d.objective, d.objective[-1:].expand(frames - d.frames, -1))) for d in demos]
        )
        start = agent.start_in(condition)
        carry = initial_carry(agent, env, start)
        inputs = sequence_inputs(agent, objective, condition, carry.state.h)
        z = self.config.model.stochastic_size
        noise = torch.stack([torch.randn(len(demos), z, generator=self.generator) for _ in range(frames)], 1)
        _, steps = unroll(agent, env, carry, inputs, start, noise)
        action = torch.stack([s.action for s in steps], 1)
        out = []
        for i, d in enumerate(demos):
            mine = action[i, : d.frames]
            out.append(Episode(d, mine, env.describe(mine)))
        return out

    def collect(self) -> None:
        kinds = ["point", "wave"] if self.config.mode == "both" else [self.config.mode]
        draws = [self.practice.draw(kind) for kind in kinds for _ in range(self.config.draws)]
        for draw, episode in zip(draws, self.rollout(draws), strict=True):
            self.buffer.add(episode)
            if self.config.mirror:
                self.buffer.add(self.practice.mirrored(draw, episode))
            self.history.episodes += 1

    # -- lines 16-20: update ---------------------------------------------------------------
    def update(self) -> dict[str, float]:
        c = self.config
        chunk = self.buffer.sample(c.chunks, c.chunk_length, self.generator)
        losses = chunk_losses(self.agent, self.env, chunk, c, self.generator)
        self.optimizer.zero_grad()
        losses.total.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(self.agent.parameters(), c.grad_clip)
        self.optimizer.step()
        self.scheduler.step()
        if self.average is not None:
            self.average.update(self.agent)
        return {**losses.numbers(), "grad_norm": float(grad_norm)}

    def run_epoch(self) -> dict[str, float]:
        self.collect()
        totals: dict[str, float] = {}
        for _ in range(self.config.updates_per_epoch):
            for k, v in self.update().items():
                totals[k] = totals.get(k, 0.0) + v / self.config.updates_per_epoch
        self.epoch += 1
        self.history.losses.append(totals)
        return totals

    # -- checkpoints -----------------------------------------------------------------------
    def state_dict(self) -> dict:
        p = self.practice
        return {
            "config": self.config.to_dict(),
            "epoch": self.epoch,
            "agent": self.agent.state_dict(),
            "averaged": self.average.model.state_dict() if self.average is not None else None,
            "average_updates": self.average.updates if self.average is not None else 0,
            "optimizer": self.optimizer.state_dict(),
            "scheduler": self.scheduler.state_dict(),
            "generator": self.generator.get_state(),
            "torch_rng": torch.get_rng_state(),
            "buffer": self.buffer.episodes,
            "queues": p.queues,
            "history": asdict(self.history),
            "codec_ranges": p.codec.ranges,
            "styles": p.styles,
            "style_types": p.style_types,
            "hand_shapes": p.shapes,
            "stance": p.rest_stance(),
            "meta": self.meta,
        }

    def load_state_dict(self, state: dict) -> None:
        self.epoch = state["epoch"]
        self.agent.load_state_dict(state["agent"])
        if self.average is not None:
            self.average.model.load_state_dict(state["averaged"])
            self.average.updates = state["average_updates"]
        self.optimizer.load_state_dict(state["optimizer"])
        self.scheduler.load_state_dict(state["scheduler"])
        self.generator.set_state(state["generator"])
        torch.set_rng_state(state["torch_rng"])
        self.buffer.episodes = state["buffer"]
        self.practice.queues = state["queues"]
        self.history = History(**state["history"])


def training_clips(dataset: Dataset, mode: str) -> list:
    return [c for c in dataset.train if mode == "both" or c.type == mode]


def _commit() -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10, cwd=RECIPES.parent
        )
        return out.stdout.strip() or None
    except OSError:
        return None


def train(
    data_dir: Path,
    out: Path,
    config: TrainConfig,
    resume: bool = False,
    eval_every: int = 1,
    progress: bool = True,
    recipe: dict | None = None,
    stop_after: int | None = None,
) -> Trainer:
    """Runs (or with `resume`, continues) a training run in `out`. `stop_after` ends this call
    after that many epochs in all, as an interruption would (for tests of resuming)."""
    if config.threads != torch.get_num_threads():
        torch.set_num_threads(config.threads)
    rig = load_rig()
    dataset = load_dataset(data_dir, rig)
    generator = torch.Generator().manual_seed(config.seed)
    practice = Practice(training_clips(dataset, config.mode), rig, config, generator)
    trainer = Trainer(config, practice)
    trainer.meta = {
        "recipe": recipe or {},
        "commit": _commit(),
        "data": str(data_dir),
        "source": dataset.index.get("source"),
        "datasetSeed": dataset.index.get("seed"),
        "meanFrames": {
            t: sum(practice.clips[i].frames for i in ids) / len(ids)
            for t, ids in practice.by_type.items()
            if ids
        },
    }
    ckpt = out / CHECKPOINT
    if resume:
        if not ckpt.exists():
            raise ValueError(f"--resume: no checkpoint at {ckpt}")
        state = load_checkpoint(ckpt)
        if TrainConfig.from_dict(state["config"]) != config:
            raise ValueError(
                f"--resume: {ckpt} was trained with another configuration; start a new --out instead"
            )
        trainer.load_state_dict(state)
    elif ckpt.exists():
        raise ValueError(f"{out} already holds a run; pass --resume to continue it or choose another --out")
    bar = tqdm(
        total=config.epochs, initial=trainer.epoch, disable=not progress, file=sys.stderr, desc=config.variant
    )
    last = config.epochs if stop_after is None else min(config.epochs, stop_after)
    while trainer.epoch < last:
        started = time.perf_counter()
        losses = trainer.run_epoch()
        trainer.history.wall_s += time.perf_counter() - started
        if eval_every and (trainer.epoch % eval_every == 0 or trainer.epoch == config.epochs):
            who = Portrayer(
                trainer.final_agent, rig, practice.codec, practice.styles, practice.shapes, practice.clips
            )
            scores = {
                split: evaluate_clips(who, clips, config.mode).means
                for split, clips in (("test", dataset.test), ("seen", dataset.seen))
            }
            trainer.history.scores.append({"epoch": trainer.epoch, **scores})
        save_checkpoint(trainer.state_dict(), out)
        bar.set_postfix({k: f"{v:.4f}" for k, v in losses.items() if k in ("total", "imitation", "position")})
        bar.update(1)
    bar.close()
    return trainer


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument(
        "--recipe",
        default="shipped",
        help=f"a recipe file, or the name of one in {RECIPES} (default: shipped)",
    )
    p.add_argument("--seed", type=int, help="overrides the recipe's seed")
    p.add_argument("--epochs", type=int, help="overrides the recipe's epochs")
    p.add_argument("--eval-every", type=int, default=5, help="evaluate every K epochs (0: only at the end)")
    p.add_argument("--resume", action="store_true")
    args = p.parse_args(argv)
    try:
        config = load_recipe(Path(args.recipe))
        overrides = {k: v for k, v in (("seed", args.seed), ("epochs", args.epochs)) if v is not None}
        config = replace(config, **overrides)
        path = Path(args.recipe)
        recipe_path = path if path.exists() else RECIPES / f"{args.recipe}.toml"
        recipe = {"file": recipe_path.name, "text": recipe_path.read_text(), "overrides": overrides}
        trainer = train(
            args.data, args.out, config, resume=args.resume, eval_every=args.eval_every, recipe=recipe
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
