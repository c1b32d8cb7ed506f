"""The widths both languages agree on (docs/contract.md): the paper's objective (Table 1),
description (Table 2) and action, and the condition's cues."""

OBJECTIVE_SIZE = 6  # [type, arm, a1, a2, a3, t/N]
DESCRIPTION_SIZE = 42  # 4 effector unit vectors, then 10 joint positions
ACTION_SIZE = 45  # 15 joints, 3 log-map components each
CUE_SIZE = 2  # [nearness, tempo] (objective.py)
FPS = 30  # the rig's frame rate: one step a frame
