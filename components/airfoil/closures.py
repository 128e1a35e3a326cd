"""Integral boundary-layer closures (Drela & Giles 1987; Drela, XFOIL 6.9 BLVAR), incompressible.

Every function takes numpy arrays (real or complex, for complex-step Jacobians): branches test the
real part only, so a complex perturbation passes through the same branch. Lengths are per chord,
velocities per free-stream speed; `rt` is the momentum-thickness Reynolds number Re * ue * theta.
"""

from __future__ import annotations

import numpy as np

# G-beta locus and shear-lag constants (XFOIL BLPINI)
SCCON, GACON, GBCON, GCCON, DLCON = 5.6, 6.70, 0.75, 18.0, 0.9
CTRCON, CTRCEX, DUXCON = 1.8, 3.3, 1.0
CTCON = 0.5 / (GACON**2 * GBCON)
HK_MIN_WALL, HK_MIN_WAKE = 1.05, 1.00005


def _lt(a, b):
    return np.real(a) < np.real(b)


def _max(a, b):
    return np.where(_lt(a, b), b, a)


def _min(a, b):
    return np.where(_lt(a, b), a, b)


def hs_laminar(hk):
    """Kinetic-energy shape factor H* of laminar (Falkner-Skan) profiles."""
    tmp = hk - 4.35
    low = 0.0111 * tmp**2 / (hk + 1.0) - 0.0278 * tmp**3 / (hk + 1.0) + 1.528 - 0.0002 * (tmp * hk) ** 2
    high = 0.015 * tmp**2 / hk + 1.528
    return np.where(_lt(hk, 4.35), low, high)


def hs_turbulent(hk, rt):
    """H* of turbulent profiles (Swafford profiles as fitted in XFOIL's HST)."""
    hsmin, dhsinf = 1.5, 0.015
    ho = np.where(_lt(400.0, rt), 3.0 + 400.0 / rt, 4.0)
    rtz = _max(rt, 200.0)
    hr = (ho - hk) / (ho - 1.0)
    attached = (2.0 - hsmin - 4.0 / rtz) * hr**2 * 1.5 / (hk + 0.5) + hsmin + 4.0 / rtz
    grt = np.log(rtz)
    hdif = hk - ho
    rtmp = hk - ho + 4.0 / grt
    htmp = 0.007 * grt / rtmp**2 + dhsinf / hk
    separated = hdif**2 * htmp + hsmin + 4.0 / rtz
    return np.where(_lt(hk, ho), attached, separated)


def cf_laminar(hk, rt):
    tmp = (5.5 - hk) ** 3 / (hk + 1.0)
    low = (0.0727 * tmp - 0.07) / rt
    tmp2 = 1.0 - 1.0 / (hk - 4.5)
    high = (0.015 * tmp2**2 - 0.07) / rt
    return np.where(_lt(hk, 5.5), low, high)


def cf_turbulent(hk, rt):
    """Coles-type turbulent skin friction fit (XFOIL CFT), incompressible."""
    grt = _max(np.log(rt), 3.0)
    gex = -1.74 - 0.31 * hk
    arg = _max(-1.33 * hk, -20.0)
    thk = np.tanh(4.0 - hk / 0.875)
    cfo = 0.3 * np.exp(arg) * (grt / 2.3026) ** gex
    return cfo + 1.1e-4 * (thk - 1.0)


def di_laminar(hk, rt):
    """Laminar 2 CD / H*."""
    low = (0.00205 * _max(4.0 - hk, 0.0) ** 5.5 + 0.207) / rt
    hkb = hk - 4.0
    high = (-0.0016 * hkb**2 / (1.0 + 0.02 * hkb**2) + 0.207) / rt
    return np.where(_lt(hk, 4.0), low, high)


def di_laminar_wake(hk, rt):
    rcd = 1.10 * (1.0 - 1.0 / hk) ** 2 / hk
    return 2.0 * rcd / (hs_laminar(hk) * rt)


def amplification_rate(hk, theta, rt):
    """Envelope e^n amplification rate dn/dx (Drela & Giles 1987, XFOIL DAMPL)."""
    dgr = 0.08
    hmi = 1.0 / (hk - 1.0)
    aa = 2.492 * hmi**0.43
    bb = np.tanh(14.0 * hmi - 9.24)
    grcrit = aa + 0.7 * (bb + 1.0)
    gr = np.log10(rt)
    rnorm = (gr - (grcrit - dgr)) / (2.0 * dgr)
    rfac = np.where(_lt(rnorm, 1.0), 3.0 * rnorm**2 - 2.0 * rnorm**3, 1.0)
    rfac = np.where(_lt(rnorm, 0.0), 0.0, rfac)
    arg = 3.87 * hmi - 2.52
    dadr = 0.028 * (hk - 1.0) - 0.0345 * np.exp(-(arg**2))
    af = -0.05 + 2.7 * hmi - 5.5 * hmi**2 + 3.0 * hmi**3
    return rfac * af * dadr / theta


def secondary(theta, dstar, s, ue, re, kind):
    """Secondary variables at stations. kind: 1 laminar, 2 turbulent, 3 wake (arrays broadcast).

    s is the amplification exponent n (laminar) or sqrt(Ctau) (turbulent, wake)."""
    h = dstar / theta
    hk = _max(h, np.where(kind == 3, HK_MIN_WAKE, HK_MIN_WALL))
    rt = _max(re * ue * theta, 40.0)
    lam = kind == 1
    wake = kind == 3
    hs = np.where(lam, hs_laminar(hk), hs_turbulent(hk, rt))
    us = 0.5 * hs * (1.0 - (hk - 1.0) / (GBCON * h))
    us = np.where(~wake & _lt(0.95, us), 0.98, us)
    us = np.where(wake & _lt(0.99995, us), 0.99995, us)
    hkc = np.where(kind == 2, _max(hk - 1.0 - GCCON / rt, 0.01), hk - 1.0)
    hkb = hk - 1.0
    cq = np.sqrt(CTCON * hs * hkb * hkc**2 / ((1.0 - us) * h * hk**2))
    cft = cf_turbulent(hk, rt)
    cfl = cf_laminar(hk, rt)
    cf = np.where(lam, cfl, np.where(wake, 0.0 * hk, _max(cft, cfl)))
    # dissipation 2 CD / H*
    di_lam = di_laminar(hk, rt)
    grt = np.log(rt)
    hmin = 1.0 + 2.1 / grt
    dfac = 0.5 + 0.5 * np.tanh((hk - 1.0) / (hmin - 1.0))
    di_wall = np.where(wake, 0.0, 0.5 * cft * us * 2.0 / hs * dfac)
    s_sq = s * s
    di_outer = s_sq * (0.995 - us) * 2.0 / hs + 0.15 * (0.995 - us) ** 2 / rt * 2.0 / hs
    di_turb = di_wall + di_outer
    di_turb = np.where(kind == 2, _max(di_turb, di_lam), di_turb)
    di_turb = np.where(wake, 2.0 * _max(di_turb, di_laminar_wake(hk, rt)), di_turb)
    di = np.where(lam, di_lam, di_turb)
    de = _min((3.15 + 1.72 / (hk - 1.0)) * theta + dstar, 12.0 * theta)
    return dict(h=h, hk=hk, rt=rt, hs=hs, us=us, cq=cq, cf=cf, di=di, de=de, theta=theta,
                dstar=dstar, s=s, ue=ue)
