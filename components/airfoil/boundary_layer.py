"""Discrete integral boundary-layer equations between two stations (Drela's BLDIF/TRDIF form).

Each interval carries three residuals: the amplification (laminar) or shear-lag (turbulent, wake)
equation, the von Karman momentum equation and the kinetic-energy shape-parameter equation, written
in logarithmic differences. Station states are (s, theta, dstar, ue): s is the amplification
exponent n in laminar flow and sqrt(Ctau) in turbulent flow and the wake; dstar includes the blunt
trailing-edge gap `dw` in the wake, which the closures do not see. Interval types:

    0 similarity (first station at the stagnation point), 1 laminar, 2 turbulent, 3 wake,
    4 transition (laminar to the transition point, turbulent after it).

All arithmetic is complex-safe, so Jacobians come from complex steps through the same code.
"""

from __future__ import annotations

import numpy as np

from .closures import (
    CTRCEX,
    CTRCON,
    DLCON,
    GACON,
    GBCON,
    GCCON,
    SCCON,
    _lt,
    _max,
    _min,
    amplification_rate,
    cf_laminar,
    cf_turbulent,
    secondary,
)

SIMILARITY, LAMINAR, TURBULENT, WAKE, TRANSITION = 0, 1, 2, 3, 4


def _axset(a, b, n1, n2, ncrit):
    ax1 = amplification_rate(a["hk"], a["theta"], a["rt"])
    ax2 = amplification_rate(b["hk"], b["theta"], b["rt"])
    axa = np.sqrt(0.5 * (ax1 * ax1 + ax2 * ax2))
    arg = _min(20.0 * (ncrit - 0.5 * (n1 + n2)), 20.0)
    exn = np.where(_lt(arg, 0.0) | (np.real(arg) == 0.0), 1.0, np.exp(-arg))
    return axa + exn * 0.002 / (a["theta"] + b["theta"])


def _midpoint_cf(a, b, itype):
    hka = 0.5 * (a["hk"] + b["hk"])
    rta = 0.5 * (a["rt"] + b["rt"])
    cfl = cf_laminar(hka, rta)
    cft = _max(cf_turbulent(hka, rta), cfl)
    return np.where(itype == LAMINAR, cfl, np.where(itype == WAKE, 0.0 * hka, cft))


def _dif(a, b, xa, xb, dwa, dwb, itype, ncrit):
    """Residuals (third, momentum, shape) of the interval a -> b for interval types 1, 2, 3."""
    lam = itype == LAMINAR
    wake = itype == WAKE
    xlog = np.log(xb / xa)
    ulog = np.log(b["ue"] / a["ue"])
    tlog = np.log(b["theta"] / a["theta"])
    hlog = np.log(b["hs"] / a["hs"])
    hdcon = np.where(wake, 1.0, 5.0) / b["hk"] ** 2
    hl = np.log((b["hk"] - 1.0) / (a["hk"] - 1.0))
    hlsq = _min(hl * hl, 15.0)
    upw = 1.0 - 0.5 * np.exp(-hlsq * hdcon)
    dxi = xb - xa
    # amplification
    r_amp = b["s"] - a["s"] - _axset(a, b, a["s"], b["s"], ncrit) * dxi
    # shear lag
    sa = (1.0 - upw) * a["s"] + upw * b["s"]
    cqa = (1.0 - upw) * a["cq"] + upw * b["cq"]
    cfa = (1.0 - upw) * a["cf"] + upw * b["cf"]
    hka = (1.0 - upw) * a["hk"] + upw * b["hk"]
    usa = 0.5 * (a["us"] + b["us"])
    rta = 0.5 * (a["rt"] + b["rt"])
    dea = 0.5 * (a["de"] + b["de"])
    da = 0.5 * (a["dstar"] + b["dstar"])
    ald = np.where(wake, DLCON, 1.0)
    hkc = np.where(itype == TURBULENT, _max(hka - 1.0 - GCCON / rta, 0.01), hka - 1.0)
    hr = hkc / (GACON * ald * hka)
    uq = (0.5 * cfa - hr * hr) / (GBCON * da)
    scc = SCCON * 1.333 / (1.0 + usa)
    slog = np.log(np.where(lam, 1.0, b["s"]) / np.where(lam, 1.0, a["s"]))
    r_lag = scc * (cqa - sa * ald) * dxi - dea * 2.0 * slog + dea * 2.0 * (uq * dxi - ulog)
    r3 = np.where(lam, r_amp, r_lag)
    # momentum
    ha = 0.5 * (a["h"] + b["h"])
    hwa = 0.5 * (dwa / a["theta"] + dwb / b["theta"])
    cfm = _midpoint_cf(a, b, itype)
    xavg, tavg = 0.5 * (xa + xb), 0.5 * (a["theta"] + b["theta"])
    xot_a, xot_b = xa / a["theta"], xb / b["theta"]
    cfx = 0.5 * cfm * xavg / tavg + 0.25 * (a["cf"] * xot_a + b["cf"] * xot_b)
    r_mom = tlog + (ha + 2.0 + hwa) * ulog - xlog * 0.5 * cfx
    # kinetic energy shape parameter
    dix = (1.0 - upw) * a["di"] * xot_a + upw * b["di"] * xot_b
    cfx_u = (1.0 - upw) * a["cf"] * xot_a + upw * b["cf"] * xot_b
    r_shape = hlog + (1.0 - ha - hwa) * ulog + xlog * (0.5 * cfx_u - dix)
    return r3, r_mom, r_shape


