"""The aerodynamic deck of a configuration (the `mdao deck` verb, and the simulator's vehicle from an
aircraft file): its complete-aircraft model (mdao.studies.aircraft, at the fidelity it selects)
tabulated for the 6-DOF simulator and written as DAVE-ML (mdao.io.daveml_deck).

Tables: lift and drag (wind axes), body-axis side force and moments (x forward, y right, z down),
moments about the configured centre of mass:
- C(alpha) of the six coefficients at beta 0, controls at zero, no rotation;
- dC(alpha, beta): C(alpha, beta) - C(alpha, 0);
- dC(alpha, delta) of each control: C(alpha, 0, delta) - C(alpha, 0, 0);
- dC/dp_hat, dC/dq_hat, dC/dr_hat, dC/dalphadot_hat (alpha): the rate derivatives at beta 0 (exact,
  complex step); alpha-dot is the lag of the wing's downwash at the tail (components.lifting_line.model,
  components.vlm.model).
The simulator sums them: C = C(alpha) + dC(alpha, beta) + sum dC(alpha, delta) + C_p p b/2V + C_q q c/2V
+ C_r r b/2V + C_alphadot alpha-dot c/2V (the deck's input angleOfAttackRate, rad/s, which the simulator
solves for with the accelerations it gives: components.dynamics.simulate.state_derivatives).
Alpha is asked from -20 to 90 deg on the lifting line, whose continuation sweep follows the polar past
stall (every other solve at an alpha starts from that sweep's circulation, and beta and deflections are
continued outwards from zero, so the tables stay on one branch); the lattice, linear, stops at 20 deg.
Each table has its own alpha range, outwards from zero: the base's and the rates' as far as the line
converges (the continuation sweep); the beta table's and each control's grid is the widest (never
below +-5 deg) whose solves converge over -10 to 20 deg alpha, and its range runs as far as they do.
Beyond its range the simulator holds a table's end values (the DAVE-ML files say so, and the simulator
logs each clamp). Nothing is interpolated across a gap. All of it is listed in the deck's header. A grid
step that fails is walked again in 1 deg substeps (since version 13): on the ASW-24 the sideslip and
rudder tables reach 35 deg alpha (the sideslip's stopped near 23 before), the aileron's 90 since the
section polars cover +/-180 deg; beyond, those asymmetric solves have no converged solution yet, while
the symmetric line goes on. The alpha-dot derivatives are in the deck since version 12. On the lifting
line, beta and the first control are walked by a second process (a fresh interpreter, `python -m
mdao.studies.deck`) while this one walks the rest: the same tables, the ASW-24's built cold in 23 s
instead of 38 s on this 2-core machine.
The deck is cached on disk (MDAO_AERO_CACHE/decks, default ~/.cache/mdao-aero/decks), keyed by the
configuration's validated content, the files it reads and the deck settings.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from components.aero.interface import AeroModelError, Condition
from components.stability.derivatives import COEFFICIENTS, derivative_column

from ..config.loader import LoadedAircraft
from ..inputs import flight_state_of

# Lift and drag (wind axes) rather than body-axis X and Z: they are smooth in alpha (CL sin alpha in CX
# is not), so the tables interpolate them linearly to a small error; the simulator turns them to body axes.
BODY = ("CL", "CD", "CY", "Cl_b", "Cm_b", "Cn_b")
S119 = {"CL": "totalCoefficientOfLift", "CD": "totalCoefficientOfDrag", "CY": "aeroBodyForceCoefficient_Y",
        "Cl_b": "aeroBodyMomentCoefficient_Roll", "Cm_b": "aeroBodyMomentCoefficient_Pitch",
        "Cn_b": "aeroBodyMomentCoefficient_Yaw"}
_COLUMN = {"CL": "CL", "CD": "CD", "CY": "CFy", "Cl_b": "CMx", "Cm_b": "CMy", "Cn_b": "CMz"}
# 1 deg where aircraft fly (linear interpolation of CD's curvature: ~4e-5 in CD), coarser beyond
ALPHA_LIFTING_LINE = np.concatenate([np.arange(-20.0, -10.0, 2.0), np.arange(-10.0, 26.0, 1.0),
                                     np.arange(30.0, 90.001, 5.0)])  # 1 deg through the stall
ALPHA_LATTICE = np.arange(-10.0, 20.001, 1.0)
BETAS = np.array([-20.0, -10.0, -5.0, 0.0, 5.0, 10.0, 20.0])
DEFLECTIONS = np.array([-20.0, -15.0, -10.0, -7.5, -5.0, -2.5, 0.0, 2.5, 5.0, 7.5, 10.0, 15.0, 20.0])
RATES = ("p_hat", "q_hat", "r_hat")
LAG = "alphadot_hat"  # its own alpha range: the downwash lag needs solves at alpha +- 0.25 deg
DECK_VERSION = 13


class DeckError(ValueError):
    """A deck that cannot be built (no converged alpha)."""


@dataclass
class Deck:
    name: str
    model: str  # the complete model's one-line description
    alphas: np.ndarray
    betas: np.ndarray
    deflections: dict  # control -> breakpoints (deg)
    base: dict  # coefficient -> (n_alpha,): at beta 0, controls at zero, no rotation
    increments: dict  # control -> coefficient -> (n_alpha, n_delta)
    rates: dict  # p_hat / q_hat / r_hat -> coefficient -> (n_alpha,)
    reference: dict  # area m^2, span m, chord m
    left_out: list = field(default_factory=list)  # (alpha, reason)
    sources: dict = field(default_factory=dict)  # table -> the stage that produced it
    key: str = ""
    table_alphas: dict = field(default_factory=dict)  # beta / control / alphadot_hat -> its table's alpha breakpoints
    sideslip: dict = field(default_factory=dict)  # coefficient -> (n_alpha_beta, n_beta): C(alpha, beta) - C(alpha, 0)


def _content_key(ac: LoadedAircraft, settings: dict) -> str:
    h = hashlib.sha256()
    h.update(ac.si.model_dump_json().encode())
    h.update(json.dumps(settings, sort_keys=True, default=float).encode())
    base = ac.path.parent
    for surf in ac.config.surfaces:
        for sec in surf.sections:
            files = [getattr(p, "file", None) for p in (sec.polars or [])] + [sec.airfoil]
            for f in files:
                if isinstance(f, str) and (base / f).is_file():
                    h.update((base / f).read_bytes())
    h.update(f"deck {DECK_VERSION}".encode())
    return h.hexdigest()[:20]


def _cache_dir() -> Path:
    root = os.environ.get("MDAO_AERO_CACHE")
    return (Path(root) if root else Path.home() / ".cache" / "mdao-aero") / "decks"


def build_deck(ac: LoadedAircraft, method: str | None = None, alphas=None, betas=BETAS,
               deflections=DEFLECTIONS) -> Deck:
    """Tabulate the configuration's complete model at its configured flight state (see module docstring)."""
    method = method or ac.config.fidelity.aero.method
    alphas = np.asarray(alphas if alphas is not None else
                        (ALPHA_LIFTING_LINE if method == "lifting_line" else ALPHA_LATTICE), float)
    model, left_out = _model_on_branch(ac, method, alphas)
    controls = tuple(model.controls)
    grids = {"beta": np.asarray(betas, float), **{c: np.asarray(deflections, float) for c in controls}}
    # the grids are independent of one another (each walk starts from the sweep's branch), so on the lifting
    # line half of them are walked by a second process while this one walks the rest: the same tables
    other = _second_half(grids) if method == "lifting_line" and (os.cpu_count() or 1) > 1 else []
    pending = _start_walk(ac, method, alphas, betas, deflections, other) if other else None
    here = [name for name in grids if pending is None or name not in other]
    per_alpha, left_out, narrowed, lag_alphas = _walk(model, alphas, left_out, grids, here, with_rates=True)
    if pending is not None:
        theirs = pending.result()
        if theirs is None or sorted(theirs) != sorted(per_alpha):  # walk them here after all: the same tables
            theirs = {a: solved for a, (_, _, solved) in _walk(model, alphas, left_out, grids, other, False)[0].items()}
        for a, solved in theirs.items():
            per_alpha[a][2].update(solved)
    kept = sorted(per_alpha)
    if len(kept) < 2:
        raise DeckError(f"{ac.path}: fewer than two alphas converged for the deck: "
                        + "; ".join(f"{a:g} deg: {why}" for a, why in left_out))
    table_alphas = {}
    for name, values in grids.items():
        half, mine = _table_extent(values, kept, {a: per_alpha[a][2].get(name) for a in kept})
        if len(mine) < 2:
            raise DeckError(f"{ac.path}: the {name} table has fewer than two converged alphas")
        table_alphas[name] = mine
        if half < max(abs(values)):
            narrowed[name] = (f"+-{half:g} deg: the widest grid that converges from {mine[0]:g} to {mine[-1]:g} deg "
                              f"alpha (tables should reach {TABLE_ALPHA_TARGET[0]:g} to {TABLE_ALPHA_TARGET[1]:g} deg)")
        grids[name] = values[np.abs(values) <= half]
        for a in mine:
            per_alpha[a][2][name] = {v: y for v, y in zip(values, per_alpha[a][2][name]) if abs(v) <= half}
        if mine[0] > kept[0] or mine[-1] < kept[-1]:
            narrowed[f"{name} alphas"] = (f"{mine[0]:g} to {mine[-1]:g} deg (wider alphas do not converge over its "
                                          "grid); beyond, the simulator holds its end values")
    base = {k: np.array([float(np.real(per_alpha[a][0][k])) for a in kept]) for k in BODY}
    sideslip = {k: np.array([[float(np.real(per_alpha[a][2]["beta"][b][k] - per_alpha[a][0][k])) for b in grids["beta"]]
                             for a in table_alphas["beta"]]) for k in BODY}
    increments = {c: {k: np.array([[float(np.real(per_alpha[a][2][c][d][k] - per_alpha[a][0][k])) for d in grids[c]]
                                   for a in table_alphas[c]]) for k in BODY} for c in controls}
    table_alphas[LAG] = sorted(lag_alphas)
    rates = {r: {k: np.array([float(np.real(per_alpha[a][1][r][COEFFICIENTS.index(_COLUMN[k])]))
                              for a in (table_alphas[LAG] if r == LAG else kept)])
                 for k in BODY} for r in (*RATES, LAG)}
    betas = grids["beta"]
    ref = ac.si.reference
    stage = model.description
    sources = {"base": f"{stage}: coefficients at each (alpha, beta)",
               "controls": f"{stage}: increments of each control at beta 0",
               "rates": f"{stage}: complex-step derivatives at beta 0 (p, q, r, and alpha-dot: the tail's downwash lag)"}
    sources.update({f"{name} range": why for name, why in narrowed.items()})
    return Deck(ac.name, stage, np.array(kept), np.asarray(betas, float), {c: grids[c] for c in controls},
                base, increments, rates, {"area": ref.area, "span": ref.span, "chord": ref.chord},
                sorted(left_out), sources, table_alphas={k: np.array(v) for k, v in table_alphas.items()},
                sideslip=sideslip)


