"""The task terms of training (losses.task_terms, body.py): each is zero where the pose does what
the task asks and grows where it does not."""

from dataclasses import replace

import torch
from test_training import tiny

from rlanimate.body import HEAD_RADIUS_M, limb_gaps, segment_distance
from rlanimate.codec import default_codec
from rlanimate.environment import FKEnvironment
from rlanimate.losses import task_terms
from rlanimate.penetration import segment_distance as numpy_segment_distance
from rlanimate.reaim import aim_pose, inside_body
from rlanimate.rig import load_rig

RIG = load_rig()
ENV = FKEnvironment(RIG, default_codec(RIG))
CONFIG = replace(tiny(), aim_weight=1.0, steady_weight=1.0, body_weight=1.0)


class FakeChunk:
    """The fields task_terms reads, for one chunk of `poses` [L, 45] with the right arm."""

    def __init__(self, poses, target, kind=1.0, hold=None):
        length = poses.shape[0]
        self.mask = torch.ones(1, length)
        self.gesturing = torch.tensor([[0.0, 1.0]])
        self.objective = torch.zeros(1, length, 6)
        self.objective[..., 0] = kind
        self.hold = torch.ones(1, length) if hold is None else hold[None]
        self.target = torch.tensor([target], dtype=torch.float32)


def terms(poses, target, kind=1.0):
    _, fingers, points = ENV.body(poses)
    return task_terms(fingers, points, FakeChunk(poses, target, kind), CONFIG)


def test_torch_segment_distance_agrees_with_the_metric():
    g = torch.Generator().manual_seed(1)
    p = torch.randn(50, 4, 3, generator=g, dtype=torch.float64)
    p[:5, 1] = p[:5, 0]  # degenerate segments
    got = segment_distance(p[:, 0], p[:, 1], p[:, 2], p[:, 3])
    want = numpy_segment_distance(*(p[:, k].numpy() for k in range(4)))
    torch.testing.assert_close(got, torch.from_numpy(want), atol=1e-6, rtol=0)


def test_aim_is_zero_on_the_target_and_grows_with_the_miss():
    rest = ENV.neutral_action[None].expand(4, -1).clone()
    _, fingers, points = ENV.body(rest)
    base, finger = points["base"][0, 1], fingers[0, 1]
    on = (base + 1.5 * finger).tolist()
    assert float(terms(rest, on).aim) < 1e-4
    off = (base + 1.5 * finger + torch.tensor([0.0, 0.0, 0.6])).tolist()
    # Huber over its delta: about the chord (radians) once past the delta, 20 degrees here.
    assert float(terms(rest, off).aim) > 0.2
    # A wave has no target: no aim term whatever the finger does.
    assert float(terms(rest, off, kind=2.0).aim) == 0.0


def test_steady_counts_fingertip_travel_within_the_hold():
    still = ENV.neutral_action[None].expand(6, -1).clone()
    far = [0.0, -1.0, 1.0]
    assert float(terms(still, far).steady) == 0.0
    moving = still.clone()
    moving[:, :] = still + torch.linspace(0, 0.2, 6)[:, None]
    assert float(terms(moving.clamp(0, 1), far).steady) > 0.01


def test_body_term_sees_a_hand_in_the_head_and_clear_arms_as_zero():
    rest = ENV.neutral_action[None]
    far = [0.0, 0.0, 2.0]
    assert float(terms(rest, far).body) == 0.0
    # Bring the right hand's finger base into the head by IK on the arm: aim it at the head's
    # centre from up close.
    pose = RIG.neutral.clone()
    head = torch.tensor([0.0, 0.68, 0.02], dtype=torch.float64)
    delta, _ = aim_pose(RIG, pose, "right", head)
    from rlanimate import quat

    joints = [RIG.index("Right" + j) for j in ("Arm", "ForeArm", "Hand")]
    pose[joints] = quat.mul(pose[joints], quat.exp(delta))
    action = ENV.codec.encode(pose[ENV.codec.joints]).float().clamp(0, 1)[None]
    _, _, points = ENV.body(action)
    gaps = limb_gaps(points)
    assert float(gaps["head"][0, 1]) < 0.2
    # A waving hand is held 10 cm clear of the face; the same pose waving costs more.
    assert float(terms(action, far, kind=2.0).body) >= float(terms(action, far).body)
    assert float(terms(action, far, kind=2.0).body) > 0.0


def test_a_target_in_the_body_is_inside_it():
    assert inside_body(RIG, torch.tensor([0.0, 0.3, 0.05], dtype=torch.float64))
    assert inside_body(RIG, torch.tensor([0.0, 0.68, 0.0], dtype=torch.float64))
    assert not inside_body(RIG, torch.tensor([0.0, 0.3, 0.5], dtype=torch.float64))
    assert HEAD_RADIUS_M > 0.05
