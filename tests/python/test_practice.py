"""What a run practises on and how it learns beyond Algorithm 1's core: mirroring
(tests/fixtures/mirror.json, shared with vitest) and the mirrored episodes in the buffer, the
shuffled draw, the augmentations (re-aim, restart, resample), the environment, the burn-in, the
loss terms on the poses FK reaches, the Beta centred on the start pose, and the averaged
weights that evaluation and export use."""

import math
from collections import Counter
from dataclasses import replace

import numpy as np
import pytest
import torch
from conftest import load_fixture
from test_training import TINY, tiny

from rlanimate import metrics, quat
from rlanimate import train as train_mod
from rlanimate.checkpoint import load_run
from rlanimate.clips import clip_fingertips, clip_positions, load_dataset
from rlanimate.codec import default_codec, pose_from_action
from rlanimate.config import TrainConfig
from rlanimate.demonstrations import reach_profile, resampled, restarted
from rlanimate.description import description_from_local
from rlanimate.environment import FKEnvironment
from rlanimate.losses import pose_terms
from rlanimate.mirror import Mirror, mirror_map
from rlanimate.models import Agent, BehaviourState
from rlanimate.practice import Practice
from rlanimate.reaim import draw_target, inside_body, reaimed
from rlanimate.rig import load_rig

RIG = load_rig()
MIRROR = Mirror(RIG)
FX = load_fixture("mirror.json")


def t(x):
    return torch.tensor(x, dtype=torch.float64)


@pytest.fixture(scope="module")
def trained(procedural_dataset, tmp_path_factory):
    """A tiny run of two epochs, its buffer, models and environment read by the tests below."""
    return train_mod.train(
        procedural_dataset,
        tmp_path_factory.mktemp("practice") / "run",
        tiny(epochs=2),
        progress=False,
        eval_every=0,
    )


def practice(dataset, **kw) -> Practice:
    clips = load_dataset(dataset, RIG).train
    return Practice(clips, RIG, tiny(**kw), torch.Generator().manual_seed(1))


def test_fixture_matches_rig_and_map():
    assert FX["rigSha256"] == RIG.sha256
    assert FX["jointMap"] == MIRROR.joint_map
    assert RIG.joints[MIRROR.joint_map[RIG.index("LeftHandIndex1")]] == "RightHandIndex1"
    assert MIRROR.joint_map[RIG.index("Spine")] == RIG.index("Spine")


@pytest.mark.parametrize("case", FX["cases"], ids=lambda c: str(len(c["local"])))
def test_mirror_fixture(case):
    torch.testing.assert_close(MIRROR.rotations(t(case["local"])), t(case["mirrored"]), atol=1e-12, rtol=0)
    # The rig is symmetric: mirroring the description equals describing the mirrored pose.
    torch.testing.assert_close(
        MIRROR.description(t(case["description"])), t(case["mirroredDescription"]), atol=1e-9, rtol=0
    )
    torch.testing.assert_close(
        description_from_local(t(case["mirrored"]), RIG), t(case["mirroredDescription"]), atol=1e-9, rtol=0
    )


def test_mirroring_twice_is_the_identity():
    pose = t(FX["cases"][2]["local"])
    torch.testing.assert_close(MIRROR.rotations(MIRROR.rotations(pose)), pose, atol=0, rtol=0)


def test_mirror_map_refuses_a_one_sided_name():
    with pytest.raises(ValueError, match="'RightEye' has no mirror image"):
        mirror_map(["LeftEye", "Head"])


def test_mirrored_clip_swaps_arm_and_target_and_keeps_its_style(procedural_dataset):
    clip = next(c for c in load_dataset(procedural_dataset, RIG).train if c.type == "point")
    image = MIRROR.clip(clip)
    assert image.label["arm"] != clip.label["arm"]
    x, y, z = clip.label["target"]
    assert image.label["target"] == [-x, y, z]
    assert image.frames == clip.frames and image.name == clip.name + "-mirror"
    assert image.provenance["styleGroup"] == clip.provenance["styleGroup"]


def test_training_adds_mirrored_episodes(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "m", tiny(epochs=1), progress=False, eval_every=0
    )
    assert trainer.history.episodes == 2  # sample episodes: the mirrors are not rollouts
    episodes = trainer.buffer.episodes
    assert len(episodes) == 4
    for original, image in (episodes[0:2], episodes[2:4]):
        assert image.demo.name.endswith("-mirror")
        assert float(image.demo.objective[0, 1]) == 1.0 - float(original.demo.objective[0, 1])
        # Its descriptions are what the environment answers to its (mirrored) actions.
        torch.testing.assert_close(trainer.env.describe(image.action), image.real, atol=2e-5, rtol=0)
        assert float(image.action.min()) >= 0 and float(image.action.max()) <= 1
    plain = train_mod.train(
        procedural_dataset, tmp_path / "n", tiny(epochs=1, mirror=False), progress=False, eval_every=0
    )
    assert len(plain.buffer.episodes) == 2


