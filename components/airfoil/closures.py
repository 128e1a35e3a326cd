"""Integral boundary-layer closures (Drela & Giles 1987; Drela, XFOIL 6.9 BLVAR), incompressible.

The kernels are scalar functions compiled with numba. They work in complex arithmetic so that every
Jacobian comes from complex steps through the same code; branches test the real part only, so a
complex perturbation passes through the branch its real value takes. Lengths are per chord,
velocities per free-stream speed; `rt` is the momentum-thickness Reynolds number Re * ue * theta.

A station's state and secondary variables sit in one complex vector of length `NSTATION`, indexed by
the constants below (S is the amplification exponent n in laminar flow and sqrt(Ctau) in turbulent
flow and the wake; DSTAR is the wall displacement thickness, without a blunt-edge wake gap).
"""

from __future__ import annotations

import numpy as np
from numba import njit

# numpy's error model: a division by zero gives inf or nan (caught by the callers' finiteness
# checks) instead of raising inside compiled code
jit = njit(cache=True, error_model="numpy")

# G-beta locus and shear-lag constants (XFOIL BLPINI)
SCCON, GACON, GBCON, GCCON, DLCON = 5.6, 6.70, 0.75, 18.0, 0.9
CTRCON, CTRCEX = 1.8, 3.3
CTCON = 0.5 / (GACON**2 * GBCON)
HK_MIN_WALL, HK_MIN_WAKE = 1.05, 1.00005

LAMINAR_KIND, TURBULENT_KIND, WAKE_KIND = 1, 2, 3

# station vector layout
S, THETA, DSTAR, UE, H, HK, RT, HS, US, CQ, CF, DI, DE = range(13)
NSTATION = 13


@jit
def _sq(x):
    # explicit products: complex pow of a negative base leaves round-off in the imaginary part,
    # which would swamp a 1e-30 complex step
    return x * x


@jit
def _cube(x):
    return x * x * x


@jit
def _lt(a, b):
    return a.real < b.real


@jit
def _max(a, b):
    return b if a.real < b.real else a


@jit
def _min(a, b):
    return a if a.real < b.real else b


@jit
def hs_laminar(hk):
    """Kinetic-energy shape factor H* of laminar (Falkner-Skan) profiles."""
    tmp = hk - 4.35
    if _lt(hk, 4.35):
        return 0.0111 * _sq(tmp) / (hk + 1.0) - 0.0278 * _cube(tmp) / (hk + 1.0) + 1.528 - 0.0002 * _sq(tmp * hk)
    return 0.015 * _sq(tmp) / hk + 1.528


@jit
def hs_turbulent(hk, rt):
    """H* of turbulent profiles (Swafford profiles as fitted in XFOIL's HST)."""
    hsmin, dhsinf = 1.5, 0.015
    ho = 3.0 + 400.0 / rt if _lt(400.0, rt) else 4.0 + 0.0 * rt
    rtz = _max(rt, 200.0 + 0.0 * rt)
    if _lt(hk, ho):
        hr = (ho - hk) / (ho - 1.0)
        return (2.0 - hsmin - 4.0 / rtz) * _sq(hr) * 1.5 / (hk + 0.5) + hsmin + 4.0 / rtz
    grt = np.log(rtz)
    hdif = hk - ho
    rtmp = hk - ho + 4.0 / grt
    htmp = 0.007 * grt / _sq(rtmp) + dhsinf / hk
    return _sq(hdif) * htmp + hsmin + 4.0 / rtz


@jit
def cf_laminar(hk, rt):
    if _lt(hk, 5.5):
        tmp = _cube(5.5 - hk) / (hk + 1.0)
        return (0.0727 * tmp - 0.07) / rt
    tmp2 = 1.0 - 1.0 / (hk - 4.5)
    return (0.015 * _sq(tmp2) - 0.07) / rt


@jit
def cf_turbulent(hk, rt):
    """Coles-type turbulent skin friction fit (XFOIL CFT), incompressible."""
    grt = _max(np.log(rt), 3.0 + 0.0 * rt)
    gex = -1.74 - 0.31 * hk
    arg = _max(-1.33 * hk, -20.0 + 0.0 * hk)
    thk = np.tanh(4.0 - hk / 0.875)
    cfo = 0.3 * np.exp(arg) * (grt / 2.3026) ** gex
    return cfo + 1.1e-4 * (thk - 1.0)


@jit
def di_laminar(hk, rt):
    """Laminar 2 CD / H*."""
    if _lt(hk, 4.0):
        return (0.00205 * (4.0 - hk) ** 5.5 + 0.207) / rt
    hkb = hk - 4.0
    return (-0.0016 * _sq(hkb) / (1.0 + 0.02 * _sq(hkb)) + 0.207) / rt


@jit
def di_laminar_wake(hk, rt):
    rcd = 1.10 * _sq(1.0 - 1.0 / hk) / hk
    return 2.0 * rcd / (hs_laminar(hk) * rt)


