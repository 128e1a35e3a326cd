"""One interface for every aerodynamic model: `coefficients(condition) -> named outputs`.

A model (the vortex lattice, the lifting line, later the drag build-up and the aero deck) answers
one flight condition with a dict of the coefficients below, always with these names and meanings, so
that the stability stage, trim and the simulator take any model.

Axes and signs (AVL's): stability axes CL, CD, CY, Cl, Cm, Cn (Cl, Cn about the stability x and z
axes); body axes (x forward, y right, z down) CX, CY, CZ, Cl_b, Cm_b, Cn_b; moments about the
reference point; reference area, chord (Cm) and span (Cl, Cn). alpha, beta in degrees, beta positive
with the wind from the right; rates non-dimensional p b/2V, q c/2V, r b/2V, alpha-dot c/2V; controls in degrees,
trailing edge down on the right-hand side.

Drag: `CDi` is the induced (lifting-surface vortex) drag, `CDp` the sections' profile drag, and `CD`
is always the total of the parts the model has (`drag_parts`). A model that lacks a part does not
report it as zero: it is absent, and `CD` says only what was summed.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

DEG = np.pi / 180.0

COEFFICIENTS = {
    "CL": "lift, stability axes",
    "CD": "total drag: the sum of drag_parts",
    "CDi": "induced drag (Trefftz plane for the VLM, the vortex system's force for the lifting line)",
    "CDp": "profile drag of the lifting sections",
    "CY": "side force",
    "Cl": "rolling moment, stability axes",
    "Cm": "pitching moment",
    "Cn": "yawing moment, stability axes",
    "CX": "body-axis x force (forward)",
    "CZ": "body-axis z force (down)",
    "Cl_b": "body-axis rolling moment",
    "Cm_b": "body-axis pitching moment",
    "Cn_b": "body-axis yawing moment",
}


class AeroModelError(ValueError):
    """A condition the model cannot answer (a rate or control it does not model, no convergence)."""


@dataclass(frozen=True)
class Condition:
    """A flight condition as the aerodynamic models see it."""

    alpha: float = 0.0  # deg
    beta: float = 0.0  # deg
    p_hat: float = 0.0  # p b / 2V
    q_hat: float = 0.0  # q c / 2V
    r_hat: float = 0.0  # r b / 2V
    alphadot_hat: float = 0.0  # (d alpha/dt) c / 2V, rad: the lag of the wing's downwash at the tail
    deflections: dict = field(default_factory=dict)  # control name -> deg


@runtime_checkable
class AeroModel(Protocol):
    """What every aerodynamic model provides."""

    reference: object  # Reference: area, chord, span, point
    variables: tuple[str, ...]  # condition variables it responds to: alpha, beta, p_hat, q_hat, r_hat
    controls: tuple[str, ...]  # controls it models
    drag_parts: tuple[str, ...]  # the drag coefficients summed into CD
    complex_step: bool  # coefficients() is exact under a complex perturbation of the condition
    description: str  # one line: method and options, for reports

    def coefficients(self, condition: Condition) -> dict: ...  # noqa: D102 (see the class docstring)


def total_drag(coefficients: dict, parts) -> object:
    """CD as the sum of the drag parts present (complex-step safe)."""
    return sum(coefficients[p] for p in parts)


def side_force_CS(coefficients: dict, alpha_deg, beta_deg):
    """Wind-axis side force CS from the body-axis forces (complex-step safe)."""
    a, b = alpha_deg * DEG, beta_deg * DEG
    return (-coefficients["CX"] * np.cos(a) * np.sin(b) + coefficients["CY"] * np.cos(b)
            - coefficients["CZ"] * np.sin(a) * np.sin(b))


def neutral_point(reference, cl_alpha, cm_alpha):
    """X of the neutral point (AVL): x_ref - (Cm_alpha / CL_alpha) c_ref; geometry axes, m."""
    return reference.point[0] - cm_alpha / cl_alpha * reference.chord


def refuse_unmodelled(model: AeroModel, condition: Condition) -> None:
    """Raise if the condition asks for a rate or control the model does not represent: a model must not
    answer a question it ignores."""
    rates = {"p_hat": condition.p_hat, "q_hat": condition.q_hat, "r_hat": condition.r_hat,
             "alphadot_hat": condition.alphadot_hat}
    ignored = [k for k, v in rates.items() if k not in model.variables and v != 0]
    ignored += [f"control:{c}" for c, v in condition.deflections.items() if c not in model.controls and np.real(v) != 0]
    if ignored:
        raise AeroModelError(f"{model.description}: does not model {', '.join(ignored)}")
