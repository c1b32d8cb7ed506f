"""Property tests: FK keeps bone lengths, the codec round-trips, the metrics behave."""

import numpy as np
import torch
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rlanimate import metrics, quat
from rlanimate.codec import default_codec, pose_from_action
from rlanimate.description import description_from_local
from rlanimate.fk import fk
from rlanimate.rig import load_rig

RIG = load_rig()
CODEC = default_codec(RIG)
unit = st.floats(0.0, 1.0, allow_nan=False)
actions = arrays(np.float64, 45, elements=unit)
quats = arrays(np.float64, (len(RIG.joints), 4), elements=st.floats(-1, 1)).filter(
    lambda q: (np.linalg.norm(q, axis=-1) > 1e-3).all()
)


@settings(max_examples=60, deadline=None)
@given(quats)
def test_fk_keeps_bone_lengths(q):
    local = quat.normalize(torch.tensor(q))
    pos = fk(local, RIG.offsets, RIG.parents).positions
    for j, p in enumerate(RIG.parents):
        if p >= 0:
            assert abs(float((pos[j] - pos[p]).norm()) - float(RIG.offsets[j].norm())) < 1e-9


@settings(max_examples=100, deadline=None)
@given(actions)
def test_encode_decode_is_identity(a):
    a = torch.tensor(a)
    torch.testing.assert_close(CODEC.encode(CODEC.decode(a)), a, atol=1e-7, rtol=0)


@settings(max_examples=40, deadline=None)
@given(
    arrays(np.float64, (12, 10, 3), elements=st.floats(-2, 2)),
    arrays(np.float64, 3, elements=st.floats(-5, 5)),
)
def test_smoothness_ignores_constant_offset(x, offset):
    ref = x + 1.0  # keep the reference away from an all-zero magnitude
    gen = ref + np.random.default_rng(0).normal(0, 0.01, ref.shape)
    a = metrics.smoothness(gen, ref)
    b = metrics.smoothness(gen + offset, ref)
    assert abs(a - b) < 1e-6


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 0.2), st.floats(0.001, 0.2))
def test_score_falls_as_error_grows(e, de):
    ref = np.ones((5, 10, 3))
    assert metrics.score(ref + e + de, ref) < metrics.score(ref + e, ref)


def test_fk_and_codec_are_differentiable():
    a = torch.full((2, 45), 0.4, dtype=torch.float64, requires_grad=True)
    d = description_from_local(pose_from_action(a, RIG, CODEC), RIG)
    d.sum().backward()
    assert a.grad is not None and torch.isfinite(a.grad).all() and a.grad.abs().sum() > 0
    assert torch.autograd.gradcheck(
        lambda x: description_from_local(pose_from_action(x, RIG, CODEC), RIG),
        (a.detach()[:1].requires_grad_(),),
    )