@jit
def amplification_rate(hk, theta, rt):
    """Envelope e^n amplification rate dn/dx (Drela & Giles 1987, XFOIL DAMPL)."""
    dgr = 0.08
    hmi = 1.0 / (hk - 1.0)
    aa = 2.492 * hmi**0.43
    bb = np.tanh(14.0 * hmi - 9.24)
    grcrit = aa + 0.7 * (bb + 1.0)
    gr = np.log10(rt)
    rnorm = (gr - (grcrit - dgr)) / (2.0 * dgr)
    if _lt(rnorm, 0.0):
        return 0.0 * hk
    rfac = 3.0 * _sq(rnorm) - 2.0 * _cube(rnorm) if _lt(rnorm, 1.0) else 1.0 + 0.0 * rnorm
    arg = 3.87 * hmi - 2.52
    dadr = 0.028 * (hk - 1.0) - 0.0345 * np.exp(-_sq(arg))
    af = -0.05 + 2.7 * hmi - 5.5 * _sq(hmi) + 3.0 * _cube(hmi)
    return rfac * af * dadr / theta


@jit
def station(out, s, theta, dstar, ue, re, kind):
    """Fill `out` (complex, NSTATION) with the state and secondary variables of one station.

    kind: 1 laminar, 2 turbulent, 3 wake. dstar is the wall part (the wake gap removed)."""
    h = dstar / theta
    hk = _max(h, (HK_MIN_WAKE if kind == WAKE_KIND else HK_MIN_WALL) + 0.0 * h)
    rt = _max(re * ue * theta, 40.0 + 0.0 * ue)
    lam = kind == LAMINAR_KIND
    wake = kind == WAKE_KIND
    hs = hs_laminar(hk) if lam else hs_turbulent(hk, rt)
    us = 0.5 * hs * (1.0 - (hk - 1.0) / (GBCON * h))
    if not wake and _lt(0.95, us):
        us = 0.98 + 0.0 * us
    if wake and _lt(0.99995, us):
        us = 0.99995 + 0.0 * us
    hkc = _max(hk - 1.0 - GCCON / rt, 0.01 + 0.0 * hk) if kind == TURBULENT_KIND else hk - 1.0
    hkb = hk - 1.0
    cq = np.sqrt(CTCON * hs * hkb * _sq(hkc) / ((1.0 - us) * h * _sq(hk)))
    cft = cf_turbulent(hk, rt)
    cfl = cf_laminar(hk, rt)
    if lam:
        cf = cfl
    elif wake:
        cf = 0.0 * hk
    else:
        cf = _max(cft, cfl)
    # dissipation 2 CD / H*
    di_lam = di_laminar(hk, rt)
    if lam:
        di = di_lam
    else:
        grt = np.log(rt)
        hmin = 1.0 + 2.1 / grt
        dfac = 0.5 + 0.5 * np.tanh((hk - 1.0) / (hmin - 1.0))
        di_wall = 0.0 * hk if wake else 0.5 * cft * us * 2.0 / hs * dfac
        di_outer = s * s * (0.995 - us) * 2.0 / hs + 0.15 * _sq(0.995 - us) / rt * 2.0 / hs
        di = di_wall + di_outer
        if kind == TURBULENT_KIND:
            di = _max(di, di_lam)
        if wake:
            di = 2.0 * _max(di, di_laminar_wake(hk, rt))
    de = _min((3.15 + 1.72 / (hk - 1.0)) * theta + dstar, 12.0 * theta)
    out[S] = s
    out[THETA] = theta
    out[DSTAR] = dstar
    out[UE] = ue
    out[H] = h
    out[HK] = hk
    out[RT] = rt
    out[HS] = hs
    out[US] = us
    out[CQ] = cq
    out[CF] = cf
    out[DI] = di
    out[DE] = de


@jit
def _stations(theta, dstar, s, ue, re, kind):
    out = np.empty((len(theta), NSTATION), dtype=np.complex128)
    for i in range(len(theta)):
        station(out[i], s[i] + 0j, theta[i] + 0j, dstar[i] + 0j, ue[i] + 0j, re, kind[i])
    return out


_NAMES = ("s", "theta", "dstar", "ue", "h", "hk", "rt", "hs", "us", "cq", "cf", "di", "de")


def secondary(theta, dstar, s, ue, re, kind):
    """Secondary variables of stations (arrays broadcast; kind 1 laminar, 2 turbulent, 3 wake).

    Returns a dict of real arrays (scalars for scalar input) named as in `_NAMES`."""
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (theta, dstar, s, ue)),
                                 np.asarray(kind, dtype=np.int64))
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a.ravel()) for a in arrays]
    out = _stations(*flat[:4], float(re), flat[4]).real
    return {name: out[:, k].reshape(shape) for k, name in enumerate(_NAMES)}
