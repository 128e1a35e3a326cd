"""The stability stage of a configuration at one condition (the `mdao stability` verb): any aero model.
Its files (VSPAERO .stab, AVL .st, CSV, JSON) are written by mdao.io.stab."""
from __future__ import annotations

from dataclasses import dataclass

from components.stability import StabilityResult, stability_derivatives
from components.vlm import Condition

from ..config.loader import LoadedAircraft, length_factor
from ..inputs import flight_state_of, x_cg_of
from .analyze import vlm_system


@dataclass
class StabilityStudy:
    aircraft: LoadedAircraft
    result: StabilityResult
    flight: object  # FlightState
    fidelity: str
    panels: int


def run_stability(ac: LoadedAircraft, alpha: float, mach: float, beta: float = 0.0, compressibility: str | None = None,
                  altitude: float | None = None, systems: dict | None = None,
                  fidelity: str | None = None) -> StabilityStudy:
    """Derivatives at (alpha, beta, mach) of the configuration's aero model (or `fidelity`: vlm,
    lifting_line). `systems` caches factorised lattices by (compressibility, Mach)."""
    method = fidelity or ac.config.fidelity.aero.method
    state = flight_state_of(ac, mach, alpha, beta, altitude)
    x_cg = x_cg_of(ac)
    if method == "lifting_line":
        from .aircraft import aircraft_model

        # the complete aircraft (the line, the bodies' terms at the configured alpha, the build-up), as
        # the group's stability stage gives its stab:* (the bodies' terms added to the line's)
        model = aircraft_model(ac, state, "lifting_line")
        result = stability_derivatives(lambda m: model, Condition(alpha=alpha, beta=beta), mach, x_cg)
        return StabilityStudy(ac, result, state, "lifting_line", model.base.line.st.n)
    compressibility = compressibility or ac.config.fidelity.aero.compressibility
    cache = systems if systems is not None else {}

    def system_at(m: float):
        key = (compressibility, round(m, 12))
        if key not in cache:
            cache[key] = vlm_system(ac, m, compressibility)
        return cache[key]

    result = stability_derivatives(system_at, Condition(alpha=alpha, beta=beta), mach, x_cg)
    return StabilityStudy(ac, result, state, "vlm", system_at(mach).lattice.n_panels)


def summary(st: StabilityStudy) -> dict:
    ac, r = st.aircraft, st.result
    L = length_factor(ac.config)
    out = {"aircraft": ac.name, "fidelity": st.fidelity, "compressibility": r.compressibility, "mach": r.mach,
           "alpha": r.condition.alpha, "beta": r.condition.beta,
           "reynolds_per_ref_chord": st.flight.reynolds(ac.si.reference.chord), "panels": st.panels,
           "length_unit": ac.config.units.length}
    out.update(r.as_dict())
    out["Xnp"] = r.x_np / L
    return out
