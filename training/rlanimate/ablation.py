"""The paper's ablations as one configuration: what each variant turns off. Every part of
training, export and evaluation that differs by variant reads one of these flags, never the
variant's name."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Ablation:
    # f1 and its task state h (off: "single dynamics space", [o_t, c] straight into f2).
    task_state: bool = True
    # The posterior reads the portrayal model's self-description d_t (off: "single state", the
    # real description d'_{t-1} of the pose already reached).
    portrayal_posterior: bool = True
    # a_{t-1} is the agent's own action (off: "supervised", teacher forcing on the clip's motion).
    own_actions: bool = True
    # L1, L2, the pose terms and the task term beside L3 (off: "supervised", L3 and the Beta's
    # likelihood only).
    model_losses: bool = True

    @property
    def posterior_input(self) -> str:
        """The manifest's name for what the posterior reads (docs/contract.md)."""
        return "portrayal" if self.portrayal_posterior else "previous-real-description"


ABLATIONS: dict[str, Ablation] = {
    "rlanimate": Ablation(),
    "single-state": Ablation(portrayal_posterior=False),
    "single-dynamics": Ablation(task_state=False),
    "supervised": Ablation(own_actions=False, model_losses=False),
}


def ablation(variant: str) -> Ablation:
    try:
        return ABLATIONS[variant]
    except KeyError:
        raise ValueError(f"variant must be one of {', '.join(ABLATIONS)}, not {variant!r}") from None
