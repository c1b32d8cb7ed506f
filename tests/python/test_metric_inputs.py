"""Bad input to the metrics gets a MetricInputError that names the problem."""

import numpy as np
import pytest

from rlanimate import metrics, penetration, swings
from rlanimate.metrics import MetricInputError

GOOD = np.ones((12, 10, 3))


BOTH = (metrics.score, metrics.smoothness)


@pytest.mark.parametrize(
    ("gen", "ref", "message", "calls"),
    [
        (np.ones((12, 9, 3)), GOOD, r"shape \[frames\]\[10\]\[3\]", BOTH),
        (np.ones((0, 10, 3)), np.ones((0, 10, 3)), "at least", BOTH),
        (np.where(np.arange(360).reshape(12, 10, 3) == 7, np.nan, 1.0), GOOD, "frame 0 holds NaN", BOTH),
        (np.full((12, 10, 3), np.inf), GOOD, "NaN or Infinity", BOTH),
        (np.ones((13, 10, 3)), GOOD, "13 frames but ref has 12", BOTH),
        # Smoothness filters with an 11-frame window and divides by the reference's motion.
        (np.ones((8, 10, 3)), np.ones((8, 10, 3)), "at least 11 frames", (metrics.smoothness,)),
        (GOOD, np.zeros((12, 10, 3)), "at the origin", (metrics.smoothness,)),
    ],
)
def test_bad_sequences(gen, ref, message, calls):
    for call in calls:
        with pytest.raises(MetricInputError, match=message):
            call(gen, ref)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: metrics.score_without_penalty(np.ones((12, 9, 3)), GOOD), r"shape \[frames\]\[10\]\[3\]"),
        (lambda: metrics.mean_joint_error_cm(np.ones((13, 10, 3)), GOOD), "13 frames but ref has 12"),
        (lambda: metrics.mean_joint_error_cm(GOOD, np.full((12, 10, 3), np.nan)), "ref: frame 0 holds NaN"),
        (lambda: metrics.max_joint_step(np.ones((1, 10, 3))), "at least 2 frames, got 1"),
        (lambda: metrics.max_joint_step_m(np.ones((5, 10, 2))), r"shape \[frames\]\[10\]\[3\]"),
        (lambda: swings.wave_swings(GOOD, "middle"), "arm must be 'left' or 'right'"),
        (lambda: swings.wave_swings(np.ones((0, 10, 3)), "left"), "at least 1 frames, got 0"),
        (
            lambda: penetration.torso_penetration(
                np.where(np.arange(360).reshape(12, 10, 3) == 100, np.inf, 1.0)
            ),
            "frame 3 holds NaN or Infinity",
        ),
        (lambda: penetration.torso_penetration_m(np.ones((4, 3))), r"shape \[frames\]\[10\]\[3\]"),
    ],
)
def test_bad_input_to_the_motion_metrics(call, message):
    with pytest.raises(MetricInputError, match=message):
        call()


TIPS = np.tile([[0.3, -0.2, 0.1], [-0.3, -0.2, 0.1]], (12, 1, 1))


@pytest.mark.parametrize(
    ("tips", "target", "arm", "message"),
    [
        (np.ones((12, 3, 3)), np.zeros(3), "left", r"tips: expected shape \[frames\]\[2\]\[3\]"),
        (np.ones((12, 2)), np.zeros(3), "left", r"tips: expected shape \[frames\]\[2\]\[3\]"),
        (TIPS[:11], np.zeros(3), "left", "positions have 12 frames but tips has 11"),
        (
            np.where(np.arange(72).reshape(12, 2, 3) == 40, np.nan, TIPS),
            np.zeros(3),
            "left",
            "tips: frame 6 holds NaN",
        ),
        (TIPS, np.zeros(3), "both", "arm must be 'left' or 'right'"),
        (TIPS, np.array([0, np.inf, 0]), "right", "three finite"),
        (TIPS, np.ones(3), "left", "target is at the index finger"),
        (np.ones((12, 2, 3)), np.zeros(3), "right", "the right fingertip is at the index base at frame 5"),
    ],
)
def test_bad_finger_input(tips, target, arm, message):
    with pytest.raises(MetricInputError, match=message):
        metrics.finger_error_deg(GOOD, tips, target, arm)
