"""Discrete integral boundary-layer equations between two stations (Drela's BLDIF/TRDIF form).

Each interval carries three residuals: the amplification (laminar) or shear-lag (turbulent, wake)
equation, the von Karman momentum equation and the kinetic-energy shape-parameter equation, written
in logarithmic differences. Station states are (s, theta, dstar, ue): s is the amplification
exponent n in laminar flow and sqrt(Ctau) in turbulent flow and the wake; dstar includes the blunt
trailing-edge gap `dw` in the wake, which the closures do not see. Interval types:

    0 similarity (first station at the stagnation point), 1 laminar, 2 turbulent, 3 wake,
    4 transition (laminar to the transition point, turbulent after it).

The kernels are numba-compiled scalar code in complex arithmetic; Jacobians are complex steps
through the same residual code (eight perturbed evaluations per interval).
"""

from __future__ import annotations

import numpy as np

from .closures import (
    CF,
    CQ,
    CTRCEX,
    CTRCON,
    DE,
    DI,
    DLCON,
    DSTAR,
    GACON,
    GBCON,
    GCCON,
    HK,
    HS,
    NSTATION,
    RT,
    SCCON,
    THETA,
    UE,
    US,
    H,
    S,
    _lt,
    _max,
    _min,
    _sq,
    amplification_rate,
    cf_laminar,
    cf_turbulent,
    jit,
    station,
)

SIMILARITY, LAMINAR, TURBULENT, WAKE, TRANSITION = 0, 1, 2, 3, 4
STEP = 1e-30


@jit
def amplification_average(a, b, n1, n2, ncrit):
    """Interval-mean amplification rate, with XFOIL's small push once n nears n_crit (AXSET)."""
    ax1 = amplification_rate(a[HK], a[THETA], a[RT])
    ax2 = amplification_rate(b[HK], b[THETA], b[RT])
    axa = np.sqrt(0.5 * (ax1 * ax1 + ax2 * ax2))
    arg = _min(20.0 * (ncrit - 0.5 * (n1 + n2)), 20.0 + 0.0 * n1)
    exn = 1.0 + 0.0 * arg if arg.real <= 0.0 else np.exp(-arg)
    return axa + exn * 0.002 / (a[THETA] + b[THETA])


@jit
def _midpoint_cf(a, b, itype):
    hka = 0.5 * (a[HK] + b[HK])
    rta = 0.5 * (a[RT] + b[RT])
    cfl = cf_laminar(hka, rta)
    if itype == LAMINAR:
        return cfl
    if itype == WAKE:
        return 0.0 * hka
    return _max(cf_turbulent(hka, rta), cfl)


@jit
def _dif(a, b, xa, xb, dwa, dwb, itype, ncrit, r):
    """Residuals (third, momentum, shape) of the plain interval a -> b (types 1, 2, 3) into r."""
    lam = itype == LAMINAR
    wake = itype == WAKE
    xlog = np.log(xb / xa)
    ulog = np.log(b[UE] / a[UE])
    tlog = np.log(b[THETA] / a[THETA])
    hlog = np.log(b[HS] / a[HS])
    hdcon = (1.0 if wake else 5.0) / _sq(b[HK])
    hl = np.log((b[HK] - 1.0) / (a[HK] - 1.0))
    hlsq = _min(hl * hl, 15.0 + 0.0 * hl)
    upw = 1.0 - 0.5 * np.exp(-hlsq * hdcon)
    dxi = xb - xa
    if lam:
        r[0] = b[S] - a[S] - amplification_average(a, b, a[S], b[S], ncrit) * dxi
    else:
        sa = (1.0 - upw) * a[S] + upw * b[S]
        cqa = (1.0 - upw) * a[CQ] + upw * b[CQ]
        cfa = (1.0 - upw) * a[CF] + upw * b[CF]
        hka = (1.0 - upw) * a[HK] + upw * b[HK]
        usa = 0.5 * (a[US] + b[US])
        rta = 0.5 * (a[RT] + b[RT])
        dea = 0.5 * (a[DE] + b[DE])
        da = 0.5 * (a[DSTAR] + b[DSTAR])
        ald = DLCON if wake else 1.0
        if itype == TURBULENT:
            hkc = _max(hka - 1.0 - GCCON / rta, 0.01 + 0.0 * hka)
        else:
            hkc = hka - 1.0
        hr = hkc / (GACON * ald * hka)
        uq = (0.5 * cfa - hr * hr) / (GBCON * da)
        scc = SCCON * 1.333 / (1.0 + usa)
        slog = np.log(b[S] / a[S])
        r[0] = scc * (cqa - sa * ald) * dxi - dea * 2.0 * slog + dea * 2.0 * (uq * dxi - ulog)
    # momentum
    ha = 0.5 * (a[H] + b[H])
    hwa = 0.5 * (dwa / a[THETA] + dwb / b[THETA])
    cfm = _midpoint_cf(a, b, itype)
    xavg, tavg = 0.5 * (xa + xb), 0.5 * (a[THETA] + b[THETA])
    xot_a, xot_b = xa / a[THETA], xb / b[THETA]
    cfx = 0.5 * cfm * xavg / tavg + 0.25 * (a[CF] * xot_a + b[CF] * xot_b)
    r[1] = tlog + (ha + 2.0 + hwa) * ulog - xlog * 0.5 * cfx
    # kinetic energy shape parameter
    dix = (1.0 - upw) * a[DI] * xot_a + upw * b[DI] * xot_b
    cfx_u = (1.0 - upw) * a[CF] * xot_a + upw * b[CF] * xot_b
    r[2] = hlog + (1.0 - ha - hwa) * ulog + xlog * (0.5 * cfx_u - dix)


