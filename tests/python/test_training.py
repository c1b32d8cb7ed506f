"""Algorithm 1 end to end on tiny models: a smoke run per variant, exact resume, export parity."""

import json

import numpy as np
import onnx
import pytest
import torch

from rlanimate import train as train_mod
from rlanimate.config import ModelConfig, TrainConfig
from rlanimate.export import export
from rlanimate.rig import load_rig

TINY = ModelConfig(task_size=8, behaviour_size=8, stochastic_size=4, hidden_size=16)


def tiny(**kw) -> TrainConfig:
    return TrainConfig(
        **{
            "epochs": 2,
            "updates_per_epoch": 2,
            "chunks": 4,
            "chunk_length": 8,
            "threads": 1,
            "model": TINY,
            **kw,
        }
    )


@pytest.mark.parametrize("variant", ["rlanimate", "single-state", "single-dynamics", "supervised"])
def test_smoke_run_each_variant(procedural_dataset, tmp_path, variant):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / variant, tiny(variant=variant), progress=False, eval_every=2
    )
    assert trainer.epoch == 2 and trainer.history.episodes == 4  # two behaviours per epoch
    losses = trainer.history.losses[-1]
    assert all(np.isfinite(v) for v in losses.values())
    scores = trainer.history.scores[-1]
    assert set(scores["test"]) == {"wave", "point", "both"} and np.isfinite(scores["test"]["both"]["score"])
    assert (tmp_path / variant / "checkpoint.pt").exists()


def test_single_behaviour_draws_one_episode_per_epoch(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "p", tiny(mode="point"), progress=False, eval_every=2
    )
    assert trainer.history.episodes == 2
    assert set(trainer.history.scores[-1]["test"]) == {"point", "both"}


def test_resume_continues_exactly(procedural_dataset, tmp_path):
    straight = train_mod.train(
        procedural_dataset, tmp_path / "a", tiny(epochs=3), progress=False, eval_every=0
    )
    # An interrupted run (stopped after epoch 2), then resumed with the same configuration.
    first = train_mod.train(
        procedural_dataset, tmp_path / "c", tiny(epochs=3), progress=False, eval_every=0, stop_after=2
    )
    assert first.epoch == 2
    resumed = train_mod.train(
        procedural_dataset, tmp_path / "c", tiny(epochs=3), resume=True, progress=False, eval_every=0
    )
    assert resumed.epoch == 3
    assert resumed.history.losses == straight.history.losses
    assert resumed.history.episodes == straight.history.episodes


def test_refuses_to_overwrite_or_resume_wrongly(procedural_dataset, tmp_path):
    train_mod.train(procedural_dataset, tmp_path / "r", tiny(epochs=1), progress=False, eval_every=0)
    with pytest.raises(ValueError, match="already holds a run"):
        train_mod.train(procedural_dataset, tmp_path / "r", tiny(epochs=1), progress=False, eval_every=0)
    with pytest.raises(ValueError, match="another configuration"):
        train_mod.train(
            procedural_dataset, tmp_path / "r", tiny(epochs=1, seed=9), resume=True, progress=False
        )
    with pytest.raises(ValueError, match="no checkpoint"):
        train_mod.train(
            procedural_dataset, tmp_path / "none", tiny(), resume=True, progress=False, eval_every=0
        )
    (tmp_path / "r" / "checkpoint.pt").write_bytes(b"garbage")
    with pytest.raises(ValueError, match="not a readable checkpoint"):
        train_mod.train(
            procedural_dataset, tmp_path / "r", tiny(epochs=1), resume=True, progress=False, eval_every=0
        )


def test_bad_dataset_and_config(tmp_path):
    with pytest.raises(ValueError, match="no readable index.json"):
        train_mod.train(tmp_path, tmp_path / "out", tiny(), progress=False, eval_every=0)
    with pytest.raises(ValueError, match="variant must be one of"):
        tiny(variant="magic")
    with pytest.raises(ValueError, match="epochs must be at least 1"):
        tiny(epochs=0)


