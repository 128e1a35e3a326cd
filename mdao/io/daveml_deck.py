"""DAVE-ML 2.0 files of a configuration for the simulator and other tools: the aerodynamic deck
(mdao.studies.deck.Deck) and the inertia model (the configuration's mass block), with AIAA S-119
standard names, SI units (m, m_s, m2, kg, kgm2), angles in deg, rates in rad_s."""
from __future__ import annotations

import datetime
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from .jsonout import write_atomic

HEADER = """<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE DAVEfunc PUBLIC "-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN"
  "http://www.daveml.org/DTDs/2p0/DAVEfunc.dtd">
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
"""
MATH = 'xmlns="http://www.w3.org/1998/Math/MathML"'


def _numbers(values) -> str:
    return ", ".join(f"{float(v):.9g}" for v in np.ravel(values))


def _variable(name, var_id, units, description, value=None, output=False, calculation=None, standard=False) -> str:
    initial = f' initialValue="{value:.9g}"' if value is not None else ""
    body = [f'  <variableDef name="{name}" varID="{var_id}" units="{units}"{initial}>',
            f"    <description>{escape(description)}</description>"]
    if calculation is not None:
        body += ["    <calculation>", f"      <math {MATH}>", f"        {calculation}", "      </math>",
                 "    </calculation>"]
    if output:
        body.append("    <isOutput/>")
    if standard:
        body.append("    <isStdAIAA/>")
    body.append("  </variableDef>")
    return "\n".join(body)


def _apply(op: str, *args: str) -> str:
    return f"<apply><{op}/>{''.join(args)}</apply>"


def _ci(var_id: str) -> str:
    return f"<ci>{var_id}</ci>"


def _header(name: str, description: str, notes: list[str]) -> str:
    today = datetime.date.today().isoformat()
    lines = [f'  <fileHeader name="{escape(name)}">', '    <author name="mdao-aero" org="this project"/>',
             f'    <creationDate date="{today}"/>', f"    <description>{escape(description)}</description>"]
    lines += [f'    <modificationRecord modID="{chr(65 + i)}" date="{today}"><description>{escape(n)}</description>'
              "</modificationRecord>" for i, n in enumerate(notes)]
    lines.append("  </fileHeader>")
    return "\n".join(lines)


