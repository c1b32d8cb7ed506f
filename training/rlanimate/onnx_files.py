"""The ONNX contract (docs/contract.md, "Models"): the three models of Figure 2 as three files,
float32, opset 17, batch dimension B, each input and output [B, n]. Exported on the CPU, each to
a temporary file that replaces the old one when it checks out."""

from __future__ import annotations

import warnings
from pathlib import Path

import torch
from torch import nn

from .atomic import atomic_write
from .models import Agent, BehaviourState, condition_size
from .sizes import ACTION_SIZE, DESCRIPTION_SIZE, OBJECTIVE_SIZE

OPSET = 17


class _Portrayal(nn.Module):
    def __init__(self, agent: Agent):
        super().__init__()
        self.m = agent.portrayal

    def forward(self, objective, condition):
        return self.m(objective, condition)


class _Behaviour(nn.Module):
    def __init__(self, agent: Agent):
        super().__init__()
        self.m = agent.behaviour

    def forward(self, objective, condition, description, action_prev, h_prev, g_prev, z_prev, noise):
        step = self.m(
            BehaviourState(h_prev, g_prev, z_prev), objective, condition, description, action_prev, noise
        )
        return step.state.h, step.state.g, step.state.z


class _Animation(nn.Module):
    def __init__(self, agent: Agent):
        super().__init__()
        self.m = agent.animation

    def forward(self, h, g, z, start):
        p = self.m(BehaviourState(h, g, z), start)
        return p.alpha, p.beta


WRAPPERS = {"portrayal": _Portrayal, "behaviour": _Behaviour, "animation": _Animation}


def sizes_of(agent: Agent) -> dict[str, int]:
    c = agent.config
    return {
        "h": agent.behaviour.task_size,
        "g": c.behaviour_size,
        "z": c.stochastic_size,
        "condition": condition_size(c),
        "style": c.style_size,
    }


def contract(agent: Agent) -> dict[str, dict]:
    """Input and output names and widths of each file (B is the batch)."""
    s = sizes_of(agent)
    return {
        "portrayal": {
            "inputs": {"objective": OBJECTIVE_SIZE, "condition": s["condition"]},
            "outputs": {"description": DESCRIPTION_SIZE},
        },
        "behaviour": {
            "inputs": {
                "objective": OBJECTIVE_SIZE,
                "condition": s["condition"],
                "description": DESCRIPTION_SIZE,
                "action_prev": ACTION_SIZE,
                "h_prev": s["h"],
                "g_prev": s["g"],
                "z_prev": s["z"],
                "noise": s["z"],
            },
            "outputs": {"h": s["h"], "g": s["g"], "z": s["z"]},
        },
        "animation": {
            "inputs": {"h": s["h"], "g": s["g"], "z": s["z"], "start": ACTION_SIZE},
            "outputs": {"alpha": ACTION_SIZE, "beta": ACTION_SIZE},
        },
    }


def _pin_feature_dims(path: Path, spec: dict) -> None:
    """The exporter leaves some outputs' feature size symbolic (after a split); the contract says
    [B, n] for every tensor, so write n into the graph and check the model again."""
    import onnx

    model = onnx.load(str(path))
    sizes = {**spec["inputs"], **spec["outputs"]}
    for value in list(model.graph.input) + list(model.graph.output):
        dims = value.type.tensor_type.shape.dim
        dims[0].dim_param = "B"
        dims[1].dim_value = sizes[value.name]
    onnx.checker.check_model(model)
    onnx.save(model, str(path))


def export_module(module: nn.Module, spec: dict, path: Path) -> None:
    """One module to `path` with the named inputs and outputs of `spec`."""
    args = tuple(torch.zeros(1, n) for n in spec["inputs"].values())
    names_in, names_out = list(spec["inputs"]), list(spec["outputs"])

    def write(tmp: Path) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            torch.onnx.export(
                module.eval(),
                args,
                str(tmp),
                input_names=names_in,
                output_names=names_out,
                dynamic_axes={n: {0: "B"} for n in names_in + names_out},
                opset_version=OPSET,
                dynamo=False,
            )
        _pin_feature_dims(tmp, spec)

    atomic_write(path, write)


def export_models(agent: Agent, out: Path) -> dict[str, dict]:
    """portrayal.onnx, behaviour.onnx and animation.onnx; returns the contract they follow."""
    spec = contract(agent)
    for name, wrapper in WRAPPERS.items():
        export_module(wrapper(agent), spec[name], out / f"{name}.onnx")
    return spec