def _walk(model, alphas, left_out: list, grids: dict, names: list, with_rates: bool):
    """Outwards from zero alpha: the base (alpha-only) coefficients and, with_rates, the rate and alpha-dot
    derivatives go as far as the line converges; each grid of `names` (beta, a control) as far as it still
    reaches +-MIN_HALF_RANGE: its table ends there (the simulator clamps its alpha beyond, as the header
    says), never bridging a gap. Returns (alpha -> (zero, rate columns, {grid: solved}), left_out,
    narrowed, alpha-dot alphas)."""
    per_alpha, narrowed, lag_alphas = {}, {}, set()
    left_out = list(left_out)
    start = int(np.argmin(np.abs(alphas)))
    for order in (range(start, len(alphas)), range(start - 1, -1, -1)):
        active, lag_on = set(names), with_rates
        for i in order:
            a = float(alphas[i])
            if any(abs(a - x) < 1e-9 for x, _ in left_out):
                break
            try:
                zero = model.coefficients(Condition(alpha=a))
                columns = {r: derivative_column(model, Condition(alpha=a), r) for r in RATES} if with_rates else {}
            except AeroModelError as err:
                left_out.append((a, str(err)))
                break
            if lag_on:
                try:
                    columns[LAG] = derivative_column(model, Condition(alpha=a), LAG)
                    lag_alphas.add(a)
                except AeroModelError as err:
                    lag_on = False
                    narrowed[f"{LAG} alphas"] = (f"stops before {a:g} deg ({err}); beyond, the simulator holds its "
                                                 "end values")
            solved = {}
            for name in sorted(active):
                if name == "beta":
                    solved[name] = _continued(model, a, grids[name], lambda b, a=a: Condition(alpha=a, beta=float(b)))
                else:
                    solved[name] = _continued(model, a, grids[name],
                                              lambda d, c=name, a=a: Condition(alpha=a, deflections={c: float(d)}))
            for name in list(solved):
                if _reach(grids[name], solved[name]) < min(MIN_HALF_RANGE, max(abs(grids[name]))):
                    active.discard(name)  # no table of this grid can reach this alpha: stop solving it
                    solved[name] = None
            per_alpha[a] = (zero, columns, {k: v for k, v in solved.items() if v is not None})
    return per_alpha, left_out, narrowed, lag_alphas


