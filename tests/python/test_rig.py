import math

import pytest
import torch

from rlanimate import rig_build
from rlanimate.codec import check_ranges
from rlanimate.fk import fk
from rlanimate.rig import RIG_PATH, load_rig, parse_rig

RIG = load_rig()


def test_rig_file_is_what_the_builder_writes():
    assert RIG_PATH.read_text() == rig_build.render(rig_build.build())


def test_edited_rig_is_refused():
    raw = RIG_PATH.read_bytes().replace(b'"rootHeight": ', b'"rootHeight": 1', 1)
    with pytest.raises(ValueError, match="sha256"):
        parse_rig(raw)


def test_names_have_no_prefix_and_parents_precede():
    assert all(":" not in n and not n.startswith("mixamorig") for n in RIG.joints)
    assert RIG.parents[0] == -1 and all(p < i for i, p in enumerate(RIG.parents))
    assert (
        len(RIG.action_joints) == 15 and len(RIG.description_joints) == 10 and len(RIG.effector_joints) == 4
    )


def test_left_and_right_mirror():
    for i, name in enumerate(RIG.joints):
        if name.startswith("Left"):
            j = RIG.index("Right" + name[4:])
            torch.testing.assert_close(RIG.offsets[j], RIG.offsets[i] * RIG.offsets.new_tensor([-1, 1, 1]))
            torch.testing.assert_close(
                RIG.neutral[j], RIG.neutral[i] * RIG.neutral.new_tensor([1, 1, -1, -1])
            )


def test_proportions_are_adult():
    pose = fk(RIG.neutral, RIG.offsets, RIG.parents).positions
    top = float(pose[RIG.index("HeadTop_End"), 1]) + RIG.root_height
    assert top == pytest.approx(1.75, abs=1e-3)
    arm = float((pose[RIG.index("LeftHand")] - pose[RIG.index("LeftArm")]).norm())
    assert 0.5 < arm < 0.65  # upper arm + forearm, 0.332 H
    # Relaxed arms hang beside the body, below the shoulder.
    assert pose[RIG.index("LeftHand"), 1] < pose[RIG.index("LeftArm"), 1] - 0.4


def test_default_ranges_fit_the_log_map():
    check_ranges(RIG.default_ranges)
    too_wide = RIG.default_ranges.clone()
    too_wide[0] = torch.tensor([-math.pi, math.pi])
    with pytest.raises(ValueError, match="past pi"):
        check_ranges(too_wide)
