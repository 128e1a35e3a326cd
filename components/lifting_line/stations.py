"""Lifting-line stations of an aircraft from its surfaces and section polars."""
from __future__ import annotations

import dataclasses

import numpy as np

from components.geometry.airfoils import PolarTable
from components.geometry.aircraft import aircraft_distributions
from components.geometry.surface import SurfaceGeometry, lifting_line_stations, planform_properties

from .polars import LinearPolar, SectionPolar, extended_polar
from .solver import DEG, LiftingLineError, StationSet, section_axes

LIFTING_ROLES = ("wing", "htail", "vtail", "canard", "fin")


def section_polar(surf: SurfaceGeometry, index: int, aspect_ratio: float, cache: dict | None = None,
                  polar_source=None):
    """The section's polar; identical tables on one surface share one object (evaluated once per solve).

    polar_source(surface, section index) -> ((PolarTable, Re), ...) computes tables for a section that
    has none (fidelity.airfoil.method viscous_panel); configured tables take precedence."""
    cache = {} if cache is None else cache
    tables = surf.section_polars[index] if surf.section_polars else ()
    if not tables and surf.airfoils and isinstance(surf.airfoils[index], PolarTable):
        tables = ((surf.airfoils[index], 1.0),)
    if not tables and polar_source is not None:
        tables = polar_source(surf, index)
    if tables:
        key = (tuple((id(t), re) for t, re in tables), round(aspect_ratio, 9))
        if key not in cache:
            cache[key] = SectionPolar([extended_polar(t, re, aspect_ratio) for t, re in tables],
                                      name=f"{surf.name}[{index}]")
        return cache[key]
    raise LiftingLineError(f"surface '{surf.name}' section {index}: the lifting line needs section polars "
                           "(sections[].polars: [{file, re}], or a polar-table airfoil), or fidelity.airfoil "
                           "{method: viscous_panel} to compute them from the section shape")


def section_polars(surfaces: dict[str, SurfaceGeometry], polar_source=None) -> dict[str, list]:
    """The polar of every section of every lifting-line surface (see section_polar): the airfoil
    stage's product, which the lifting line blends onto its stations."""
    out, cache = {}, {}
    for name, surf in surfaces.items():
        if surf.role in LIFTING_ROLES:
            ar = planform_properties(surf.le, surf.chord, surf.symmetric).aspect_ratio
            out[name] = [section_polar(surf, i, ar, cache, polar_source) for i in range(surf.n_sections)]
    return out


def station_polars(st: StationSet, polars: dict[str, list]) -> tuple:
    """(polar_a, polar_b, weight) per station: each station blends the polars of its bounding sections."""
    return tuple((polars[st.names[k]][i], polars[st.names[k]][i + 1], w)
                 for k, i, w in zip(st.surface, st.section_index, st.section_weight))


def flap_effectiveness(hinge: float) -> tuple[float, float]:
    """Thin-airfoil theory of a plain flap hinged at x/c = hinge (Glauert; Abbott & von Doenhoff,
    "Theory of Wing Sections", sec. 5.4): the section's zero-lift angle moves by -tau delta,
    tau = 1 - (theta_h - sin theta_h) / pi, and its quarter-chord moment changes by
    dcm/ddelta = -sin(theta_h) (1 - cos theta_h) / 2 per rad, theta_h = arccos(1 - 2 hinge).
    The same camber-line rotation the vortex lattice applies aft of the hinge, so both branches see one
    control model; it is inviscid (no gap, no boundary-layer loss of effectiveness)."""
    theta = np.arccos(1.0 - 2.0 * hinge)
    return 1.0 - (theta - np.sin(theta)) / np.pi, -0.5 * np.sin(theta) * (1.0 - np.cos(theta))


def control_arrays(controls, n: int):
    """(names, alpha shift per degree (n_controls, n), deg/deg, cm change per degree (n_controls, n)).

    A control of one name may span several surfaces (a stabilator on both tail halves); each station's
    shift is gain x tau on its span range, x sign_dup on the mirrored half, positive trailing edge down."""
    names = tuple(dict.fromkeys(name for name, *_ in controls))
    shift, cm = np.zeros((len(names), n)), np.zeros((len(names), n))
    for name, offset, st, ctl in controls:
        k = names.index(name)
        on = (st.eta >= ctl.eta_start - 1e-12) & (st.eta <= ctl.eta_end + 1e-12)
        sign = np.where(st.mirrored, float(ctl.sign_dup), 1.0) * ctl.gain * on
        tau, dcm = flap_effectiveness(ctl.hinge)
        rows = slice(offset, offset + len(st.chord))
        shift[k, rows] += tau * sign
        cm[k, rows] += dcm * DEG * sign
    return names, shift, cm


def build_stations(surfaces: dict[str, SurfaceGeometry], polar_override=None,
                   polar_source=None) -> tuple[StationSet, list[str]]:
    """Stations of every wing/tail surface (struts, juries and bodies are VLM-only), and the names left out.

    polar_override: a polar object used for every section instead of the configured ones (tests, studies).
    polar_source: computes tables for sections without configured ones (see section_polar).
    """
    dist = aircraft_distributions(surfaces)
    parts = {k: [] for k in ("left", "right", "cp", "chord", "width", "twist", "surface", "span", "index",
                             "weight", "eta")}
    names, skipped, controls = [], [], []  # controls: (name, station offset, Stations, ControlSpec)
    for name, surf in surfaces.items():
        if surf.role not in LIFTING_ROLES:
            skipped.append(name)
            continue
        st = lifting_line_stations(surf, dist[name])
        k = len(names)
        names.append(name)
        parts["left"].append(st.left_edge)
        parts["right"].append(st.right_edge)
        parts["cp"].append(st.quarter_chord)
        parts["chord"].append(st.chord)
        parts["width"].append(st.width)
        parts["twist"].append(st.twist)
        parts["surface"].append(np.full(len(st.chord), k))
        parts["index"].append(st.section_index)
        parts["weight"].append(st.section_weight)
        parts["eta"].append(st.eta)
        offset = sum(len(c) for c in parts["chord"][:-1])
        controls += [(ctl.name, offset, st, ctl) for ctl in surf.controls]
        d = st.right_edge - st.left_edge
        parts["span"].append(d / np.linalg.norm(d, axis=1, keepdims=True))
    if not names:
        raise LiftingLineError("no wing or tail surface for the lifting line")
    cat = {k: np.concatenate(v) for k, v in parts.items()}
    u_a, u_n, u_a0, u_n0 = section_axes(cat["span"], np.zeros(len(cat["chord"])))
    control_names, control_alpha, control_cm = control_arrays(controls, len(cat["chord"]))
    stations = StationSet(tuple(names), cat["left"], cat["right"], cat["cp"], cat["chord"], cat["width"],
                          cat["twist"], cat["surface"], (), (u_a0, u_n0, cat["span"]), cat["index"], cat["weight"],
                          control_names, control_alpha, control_cm, tuple(surfaces[n].role for n in names),
                          cat["eta"])
    if polar_override is not None:
        polars = {name: [polar_override] * surfaces[name].n_sections for name in names}
    else:
        polars = section_polars(surfaces, polar_source)
    return dataclasses.replace(stations, polars=station_polars(stations, polars)), skipped


__all__ = ["build_stations", "section_polars", "station_polars", "LinearPolar", "SectionPolar"]