def _second_half(grids: dict) -> list:
    """The grids the second process walks: beta and the first control, against the other controls, the base
    and the rates here (measured on the ASW-24's line, -20 to 25 deg: beta 4.6 s, aileron 2.1 s, elevator
    1.2 s, rudder 5.7 s, the base and rates about 3 s, and the second process's start-up about 3.5 s)."""
    names = list(grids)
    return names[:2] if len(names) >= 3 else []


class _Walk:
    """The second process's walk: a fresh interpreter (`python -m mdao.studies.deck IN OUT`, not a fork of
    this one, and never a re-run of the caller's script) reading its arguments from a pickle file and
    writing its result to another."""

    def __init__(self, arguments: tuple):
        import pickle
        import subprocess
        import sys
        import tempfile

        self.folder = tempfile.TemporaryDirectory(prefix="mdao-deck-")
        self.inputs, self.outputs = Path(self.folder.name) / "in.pickle", Path(self.folder.name) / "out.pickle"
        self.inputs.write_bytes(pickle.dumps(arguments))
        self.process = subprocess.Popen([sys.executable, "-m", "mdao.studies.deck", str(self.inputs), str(self.outputs)],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)

    def result(self) -> dict | None:
        """{alpha: {grid: solved}}, or None if the process failed (the caller then walks those grids itself)."""
        import pickle

        _, err = self.process.communicate()
        try:
            return pickle.loads(self.outputs.read_bytes()) if self.process.returncode == 0 else None
        except (OSError, pickle.UnpicklingError):
            return None
        finally:
            self.error = err.decode(errors="replace").strip()
            self.folder.cleanup()


