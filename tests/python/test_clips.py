"""The Python side reads the clips and datasets the TypeScript CLI writes."""

import json

import numpy as np
import pytest
import torch

from rlanimate import metrics
from rlanimate.clips import (
    ClipError,
    clip_actions,
    clip_fingertips,
    clip_objective,
    clip_positions,
    load_clip,
    load_dataset,
)
from rlanimate.codec import fitted_codec
from rlanimate.rig import load_rig

RIG = load_rig()


def test_dataset_protocol(procedural_dataset):
    data = load_dataset(procedural_dataset, RIG)
    assert len(data.train) == 100 and len(data.test) == 10 and len(data.seen) == 10
    assert sum(c.type == "point" for c in data.test) == 6
    train_e = [c.label["exaggeration"] for c in data.train if c.type == "wave"]
    for c in data.test:
        if c.type == "wave":
            assert not min(train_e) <= c.label["exaggeration"] <= max(train_e)


def test_clip_tensors(procedural_dataset):
    data = load_dataset(procedural_dataset, RIG)
    codec = fitted_codec(RIG, torch.cat([c.rotations[:, RIG.action_joints] for c in data.train]))
    for clip in data.train[:3] + data.train[50:53]:
        o = clip_objective(RIG, clip)
        assert o.shape == (clip.frames, 6) and float(o[-1, 5]) == 1.0
        a = clip_actions(clip, codec)
        assert a.shape == (clip.frames, 45)
        # The motion fits the codec's ranges, so the Beta's support [0, 1] can express it.
        assert float(a.min()) >= 0.0 and float(a.max()) <= 1.0
    # The held-out clips too, with the margin the ranges leave.
    for clip in data.test:
        a = clip_actions(clip, codec)
        assert float(a.min()) >= -0.02 and float(a.max()) <= 1.02
        assert torch.isfinite(clip_positions(clip, RIG)).all()


def test_pointing_clips_aim_the_hand_at_their_targets(procedural_dataset):
    # The generator aims the hand's line (wrist to index base) and keeps the index finger
    # straight, 13 to 15 degrees off that line: at the apex of every clip its visible finger misses
    # the target by that bend, not more (as it would in transit) nor less.
    data = load_dataset(procedural_dataset, RIG)
    errors = [
        metrics.finger_error_deg(
            clip_positions(c, RIG).numpy(),
            clip_fingertips(c, RIG).numpy(),
            np.array(c.label["target"]),
            c.label["arm"],
        )
        for c in data.train + data.test
        if c.type == "point"
    ]
    assert 13 < min(errors) and max(errors) < 15


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.update(format="x"), "not an rlanimate clip"),
        (lambda d: d.update(rigSha256="0"), "another rig"),
        (lambda d: d["label"].update(type="dance"), "unknown gesture type"),
        (lambda d: d.update(rotations=[[[1, 0, 0]]]), "rotations must be"),
    ],
)
def test_bad_clips_are_named(procedural_dataset, tmp_path, edit, message):
    data = json.loads((procedural_dataset / "clips" / "point-left-000.json").read_text())
    edit(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ClipError, match=message):
        load_clip(path, RIG)
