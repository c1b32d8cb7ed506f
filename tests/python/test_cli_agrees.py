"""`rlanimate metrics` (TypeScript, through node) and the Python metrics give the same numbers."""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rlanimate import metrics, penetration, swings

REPO = Path(__file__).resolve().parents[2]
CLI = REPO / "bin" / "rlanimate.mjs"


def run_cli(*args: str) -> subprocess.CompletedProcess:
    if shutil.which("node") is None or not (REPO / "node_modules" / "tsx").is_dir():
        pytest.fail("node and the npm packages are needed: run npm ci first")
    return subprocess.run(["node", str(CLI), *args], capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_metrics_command_matches_python(tmp_path, seed):
    rng = np.random.default_rng(seed)
    frames = int(rng.integers(11, 60))
    t = np.linspace(0, 1, frames)[:, None, None]
    ref = rng.uniform(-0.5, 0.5, (1, 10, 3)) + 0.1 * np.sin(6 * t + rng.uniform(0, 6, (1, 10, 3)))
    gen = ref + rng.normal(0, 0.004 * seed, ref.shape)
    target = rng.uniform(-2, 2, 3)
    tips = gen[:, [4, 9]] + rng.normal(0, 0.05, (frames, 2, 3))
    (tmp_path / "gen.json").write_text(json.dumps(gen.tolist()))
    (tmp_path / "ref.json").write_text(json.dumps(ref.tolist()))
    (tmp_path / "tips.json").write_text(json.dumps(tips.tolist()))
    arm = "left" if seed % 2 else "right"
    out = run_cli(
        "metrics",
        "--gen",
        str(tmp_path / "gen.json"),
        "--ref",
        str(tmp_path / "ref.json"),
        "--target=" + ",".join(map(str, target)),
        "--arm",
        arm,
        "--tips",
        str(tmp_path / "tips.json"),
    )
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["score"] == pytest.approx(metrics.score(gen, ref), rel=1e-9)
    assert got["smoothness"] == pytest.approx(metrics.smoothness(gen, ref), rel=1e-9)
    assert got["jerk"] == pytest.approx(metrics.wrist_jerk(gen), rel=1e-9)
    assert got["scoreWithoutPenalty"] == pytest.approx(metrics.score_without_penalty(gen, ref), rel=1e-9)
    assert got["meanJointErrorCm"] == pytest.approx(metrics.mean_joint_error_cm(gen, ref), rel=1e-9)
    assert got["maxJointStepM"] == pytest.approx(metrics.max_joint_step_m(gen), rel=1e-9)
    assert got["torsoPenetrationM"] == pytest.approx(
        penetration.torso_penetration_m(gen), rel=1e-9, abs=1e-12
    )
    assert got["fingerErrorDeg"] == pytest.approx(metrics.finger_error_deg(gen, tips, target, arm), rel=1e-9)
    for name, x in (("gen", gen), ("ref", ref)):
        turns = swings.wave_swings(x, arm)
        assert got["waveSwings"][name]["reversals"] == turns.reversals
        assert got["waveSwings"][name]["raisedFrames"] == turns.raised_frames
        assert got["waveSwings"][name]["amplitudeDeg"] == pytest.approx(
            turns.amplitude_deg, rel=1e-9, abs=1e-12
        )