def test_shuffled_draw_visits_every_clip_once_per_pass(procedural_dataset):
    p = practice(procedural_dataset, reaim_probability=0, restart_probability=0, resample_probability=0)
    n = len(p.by_type["point"])
    drawn = Counter(p.draw("point").clip.name for _ in range(2 * n))
    assert set(drawn) == {p.clips[i].name for i in p.by_type["point"]} and set(drawn.values()) == {2}


def test_environment_is_the_packages_fk_and_description():
    codec = default_codec(RIG)
    env = FKEnvironment(RIG, codec, dtype=torch.float64)
    a = torch.rand(6, 45, generator=torch.Generator().manual_seed(2), dtype=torch.float64)
    full = pose_from_action(a, RIG, codec)
    torch.testing.assert_close(env.describe(a), description_from_local(full, RIG), atol=1e-12, rtol=0)
    tips = env.fingertips(a)
    from rlanimate.fk import fk

    want = fk(full, RIG.offsets, RIG.parents).positions[
        :, [RIG.index("LeftHandIndex4"), RIG.index("RightHandIndex4")]
    ]
    torch.testing.assert_close(tips, want, atol=1e-12, rtol=0)


def test_restarted_clip_starts_and_ends_in_the_new_stance_and_keeps_its_apex(procedural_dataset):
    clips = load_dataset(procedural_dataset, RIG).train
    clip = next(c for c in clips if c.type == "point")
    stance = MIRROR.rotations(next(c for c in clips if c.type == "wave").rotations[0])
    moved = restarted(clip, RIG, stance, "r")
    assert float(quat.angle_between(moved.rotations[0], stance).max()) < 1e-6
    x = clip_positions(clip, RIG).numpy()
    apex = metrics.apex_frame(x, clip.label["arm"])
    assert float(reach_profile(clip, RIG)[apex]) > 0.6
    torch.testing.assert_close(moved.rotations[apex], clip.rotations[apex], atol=1e-3, rtol=0)