def _stations(u, dw, kind, re):
    s, theta, dstar, ue = u[..., 0], u[..., 1], u[..., 2], u[..., 3]
    return secondary(theta, dstar - dw, s, ue, re, kind)


def interval_residuals(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced):
    """Residuals (n, 3) of the intervals ending at u2 (n, 4), and the transition point xi (n,)
    (equal to x2 where the interval is not a transition interval)."""
    # branches not taken may divide by zero; np.where discards them
    with np.errstate(all="ignore"):
        return _interval_residuals(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced)


def _interval_residuals(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced):
    itype = np.asarray(itype)
    station_kind = np.where(itype == WAKE, 3, np.where((itype == TURBULENT) | (itype == TRANSITION), 2, 1))
    first_kind = np.where(itype == WAKE, 3, np.where(itype == TURBULENT, 2, 1))
    b = _stations(u2, dw2, station_kind, re)
    a = _stations(u1, dw1, first_kind, re)
    plain_type = np.where(itype == TRANSITION, LAMINAR, np.where(itype == SIMILARITY, LAMINAR, itype))
    r3, r_mom, r_shape = _dif(a, b, x1, x2, dw1, dw2, plain_type, ncrit)

    # similarity station: both ends are station 2, ln(ue)/ln(x) slope 1 (Hiemenz flow)
    bl = _stations(u2, dw2, np.ones_like(station_kind), re)
    xot = x2 / u2[..., 1]
    sim3 = u2[..., 0]
    sim_mom = (bl["h"] + 2.0) - 0.5 * bl["cf"] * xot
    sim_shape = (1.0 - bl["h"]) + 0.5 * bl["cf"] * xot - bl["di"] * xot

    # transition interval
    b_lam = bl
    ax = _axset(a, b_lam, u1[..., 0], ncrit, ncrit)
    x_free = x1 + (ncrit - u1[..., 0]) / ax
    xt = _min(_max(x_free, x1 + 1e-9 * (x2 - x1)), x2)
    xt = np.where(_lt(x_forced, xt) & _lt(x1, x_forced), x_forced, xt)
    w2 = (xt - x1) / (x2 - x1)
    w1 = 1.0 - w2
    ut = w1[..., None] * u1 + w2[..., None] * u2
    dwt = w1 * dw1 + w2 * dw2
    ut_lam = ut.copy()
    ut_lam[..., 0] = ncrit
    t_lam = _stations(ut_lam, dwt, np.ones_like(station_kind), re)
    _, lam_mom, lam_shape = _dif(a, t_lam, x1, xt, dw1, dwt, np.full_like(itype, LAMINAR), ncrit)
    t_turb = _stations(ut, dwt, np.full_like(station_kind, 2), re)
    ctr = CTRCON * np.exp(-CTRCEX / (t_turb["hk"] - 1.0))
    ut_turb = ut.copy()
    ut_turb[..., 0] = ctr * t_turb["cq"]
    t_turb = _stations(ut_turb, dwt, np.full_like(station_kind, 2), re)
    b_turb = b
    tr3, tr_mom, tr_shape = _dif(t_turb, b_turb, xt, x2, dwt, dw2, np.full_like(itype, TURBULENT), ncrit)
    # a zero-length laminar part (transition right at x1) contributes nothing
    lam_mom = np.where(np.real(xt - x1) > 0, lam_mom, 0.0)
    lam_shape = np.where(np.real(xt - x1) > 0, lam_shape, 0.0)
    tr3 = np.where(np.real(x2 - xt) > 0, tr3, u2[..., 0] - ut_turb[..., 0])
    tr_mom = np.where(np.real(x2 - xt) > 0, tr_mom, 0.0)
    tr_shape = np.where(np.real(x2 - xt) > 0, tr_shape, 0.0)

    is_sim = itype == SIMILARITY
    is_tr = itype == TRANSITION
    r3 = np.where(is_sim, sim3, np.where(is_tr, tr3, r3))
    r_mom = np.where(is_sim, sim_mom, np.where(is_tr, lam_mom + tr_mom, r_mom))
    r_shape = np.where(is_sim, sim_shape, np.where(is_tr, lam_shape + tr_shape, r_shape))
    return np.stack([r3, r_mom, r_shape], axis=-1), np.where(is_tr, xt, x2)


def interval_jacobians(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, step=1e-30):
    """Residuals (n, 3), d/du1 and d/du2 (n, 3, 4) by complex step, and transition points."""
    n = u1.shape[0]
    u1c = np.repeat(u1[None].astype(complex), 9, axis=0)
    u2c = np.repeat(u2[None].astype(complex), 9, axis=0)
    for k in range(4):
        u1c[1 + k, :, k] += 1j * step
        u2c[5 + k, :, k] += 1j * step
    bc = lambda v: np.broadcast_to(v, (9, n))
    r, xt = interval_residuals(u1c, u2c, bc(x1), bc(x2), bc(dw1), bc(dw2), bc(itype), ncrit, re,
                               bc(x_forced))
    res = r[0].real
    d1 = np.stack([r[1 + k].imag / step for k in range(4)], axis=-1)
    d2 = np.stack([r[5 + k].imag / step for k in range(4)], axis=-1)
    return res, d1, d2, xt[0].real
