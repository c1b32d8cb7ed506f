"""Algorithm 1 end to end on tiny models: a smoke run per variant, exact resume, recipes, export
parity and the contract, the report."""

import json

import numpy as np
import onnx
import pytest
import torch

from rlanimate import train as train_mod
from rlanimate.checkpoint import load_run
from rlanimate.config import SIZES, TrainConfig, load_recipe
from rlanimate.export import export
from rlanimate.rig import load_rig

TINY = SIZES["tiny"]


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


@pytest.fixture(scope="module")
def scored_run(procedural_dataset, tmp_path_factory):
    """A tiny run scored every epoch, and the report's evaluation of it: read, never written, by
    the export and report tests."""
    from rlanimate.report import evaluate_run

    run = tmp_path_factory.mktemp("scored") / "run"
    train_mod.train(procedural_dataset, run, tiny(), progress=False, eval_every=1)
    return run, evaluate_run(run, procedural_dataset)


@pytest.mark.parametrize("variant", ["rlanimate", "single-state", "single-dynamics", "supervised"])
def test_smoke_run_each_variant(procedural_dataset, tmp_path, variant):
    trainer = train_mod.train(
        procedural_dataset, tmp_path / variant, tiny(variant=variant), progress=False, eval_every=2
    )
    assert trainer.epoch == 2 and trainer.history.episodes == 4  # two behaviours per epoch
    losses = trainer.history.losses[-1]
    assert all(np.isfinite(v) for v in losses.values())
    assert {"description", "kl", "imitation", "position", "finger", "style"} <= set(losses)
    scores = trainer.history.scores[-1]
    assert set(scores["test"]) == {"wave", "point", "both"} and np.isfinite(scores["test"]["both"]["score"])
    assert (tmp_path / variant / "checkpoint.pt").exists()


def test_an_epoch_of_updates_lowers_the_losses_on_a_fixed_batch(procedural_dataset):
    from rlanimate.clips import load_dataset
    from rlanimate.losses import chunk_losses
    from rlanimate.practice import Practice

    # A constant learning rate, and no free nats so that L2 is the KL itself and has a gradient.
    config = tiny(updates_per_epoch=12, lr_decay=False, kl_free_nats=0.0)
    rig = load_rig()
    dataset = load_dataset(procedural_dataset, rig)
    practice = Practice(
        train_mod.training_clips(dataset, config.mode),
        rig,
        config,
        torch.Generator().manual_seed(config.seed),
    )
    trainer = train_mod.Trainer(config, practice)
    trainer.run_epoch()
    # One batch and one noise draw, scored before and after the next epoch: only the weights differ.
    batch = trainer.buffer.sample(8, 8, torch.Generator().manual_seed(0))

    def scored() -> dict[str, float]:
        with torch.no_grad():
            losses = chunk_losses(trainer.agent, trainer.env, batch, config, torch.Generator().manual_seed(0))
        return losses.numbers()

    before = scored()
    trainer.run_epoch()
    after = scored()
    assert after["description"] < 0.9 * before["description"]  # L1
    assert after["imitation"] < before["imitation"]  # L3
    assert np.isfinite(after["kl"]) and after["kl"] < before["kl"]  # L2
    assert after["total"] < before["total"]
    # The epoch's mean over its own (random) batches falls too.
    first, second = trainer.history.losses
    assert second["description"] < 0.9 * first["description"]
    assert np.isfinite(second["kl"])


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
    saved = (tmp_path / "r" / "checkpoint.pt").read_bytes()
    (tmp_path / "r" / "checkpoint.pt").write_bytes(b"garbage")
    with pytest.raises(ValueError, match="not a readable checkpoint"):
        train_mod.train(
            procedural_dataset, tmp_path / "r", tiny(epochs=1), resume=True, progress=False, eval_every=0
        )
    assert saved[:2] == b"PK"  # a torch zip archive: what a finished save leaves


def test_bad_dataset_and_config(tmp_path):
    with pytest.raises(ValueError, match="no readable index.json"):
        train_mod.train(tmp_path, tmp_path / "out", tiny(), progress=False, eval_every=0)
    with pytest.raises(ValueError, match="variant must be one of"):
        tiny(variant="magic")
    with pytest.raises(ValueError, match="epochs must be at least 1"):
        tiny(epochs=0)
    with pytest.raises(ValueError, match="restart_probability must be in"):
        tiny(restart_probability=1.5)


