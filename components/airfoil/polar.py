"""Airfoil polars from the panel method and from the viscous/inviscid coupling (validated against XFOIL and
experiment: tests/components/airfoil).

`inviscid_polar` gives lift, quarter-chord moment and minimum pressure coefficient per angle, with
the Karman-Tsien rule for Mach. One factorisation of the influence matrix serves every angle.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from components.geometry.airfoils import Airfoil, PolarTable, load_airfoil

from .panels import PanelAirfoil, karman_tsien, repanel
from .viscous import ViscousAirfoil, ViscousPoint, single_threaded_blas

DEFAULT_PANELS = 160
# half-widths (fractions of the contour length; 0.01 is about 2 % of chord) of the interval refined
# around a separation point, tried in turn: which one rescues a point varies from case to case
# (alone, each converged 321 or 322 of the 328 points of the -15 to 25 deg sweep; S809 at Re 1e6
# converged to 23 deg only with 0.03)
SEPARATION_HALF_WIDTHS = (0.01, 0.03, 0.05)


def section(spec: str, base_dir: Path | None = None) -> Airfoil:
    """A NACA designation (naca2412, naca23015) or a coordinate file (Selig or Lednicer)."""
    shape = load_airfoil(spec, base_dir)
    if isinstance(shape, PolarTable):
        raise ValueError(f"'{spec}' is a polar table, not airfoil coordinates")
    return shape


def panel_airfoil(shape: Airfoil, n_panels: int = DEFAULT_PANELS) -> PanelAirfoil:
    """Repanel a section. An even panel count is raised by one, so that the node count is even and
    no node lands on the leading edge of a symmetric section, where the zero-incidence stagnation
    point would sit exactly on a node (a singular start for the boundary layer). The panels keep
    their shape as `source`, for repanelling around separated regions later (`refined_solver`)."""
    if n_panels < 40:
        raise ValueError(f"at least 40 panels are needed, got {n_panels}")
    n_panels += 1 - n_panels % 2
    panel = PanelAirfoil(repanel(shape.x, shape.y, n_panels + 1))
    panel.source = shape
    return panel


def refinement_intervals(arcs, half_width: float = SEPARATION_HALF_WIDTHS[0]) -> list[tuple[float, float]]:
    """Contour intervals to cluster nodes in around separated regions (contour fractions, as in
    ViscousPoint.separated_arcs): a bubble whole, from separation to reattachment; a region
    separated to the trailing edge within `half_width` of its separation point."""
    intervals = []
    for start, end in arcs:
        if start <= 1e-6:  # upper side, separated to the edge: separation is at `end`
            intervals.append((end - half_width, end + half_width))
        elif end >= 1.0 - 1e-6:
            intervals.append((start - half_width, start + half_width))
        else:
            intervals.append((start, end))
    return intervals


def refined_solver(solver: ViscousAirfoil, arcs, half_width: float = SEPARATION_HALF_WIDTHS[0]) -> ViscousAirfoil:
    """The same analysis on panels redistributed around the separated regions `arcs` (the seed's
    restart for bubbles that a panelling resolves too coarsely), with the same node count."""
    panel = solver.panel
    shape = panel.source
    x, y = (shape.x, shape.y) if shape is not None else (panel.nodes[:, 0], panel.nodes[:, 1])
    refined = PanelAirfoil(repanel(x, y, panel.n, refine=refinement_intervals(arcs, half_width)))
    refined.source = shape
    return ViscousAirfoil(refined, solver.re, solver.ncrit, solver.xtr[0], solver.xtr[1],
                          wake_length=solver.wake_length, mach=solver.mach, post_stall=solver.post_stall)


def alpha_range(start: float, stop: float, step: float) -> np.ndarray:
    if step == 0 or (stop - start) * step < 0:
        raise ValueError(f"--alpha {start} {stop} {step}: the step must be non-zero and point from start to stop")
    count = int(np.floor((stop - start) / step + 1e-9)) + 1
    if count > MAX_ANGLES:
        raise ValueError(f"--alpha {start} {stop} {step}: {count} angles, over the {MAX_ANGLES} a polar may have")
    return start + step * np.arange(count)


MAX_ANGLES = 1000


def inviscid_polar(panel: PanelAirfoil, alphas_deg, mach: float = 0.0) -> list[dict]:
    """cl, cm (quarter chord, nose up) and cp_min per angle; Mach by Karman-Tsien."""
    rows = []
    for alpha_deg in np.atleast_1d(alphas_deg):
        alpha = np.radians(alpha_deg)
        gamma = panel.inviscid.gamma(alpha)
        cp = karman_tsien(1.0 - gamma**2, mach)
        cl, cm, _ = panel.forces_from_cp(cp, alpha)
        rows.append({"alpha_deg": float(alpha_deg), "cl": cl, "cm": cm, "cp_min": float(cp.min())})
    return rows


def viscous_polar(panel: PanelAirfoil, reynolds: float, alphas_deg, ncrit: float = 11.0,
                  xtr: tuple[float, float] = (1.0, 1.0), mach: float = 0.0,
                  progress=None, post_stall: bool = False) -> list[ViscousPoint]:
    """Viscous polar by continuation: from the angle nearest zero upwards, then downwards, each
    point warm-started from its converged neighbour. A point that fails is retried through
    intermediate angles from the last converged one, then from a cold start, and at the end once
    more from its nearest converged angle; a point that still fails is returned with
    converged=False, its residual and a message, never dropped. Results come back in the order of
    `alphas_deg`. progress(done, total, reynolds), if given, is called after each angle (the caller
    draws a bar; the kernel prints nothing)."""
    with single_threaded_blas():
        return _viscous_polar(ViscousAirfoil(panel, reynolds, ncrit, xtr[0], xtr[1], mach=mach,
                                             post_stall=post_stall), alphas_deg, progress)


def _viscous_polar(solver: ViscousAirfoil, alphas_deg, progress) -> list[ViscousPoint]:
    requested = [float(a) for a in np.atleast_1d(alphas_deg)]
    angles = sorted(set(requested))
    if not angles:
        return []
    start = int(np.argmin(np.abs(angles)))
    branches = (angles[start:], angles[:start][::-1])
    solved: dict[float, ViscousPoint] = {}
    states: dict[float, tuple] = {}  # converged solver states, for restarts
    started_from: dict[float, float | None] = {}  # the converged angle each point was continued from
    for b, branch in enumerate(branches):
        last_good = None
        solver.state = None
        if b == 1 and states:
            last_good = min(states)  # the converged angle of the upward branch nearest this one
            solver.state = states[last_good]
        for alpha in branch:
            started_from[alpha] = last_good
            point = _solve_continued(solver, alpha, last_good)
            if point.converged:
                last_good = alpha
                states[alpha] = solver.state
            solved[alpha] = point
            if progress is not None:
                progress(len(solved), len(angles), solver.re)
    # a point that failed before any neighbour had converged (a cold start) gets another try,
    # continued from the nearest converged angle
    for alpha in sorted((a for a, p in solved.items() if not p.converged),
                        key=lambda a: min((abs(a - c) for c in states), default=np.inf)):
        if not states:
            break
        nearest = min(states, key=lambda c: abs(c - alpha))
        if nearest == started_from[alpha]:
            continue  # the same start gives the same failure
        solver.state = states[nearest]
        point = _solve_continued(solver, alpha, nearest)
        if point.converged:
            solved[alpha] = point
            states[alpha] = solver.state
    # what still fails is solved again on panels redistributed around the separated regions of its
    # nearest converged neighbour (the seed restarts a bubble on panels clustered around it),
    # continued from that neighbour solved afresh on the new panels; a point converged so
    # continues on its panels to the next one
    refined_states: dict[float, tuple] = {}
    for alpha in sorted((a for a, p in solved.items() if not p.converged),
                        key=lambda a: min((abs(a - c) for c in states), default=np.inf)):
        if not states:
            break
        nearest = min([*states, *refined_states], key=lambda c: abs(c - alpha))
        for refined in _refined_starts(solver, nearest, solved, refined_states):
            point = _solve_continued(refined, alpha, nearest)
            if point.converged:
                point.message = "converged on panels refined around its separated regions"
                solved[alpha] = point
                refined_states[alpha] = (refined, refined.state)
                break
    return [solved[a] for a in requested]


def _refined_starts(solver, nearest, solved, refined_states):
    """Solvers on refined panels, each holding a converged state at the angle `nearest`: the
    panels that angle converged on, when it was itself rescued, else panels refined around its
    separated regions with each separation half-width in turn."""
    if nearest in refined_states:
        refined, state = refined_states[nearest]
        refined.state = state
        yield refined
        return
    # a converged neighbour's regions are a solution's; the failed state's may be spurious (taking
    # both, or the failed state's first, rescued fewer points of the -15 to 25 deg sweep)
    arcs = solved[nearest].separated_arcs
    if not arcs:
        return
    for half_width in SEPARATION_HALF_WIDTHS:
        refined = refined_solver(solver, arcs, half_width)
        if refined.solve(nearest).converged:
            yield refined


def _solve_continued(solver: ViscousAirfoil, alpha: float, last_good: float | None) -> ViscousPoint:
    point = solver.solve(alpha)
    if point.converged:
        return point
    good_state = solver.state
    if last_good is not None:
        for substeps in (2, 4):
            solver.state = good_state
            for a in np.linspace(last_good, alpha, substeps + 1)[1:]:
                point = solver.solve(float(a))
                if not point.converged:
                    break
            if point.converged:
                return point
    solver.state = None
    point = solver.solve(alpha)
    if not point.converged:
        solver.state = good_state
        point.message = (f"{point.message or 'not converged'} (rms residual {point.residual:.2e}); "
                         f"also tried from intermediate angles and from a cold start")
    return point


def viscous_rows(points: list[ViscousPoint]) -> list[dict]:
    """Polar rows for tables and the CLI (separation and reattachment as x/c lists)."""
    rows = []
    for p in points:
        rows.append({"alpha_deg": p.alpha_deg, "cl": p.cl, "cd": p.cd, "cdp": p.cdp, "cdf": p.cdf,
                     "cm": p.cm, "xtr_upper": p.xtr_upper, "xtr_lower": p.xtr_lower,
                     "converged": p.converged, "residual": p.residual, "iterations": p.iterations,
                     "separation_upper": p.separation_upper, "separation_lower": p.separation_lower,
                     "vortex_strength": p.vortex_strength, "message": p.message})
    return rows


def zero_lift_angle(panel: PanelAirfoil) -> float:
    """Zero-lift angle (deg) of the inviscid solution, by linear interpolation of cl(0) and cl(1 deg)."""
    cl0 = inviscid_polar(panel, [0.0])[0]["cl"]
    cl1 = inviscid_polar(panel, [1.0])[0]["cl"]
    return float(-cl0 / (cl1 - cl0))
