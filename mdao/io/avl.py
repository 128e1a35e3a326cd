"""AVL's stability-derivative listing (the OPER menu's `ST` output), written from a stability study, and
a reader for it.

The layout and names are AVL 3.40's (`OUTTOT` and `DERMATS` in aoutput.f): the total-forces block
(CXtot ... Cn'tot, CLtot, CDtot in its "Standard axis orientation, X fwd, Z down"), then
"Stability-axis derivatives...": CLa ... Cnb per radian; CLp ... Cnr per unit p'b/2V, qc/2V, r'b/2V,
the stability-axis rates; each control numbered as AVL numbers them, `elevator d01`, with CLd01 ...
Cnd01 per degree; the neutral point Xnp and the spiral-stability ratio Clb Cnr / (Clr Cnb).
How this project's derivatives map onto AVL's:
- the rate derivatives are taken with respect to body rates here (components.stability); AVL's are
  with respect to stability-axis rates p' = p cos(alpha) + r sin(alpha), r' = r cos(alpha) - p sin(alpha),
  so d/dp' = cos(alpha) d/dp + sin(alpha) d/dr and d/dr' = cos(alpha) d/dr - sin(alpha) d/dp;
- AVL's control rows Cld, Cnd are body-axis moments (DERMATS writes DIR*CMT_D, not the stability-axis
  CMSAX_D it computes), so they are this project's CMx and CMz derivatives; CLd, CYd, Cmd as they are.
Values carry 10 decimals instead of AVL's 6 (so the file round-trips to 1e-9); every `name = value`
parser reads them the same. Not written, because a stability study does not compute them: the Trefftz
lines (CLff, CDff, CYff, e), CDvis and CDind, and the controls' CDffd and ed rows; the analysis JSON
has CDi and e. Lines AVL prints that this project has no value for are left out, never filled with zeros.
"""
from __future__ import annotations

import math
import re

from ..config.loader import length_factor

RULE = " " + "-" * 63
NUMBER = "{:15.10f}"
ROW_LABELS = (("CL", " z' force CL |"), ("CY", " y  force CY |"), ("Cl", " x' mom.  Cl'|"), ("Cm", " y  mom.  Cm |"),
              ("Cn", " z' mom.  Cn'|"))
CONTROL_SOURCE = {"CL": "CL", "CY": "CY", "Cl": "CMx", "Cm": "Cm", "Cn": "CMz"}


def stability_axis_rates(derivatives: dict, coefficient: str, alpha_deg: float) -> tuple[float, float, float]:
    """(dC/dp', dC/dq, dC/dr') of a coefficient from its body-rate derivatives ((coefficient, 'p'), ...)."""
    ca, sa = math.cos(math.radians(alpha_deg)), math.sin(math.radians(alpha_deg))
    p, q, r = (derivatives[(coefficient, v)] for v in ("p", "q", "r"))
    return ca * p + sa * r, q, ca * r - sa * p


def _fmt(value: float) -> str:
    return NUMBER.format(value)


