"""The body the hands must keep out of, as capsules on the rig, for training's task terms:
differentiable closest distances between the arms' segments and the torso and head capsules.

The torso is the metric's (penetration.py: hips to the collars' midpoint, TORSO_RADIUS_M); the
head runs from the Head joint to HeadTop_End with HEAD_RADIUS_M, about an adult head's half-width
(the rig's eyes sit 9.5 cm in front of that axis, the face's surface about there)."""

from __future__ import annotations

import torch

from .penetration import FOREARM_RADIUS_M, HAND_RADIUS_M, TORSO_RADIUS_M

HEAD_RADIUS_M = 0.095
PARALLEL = 1e-9


def segment_distance(p1: torch.Tensor, q1: torch.Tensor, p2: torch.Tensor, q2: torch.Tensor) -> torch.Tensor:
    """Closest distance between segments p1-q1 and p2-q2 ([..., 3] each), as penetration.py's
    segment_distance (Ericson 5.1.9), in torch so that its gradient reaches the poses."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, b, c = (d1 * d1).sum(-1), (d1 * d2).sum(-1), (d1 * r).sum(-1)
    e, f = (d2 * d2).sum(-1), (d2 * r).sum(-1)
    denom = a * e - b * b
    s = torch.where(
        denom > PARALLEL * a * e, ((b * f - c * e) / denom.clamp_min(PARALLEL)).clamp(0, 1), 0 * a
    )
    t = ((b * s + f) / e.clamp_min(PARALLEL)).clamp(0, 1)
    s = ((b * t - c) / a.clamp_min(PARALLEL)).clamp(0, 1)
    gap = r + d1 * s[..., None] - d2 * t[..., None]
    return (gap.square().sum(-1) + 1e-12).sqrt()


def limb_gaps(points: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """Surface-to-surface gaps [B, 2] (left, right arm), negative where the capsules overlap:
    forearm and hand against the torso, and the hand (wrist to fingertip) against the head.
    `points` holds [B, 2, 3] elbows, wrists, index bases and fingertips (left, right), and [B, 3]
    hips, neck, head and head_top."""
    hips, neck = points["hips"][:, None], points["neck"][:, None]
    head, top = points["head"][:, None], points["head_top"][:, None]
    elbow, wrist, base, tip = points["elbow"], points["wrist"], points["base"], points["tip"]
    expand = lambda p: p.expand_as(wrist)  # noqa: E731
    forearm_torso = (
        segment_distance(expand(hips), expand(neck), elbow, wrist) - TORSO_RADIUS_M - FOREARM_RADIUS_M
    )
    hand_torso = segment_distance(expand(hips), expand(neck), wrist, base) - TORSO_RADIUS_M - HAND_RADIUS_M
    hand_head = (
        torch.minimum(
            segment_distance(expand(head), expand(top), wrist, base),
            segment_distance(expand(head), expand(top), base, tip),
        )
        - HEAD_RADIUS_M
        - HAND_RADIUS_M
    )
    return {"torso": torch.minimum(forearm_torso, hand_torso), "head": hand_head}