@jit
def _fill(out, u, dw, re, kind):
    station(out, u[0], u[1], u[2] - dw, u[3], re, kind)


@jit
def _amplification_residual(a, u1, u2, x1, x2, dw1, dw2, ncrit, re, n2, t):
    """n2 - n1 - (mean rate between station 1 and the point T) (x2 - x1), with T the point where
    n reaches n_crit when n2 > n_crit (else T is station 2). Returns (residual, weight of 2 in T)."""
    n1 = u1[0]
    if n2.real <= ncrit:
        n_t = n2
        w2 = 1.0 + 0j
    else:
        n_t = ncrit + 0j
        w2 = (ncrit - n1) / (n2 - n1)
    w1 = 1.0 - w2
    station(t, n_t, w1 * u1[1] + w2 * u2[1], w1 * (u1[2] - dw1) + w2 * (u2[2] - dw2),
            w1 * u1[3] + w2 * u2[3], re, 1)
    ax = amplification_average(a, t, n1, n_t, ncrit)
    return n2 - n1 - ax * (x2 - x1), w2


@jit
def transition_point(a, u1, u2, x1, x2, dw1, dw2, ncrit, re, t):
    """Free-transition point of the interval (XFOIL's TRCHEK2): the amplification exponent n2 at x2
    solves n2 = n1 + ax (x2 - x1) with the rate ax averaged between station 1 and the transition
    point T itself (interpolated between the stations where n = n_crit), not station 2, whose
    state is turbulent. Returns x2 when n_crit is not reached. Complex-safe: the secant iteration
    runs in complex arithmetic, so the imaginary parts converge to the derivatives."""
    n1 = u1[0]
    station(t, ncrit + 0j, u2[1], u2[2] - dw2, u2[3], re, 1)
    n_prev = n1 + amplification_average(a, t, n1, ncrit + 0j, ncrit) * (x2 - x1)
    r_prev, _ = _amplification_residual(a, u1, u2, x1, x2, dw1, dw2, ncrit, re, n_prev, t)
    n2 = n_prev - r_prev
    w2 = 1.0 + 0j
    for _ in range(40):
        r_now, w2 = _amplification_residual(a, u1, u2, x1, x2, dw1, dw2, ncrit, re, n2, t)
        slope = (r_now - r_prev) / (n2 - n_prev) if abs((n2 - n_prev).real) > 1e-14 else 1.0 + 0j
        if abs(slope.real) < 0.05:
            slope = 1.0 + 0j
        step = r_now / slope
        n_prev, r_prev = n2, r_now
        n2 = n2 - step
        if abs(step.real) < 1e-12 and abs(step.imag) <= 1e-12 * abs(n2.imag) + 1e-300:
            break
    if n2.real <= ncrit:
        return x2 + 0j
    w2 = (ncrit - n1) / (n2 - n1)
    return x1 + w2 * (x2 - x1)


