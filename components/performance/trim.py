"""Longitudinal trim, trimmed polars and the speed polar of any aerodynamic model (plain numpy, SI).

Trim: the pitch control deflection delta (deg) with Cm(alpha, delta) = 0 about the centre of mass, at
each alpha (the trimmed lift curve), or the (alpha, delta) pair with CL = CL_required and Cm = 0 (level
or gliding flight at a speed). The model's moment reference is the configuration's cg.
A point the control cannot trim within its limits is marked untrimmed with the reason; it is never
extrapolated.
Speed polar (steady glide, no thrust): L = W cos(gamma), D = W sin(gamma), so CL = 2 W cos(gamma) /
(rho V^2 S), tan(gamma) = CD / CL and the sink rate is V sin(gamma).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from components.aero.interface import AeroModelError, Condition

TRIM_TOLERANCE = 1e-9  # |Cm| of a trimmed point is below 1e-6 with a margin


class TrimError(ValueError):
    """A point the control cannot trim (reported per point, never raised out of a polar)."""


@dataclass
class TrimPoint:
    alpha: float  # deg
    deflection: float | None  # deg, None if untrimmed
    trimmed: bool
    coefficients: dict = field(default_factory=dict)
    reason: str = ""


def _coefficients(model, alpha, control, delta, beta=0.0):
    return model.coefficients(Condition(alpha=alpha, beta=beta, deflections={control: delta}))


def trim_at_alpha(model, alpha: float, control: str, limits: tuple[float, float]) -> TrimPoint:
    """The deflection that makes Cm = 0 at alpha (Brent on the control's range)."""
    lo, hi = limits
    try:
        cm_lo = _coefficients(model, alpha, control, lo)["Cm"]
        cm_hi = _coefficients(model, alpha, control, hi)["Cm"]
    except AeroModelError as err:
        return TrimPoint(alpha, None, False, reason=str(err))
    if cm_lo * cm_hi > 0:
        side = "nose-down" if cm_lo > 0 else "nose-up"
        return TrimPoint(alpha, None, False, reason=f"{control} at {lo:g}..{hi:g} deg leaves Cm "
                         f"{cm_lo:+.4f}..{cm_hi:+.4f}: not enough {side} authority")
    try:
        delta = brentq(lambda d: _coefficients(model, alpha, control, d)["Cm"], lo, hi, xtol=1e-10, rtol=1e-12)
        y = _coefficients(model, alpha, control, delta)
    except AeroModelError as err:
        return TrimPoint(alpha, None, False, reason=str(err))
    return TrimPoint(alpha, float(delta), True, {k: float(np.real(v)) for k, v in y.items()})


def trim_for_lift(model, cl_required: float, control: str, limits: tuple[float, float],
                  guess: tuple[float, float] = (2.0, 0.0)) -> TrimPoint:
    """(alpha, delta) with CL = cl_required and Cm = 0: Newton's method on the 2x2 system from `guess`
    (Jacobian by central differences, halving steps that do not lower the residual), falling back to
    Brent's method on alpha over the trimmed lift curve when Newton stalls (near CL_max)."""
    def residual(x):
        y = _coefficients(model, x[0], control, x[1])
        return np.array([y["CL"] - cl_required, y["Cm"]]), y

    def jacobian(x, r):  # forward differences: the residual at x is known
        h = 1e-4
        return np.column_stack([(residual(x + e)[0] - r) / h for e in np.eye(2) * h])

    x = np.asarray(guess, float)
    try:
        r, y = residual(x)
        J = jacobian(x, r)
        for _ in range(30):
            norm = np.max(np.abs(r))
            if norm < TRIM_TOLERANCE:
                break
            step = np.linalg.solve(J, -r)
            lam = 1.0
            while lam > 1e-3:
                trial = x + lam * step
                r_trial, y_trial = residual(trial)
                if np.max(np.abs(r_trial)) < norm:
                    break
                lam *= 0.5
            else:
                break
            x, r, y = trial, r_trial, y_trial
            if np.max(np.abs(r)) > 0.1 * norm:  # the chord (frozen-Jacobian) step is slowing down: refresh it
                J = jacobian(x, r)
    except (AeroModelError, np.linalg.LinAlgError):
        r = np.array([np.inf])
    if np.max(np.abs(r)) >= TRIM_TOLERANCE:
        return _trim_for_lift_bracketed(model, cl_required, control, limits, x[0])
    alpha, delta = float(x[0]), float(x[1])
    if not limits[0] <= delta <= limits[1]:
        return TrimPoint(alpha, None, False, reason=f"trim needs {control} {delta:.2f} deg, outside "
                         f"{limits[0]:g}..{limits[1]:g} deg")
    return TrimPoint(alpha, delta, True, {k: float(np.real(v)) for k, v in y.items()})


def _trim_for_lift_bracketed(model, cl_required, control, limits, alpha_guess) -> TrimPoint:
    """Brent on alpha of the trimmed CL (each alpha trimmed by Brent on delta), bracketed outwards."""
    def excess(alpha):
        p = trim_at_alpha(model, alpha, control, limits)
        if not p.trimmed:
            raise TrimError(p.reason)
        return p.coefficients["CL"] - cl_required

    try:
        lo = hi = float(alpha_guess) if np.isfinite(alpha_guess) else 2.0
        f_lo = f_hi = excess(lo)
        width = 0.5
        while f_lo * f_hi > 0 and width < 16:
            lo, hi = lo - width, hi + width
            f_lo, f_hi = excess(lo), excess(hi)
            width *= 2
        if f_lo * f_hi > 0:
            return TrimPoint(float(alpha_guess), None, False,
                             reason=f"no trimmed alpha gives CL {cl_required:.4f} (beyond the trimmed CL range)")
        alpha = brentq(excess, lo, hi, xtol=1e-10)
    except TrimError as err:
        return TrimPoint(float(alpha_guess), None, False, reason=f"no trim for CL {cl_required:.4f}: {err}")
    return trim_at_alpha(model, alpha, control, limits)


@dataclass
class GlidePoint:
    speed: float  # m/s true airspeed
    sink: float  # m/s
    glide_ratio: float  # L/D
    trim: TrimPoint


def glide(model_at_speed, speed: float, weight: float, density: float, area: float, control: str,
          limits: tuple[float, float], guess=(2.0, 0.0)) -> GlidePoint:
    """Steady glide at a speed; model_at_speed(V) gives the model at that Reynolds number."""
    model = model_at_speed(speed)
    q = 0.5 * density * speed**2
    gamma, point = 0.0, None
    for _ in range(3):  # cos(gamma) is within 1e-4 of 1 for any real glider: three passes converge it
        point = trim_for_lift(model, weight * np.cos(gamma) / (q * area), control, limits, guess)
        if not point.trimmed:
            return GlidePoint(speed, float("nan"), float("nan"), point)
        guess = (point.alpha, point.deflection)
        gamma = np.arctan2(point.coefficients["CD"], point.coefficients["CL"])
    ratio = point.coefficients["CL"] / point.coefficients["CD"]
    return GlidePoint(speed, float(speed * np.sin(gamma)), float(ratio), point)


def speed_polar(model_at_speed, speeds, weight, density, area, control, limits) -> list[GlidePoint]:
    """Glide points over speeds, each trim starting from its neighbour's."""
    out, guess = [], (2.0, 0.0)
    for v in speeds:
        g = glide(model_at_speed, float(v), weight, density, area, control, limits, guess)
        if g.trim.trimmed:
            guess = (g.trim.alpha, g.trim.deflection)
        out.append(g)
    return out


def polar_optima(model_at_speed, points: list[GlidePoint], weight, density, area, control, limits) -> dict:
    """Best glide (maximum L/D) and minimum sink, each refined by a bounded scalar search around the
    best sampled speed."""
    good = [p for p in points if p.trim.trimmed]
    if len(good) < 3:
        raise TrimError("fewer than three trimmed speeds: no polar optimum")
    speeds = np.array([p.speed for p in good])
    out = {}
    for name, key, sign in (("best_glide", "glide_ratio", -1.0), ("min_sink", "sink", 1.0)):
        values = np.array([getattr(p, key) for p in good])
        k = int(np.argmin(sign * values))
        lo, hi = speeds[max(k - 1, 0)], speeds[min(k + 1, len(speeds) - 1)]
        guess = (good[k].trim.alpha, good[k].trim.deflection)

        def f(v, guess=guess, key=key, sign=sign):
            g = glide(model_at_speed, v, weight, density, area, control, limits, guess)
            return sign * getattr(g, key) if g.trim.trimmed else np.inf

        if lo < hi:
            best = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-3})
            v = float(best.x)
        else:
            v = float(speeds[k])
        g = glide(model_at_speed, v, weight, density, area, control, limits, guess)
        out[name] = {"speed": v, "sink": g.sink, "glide_ratio": g.glide_ratio, "alpha": g.trim.alpha,
                     "deflection": g.trim.deflection, "at_sample_edge": k in (0, len(good) - 1)}
    return out
