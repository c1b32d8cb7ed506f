"""Training options beyond Algorithm 1's core: mirroring (tests/fixtures/mirror.json, shared with
vitest) and the mirrored episodes in the buffer, the shuffled draw of clips, and the moving
average of the weights that evaluation and export use."""

from collections import Counter

import pytest
import torch
from conftest import load_fixture
from test_training import tiny

from rlanimate import train as train_mod
from rlanimate.clips import load_dataset
from rlanimate.config import TrainConfig
from rlanimate.description import description_from_local
from rlanimate.mirror import Mirror, mirror_map
from rlanimate.rig import load_rig

RIG = load_rig()
MIRROR = Mirror(RIG)
FX = load_fixture("mirror.json")


def t(x):
    return torch.tensor(x, dtype=torch.float64)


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


def test_mirrored_clip_swaps_arm_and_target(procedural_dataset):
    clip = next(c for c in load_dataset(procedural_dataset, RIG).train if c.type == "point")
    image = MIRROR.clip(clip)
    assert image.label["arm"] != clip.label["arm"]
    x, y, z = clip.label["target"]
    assert image.label["target"] == [-x, y, z]
    assert image.frames == clip.frames and image.name == clip.name + "-mirror"


def test_training_adds_mirrored_episodes(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "m", tiny(epochs=1), progress=False, eval_every=0
    )
    assert trainer.history.episodes == 2  # sample episodes: the mirrors are not rollouts
    episodes = trainer.buffer.episodes
    assert len(episodes) == 4
    for original, image in (episodes[0:2], episodes[2:4]):
        assert image.clip == original.clip + "-mirror"
        arm_code = original.objective[0, 1]
        assert float(image.objective[0, 1]) == 1.0 - float(arm_code)
        # Its descriptions are what the environment answers to its (mirrored) actions.
        torch.testing.assert_close(trainer.env.describe(image.action), image.real, atol=2e-5, rtol=0)
        assert float(image.action.min()) >= 0 and float(image.action.max()) <= 1


def test_without_mirror_the_buffer_holds_rollouts_only(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "n", tiny(epochs=1, mirror=False), progress=False, eval_every=0
    )
    assert [e.clip.endswith("-mirror") for e in trainer.buffer.episodes] == [False, False]


def test_shuffled_draw_visits_every_clip_once_per_pass(procedural_dataset):
    data = train_mod.prepare(load_dataset(procedural_dataset, RIG), RIG, "both")
    trainer = train_mod.Trainer(tiny(), data)
    n = len(data.by_type["point"])
    drawn = Counter(trainer.draw_clip("point") for _ in range(2 * n))
    assert set(drawn) == set(data.by_type["point"]) and set(drawn.values()) == {2}
    random = train_mod.Trainer(tiny(draw="random"), data)
    assert len({random.draw_clip("point") for _ in range(n)}) < n  # with replacement


def test_mirror_needs_burn_in():
    with pytest.raises(ValueError, match="mirror needs burn_in"):
        TrainConfig(burn_in=False)
    assert TrainConfig(burn_in=False, mirror=False).burn_in is False


def test_runs_saved_before_mirroring_resume_as_they_ran():
    old = {k: v for k, v in TrainConfig().to_dict().items() if k not in ("mirror", "draw", "ema_decay")}
    config = TrainConfig.from_dict(old)
    assert config.mirror is False and config.draw == "random" and config.ema_decay == 0.0


def test_evaluation_and_export_use_the_averaged_weights(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "e", tiny(epochs=1), progress=False, eval_every=0
    )
    assert trainer.final_agent is trainer.averaged and trainer.updates == 2
    live = torch.cat([p.flatten() for p in trainer.agent.parameters()])
    averaged = torch.cat([p.flatten() for p in trainer.averaged.parameters()])
    assert not torch.equal(live, averaged)
    state = train_mod.load_checkpoint(tmp_path / "e" / train_mod.CHECKPOINT)
    agent = train_mod.prepare_from_checkpoint(state, tmp_path / "e")[0]
    torch.testing.assert_close(torch.cat([p.flatten() for p in agent.parameters()]), averaged, atol=0, rtol=0)
    plain = train_mod.train(
        procedural_dataset, tmp_path / "p", tiny(epochs=1, ema_decay=0.0), progress=False, eval_every=0
    )
    assert plain.final_agent is plain.agent and plain.averaged is None
    with pytest.raises(ValueError, match="ema_decay must be in"):
        TrainConfig(ema_decay=1.0)


