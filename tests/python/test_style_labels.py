"""Style labels: the styles a list offers that share words are told apart by what they differ in."""

import numpy as np

from rlanimate.metrics import ELBOW, INDEX, SIDE, WRIST
from rlanimate.style_distance import POINT_FEATURES, distinct_labels, merge_untold, point_features

WORDS = {"tempo": ("quick reach", "slow reach", 0.05), "elbow": ("elbow low", "elbow raised", 0.03)}


def test_styles_sharing_words_get_the_word_they_stand_out_in():
    labels = {
        "a": "Pointing: elbow bent",
        "b": "Pointing: elbow bent",
        "c": "Pointing: elbow bent",
        "d": "Angry",
    }
    features = {
        "a": {"tempo": 0.2, "elbow": 0.0},  # the quickest by far
        "b": {"tempo": 0.4, "elbow": 0.1},  # the elbow highest
        "c": {"tempo": 0.42, "elbow": -0.1},
        "d": {"tempo": 0.9, "elbow": 0.9},
    }
    out, untold = distinct_labels(labels, features, WORDS)
    assert untold == []
    assert out["a"] == "Pointing: elbow bent, quick reach"
    assert out["d"] == "Angry"  # alone under its words, left as it is
    assert len({out[k] for k in "abc"}) == 3 and all(
        out[k].startswith("Pointing: elbow bent, ") for k in "abc"
    )


def test_styles_no_measure_tells_apart_are_listed_under_one():
    labels = {k: "Waving" for k in "abcd"}
    # Under what a viewer sees among a, b, c (1 cm of elbow height, 0.02 of the tempo); d's elbow
    # is 10 cm higher.
    features = {
        "a": {"tempo": 0.5, "elbow": 0.0},
        "b": {"tempo": 0.52, "elbow": 0.01},
        "c": {"tempo": 0.5, "elbow": 0.0},
        "d": {"tempo": 0.5, "elbow": 0.1},
    }
    out, untold = distinct_labels(labels, features, WORDS)
    assert out["d"] == "Waving, elbow raised" and sorted(untold) == ["a", "b", "c"]
    assert all(out[k] == "Waving" for k in "abc")
    # b has the most clips, so a and c are shown as b; e, shown as a before, now as b.
    shown = merge_untold(untold, out, {"e": "a"}, {"a": 3, "b": 5, "c": 5})
    assert shown == {"e": "b", "a": "b", "c": "b"}


def test_point_features_measure_the_apex():
    # A right-arm point: shoulder at the origin, the elbow 20 cm out and 10 cm up, the forearm
    # straight on; the apex (the index farthest out) comes at the middle frame of five.
    x = np.zeros((5, 10, 3))
    s = SIDE["right"]
    for t, w in enumerate((0.2, 0.6, 1.0, 0.6, 0.2)):
        x[t, s + ELBOW] = [-0.2 * w, 0.1 * w, 0.0]
        x[t, s + WRIST] = [-0.4 * w, 0.2 * w, 0.0]
        x[t, s + INDEX] = [-0.5 * w, 0.25 * w, 0.0]
    f = point_features([x], ["right"])
    assert list(f) == list(POINT_FEATURES)
    assert f["tempo"] == 0.5 and abs(f["bend"]) < 1e-6
    assert abs(f["elbow"] - 0.1) < 1e-9 and abs(f["reach"] - np.hypot(0.5, 0.25)) < 1e-9
