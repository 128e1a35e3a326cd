"""A configuration's aerodynamic deck (mdao.studies.deck) and mass block as a JSBSim aircraft file.

Frames: JSBSim's structural frame is x aft, y right, z up, the project's geometry axes, so locations
go across unchanged (metres). The aerodynamic reference and the centre of mass are both the configured
cg, as the deck's moments are. Forces: the project's simulator applies the deck's lift and drag in wind
axes and its side force along the body y axis (components.dynamics.models.DaveAero); in JSBSim's wind
axes that same force is DRAG = CD - CY sin(beta), SIDE = CY cos(beta), LIFT = CL, so both simulators
apply the same force. Moments are body axes (ROLL, PITCH, YAW). Rates enter as p b/2V, q c/2V, r b/2V
(JSBSim's aero/bi2vel, aero/ci2vel). Controls are properties fcs/<name>-deg (deg, trailing edge down on
the right). Tables hold their end values outside their ranges, as the DAVE-ML deck does. No engine and
no ground contacts: the file is for flight, not for taxiing.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .jsonout import write_atomic

AXIS = {"CL": "LIFT", "Cl_b": "ROLL", "Cm_b": "PITCH", "Cn_b": "YAW"}
LENGTH = {"Cl_b": "metrics/bw-ft", "Cm_b": "metrics/cbarw-ft", "Cn_b": "metrics/bw-ft"}
RATE = {"p_hat": ("aero/bi2vel", "velocities/p-aero-rad_sec"), "q_hat": ("aero/ci2vel", "velocities/q-aero-rad_sec"),
        "r_hat": ("aero/bi2vel", "velocities/r-aero-rad_sec"), "alphadot_hat": ("aero/ci2vel", "aero/alphadot-rad_sec")}


def _table_1d(var: str, x, y) -> str:
    rows = "\n".join(f"            {a:.9g} {v:.9g}" for a, v in zip(x, y))
    return f"<table><independentVar>{var}</independentVar><tableData>\n{rows}\n          </tableData></table>"


def _table_2d(row_var: str, col_var: str, rows_x, cols_x, values) -> str:
    head = "            " + " ".join(f"{c:.9g}" for c in cols_x)
    body = "\n".join("            " + f"{a:.9g} " + " ".join(f"{v:.9g}" for v in line) for a, line in zip(rows_x, values))
    return (f'<table><independentVar lookup="row">{row_var}</independentVar>'
            f'<independentVar lookup="column">{col_var}</independentVar><tableData>\n{head}\n{body}\n'
            "          </tableData></table>")


def _coefficient_function(name: str, coefficient: str, deck) -> str:
    """The sum of a coefficient's tables (no dynamic pressure, area or length): aero/coefficient/<name>."""
    terms = [_table_1d("aero/alpha-deg", deck.alphas, deck.base[coefficient]),
             _table_2d("aero/alpha-deg", "aero/beta-deg", deck.table_alphas["beta"], deck.betas,
                       deck.sideslip[coefficient])]
    for control, values in deck.deflections.items():
        terms.append(_table_2d("aero/alpha-deg", f"fcs/{control}-deg", deck.table_alphas[control], values,
                               deck.increments[control][coefficient]))
    for rate, (scale, prop) in RATE.items():
        if rate not in deck.rates:
            continue
        alphas = deck.table_alphas.get(rate, deck.alphas)
        terms.append(f"<product><property>{scale}</property><property>{prop}</property>"
                     f"{_table_1d('aero/alpha-deg', alphas, deck.rates[rate][coefficient])}</product>")
    body = "\n          ".join(terms)
    return f'    <function name="aero/coefficient/{name}">\n      <sum>\n          {body}\n      </sum>\n    </function>'


def write_jsbsim(deck, ac, folder: Path) -> Path:
    """folder/<name>/<name>.xml, JSBSim's aircraft layout (set the aircraft path to `folder`)."""
    ref, mass = deck.reference, ac.si.mass
    cg = np.asarray(mass.cg, float)
    i = mass.inertia
    controls = "\n".join(f'    <property value="0">fcs/{c}-deg</property>' for c in deck.deflections)
    coefficients = "\n".join(_coefficient_function(k, k, deck) for k in ("CL", "CD", "CY", "Cl_b", "Cm_b", "Cn_b"))

    def force(axis: str, expression: str) -> str:
        return (f'    <axis name="{axis}">\n      <function name="aero/force/{axis.lower()}">\n        <product>'
                "<property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>"
                f"{expression}</product>\n      </function>\n    </axis>")

    axes = [force("LIFT", "<property>aero/coefficient/CL</property>"),
            force("DRAG", "<difference><property>aero/coefficient/CD</property><product>"
                          "<property>aero/coefficient/CY</property><sin><property>aero/beta-rad</property></sin>"
                          "</product></difference>"),
            force("SIDE", "<property>aero/coefficient/CY</property><cos><property>aero/beta-rad</property></cos>")]
    for k in ("Cl_b", "Cm_b", "Cn_b"):
        axes.append(force(AXIS[k], f"<property>{LENGTH[k]}</property><property>aero/coefficient/{k}</property>"))
    xyz = f"<x> {cg[0]:.9g} </x> <y> {cg[1]:.9g} </y> <z> {cg[2]:.9g} </z>"
    text = f"""<?xml version="1.0"?>
<fdm_config name="{ac.name}" version="2.0" release="ALPHA">
  <fileheader>
    <author> mdao-aero </author>
    <description> {ac.name}: the aerodynamic deck of {deck.model}, and the configuration's mass block.
      Tables hold their end values outside their ranges; {'; '.join(f'{k}: {v}' for k, v in deck.sources.items())}
    </description>
  </fileheader>
  <metrics>
    <wingarea unit="M2"> {ref['area']:.9g} </wingarea>
    <wingspan unit="M"> {ref['span']:.9g} </wingspan>
    <chord unit="M"> {ref['chord']:.9g} </chord>
    <htailarea unit="M2"> 0 </htailarea> <htailarm unit="M"> 0 </htailarm>
    <vtailarea unit="M2"> 0 </vtailarea> <vtailarm unit="M"> 0 </vtailarm>
    <location name="AERORP" unit="M"> {xyz} </location>
    <location name="EYEPOINT" unit="M"> {xyz} </location>
    <location name="VRP" unit="M"> {xyz} </location>
  </metrics>
  <mass_balance negated_crossproduct_inertia="false">
    <ixx unit="KG*M2"> {i.Ixx:.9g} </ixx> <iyy unit="KG*M2"> {i.Iyy:.9g} </iyy> <izz unit="KG*M2"> {i.Izz:.9g} </izz>
    <ixz unit="KG*M2"> {i.Ixz:.9g} </ixz>
    <emptywt unit="KG"> {mass.mass:.9g} </emptywt>
    <location name="CG" unit="M"> {xyz} </location>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <flight_control name="fcs">
{controls}
  </flight_control>
  <aerodynamics>
{coefficients}
{chr(10).join(axes)}
  </aerodynamics>
</fdm_config>
"""
    target = Path(folder) / ac.name
    target.mkdir(parents=True, exist_ok=True)
    path = target / f"{ac.name}.xml"
    write_atomic(path, text)
    return path