def st_text(st) -> str:
    """The `ST` listing of a stability study (mdao.studies.stability.StabilityStudy). Rates and
    controls the model does not give (the lifting line has no Mach derivatives; every model has the
    rates) are left out with the rows that need them."""
    ac, r, ref = st.aircraft, st.result, st.result.reference
    L = length_factor(ac.config)
    b, d, alpha = r.base, r.derivatives, r.condition.alpha
    lines = [RULE, " Vortex Lattice Output -- Total Forces", "",
             f" Configuration: {ac.name} (mdao stability, {st.fidelity}, {r.compressibility}; lengths in "
             f"{ac.config.units.length})",
             f"     # Surfaces ={len(ac.surfaces):4d}", "",
             f"  Sref ={ref.area / L**2:12.5g}   Cref ={ref.chord / L:12.5g}   Bref ={ref.span / L:12.5g}",
             f"  Xref ={ref.point[0] / L:12.5g}   Yref ={ref.point[1] / L:12.5g}   Zref ={ref.point[2] / L:12.5g}", "",
             " Standard axis orientation,  X fwd, Z down", "",
             f" Run case: alpha {alpha:g} deg, beta {r.condition.beta:g} deg, Mach {r.mach:g}", "",
             f"  Alpha ={alpha:10.5f}     pb/2V ={0.0:10.5f}     p'b/2V ={0.0:10.5f}",
             f"  Beta  ={r.condition.beta:10.5f}     qc/2V ={0.0:10.5f}",
             f"  Mach  ={r.mach:10.3f}     rb/2V ={0.0:10.5f}     r'b/2V ={0.0:10.5f}", "",
             f"  CXtot ={_fmt(b['CFx'])}     Cltot ={_fmt(b['CMx'])}     Cl'tot ={_fmt(b['Cl'])}",
             f"  CYtot ={_fmt(b['CY'])}     Cmtot ={_fmt(b['Cm'])}",
             f"  CZtot ={_fmt(b['CFz'])}     Cntot ={_fmt(b['CMz'])}     Cn'tot ={_fmt(b['Cn'])}", "",
             f"  CLtot ={_fmt(b['CL'])}", f"  CDtot ={_fmt(b['CD'])}", ""]
    lines += [f"   {name:<16}={0.0:10.5f}" for name in r.controls]
    lines += [RULE, "", " Stability-axis derivatives...", "",
              " " * 18 + "           alpha" + " " * 4 + "            beta",
              " " * 18 + "-" * 16 + " " * 4 + "-" * 16]
    for c, label in ROW_LABELS:
        lines.append(f"{label}    {c}a ={_fmt(d[(c, 'alpha')])}    {c}b ={_fmt(d[(c, 'beta')])}")
    lines += ["", " " * 18 + "   roll rate  p'" + " " * 4 + "  pitch rate  q'" + " " * 4 + "    yaw rate  r'",
              " " * 18 + ("-" * 16 + " " * 4) * 2 + "-" * 16]
    rates = {c: stability_axis_rates(d, c, alpha) for c, _ in ROW_LABELS}
    for c, label in ROW_LABELS:
        p, q, rr = rates[c]
        lines.append(f"{label}    {c}p ={_fmt(p)}    {c}q ={_fmt(q)}    {c}r ={_fmt(rr)}")
    if r.controls:
        lines += ["", " " * 14 + "".join(f"    {name[:12]:<12} d{k + 1:02d} " for k, name in enumerate(r.controls)),
                  " " * 14 + "   " + "    ".join("-" * 16 for _ in r.controls)]
        for c, label in ROW_LABELS:
            source = CONTROL_SOURCE[c]
            lines.append(label + "".join(f"   {c}d{k + 1:02d} ={_fmt(d[(source, f'd:{name}')])}"
                                         for k, name in enumerate(r.controls)))
    lines += ["", f" Neutral point  Xnp ={_fmt(r.x_np / L)}"]
    clb, cnb = d[("Cl", "beta")], d[("Cn", "beta")]
    clr, cnr = rates["Cl"][2], rates["Cn"][2]
    if abs(clr * cnb) > 1e-12:
        lines += ["", f" Clb Cnr / Clr Cnb  ={_fmt(clb * cnr / (clr * cnb))}    (  > 1 if spirally stable )"]
    lines.append("")
    return "\n".join(lines)


_PAIR = re.compile(r"(?<![\w/'])([A-Za-z][A-Za-z0-9'/]*)\s*=\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?)")
_CONTROL = re.compile(r"(\S+)\s+d(\d+)\b")


def read_st(text: str) -> dict:
    """Every `name = value` of an AVL ST listing (the first occurrence of each name; Fortran D
    exponents read), plus `controls`: the control names in AVL's numbering (d01 -> index 0). The
    spiral ratio is under `spiral_ratio`. Raises ValueError when there is no derivative block."""
    if "Stability-axis derivatives" not in text:
        raise ValueError("no 'Stability-axis derivatives...' block: not an AVL ST listing")
    values: dict = {}
    for line in text.splitlines():
        if "Clb Cnr / Clr Cnb" in line:
            values["spiral_ratio"] = float(line.split("=")[1].split()[0])
            continue
        for name, number in _PAIR.findall(line):
            values.setdefault(name, float(number.replace("D", "E").replace("d", "e")))
    block = text.split("Stability-axis derivatives", 1)[1]
    controls: dict[int, str] = {}
    for line in block.splitlines():
        if "=" in line:
            continue
        for name, index in _CONTROL.findall(line):
            controls[int(index)] = name
    values["controls"] = [controls[k] for k in sorted(controls)]
    return values