def test_cli_reports_errors_with_exit_2(tmp_path, capsys):
    assert train_mod.main(["--data", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "no readable index.json" in capsys.readouterr().err


def test_hand_shapes_are_the_clips_mean_finger_poses(procedural_dataset):
    from rlanimate.clips import load_dataset
    from rlanimate.hand_shapes import finger_joints, hand_shapes

    rig = load_rig()
    data = load_dataset(procedural_dataset, rig)
    shapes = hand_shapes(data, rig)
    left = finger_joints(rig, "Left")
    assert shapes["joints"]["left"] == [rig.joints[j] for j in left]
    assert "LeftHandIndex1" not in shapes["joints"]["left"]  # in the action
    middle = shapes["joints"]["left"].index("LeftHandMiddle2")
    # The procedural pointing hand curls its middle finger; the waving hand stays open.
    curl = lambda q: 2 * float(torch.acos(torch.clamp(torch.tensor(q[0]).abs(), max=1.0)))  # noqa: E731
    neutral = rig.neutral[rig.index("LeftHandMiddle2")].tolist()
    assert curl(shapes["point"]["left"][middle]) > curl(neutral) + 0.5
    assert abs(curl(shapes["wave"]["left"][middle]) - curl(neutral)) < 0.05


def test_export_matches_torch_and_the_contract(procedural_dataset, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the fixture names its models folder relative to here
    trainer = train_mod.train(procedural_dataset, tmp_path / "run", tiny(), progress=False, eval_every=0)
    out = tmp_path / "models"
    state = trainer.state_dict()
    agent, rig, codec, config, training = train_mod.prepare_from_checkpoint(
        {**state, "history": state["history"]}, tmp_path / "run"
    )
    manifest = export(agent, rig, codec, config, out, training, {}, fixture=tmp_path / "parity.json")
    assert manifest["evaluation"]["parityMaxAbsDiff"] < 1e-4
    assert manifest["rigSha256"] == load_rig().sha256
    assert manifest["training"]["sampleEpisodes"] == 4
    step = manifest["models"]["step"]
    assert [t["name"] for t in step["inputs"]] == ["state"]
    assert [t["name"] for t in step["outputs"]] == ["next"]
    assert [p["name"] for p in step["layout"]["state"]] == [
        "objective",
        "action_prev",
        "h_prev",
        "g_prev",
        "z_prev",
        "noise",
    ]
    assert [p["name"] for p in step["layout"]["next"]] == ["description", "h", "g", "z", "alpha", "beta"]
    for row, tensor in (("state", step["inputs"][0]), ("next", step["outputs"][0])):
        assert tensor["shape"][1] == sum(p["size"] for p in step["layout"][row])
    # One node per GRU cell, where torch's GRUCell export is a dozen: the runtime pays per node.
    assert sum(n.op_type == "GRU" for n in onnx.load(str(out / "step.onnx")).graph.node) == 2
    for name in ("portrayal", "behaviour", "animation", "step"):
        model = onnx.load(str(out / f"{name}.onnx"))
        assert model.opset_import[0].version >= 17
        for value in model.graph.input:
            dims = value.type.tensor_type.shape.dim
            assert dims[0].dim_param == "B" and dims[1].dim_value > 0
    assert not list(out.glob("*.tmp"))
    vectors = json.loads((tmp_path / "parity.json").read_text())
    assert len(vectors["actions"]) == 100
    assert vectors["models"] == "models"


def test_single_state_step_takes_the_real_description_in_its_state_row(tmp_path):
    from rlanimate.codec import default_codec
    from rlanimate.models import Agent

    torch.manual_seed(3)
    rig = load_rig()
    config = TrainConfig(epochs=1, variant="single-state", model=TINY)
    manifest = export(Agent(TINY, "single-state"), rig, default_codec(rig), config, tmp_path, {}, {})
    step = manifest["models"]["step"]
    assert manifest["posteriorInput"] == "previous-real-description"
    assert [p["name"] for p in step["layout"]["state"]][:2] == ["objective", "description"]
    assert "description" not in [p["name"] for p in step["layout"]["next"]]
    assert manifest["evaluation"]["parityMaxAbsDiff"] < 1e-4


def test_single_dynamics_export_is_refused_clearly(procedural_dataset, tmp_path):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / "sd", tiny(variant="single-dynamics", epochs=1), progress=False
    )
    agent, rig, codec, config, training = train_mod.prepare_from_checkpoint(
        trainer.state_dict(), tmp_path / "sd"
    )
    with pytest.raises(ValueError, match="single-dynamics"):
        export(agent, rig, codec, config, tmp_path / "m", training, {})
    assert torch.isfinite(next(agent.parameters())).all()


def test_report_writes_tables_figures_and_duration_curve(procedural_dataset, tmp_path):
    from rlanimate.report import SCALES, evaluate_run, write_report

    train_mod.train(procedural_dataset, tmp_path / "run", tiny(), progress=False, eval_every=1)
    result = evaluate_run(tmp_path / "run", procedural_dataset)
    assert [c["scale"] for c in result["duration"]] == SCALES
    assert set(result["test"]) == {"wave", "point", "both"} and result["seen"]["both"]["clips"] == 10
    write_report([result], tmp_path / "report", procedural_dataset)
    for name in ("report.md", "metrics.json", "figure4.png", "duration.png"):
        assert (tmp_path / "report" / name).stat().st_size > 0
    text = (tmp_path / "report" / "report.md").read_text()
    assert "Table 3, held-out test set" in text and "rlanimate (both)" in text
    assert not list((tmp_path / "report").glob("*.tmp*"))
    # Two runs of one variant and mode are told apart by their folders.
    other = {**result, "run": str(tmp_path / "other")}
    write_report([result, other], tmp_path / "two", procedural_dataset)
    text = (tmp_path / "two" / "report.md").read_text()
    assert "| rlanimate (both, run) |" in text and "| rlanimate (both, other) |" in text