def write_deck(deck, path: Path) -> Path:
    """The deck as one DAVE-ML file: inputs, breakpoints, one gridded table per coefficient and part, the
    S-119 outputs as their sums (see mdao.studies.deck)."""
    from mdao.studies.deck import BODY, S119

    notes = [f"table {k}: {v}" for k, v in deck.sources.items()]
    notes += [f"alpha {a:g} deg left out of every table: {why}" for a, why in deck.left_out]
    notes.append(f"content key {deck.key}: the configuration, the files it reads and the deck settings")
    out = [HEADER, _header(f"{deck.name} aerodynamic deck",
                           f"Aerodynamic deck of configuration '{deck.name}' from {deck.model}. Lift and drag in wind "
                           "axes, side force and moments in body axes (x forward, z down), moments about the configured "
                           "centre of mass.", notes)]
    ref = deck.reference
    out += [
        _variable("trueAirspeed", "vt", "m_s", "true airspeed", standard=True),
        _variable("angleOfAttack", "alpha", "deg", "angle of attack", standard=True),
        _variable("angleOfSideslip", "beta", "deg", "angle of sideslip, wind from the right positive", standard=True),
        _variable("bodyAngularRate_Roll", "p", "rad_s", "body roll rate", 0.0, standard=True),
        _variable("bodyAngularRate_Pitch", "q", "rad_s", "body pitch rate", 0.0, standard=True),
        _variable("bodyAngularRate_Yaw", "r", "rad_s", "body yaw rate", 0.0, standard=True),
        _variable("angleOfAttackRate", "adot", "rad_s", "time rate of the angle of attack (the simulator solves "
                  "for it with the accelerations this model gives)", 0.0),
    ]
    for c in deck.deflections:
        out.append(_variable(c, f"d_{c}", "deg", f"control {c}, trailing edge down on the right-hand side", 0.0))
    out += [_variable("referenceWingArea", "sref", "m2", "reference area", ref["area"], output=True, standard=True),
            _variable("referenceWingSpan", "bref", "m", "reference span", ref["span"], output=True, standard=True),
            _variable("referenceWingChord", "cref", "m", "reference chord", ref["chord"], output=True, standard=True)]
    speed = _apply("max", _ci("vt"), "<cn>0.1</cn>")
    out += [_variable("p_hat", "p_hat", "nd", "p b / 2V",
                      calculation=_apply("divide", _apply("times", _ci("p"), _ci("bref")), _apply("times", "<cn>2</cn>", speed))),
            _variable("q_hat", "q_hat", "nd", "q c / 2V",
                      calculation=_apply("divide", _apply("times", _ci("q"), _ci("cref")), _apply("times", "<cn>2</cn>", speed))),
            _variable("r_hat", "r_hat", "nd", "r b / 2V",
                      calculation=_apply("divide", _apply("times", _ci("r"), _ci("bref")), _apply("times", "<cn>2</cn>", speed))),
            _variable("alphadot_hat", "alphadot_hat", "nd", "alpha-dot c / 2V",
                      calculation=_apply("divide", _apply("times", _ci("adot"), _ci("cref")),
                                         _apply("times", "<cn>2</cn>", speed)))]
    functions = []
    for k in BODY:
        terms = [_ci(f"{k}_base"), _ci(f"{k}_beta")]
        out.append(_variable(f"{k}_base", f"{k}_base", "nd", f"{k} at beta 0, controls at zero, no rotation"))
        functions.append((f"{k}_base", ("alpha",), ("ALPHA",), deck.base[k]))
        out.append(_variable(f"{k}_beta", f"{k}_beta", "nd", f"{k} increment of sideslip"))
        functions.append((f"{k}_beta", ("alpha", "beta"), ("ALPHA_beta", "BETA"), deck.sideslip[k]))
        for c in deck.deflections:
            vid = f"{k}_d_{c}"
            out.append(_variable(vid, vid, "nd", f"{k} increment of {c}"))
            functions.append((vid, ("alpha", f"d_{c}"), (f"ALPHA_{c}", f"DELTA_{c}"), deck.increments[c][k]))
            terms.append(_ci(vid))
        for rate in deck.rates:
            vid = f"{k}_{rate}"
            out.append(_variable(vid, vid, "nd", f"d{k}/d{rate}"))
            own = rate in deck.table_alphas  # the alpha-dot table has its own alpha range
            functions.append((vid, ("alpha",), (f"ALPHA_{rate}" if own else "ALPHA",), deck.rates[rate][k]))
            terms.append(_apply("times", _ci(vid), _ci(rate)))
        out.append(_variable(S119[k], k, "nd", f"total {k}", output=True, standard=True,
                             calculation=_apply("plus", *terms)))
    out.append(f'  <breakpointDef name="alpha" bpID="ALPHA" units="deg"><bpVals>{_numbers(deck.alphas)}</bpVals>'
               "</breakpointDef>")
    for name, values in deck.table_alphas.items():
        out.append(f'  <breakpointDef name="alpha of the {name} table" bpID="ALPHA_{name}" units="deg"><bpVals>'
                   f"{_numbers(values)}</bpVals></breakpointDef>")
    out.append(f'  <breakpointDef name="beta" bpID="BETA" units="deg"><bpVals>{_numbers(deck.betas)}</bpVals>'
               "</breakpointDef>")
    for c, values in deck.deflections.items():
        out.append(f'  <breakpointDef name="{c}" bpID="DELTA_{c}" units="deg"><bpVals>{_numbers(values)}</bpVals>'
                   "</breakpointDef>")
    for vid, inputs, bps, table in functions:
        refs = "".join(f'<independentVarRef varID="{i}" extrapolate="neither"/>' for i in inputs)
        bp = "".join(f'<bpRef bpID="{b}"/>' for b in bps)
        out.append(f'  <function name="{vid}">{refs}<dependentVarRef varID="{vid}"/><functionDefn name="{vid}_fn">'
                   f'<griddedTableDef><breakpointRefs>{bp}</breakpointRefs><dataTable>{_numbers(table)}</dataTable>'
                   "</griddedTableDef></functionDefn></function>")
    out.append("</DAVEfunc>\n")
    write_atomic(path, "\n".join(out))
    return Path(path)


def write_inertia(name: str, mass, path: Path) -> Path:
    """The configuration's mass block (SI) as an S-119 inertia model."""
    i = mass.inertia
    out = [HEADER, _header(f"{name} inertia", f"Mass and inertia of configuration '{name}' (its mass block).", []),
           _variable("totalMass", "mass", "kg", "total mass", mass.mass, output=True, standard=True),
           _variable("bodyMomentOfInertia_Roll", "ixx", "kgm2", "Ixx", i.Ixx, output=True, standard=True),
           _variable("bodyMomentOfInertia_Pitch", "iyy", "kgm2", "Iyy", i.Iyy, output=True, standard=True),
           _variable("bodyMomentOfInertia_Yaw", "izz", "kgm2", "Izz", i.Izz, output=True, standard=True),
           _variable("bodyProductOfInertia_ZX", "ixz", "kgm2", "Ixz", i.Ixz, output=True, standard=True),
           "</DAVEfunc>\n"]
    write_atomic(path, "\n".join(out))
    return Path(path)