@jit
def interval(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, r, work):
    """Residuals of the interval ending at u2 into r (3,); returns the transition point (x2 for
    intervals other than transition). u1, u2 complex (4,); work complex (6, NSTATION)."""
    a, b, t_lam, t_turb = work[0], work[1], work[2], work[3]
    if itype == SIMILARITY:
        # both ends are station 2, ln(ue)/ln(x) slope 1 (Hiemenz flow)
        _fill(b, u2, dw2, re, 1)
        xot = x2 / u2[1]
        r[0] = u2[0]
        r[1] = (b[H] + 2.0) - 0.5 * b[CF] * xot
        r[2] = (1.0 - b[H]) + 0.5 * b[CF] * xot - b[DI] * xot
        return x2 + 0j
    if itype != TRANSITION:
        kind = 3 if itype == WAKE else (2 if itype == TURBULENT else 1)
        _fill(a, u1, dw1, re, kind)
        _fill(b, u2, dw2, re, kind)
        _dif(a, b, x1, x2, dw1, dw2, itype, ncrit, r)
        return x2 + 0j
    # transition interval: laminar x1 -> xt, turbulent xt -> x2
    _fill(a, u1, dw1, re, 1)
    xt = transition_point(a, u1, u2, x1, x2, dw1, dw2, ncrit, re, b)
    if _lt(x_forced, xt) and _lt(x1, x_forced):
        xt = x_forced + 0j
    w2 = (xt - x1) / (x2 - x1)
    w1 = 1.0 - w2
    ut = w1 * u1 + w2 * u2
    dwt = w1 * dw1 + w2 * dw2
    lam_part = np.zeros(3, dtype=np.complex128)
    if (xt - x1).real > 0:
        station(t_lam, ncrit + 0j, ut[1], ut[2] - dwt, ut[3], re, 1)
        _dif(a, t_lam, x1, xt, dw1, dwt, LAMINAR, ncrit, lam_part)
    station(t_turb, 0j, ut[1], ut[2] - dwt, ut[3], re, 2)
    ctr = CTRCON * np.exp(-CTRCEX / (t_turb[HK] - 1.0))
    s_turb = ctr * t_turb[CQ]
    station(t_turb, s_turb, ut[1], ut[2] - dwt, ut[3], re, 2)
    if (x2 - xt).real > 0:
        _fill(b, u2, dw2, re, 2)
        _dif(t_turb, b, xt, x2, dwt, dw2, TURBULENT, ncrit, r)
    else:
        r[0] = u2[0] - s_turb
        r[1] = 0.0
        r[2] = 0.0
    r[1] += lam_part[1]
    r[2] += lam_part[2]
    return xt


@jit
def _station_kind(itype):
    return 3 if itype == WAKE else (2 if itype == TURBULENT else 1)


@jit
def fill_station(out, u, dw, re, itype):
    """Closures of a station as the upstream end of a plain interval of type itype."""
    c = np.empty(4, dtype=np.complex128)
    for k in range(4):
        c[k] = u[k]
    _fill(out, c, dw, re, _station_kind(itype))


@jit
def plain_own_jacobian(a, u2, x1, x2, dw1, dw2, itype, ncrit, re, r, d2, work):
    """Residuals and d r/d u2 of a plain interval (laminar, turbulent or wake) whose upstream
    station's closures `a` are filled: a complex step of u2 changes only station 2's closures (a
    station march holds `a` while it iterates on u2). Leaves station 2's unperturbed closures in
    work[1]; uses work[3]."""
    kind = _station_kind(itype)
    b, b_step = work[1], work[3]
    c = np.empty(4, dtype=np.complex128)
    rc = np.empty(3, dtype=np.complex128)
    for k in range(4):
        c[k] = u2[k]
    _fill(b, c, dw2, re, kind)
    _dif(a, b, x1, x2, dw1, dw2, itype, ncrit, rc)
    for j in range(3):
        r[j] = rc[j].real
    for k in range(4):
        c[k] = u2[k] + 1j * STEP
        _fill(b_step, c, dw2, re, kind)
        _dif(a, b_step, x1, x2, dw1, dw2, itype, ncrit, rc)
        for j in range(3):
            d2[j, k] = rc[j].imag / STEP
        c[k] = u2[k]


