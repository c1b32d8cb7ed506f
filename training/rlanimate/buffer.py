"""The episode buffer B of Algorithm 1: rollouts (o_t, a_t, d'_t, m_t) with the demonstration
each imitated, and chunks of them for the updates (line 17)."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from .demonstrations import Demonstration


@dataclass
class Episode:
    demo: Demonstration  # o_t, the condition and m_t (with the reference's joints and fingers)
    action: torch.Tensor  # [F, 45] the agent's actions a_t
    real: torch.Tensor  # [F, 42] d'_t, what the environment answered

    @property
    def frames(self) -> int:
        return self.action.shape[0]


@dataclass
class Chunk:
    """C chunks of up to L steps, each from step k of its episode, with o_1..o_k for burn-in."""

    style: torch.Tensor  # [C] style rows
    start: torch.Tensor  # [C, 45] a_{-1}
    cues: torch.Tensor  # [C, 2]
    objective: torch.Tensor  # [C, L, 6]
    real: torch.Tensor  # [C, L, 42]
    motion: torch.Tensor  # [C, L, 45]
    positions: torch.Tensor  # [C, L, 30]
    fingers: torch.Tensor  # [C, L, 2, 3]
    shape: torch.Tensor  # [C, L, 4, 4]
    gesturing: torch.Tensor  # [C, 2] 1 for the gesturing arm (left, right)
    mask: torch.Tensor  # [C, L] 1 for a chunk's own steps, 0 for its padding
    offset: torch.Tensor  # [C] k
    prefix_objective: torch.Tensor  # [C, max k, 6], zero-padded
    prefix_motion: torch.Tensor  # [C, max k, 45], zero-padded (the supervised ablation's inputs)
    target: torch.Tensor  # [C, 3] the pointing target (zeros for waves)
    hold: torch.Tensor  # [C, L] 1 at the point's hold
    reference: torch.Tensor  # [C] 1 where the chunk's motion is one to imitate
    imitate: torch.Tensor  # [C, 45] L3's weight per action component
    imitate_joints: torch.Tensor  # [C, 10] the position term's weight per metric joint


class EpisodeBuffer:
    def __init__(self) -> None:
        self.episodes: list[Episode] = []

    def add(self, episode: Episode) -> None:
        self.episodes.append(episode)

    def __len__(self) -> int:
        return len(self.episodes)

    def sample(self, chunks: int, length: int, generator: torch.Generator) -> Chunk:
        """C chunks at random episodes: each L steps from a random offset, or a whole episode
        from its first step where it is no longer than L. Shorter chunks are padded with their
        last step, which `mask` leaves out of the losses."""
        picks = torch.randint(len(self.episodes), (chunks,), generator=generator).tolist()
        episodes = [self.episodes[i] for i in picks]
        sizes = [min(length, ep.frames) for ep in episodes]
        offsets = [
            int(torch.randint(ep.frames - n + 1, (1,), generator=generator))
            for ep, n in zip(episodes, sizes, strict=True)
        ]
        rows = list(zip(episodes, offsets, sizes, strict=True))
        width = max(sizes)

        def window(get) -> torch.Tensor:
            out = []
            for ep, k, n in rows:
                w = get(ep)[k : k + n]
                out.append(torch.cat((w, w[-1:].expand(width - n, *w.shape[1:]))))
            return torch.stack(out)

        longest = max(1, max(offsets))

        def prefix(get, size: int) -> torch.Tensor:
            out = torch.zeros(len(rows), longest, size)
            for i, (ep, k, _) in enumerate(rows):
                out[i, :k] = get(ep)[:k]
            return out

        return Chunk(
            style=torch.tensor([ep.demo.style for ep in episodes]),
            start=torch.stack([ep.demo.start for ep in episodes]),
            cues=torch.stack([ep.demo.cues for ep in episodes]),
            objective=window(lambda ep: ep.demo.objective),
            real=window(lambda ep: ep.real),
            motion=window(lambda ep: ep.demo.motion),
            positions=window(lambda ep: ep.demo.positions),
            fingers=window(lambda ep: ep.demo.fingers),
            shape=window(lambda ep: ep.demo.shape),
            gesturing=torch.tensor(
                [[ep.demo.arm == "left", ep.demo.arm == "right"] for ep in episodes]
            ).float(),
            mask=torch.tensor([[t < n for t in range(width)] for n in sizes]).float(),
            offset=torch.tensor(offsets),
            prefix_objective=prefix(lambda ep: ep.demo.objective, 6),
            prefix_motion=prefix(lambda ep: ep.demo.motion, 45),
            target=torch.stack([ep.demo.target for ep in episodes]),
            hold=window(lambda ep: ep.demo.hold),
            reference=torch.tensor([ep.demo.reference for ep in episodes]),
            imitate=torch.stack([ep.demo.imitate for ep in episodes]),
            imitate_joints=torch.stack([ep.demo.imitate_joints for ep in episodes]),
        )
