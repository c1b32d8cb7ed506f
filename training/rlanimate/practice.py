"""What a run practises on: its training clips as demonstrations, drawn for Algorithm 1's
line 5 or 7 (each clip of a behaviour once per pass, in a new random order each pass), each draw
possibly augmented (demonstrations.py), and the mirror image of each episode for the buffer."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from . import quat
from .buffer import Episode
from .clips import Clip, style_group
from .codec import ActionCodec, fitted_codec
from .config import TrainConfig
from .demonstrations import TASK, Demonstration, demonstration, resampled, restarted
from .environment import FKEnvironment
from .hand_shapes import hand_shapes_of
from .mirror import Mirror
from .reaim import draw_target, reaimed
from .rig import Rig


@dataclass
class Draw:
    clip: Clip  # the clip as augmented
    demo: Demonstration


class Practice:
    def __init__(self, clips: list[Clip], rig: Rig, config: TrainConfig, generator: torch.Generator):
        if not clips:
            raise ValueError(f"no training clips for mode {config.mode!r}")
        self.clips = clips
        self.rig = rig
        self.config = config
        self.generator = generator
        self.mirror = Mirror(rig)
        images = [self.mirror.clip(c) for c in clips]
        # The codec's ranges cover the mirrored poses too, so their actions stay inside [0, 1].
        self.codec: ActionCodec = fitted_codec(
            rig, torch.cat([c.rotations[:, rig.action_joints] for c in clips + images])
        )
        self.env = FKEnvironment(rig, codec=self.codec)
        self.styles = sorted({style_group(c) for c in clips})
        self.style_types = {style_group(c): c.type for c in clips}
        self.shapes = hand_shapes_of(clips, rig)
        self.stances = torch.stack([c.rotations[0] for c in clips + images])
        self.by_type = {t: [i for i, c in enumerate(clips) if c.type == t] for t in ("point", "wave")}
        self.queues: dict[str, list[int]] = {}

    def rest_stance(self) -> torch.Tensor:
        """The rest pose [J, 4] the runtime starts from by default: the training clips' most
        central first frame (least summed L1 distance to the others, in action space)."""
        first = self.codec.encode(self.stances[:, self.rig.action_joints]).float()
        k = int(torch.cdist(first, first, p=1).sum(1).argmin())
        return self.stances[k].clone()

    def demonstration(self, clip: Clip) -> Demonstration:
        return demonstration(
            clip, self.rig, self.codec, self.env, self.styles.index(style_group(clip)), self.shapes
        )

    def _uniform(self) -> float:
        return float(torch.rand(1, generator=self.generator))

    def draw(self, kind: str) -> Draw:
        queue = self.queues.setdefault(kind, [])
        if not queue:
            ids = self.by_type[kind]
            queue.extend(ids[i] for i in torch.randperm(len(ids), generator=self.generator).tolist())
        clip = self.clips[queue.pop(0)]
        c = self.config
        if kind == "point" and c.task_probability > 0 and self._uniform() < c.task_probability:
            clip = self._task(clip)
        elif kind == "point" and self._uniform() < c.reaim_probability:
            clip = self._reaimed(clip)
        if self._uniform() < c.restart_probability:
            clip = restarted(clip, self.rig, self._stance(), clip.name + "-restart")
        if self._uniform() < c.resample_probability:
            lo, hi = c.resample_range
            frames = max(12, round(clip.frames * (lo + (hi - lo) * self._uniform())))
            clip = resampled(clip, frames, clip.name + f"-n{frames}")
        return Draw(clip, self.demonstration(clip))

    def _stance(self) -> torch.Tensor:
        """A stance [J, 4] to begin from: between two training clips' first frames, or past
        them by up to half their difference (per joint slerp), so stances the clips do not hold
        are met in training too."""
        a, b = torch.randint(len(self.stances), (2,), generator=self.generator).tolist()
        u = -0.5 + 2.0 * self._uniform()
        return quat.normalize(
            quat.slerp(
                self.stances[a], self.stances[b], torch.full(self.stances.shape[1:2], u, dtype=torch.float64)
            )
        )

    def _task(self, clip: Clip) -> Clip:
        """A task episode: the clip's timing, style and start aimed at a target drawn over the
        whole reachable range, with no motion to imitate (the task terms alone train it)."""
        target = draw_target(self.rig, clip.label["arm"], self.generator)
        label = {**clip.label, "target": [float(v) for v in target]}
        return Clip(clip.name + "-task", label, clip.rotations, {**clip.provenance, TASK: True})

    def _reaimed(self, clip: Clip) -> Clip:
        """The clip pointing at a target drawn anywhere a person could point (reaim.py); the
        clip itself where three targets fail."""
        for attempt in range(3):
            target = draw_target(self.rig, clip.label["arm"], self.generator)
            out = reaimed(self.rig, clip, target, clip.name + f"-reaim{attempt}")
            if out is not None:
                return out
        return clip

    def mirrored(self, draw: Draw, episode: Episode) -> Episode:
        """The episode with the other arm: the mirror of the agent's actions and descriptions,
        paired with the mirrored clip as its demonstration."""
        codec, mirror = self.codec, self.mirror
        rotations = mirror.action_rotations(codec.decode(episode.action.double()))
        return Episode(
            self.demonstration(mirror.clip(draw.clip)),
            codec.encode(rotations).float().clamp(0, 1),
            mirror.description(episode.real),
        )