@jit
def _jacobian(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, r, d1, d2, work, upstream):
    """Residuals r (3,), d r/d u2 and, with `upstream`, d r/d u1 (3, 4) by complex step; returns
    the transition point. For a plain interval each end's unperturbed closures are filled once
    (9 station fills in place of 18); transition and similarity intervals step `interval` whole."""
    if itype == LAMINAR or itype == TURBULENT or itype == WAKE:
        a, a_step = work[0], work[2]
        fill_station(a, u1, dw1, re, itype)
        plain_own_jacobian(a, u2, x1, x2, dw1, dw2, itype, ncrit, re, r, d2, work)
        if upstream:
            b = work[1]
            c = np.empty(4, dtype=np.complex128)
            rc = np.empty(3, dtype=np.complex128)
            for k in range(4):
                c[k] = u1[k]
            for k in range(4):
                c[k] = u1[k] + 1j * STEP
                _fill(a_step, c, dw1, re, _station_kind(itype))
                _dif(a_step, b, x1, x2, dw1, dw2, itype, ncrit, rc)
                for j in range(3):
                    d1[j, k] = rc[j].imag / STEP
                c[k] = u1[k]
        return x2
    c1 = np.empty(4, dtype=np.complex128)
    c2 = np.empty(4, dtype=np.complex128)
    rc = np.empty(3, dtype=np.complex128)
    for k in range(4):
        c1[k] = u1[k]
        c2[k] = u2[k]
    xt = interval(c1, c2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, rc, work)
    for j in range(3):
        r[j] = rc[j].real
    for k in range(4):
        if upstream:
            c1[k] = u1[k] + 1j * STEP
            interval(c1, c2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, rc, work)
            for j in range(3):
                d1[j, k] = rc[j].imag / STEP
            c1[k] = u1[k]
        c2[k] = u2[k] + 1j * STEP
        interval(c1, c2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, rc, work)
        for j in range(3):
            d2[j, k] = rc[j].imag / STEP
        c2[k] = u2[k]
    return xt.real


@jit
def interval_jacobian(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, r, d1, d2, work):
    """Residuals r (3,), d r/d u1 and d r/d u2 (3, 4) by complex step; returns the transition point."""
    return _jacobian(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, r, d1, d2, work, True)


@jit
def interval_jacobian_own(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, r, d2, work):
    """Residuals r (3,) and d r/d u2 (3, 4) only (the station marches hold u1): half the complex
    steps of `interval_jacobian`. Returns the transition point."""
    return _jacobian(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, r, d2, d2, work, False)


@jit
def _batch(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, need_jacobian):
    n = u1.shape[0]
    r = np.zeros((n, 3))
    d1 = np.zeros((n, 3, 4))
    d2 = np.zeros((n, 3, 4))
    xt = np.zeros(n)
    work = np.empty((6, NSTATION), dtype=np.complex128)
    rc = np.empty(3, dtype=np.complex128)
    for i in range(n):
        if need_jacobian:
            xt[i] = interval_jacobian(u1[i], u2[i], x1[i], x2[i], dw1[i], dw2[i], itype[i], ncrit, re,
                                      x_forced[i], r[i], d1[i], d2[i], work)
        else:
            xt[i] = interval(u1[i].astype(np.complex128), u2[i].astype(np.complex128), x1[i], x2[i],
                             dw1[i], dw2[i], itype[i], ncrit, re, x_forced[i], rc, work).real
            for j in range(3):
                r[i, j] = rc[j].real
    return r, d1, d2, xt


