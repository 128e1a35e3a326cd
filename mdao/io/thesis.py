"""Reader of the seed thesis's VSPAERO tables (mdao/data/sarode_thesis, copied from
../shared/reference/aircraft/thesis with its SOURCES.md), for `mdao compare`.

Names as printed: coefficients CL, CD, CS, Cl, Cm, Cn per (config, Mach, alpha); derivatives
<coefficient><variable> with variable a, b, p, q, r, M, u (Tables 4.7, 4.8: CL and CD; B.1, B.2: the
body-axis CFx..CMz of VSPAERO, whose axes are OpenVSP's geometry axes, x aft, y right, z up).
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from importlib import resources

VARIABLE = {"a": "alpha", "b": "beta", "p": "p", "q": "q", "r": "r", "M": "mach", "u": "u"}
# (x_ref, z_ref) of the thesis runs, ft, geometry axes (Appendix B headers; the SBW's is not printed)
MOMENT_REFERENCE_FT = {"tbw": (5.1068, -4.2840), "tbw2": (5.0931, -4.2695)}
# the reference's own notes (SOURCES.md): printed values that are not physical
NOT_PHYSICAL = {("4.1", "sbw", 0.7, 2.0, "Cm"), ("B.2", "sbw", 0.7, 2.5, "CMya"), ("B.1", "tbw2", 0.7, 2.5, "CFyb")}


@dataclass(frozen=True)
class ThesisValue:
    table: str
    config: str
    mach: float
    alpha: float
    quantity: str
    value: float

    @property
    def not_physical(self) -> bool:
        return (self.table, self.config, self.mach, self.alpha, self.quantity) in NOT_PHYSICAL


def thesis_values() -> list[ThesisValue]:
    """Every value of Tables 4.1-4.8, B.1 and B.2."""
    text = resources.files("mdao.data").joinpath("sarode_thesis", "sarode_vspaero_tables.csv").read_text()
    rows = csv.DictReader(line for line in text.splitlines() if line and not line.startswith("#"))
    return [ThesisValue(r["table"], r["config"], float(r["mach"]), float(r["alpha_deg"]), r["quantity"],
                        float(r["value"])) for r in rows]


def split_derivative(quantity: str) -> tuple[str, str]:
    """'CFza' -> ('CFz', 'alpha'); 'CLM' -> ('CL', 'mach')."""
    return quantity[:-1], VARIABLE[quantity[-1]]