def test_resampled_clip_has_the_length_and_the_ends(procedural_dataset):
    clip = load_dataset(procedural_dataset, RIG).train[0]
    for frames in (clip.frames // 2, 2 * clip.frames):
        out = resampled(clip, frames, "n")
        assert out.frames == frames and out.label["frames"] == frames
        for a, b in ((out.rotations[0], clip.rotations[0]), (out.rotations[-1], clip.rotations[-1])):
            assert float(quat.angle_between(a, b).max()) < 1e-6
    with pytest.raises(ValueError, match="at least 2 frames"):
        resampled(clip, 1, "n")


def test_reaimed_clip_points_its_visible_finger_at_near_and_far_targets(procedural_dataset):
    clips = [c for c in load_dataset(procedural_dataset, RIG).train if c.type == "point"][:6]
    g = torch.Generator().manual_seed(4)
    done = 0
    for clip in clips:
        target = draw_target(RIG, clip.label["arm"], g)
        out = reaimed(RIG, clip, target, "a")
        if out is None:
            continue
        x = clip_positions(out, RIG).numpy()
        error = metrics.finger_error_deg(
            x, clip_fingertips(out, RIG).numpy(), target.numpy(), clip.label["arm"]
        )
        assert error <= 2.0 and out.label["target"] == pytest.approx(target.tolist())
        done += 1
    assert done >= 4
    for arm in ("left", "right"):
        from rlanimate.objective import shoulder_rest_position

        s = shoulder_rest_position(RIG, arm)
        targets = [draw_target(RIG, arm, g) for _ in range(300)]
        d = [float((p - s).norm()) for p in targets]
        assert 0.3 <= min(d) and max(d) <= 3.0 and sum(x < 0.7 for x in d) > 60
        # Across the body as well as to the arm's own side (+x is the character's left), never
        # inside the body, up to 75 degrees up and 60 down.
        own = 1.0 if arm == "left" else -1.0
        across = [float(own * (p - s)[0]) < 0 for p in targets]
        assert 30 < sum(across) < 150
        assert not any(inside_body(RIG, p) for p in targets)
        up = [math.degrees(math.asin(float((p - s)[1]) / float((p - s).norm()))) for p in targets]
        assert -60.01 <= min(up) < -45 and 60 < max(up) <= 75.01
    # A near target: the elbow bends so the fingertip stops short of it and the finger aims.
    from rlanimate.objective import shoulder_rest_position

    aimed = 0
    for clip in clips:
        side = 0 if clip.label["arm"] == "left" else 1
        target = shoulder_rest_position(RIG, clip.label["arm"]) + t([0.1 - 0.2 * side, 0.0, 0.45])
        out = reaimed(RIG, clip, target, "near")
        if out is None:
            continue
        x = clip_positions(out, RIG).numpy()
        tips = clip_fingertips(out, RIG).numpy()
        assert metrics.finger_error_deg(x, tips, target.numpy(), clip.label["arm"]) <= 2.0
        apex = metrics.apex_frame(x, clip.label["arm"])
        assert float(np.linalg.norm(target.numpy() - tips[apex, side])) >= 0.07
        aimed += 1
    assert aimed >= 4


def test_pose_terms_compare_each_pose_with_its_own_frame(trained):
    trainer = trained
    chunk = trainer.buffer.sample(4, 8, torch.Generator().manual_seed(5))
    env, config = trainer.env, trainer.config
    # The clips' own actions reach the clips' positions and fingers, up to the hand shape the
    # runtime shows on the agent, which the references' own fingers need not hold.
    own = pose_terms(
        env, chunk.motion, replace(chunk, shape=env.neutral[env.finger_slots].expand_as(chunk.shape)), config
    )
    shifted = pose_terms(env, chunk.motion.roll(1, dims=0), chunk, config)
    # Within a millimetre or so (float32, and augmented poses clamped to the codec's box) ...
    assert float(own[0]) < 0.01
    # ... and the same poses paired with other chunks' frames are far off.
    assert float(shifted[0]) > 10 * float(own[0]) and float(shifted[1]) > float(own[1])


def test_the_beta_holds_the_start_pose_where_its_gate_is_open():
    agent = Agent(TINY, "rlanimate", ["a"])
    last = agent.animation.net[-1]
    torch.nn.init.zeros_(last.weight)
    torch.nn.init.zeros_(last.bias)
    start = torch.rand(3, 45, generator=torch.Generator().manual_seed(6)) * 0.9 + 0.05
    state = BehaviourState(
        torch.randn(3, TINY.task_size),
        torch.randn(3, TINY.behaviour_size),
        torch.randn(3, TINY.stochastic_size),
    )
    with torch.no_grad():
        last.bias[90:] = 30.0  # the gate open: the mean is the start pose
        beta = agent.animation(state, start)
        torch.testing.assert_close(beta.mean, start, atol=1e-6, rtol=0)
        assert float(beta.alpha.min()) >= 1.0 and float(beta.beta.min()) >= 1.0
        last.bias[90:] = -30.0  # closed: the network's own pose (delta = 0: the middle of each range)
        last.bias[:45] = 0.0
        torch.testing.assert_close(
            agent.animation(state, start).mean, torch.full((3, 45), 0.5), atol=1e-6, rtol=0
        )


def test_evaluation_and_export_use_the_averaged_weights(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "e", tiny(epochs=1), progress=False, eval_every=0
    )
    assert trainer.final_agent is trainer.average.model and trainer.average.updates == 2
    live = torch.cat([p.flatten() for p in trainer.agent.parameters()])
    averaged = torch.cat([p.flatten() for p in trainer.average.model.parameters()])
    assert not torch.equal(live, averaged)
    agent = load_run(tmp_path / "e").agent
    torch.testing.assert_close(torch.cat([p.flatten() for p in agent.parameters()]), averaged, atol=0, rtol=0)
    plain = train_mod.train(
        procedural_dataset, tmp_path / "p", tiny(epochs=1, ema_decay=0.0), progress=False, eval_every=0
    )
    assert plain.final_agent is plain.agent and plain.average is None
    with pytest.raises(ValueError, match="ema_decay must be in"):
        TrainConfig(ema_decay=1.0)


def test_pose_terms_are_on_by_default_and_switch_off(procedural_dataset, trained, tmp_path):
    on = trained
    off = train_mod.train(
        procedural_dataset,
        tmp_path / "off",
        tiny(epochs=1, position_weight=0.0, finger_weight=0.0),
        progress=False,
        eval_every=0,
    )
    assert on.history.losses[0]["position"] > 0 and on.history.losses[0]["finger"] > 0
    assert off.history.losses[0]["position"] == 0 and off.history.losses[0]["finger"] == 0