def test_recipes_name_what_differs_and_refuse_what_is_unknown(tmp_path):
    shipped = load_recipe("shipped")
    assert shipped.mode == "both" and shipped.variant == "rlanimate"
    paper = load_recipe("paper")
    assert paper.model.style_size == 0 and paper.position_weight == 0 and not paper.mirror
    assert load_recipe("no-style").model.style_size == 0
    bad = tmp_path / "bad.toml"
    bad.write_text("epochs = 3\nwave_jitter = 0.1\n")
    with pytest.raises(ValueError, match="unknown training settings: wave_jitter"):
        load_recipe(bad)
    bad.write_text("epochs = [\n")
    with pytest.raises(ValueError, match="not a TOML recipe"):
        load_recipe(bad)
    bad.write_text('model = "huge"\n')
    with pytest.raises(ValueError, match="model size must be one of"):
        load_recipe(bad)
    with pytest.raises(ValueError, match="cannot read the recipe"):
        load_recipe(tmp_path / "missing.toml")


def test_cli_reports_errors_with_exit_2(tmp_path, capsys):
    assert train_mod.main(["--data", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "no readable index.json" in capsys.readouterr().err
    assert train_mod.main(["--data", str(tmp_path), "--out", str(tmp_path / "o"), "--recipe", "nope"]) == 2
    assert "cannot read the recipe" in capsys.readouterr().err


def test_cli_records_the_recipe_and_its_overrides(procedural_dataset, tmp_path, capsys):
    recipe = tmp_path / "smoke.toml"
    recipe.write_text('epochs = 1\nupdates_per_epoch = 1\nchunks = 2\nchunk_length = 6\nmodel = "tiny"\n')
    code = train_mod.main(
        [
            "--data",
            str(procedural_dataset),
            "--out",
            str(tmp_path / "run"),
            "--recipe",
            str(recipe),
            "--seed",
            "4",
        ]
    )
    assert code == 0, capsys.readouterr().err
    run = load_run(tmp_path / "run")
    assert run.training["recipe"]["file"] == "smoke.toml"
    assert run.training["recipe"]["text"] == recipe.read_text()
    assert run.training["recipe"]["overrides"] == {"seed": 4} and run.config.seed == 4


def test_export_matches_torch_and_the_contract(procedural_dataset, scored_run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the fixture names its models folder relative to here
    out = tmp_path / "models"
    run = load_run(scored_run[0])
    manifest = export(run, out, {}, procedural_dataset, fixture=tmp_path / "parity.json")
    assert manifest["evaluation"]["parityMaxAbsDiff"] < 1e-4
    assert manifest["rigSha256"] == load_rig().sha256
    assert manifest["formatVersion"] == 2
    assert manifest["training"]["sampleEpisodes"] == 4
    sizes = manifest["sizes"]
    assert sizes["condition"] == sizes["style"] + 45 + 2
    assert [p["name"] for p in manifest["condition"]["layout"]] == ["style", "start", "cues"]
    # Every style is listed with its vector and the training clips it came from.
    assert [s["name"] for s in manifest["styles"]] == run.styles
    assert all(len(s["vector"]) == sizes["style"] and s["clips"] for s in manifest["styles"])
    assert manifest["defaultStyles"]["point"] in run.styles
    assert len(manifest["restPose"]) == len(load_rig().joints)
    step = manifest["models"]["step"]
    assert [t["name"] for t in step["inputs"]] == ["state"]
    assert [t["name"] for t in step["outputs"]] == ["next"]
    assert [p["name"] for p in step["layout"]["state"]] == [
        "objective",
        "condition",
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
    inputs = {
        name: [v.name for v in onnx.load(str(out / f"{name}.onnx")).graph.input]
        for name in ("portrayal", "behaviour", "animation")
    }
    assert inputs["portrayal"] == ["objective", "condition"]
    assert inputs["animation"] == ["h", "g", "z", "start"]
    for name in ("portrayal", "behaviour", "animation", "step"):
        model = onnx.load(str(out / f"{name}.onnx"))
        assert model.opset_import[0].version >= 17
        for value in model.graph.input:
            dims = value.type.tensor_type.shape.dim
            assert dims[0].dim_param == "B" and dims[1].dim_value > 0
    assert not [p for p in out.iterdir() if ".tmp" in p.name]
    vectors = json.loads((tmp_path / "parity.json").read_text())
    assert len(vectors["actions"]) == 100 and len(vectors["conditions"]) == 100
    assert vectors["models"] == "models"
    assert (out / "README.md").read_text().startswith("# RLAnimate agent")


def test_single_state_step_takes_the_real_description_in_its_state_row(procedural_dataset, tmp_path):
    train_mod.train(
        procedural_dataset,
        tmp_path / "ss",
        tiny(variant="single-state", epochs=1),
        progress=False,
        eval_every=0,
    )
    manifest = export(load_run(tmp_path / "ss"), tmp_path / "m", {})
    step = manifest["models"]["step"]
    assert manifest["posteriorInput"] == "previous-real-description"
    assert [p["name"] for p in step["layout"]["state"]][:3] == ["objective", "condition", "description"]
    assert "description" not in [p["name"] for p in step["layout"]["next"]]
    assert manifest["evaluation"]["parityMaxAbsDiff"] < 1e-4


def test_single_dynamics_export_is_refused_clearly(procedural_dataset, tmp_path):
    train_mod.train(
        procedural_dataset, tmp_path / "sd", tiny(variant="single-dynamics", epochs=1), progress=False
    )
    run = load_run(tmp_path / "sd")
    with pytest.raises(ValueError, match="single-dynamics"):
        export(run, tmp_path / "m", {})
    assert not (tmp_path / "m" / "agent.json").exists()
    assert torch.isfinite(next(run.agent.parameters())).all()


def test_report_writes_tables_figures_and_duration_curve(procedural_dataset, scored_run, tmp_path):
    from rlanimate.report import SCALES, write_report

    result = scored_run[1]
    assert [c["scale"] for c in result["duration"]] == SCALES
    assert set(result["test"]) == {"wave", "point", "both"} and result["seen"]["both"]["clips"] == 10
    write_report([result], tmp_path / "report", procedural_dataset)
    for name in ("report.md", "metrics.json", "figure4.png", "duration.png"):
        assert (tmp_path / "report" / name).stat().st_size > 0
    text = (tmp_path / "report" / "report.md").read_text()
    assert "Table 3, held-out test set" in text and "rlanimate (both)" in text
    assert not [p for p in (tmp_path / "report").iterdir() if ".tmp" in p.name]
    # Two runs of one variant and mode are told apart by their folders.
    other = {**result, "run": str(tmp_path / "other")}
    write_report([result, other], tmp_path / "two", procedural_dataset)
    text = (tmp_path / "two" / "report.md").read_text()
    assert "| rlanimate (both, run) |" in text and "| rlanimate (both, other) |" in text


def test_report_scores_exported_runs_with_the_typescript_eval(procedural_dataset, scored_run, tmp_path):
    from rlanimate.real_clips import evaluate_real, real_tables
    from rlanimate.report import write_report

    run, result = scored_run
    real = evaluate_real([run], procedural_dataset)
    for split in ("test", "seen"):
        block = real[split]
        agent = block["agents"][str(run)]
        assert agent["split"] == split and "agent" in agent["portrayals"]
        assert {"nearest training clip", "first frame held", "best training clip"} <= set(
            block["baselines"]["portrayals"]
        )
        assert np.isfinite(agent["means"]["agent"]["both"]["score"])
    lines = real_tables(real, {str(run): "tiny"})
    assert any(line.startswith("| tiny: agent | point |") for line in lines)
    assert any(line.startswith("| first frame held | wave |") for line in lines)
    write_report([result], tmp_path / "out", procedural_dataset, real, tmp_path / "results.md")
    text = (tmp_path / "results.md").read_text()
    assert "Real clips, test split" in text and "(out/figure4.png)" in text
    assert json.loads((tmp_path / "out" / "metrics.json").read_text())["real"]["seen"]["baselines"]
