"""The episode buffer B of Algorithm 1: rollouts (o_t, a_t, d'_t, m_t) and the recurrent state
each step started from, so a chunk drawn from the middle of an episode starts in context."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from .models import BehaviourState


@dataclass
class Episode:
    clip: str
    objective: torch.Tensor  # [F, 6]
    action: torch.Tensor  # [F, 45] the agent's actions
    real: torch.Tensor  # [F, 42] d', what the environment answered
    motion: torch.Tensor  # [F, 45] m, the clip's pose in action space
    start: BehaviourState  # states before step t, each [F, n]
    motion_positions: torch.Tensor  # [F, 30] the clip's description-joint positions

    @property
    def frames(self) -> int:
        return self.objective.shape[0]


@dataclass
class Chunk:
    objective: torch.Tensor  # [C, L, 6]
    action: torch.Tensor  # [C, L, 45]
    real: torch.Tensor  # [C, L, 42]
    motion: torch.Tensor  # [C, L, 45]
    motion_prev: torch.Tensor  # [C, 45] m_{k-1}
    motion_positions: torch.Tensor  # [C, L, 30]
    action_prev: torch.Tensor  # [C, 45] a_{k-1}
    real_prev: torch.Tensor  # [C, 42] d'_{k-1}
    start: BehaviourState  # [C, n]
    offset: torch.Tensor  # [C] k, where each chunk starts in its episode
    prefix_objective: torch.Tensor  # [C, max k, 6] o_1..o_k (zero-padded), for burn-in
    prefix_motion: torch.Tensor  # [C, max k, 45] m_1..m_k (zero-padded)


class EpisodeBuffer:
    def __init__(self) -> None:
        self.episodes: list[Episode] = []

    def add(self, episode: Episode) -> None:
        self.episodes.append(episode)

    def __len__(self) -> int:
        return len(self.episodes)

    def sample(
        self,
        chunks: int,
        length: int,
        generator: torch.Generator,
        neutral_action: torch.Tensor,
        neutral_real: torch.Tensor,
    ) -> Chunk:
        """C chunks of length L at random episodes and offsets (shorter episodes give their whole
        length, clipped to the shortest drawn)."""
        picks = torch.randint(len(self.episodes), (chunks,), generator=generator).tolist()
        length = min(length, min(self.episodes[i].frames for i in picks))
        rows = []
        for i in picks:
            ep = self.episodes[i]
            k = int(torch.randint(ep.frames - length + 1, (1,), generator=generator))
            rows.append((ep, k))

        def stack(get) -> torch.Tensor:
            return torch.stack([get(ep, k) for ep, k in rows])

        def prev(seq: str, neutral: torch.Tensor):
            return lambda ep, k: getattr(ep, seq)[k - 1] if k > 0 else neutral

        longest = max(1, max(k for _, k in rows))

        def prefix(seq: str, width: int) -> torch.Tensor:
            out = torch.zeros(len(rows), longest, width)
            for i, (ep, k) in enumerate(rows):
                out[i, :k] = getattr(ep, seq)[:k]
            return out

        return Chunk(
            objective=stack(lambda ep, k: ep.objective[k : k + length]),
            action=stack(lambda ep, k: ep.action[k : k + length]),
            real=stack(lambda ep, k: ep.real[k : k + length]),
            motion=stack(lambda ep, k: ep.motion[k : k + length]),
            motion_prev=stack(prev("motion", neutral_action)),
            motion_positions=stack(lambda ep, k: ep.motion_positions[k : k + length]),
            action_prev=stack(prev("action", neutral_action)),
            real_prev=stack(prev("real", neutral_real)),
            offset=torch.tensor([k for _, k in rows]),
            prefix_objective=prefix("objective", 6),
            prefix_motion=prefix("motion", 45),
            start=BehaviourState(
                *(stack(lambda ep, k, n=n: getattr(ep.start, n)[k]) for n in BehaviourState._fields)
            ),
        )