@jit
def _batch_shared(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, upstream):
    """`_batch` with the Jacobian, sharing closures between neighbouring intervals: a station is
    the end of one interval and the start of the next, and when both are plain intervals of one
    kind its unperturbed and four complex-stepped closures serve both (5 station fills per
    interval in place of 9). upstream[i] is the batch position of the interval that ends where
    interval i starts (-1 when there is none). Values equal `_batch`'s to the last bit."""
    n = u1.shape[0]
    r = np.zeros((n, 3))
    d1 = np.zeros((n, 3, 4))
    d2 = np.zeros((n, 3, 4))
    xt = np.zeros(n)
    work = np.empty((6, NSTATION), dtype=np.complex128)
    end_base = np.empty((n, NSTATION), dtype=np.complex128)
    end_step = np.empty((n, 4, NSTATION), dtype=np.complex128)
    kinds = np.zeros(n, dtype=np.int64)
    c = np.empty(4, dtype=np.complex128)
    for i in range(n):
        it = itype[i]
        if it == LAMINAR or it == TURBULENT or it == WAKE:
            kinds[i] = _station_kind(it)
            for k in range(4):
                c[k] = u2[i, k]
            _fill(end_base[i], c, dw2[i], re, kinds[i])
            for k in range(4):
                c[k] = u2[i, k] + 1j * STEP
                _fill(end_step[i, k], c, dw2[i], re, kinds[i])
                c[k] = u2[i, k]
    rc = np.empty(3, dtype=np.complex128)
    a_base = np.empty(NSTATION, dtype=np.complex128)
    a_step = np.empty((4, NSTATION), dtype=np.complex128)
    for i in range(n):
        kind = kinds[i]
        if kind == 0:
            xt[i] = interval_jacobian(u1[i], u2[i], x1[i], x2[i], dw1[i], dw2[i], itype[i], ncrit, re,
                                      x_forced[i], r[i], d1[i], d2[i], work)
            continue
        xt[i] = x2[i]
        j = upstream[i]
        if j >= 0 and kinds[j] == kind:
            a_base[:] = end_base[j]
            a_step[:, :] = end_step[j]
        else:
            for k in range(4):
                c[k] = u1[i, k]
            _fill(a_base, c, dw1[i], re, kind)
            for k in range(4):
                c[k] = u1[i, k] + 1j * STEP
                _fill(a_step[k], c, dw1[i], re, kind)
                c[k] = u1[i, k]
        _dif(a_base, end_base[i], x1[i], x2[i], dw1[i], dw2[i], itype[i], ncrit, rc)
        for q in range(3):
            r[i, q] = rc[q].real
        for k in range(4):
            _dif(a_base, end_step[i, k], x1[i], x2[i], dw1[i], dw2[i], itype[i], ncrit, rc)
            for q in range(3):
                d2[i, q, k] = rc[q].imag / STEP
            _dif(a_step[k], end_base[i], x1[i], x2[i], dw1[i], dw2[i], itype[i], ncrit, rc)
            for q in range(3):
                d1[i, q, k] = rc[q].imag / STEP
    return r, d1, d2, xt


def _args(u1, u2, x1, x2, dw1, dw2, itype, x_forced):
    def f(v):
        return np.ascontiguousarray(np.asarray(v, dtype=float))

    u1, u2 = f(u1).reshape(-1, 4), f(u2).reshape(-1, 4)
    n = len(u1)

    def b(v):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=float), (n,)))

    it = np.ascontiguousarray(np.broadcast_to(np.asarray(itype, dtype=np.int64), (n,)))
    return u1, u2, b(x1), b(x2), b(dw1), b(dw2), it, b(x_forced)


def interval_residuals(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced):
    """Residuals (n, 3) of the intervals ending at u2 (n, 4), and the transition point xi (n,)
    (equal to x2 where the interval is not a transition interval)."""
    u1, u2, x1, x2, dw1, dw2, it, xf = _args(u1, u2, x1, x2, dw1, dw2, itype, x_forced)
    try:
        r, _, _, xt = _batch(u1, u2, x1, x2, dw1, dw2, it, float(ncrit), float(re), xf, False)
    except ZeroDivisionError:  # compiled complex division by an exact zero: a degenerate state
        return np.full((len(u1), 3), np.nan), x2.copy()
    return r, xt


def interval_jacobians(u1, u2, x1, x2, dw1, dw2, itype, ncrit, re, x_forced, upstream=None):
    """Residuals (n, 3), d/du1 and d/du2 (n, 3, 4) by complex step, and transition points.
    upstream (n,), optional: the position of the interval ending where each one starts (-1 for
    none), which lets neighbouring intervals share their common station's closures."""
    u1, u2, x1, x2, dw1, dw2, it, xf = _args(u1, u2, x1, x2, dw1, dw2, itype, x_forced)
    try:
        if upstream is not None:
            up = np.ascontiguousarray(upstream, dtype=np.int64)
            return _batch_shared(u1, u2, x1, x2, dw1, dw2, it, float(ncrit), float(re), xf, up)
        return _batch(u1, u2, x1, x2, dw1, dw2, it, float(ncrit), float(re), xf, True)
    except ZeroDivisionError:  # compiled complex division by an exact zero: a degenerate state
        n = len(u1)
        return np.full((n, 3), np.nan), np.full((n, 3, 4), np.nan), np.full((n, 3, 4), np.nan), x2.copy()

