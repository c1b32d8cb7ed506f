"""Bad input to the metrics gets a MetricInputError that names the problem."""

import numpy as np
import pytest

from rlanimate import metrics
from rlanimate.metrics import MetricInputError

GOOD = np.ones((12, 10, 3))


@pytest.mark.parametrize(
    ("gen", "ref", "message"),
    [
        (np.ones((12, 9, 3)), GOOD, r"shape \[frames\]\[10\]\[3\]"),
        (np.ones((0, 10, 3)), np.ones((0, 10, 3)), "at least"),
        (np.where(np.arange(360).reshape(12, 10, 3) == 7, np.nan, 1.0), GOOD, "frame 0 holds NaN"),
        (np.full((12, 10, 3), np.inf), GOOD, "NaN or Infinity"),
        (np.ones((13, 10, 3)), GOOD, "13 frames but ref has 12"),
        (np.ones((8, 10, 3)), np.ones((8, 10, 3)), "at least 11 frames"),
        (GOOD, np.zeros((12, 10, 3)), "at the origin"),
    ],
)
def test_bad_sequences(gen, ref, message):
    with pytest.raises(MetricInputError, match=message):
        metrics.score(gen, ref)
        metrics.smoothness(gen, ref)


def test_bad_pointing_input():
    with pytest.raises(MetricInputError, match="arm"):
        metrics.pointing_error_deg(GOOD, np.zeros(3), "middle")
    with pytest.raises(MetricInputError, match="three finite"):
        metrics.pointing_error_deg(GOOD, np.array([0, np.nan, 0]), "left")
