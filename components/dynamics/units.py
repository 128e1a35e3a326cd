"""Conversions between SI and the units DAVE-ML files and NASA's check cases declare (S-119 unit
names: ft, ft_s, ft2, slug, slugft2, lbf, ftlbf, deg, deg_s, ...). Exact factors (ft = 0.3048 m,
lbf = 4.4482216152605 N, slug = lbf s^2 / ft)."""
from __future__ import annotations

import numpy as np

FT = 0.3048
LBF = 4.4482216152605
SLUG = LBF / FT  # kg
DEG = np.pi / 180.0

# unit name -> SI value of one unit
FACTORS = {"m": 1.0, "ft": FT, "ft_s": FT, "ft_s2": FT, "m_s": 1.0, "ft2": FT**2, "m2": 1.0,
           "slug": SLUG, "kg": 1.0, "slugft2": SLUG * FT**2, "kgm2": 1.0, "lbf": LBF, "N": 1.0,
           "ftlbf": FT * LBF, "lb": LBF, "Nm": 1.0, "deg": DEG, "rad": 1.0, "deg_s": DEG, "rad_s": 1.0, "nd": 1.0,
           "_rad": 1.0, "pct": 1.0, "lbf_ft2": LBF / FT**2, "slug_ft3": SLUG / FT**3, "s": 1.0,
           "": 1.0, "nmi_h": 1852.0 / 3600.0, "dgR": 5.0 / 9.0, "ft_min": FT / 60.0, "frac": 1.0}


class UnitError(ValueError):
    """A unit name this project does not know."""


def factor(unit: str) -> float:
    try:
        return FACTORS[unit]
    except KeyError:
        raise UnitError(f"unknown unit '{unit}' (known: {', '.join(sorted(k for k in FACTORS if k))})") from None


def to_si(value, unit: str):
    return value * factor(unit)


def from_si(value, unit: str):
    return value / factor(unit)
