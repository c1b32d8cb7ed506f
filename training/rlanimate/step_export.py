"""The fused step model, step.onnx: the three models in one graph with one input and one output.

onnxruntime-web spends about a microsecond per graph node and a few per input or output tensor,
which at one agent costs more than the arithmetic. So the runtime's default model packs the
recurrent state into one input row per agent (`state`) and everything the step returns into one
output row (`next`); agent.json gives both rows' layouts. The GRU cells are exported as ONNX GRU
nodes (one node each, where torch's GRUCell export is a dozen), with the same weights.
"""

from __future__ import annotations

import copy

import numpy as np
import torch
from torch import nn

from .models import Agent, BehaviourState
from .sizes import ACTION_SIZE, DESCRIPTION_SIZE, OBJECTIVE_SIZE


def step_layout(sizes: dict[str, int], posterior: str) -> dict[str, list[dict]]:
    """The named parts of the `state` row and of the `next` row, in order."""
    portrayal = posterior == "portrayal"
    state = [("objective", OBJECTIVE_SIZE), ("condition", sizes["condition"])]
    state += [] if portrayal else [("description", DESCRIPTION_SIZE)]
    state += [
        ("action_prev", ACTION_SIZE),
        ("h_prev", sizes["h"]),
        ("g_prev", sizes["g"]),
        ("z_prev", sizes["z"]),
        ("noise", sizes["z"]),
    ]
    out = [("description", DESCRIPTION_SIZE)] if portrayal else []
    out += [
        ("h", sizes["h"]),
        ("g", sizes["g"]),
        ("z", sizes["z"]),
        ("alpha", ACTION_SIZE),
        ("beta", ACTION_SIZE),
    ]
    as_list = lambda parts: [{"name": n, "size": k} for n, k in parts]  # noqa: E731
    return {"state": as_list(state), "next": as_list(out)}


def step_contract(layout: dict[str, list[dict]]) -> dict:
    width = lambda parts: sum(p["size"] for p in parts)  # noqa: E731
    return {"inputs": {"state": width(layout["state"])}, "outputs": {"next": width(layout["next"])}}


def split_row(row: torch.Tensor | np.ndarray, parts: list[dict]) -> dict:
    """The named parts of a batch of rows [B, width]."""
    out, at = {}, 0
    for p in parts:
        out[p["name"]] = row[:, at : at + p["size"]]
        at += p["size"]
    if at != row.shape[1]:
        raise ValueError(f"a row of {row.shape[1]} numbers does not fit a layout of {at}")
    return out


class _CellAsGRU(nn.Module):
    """A GRUCell's weights in an nn.GRU (the same gates and layout), which exports as one node."""

    def __init__(self, cell: nn.GRUCell):
        super().__init__()
        self.gru = nn.GRU(cell.input_size, cell.hidden_size)
        with torch.no_grad():
            for name in ("weight_ih", "weight_hh", "bias_ih", "bias_hh"):
                getattr(self.gru, f"{name}_l0").copy_(getattr(cell, name))

    def forward(self, x: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        return self.gru(x.unsqueeze(0), h.unsqueeze(0))[1].squeeze(0)


class PackedStep(nn.Module):
    """state row -> next row: portrayal (or the given description), behaviour, animation."""

    def __init__(self, agent: Agent, layout: dict[str, list[dict]]):
        super().__init__()
        self.agent = copy.deepcopy(agent)
        # f1 is an nn.GRU already (one node); f2's cell is exported as one too.
        self.agent.behaviour.f2 = _CellAsGRU(self.agent.behaviour.f2)
        self.layout = layout

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        x = split_row(state, self.layout["state"])
        portrayal = "description" not in x
        condition = x["condition"]
        description = self.agent.portrayal(x["objective"], condition) if portrayal else x["description"]
        step = self.agent.behaviour(
            BehaviourState(x["h_prev"], x["g_prev"], x["z_prev"]),
            x["objective"],
            condition,
            description,
            x["action_prev"],
            x["noise"],
        )
        parts = (
            *((description,) if portrayal else ()),
            *step.state,
            self.agent.animation.concentrations(step.state, self.agent.start_in(condition)),
        )
        return torch.cat(parts, -1)