def _start_walk(ac, method, alphas, betas, deflections, names):
    """The second process walking `names`, or None where none can be started."""
    try:
        return _Walk((ac, method, np.asarray(alphas, float), np.asarray(betas, float), np.asarray(deflections, float),
                      list(names)))
    except (OSError, TypeError, AttributeError):  # no interpreter to start, or a configuration that does not pickle
        return None


def _model_on_branch(ac, method: str, alphas) -> tuple:
    """(the complete model at the configured flight state, the alphas its continuation sweep left out):
    on the lifting line every later solve at an alpha starts from that sweep's circulation."""
    from .aircraft import aircraft_model

    model = aircraft_model(ac, flight_state_of(ac, ac.si.flight.mach), method)
    if method != "lifting_line":
        return model, []
    sweep = model.base.line.sweep(alphas)
    model.base.branch = {round(float(r.alpha), 9): r.gamma for r in sweep if r.converged}
    return model, [(float(r.alpha), f"the continuation sweep did not converge (residual {r.residual:.1e})")
                   for r in sweep if not r.converged]


def _walk_elsewhere(ac, method, alphas, betas, deflections, names) -> dict:
    """In the second process: the same model and continuation sweep (deterministic: the same branch), then the
    walk of `names`; alpha -> {grid: solved}."""
    model, left_out = _model_on_branch(ac, method, alphas)
    controls = tuple(model.controls)
    grids = {"beta": betas, **{c: deflections for c in controls}}
    per_alpha, _, _, _ = _walk(model, alphas, left_out, grids, names, with_rates=False)
    return {a: solved for a, (_, _, solved) in per_alpha.items()}


MIN_HALF_RANGE = 5.0  # deg: a beta or deflection grid is never narrowed below +-5 deg
TABLE_ALPHA_TARGET = (-10.0, 20.0)  # deg: each table's grid is the widest that still covers these alphas