def test_pose_losses_compare_each_pose_with_its_own_frame(procedural_dataset):
    data = train_mod.prepare(load_dataset(procedural_dataset, RIG), RIG, "both")
    env = train_mod.FKEnvironment(RIG, data.codec)
    clips = (0, data.by_type["wave"][0])  # a point and a wave, mid-gesture: [2, 30, 45]
    motion = torch.stack([data.motion[i][15:45] for i in clips])
    positions = torch.stack([data.positions[i][15:45] for i in clips])

    def losses(m):
        return [float(x) for x in train_mod.pose_losses(env, m, positions, 0.01, 0.02)]

    # The clips' own actions reach the clips' positions and hand directions (to float rounding) ...
    assert max(losses(motion)) < 1e-6
    # ... and the same poses a few frames out of step, or paired with the other clip, do not.
    assert min(losses(motion.roll(10, dims=1))) > 0.01
    assert min(losses(motion.flip(0))) > 0.01


def test_aim_term_measures_the_hand_direction_alone():
    x = torch.zeros(1, 10, 3)
    x[0, [3, 8], 2] = 0.5  # wrists 0.5 m forward, index bases 0.1 m beyond them
    x[0, [4, 9], 2] = 0.6
    moved, turned = x.clone(), x.clone()
    moved[0, [3, 4], 1] += 0.1  # the left hand carried 10 cm up: same direction
    turned[0, 4, 0] += 0.1  # the left index base swung 45 degrees sideways

    class Identity:
        @staticmethod
        def describe(a):
            return torch.cat((torch.zeros(a.shape[0], 12), a), -1)

    def losses(got):
        return [float(v) for v in train_mod.pose_losses(Identity, got.reshape(1, 1, 30), x, 0.01, 0.02)]

    assert losses(moved)[0] > 0 and losses(moved)[1] < 1e-9
    pos, aim = losses(turned)
    # One of the six unit-vector components changes by sin 45, another by 1 - cos 45.
    expected = ((2**-0.5 - 0.01) + (1 - 2**-0.5 - 0.01)) / 6  # Huber past delta, in units of delta
    assert pos > 0 and aim == pytest.approx(expected, rel=1e-5)


def test_pose_terms_are_on_by_default_and_switch_off(procedural_dataset, tmp_path):
    on = train_mod.train(procedural_dataset, tmp_path / "on", tiny(epochs=1), progress=False, eval_every=0)
    off = train_mod.train(
        procedural_dataset,
        tmp_path / "off",
        tiny(epochs=1, position_weight=0.0, aim_weight=0.0),
        progress=False,
        eval_every=0,
    )
    assert on.history.losses[0]["pos"] > 0 and on.history.losses[0]["aim"] > 0
    assert off.history.losses[0]["pos"] == 0 and off.history.losses[0]["aim"] == 0
    # Runs saved before the direction term existed resume without it.
    old = {k: v for k, v in TrainConfig().to_dict().items() if k != "aim_weight"}
    assert TrainConfig.from_dict(old).aim_weight == 0.0


def test_wave_jitter_moves_each_waving_episodes_exaggeration_alone(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "j", tiny(epochs=3, wave_jitter=0.1), progress=False, eval_every=0
    )
    data = trainer.data
    by_name = {c.name: i for i, c in enumerate(data.dataset.train)}
    moved = []
    for original, image in zip(trainer.buffer.episodes[0::2], trainer.buffer.episodes[1::2], strict=True):
        i = by_name[original.clip]
        clip = data.objective[i]
        # Type, arm and t/N are the clip's.
        torch.testing.assert_close(original.objective[:, [0, 1, 5]], clip[:, [0, 1, 5]])
        torch.testing.assert_close(original.motion, data.motion[i])  # the motion is not moved
        if i in data.by_type["point"]:
            torch.testing.assert_close(original.objective, clip)
        else:
            # The mirror image carries the same exaggeration.
            torch.testing.assert_close(image.objective[:, 2:5], original.objective[:, 2:5])
            shift = (original.objective[:, 2:5] - clip[:, 2:5]).unique()
            assert len(shift) == 1 and abs(float(shift)) <= 0.1 + 1e-6
            moved.append(float(shift))
    assert len(moved) == 3 and all(m != 0 for m in moved)


def test_wave_jitter_is_off_by_default_and_checked(procedural_dataset, tmp_path):
    with pytest.raises(ValueError, match=r"wave_jitter must be in \[0, 0.5\], not 0.7"):
        TrainConfig(wave_jitter=0.7)
    plain = train_mod.train(procedural_dataset, tmp_path / "p", tiny(epochs=1), progress=False, eval_every=0)
    assert plain.config.wave_jitter == 0.0
    data = plain.data
    by_name = {c.name: i for i, c in enumerate(data.dataset.train)}
    original = plain.buffer.episodes[2]  # the epoch's wave
    torch.testing.assert_close(original.objective, data.objective[by_name[original.clip]])