def _table_extent(values, kept: list, solved: dict) -> tuple[float, list]:
    """(half-width, alphas) of one table: the widest symmetric grid whose alpha range (outwards from the
    alpha nearest zero, while every value of the grid converged) covers TABLE_ALPHA_TARGET (or as much
    of it as the line does); if none does, the widest range at +-MIN_HALF_RANGE."""
    start = int(np.argmin(np.abs(kept)))

    def extent(h):
        alphas = []
        for order in (range(start, len(kept)), range(start - 1, -1, -1)):
            for i in order:
                got = solved[kept[i]]
                if got is None or _reach(values, got) < h:
                    break
                alphas.append(kept[i])
        return sorted(alphas)

    lo, hi = max(TABLE_ALPHA_TARGET[0], kept[0]), min(TABLE_ALPHA_TARGET[1], kept[-1])
    widths = sorted({abs(v) for v in values if abs(v) >= min(MIN_HALF_RANGE, max(abs(values)))}, reverse=True)
    for h in widths:
        alphas = extent(h)
        if alphas and alphas[0] <= lo and alphas[-1] >= hi:
            return h, alphas
    h = widths[-1]
    return h, extent(h)


def _reach(values, solved) -> float:
    """The widest h with every value of |v| <= h solved."""
    bad = min((abs(v) for v, y in zip(values, solved) if y is None), default=np.inf)
    return max((abs(v) for v in values if abs(v) < bad), default=0.0)


SUBSTEP = 1.0  # deg: the finest continuation step between two grid values (beta or a deflection)


def _continued(model, alpha: float, values, condition_of) -> list:
    """Coefficients over one more variable (beta or a deflection) at an alpha, each solve starting from
    its neighbour's circulation outwards from zero on the lifting line (as the alpha sweep does). Where a
    grid step fails, it is walked again in steps of at most SUBSTEP from the last solved value, each
    solve a guess for the next (past stall the line's solutions branch: a 5 deg step of sideslip at 24
    deg alpha on the ASW-24 lands on no solution, 1 deg steps reach 20 deg)."""
    base = getattr(model.base, "branch", None)  # the lifting line's continuation guesses (None: the lattice)
    values = np.asarray(values, float)
    out = [None] * len(values)
    start = int(np.argmin(np.abs(values)))
    key = round(alpha, 9)
    saved = None if base is None else base.get(key)

    def solve(value):
        result = model.coefficients(condition_of(value))
        if base is not None:
            base[key] = model.base._last[1].gamma
        return result

    for order in (range(start, len(values)), range(start, -1, -1)):
        if base is not None and saved is not None:
            base[key] = saved
        previous = None
        for i in order:
            if out[i] is not None:
                previous = values[i]
                continue
            try:
                out[i] = solve(values[i])
            except AeroModelError:
                if base is None or previous is None:
                    break
                steps = int(np.ceil(abs(values[i] - previous) / SUBSTEP))
                try:
                    for value in np.linspace(previous, values[i], steps + 1)[1:]:
                        out[i] = solve(value)
                except AeroModelError:
                    out[i] = None
                    break  # the values beyond stay unsolved (None): continuation does not jump a failure
            previous = values[i]
    if base is not None and saved is not None:
        base[key] = saved
    return out


def deck_file(ac: LoadedAircraft, method: str | None = None) -> Path:
    """The configuration's DAVE-ML deck, from the cache or built and cached now."""
    from ..io.daveml_deck import write_deck

    method = method or ac.config.fidelity.aero.method
    key = _content_key(ac, {"method": method, "betas": BETAS.tolist(), "deflections": DEFLECTIONS.tolist()})
    path = _cache_dir() / f"{ac.name}_{key}_aero.dml"
    if not path.is_file():
        deck = build_deck(ac, method)
        deck.key = key
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        write_deck(deck, tmp)
        tmp.replace(path)  # whole or absent: a killed build never leaves half a deck in the cache
    return path


if __name__ == "__main__":  # the second process of build_deck (_Walk)
    import pickle
    import sys

    arguments = pickle.loads(Path(sys.argv[1]).read_bytes())
    Path(sys.argv[2]).write_bytes(pickle.dumps(_walk_elsewhere(*arguments)))
