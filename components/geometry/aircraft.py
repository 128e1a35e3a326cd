"""Meshes of a whole aircraft: every surface, with strip edges where members attach, plus body plates."""
from __future__ import annotations

import dataclasses

from .bodies import PLATE_CHORDWISE, PLATE_SPANWISE, body_plates
from .surface import SpanDistribution, SurfaceGeometry, SurfaceMesh, span_distribution, surface_mesh


def attachment_breaks(surfaces: dict[str, SurfaceGeometry]) -> dict[str, list[float]]:
    """Host name -> stations (eta) where a strut or jury end meets it."""
    breaks: dict[str, list[float]] = {name: [] for name in surfaces}
    for surf in surfaces.values():
        for spec in surf.attach:
            if spec.host in breaks:
                breaks[spec.host].append(spec.eta)
    return breaks


def aircraft_distributions(surfaces: dict[str, SurfaceGeometry]) -> dict[str, SpanDistribution]:
    breaks = attachment_breaks(surfaces)
    return {name: span_distribution(s.le, s.spanwise, s.spacing, breaks[name]) for name, s in surfaces.items()}


def refined(surfaces: dict[str, SurfaceGeometry], factor: int) -> dict[str, SurfaceGeometry]:
    """The surfaces with `factor` times their chordwise and spanwise panels (mesh studies)."""
    if factor == 1:
        return surfaces
    return {name: dataclasses.replace(s, chordwise=s.chordwise * factor, spanwise=s.spanwise * factor)
            for name, s in surfaces.items()}


def aircraft_meshes(surfaces: dict[str, SurfaceGeometry], bodies=(), body_model: str = "plates",
                    distributions: dict[str, SpanDistribution] | None = None, refinement: int = 1) -> list[SurfaceMesh]:
    """Lattice meshes of all surfaces (and body plates when body_model == 'plates'); refinement
    multiplies every surface's and plate's panel counts (mesh studies; distributions must be None)."""
    surfaces = refined(surfaces, refinement)
    dist = distributions or aircraft_distributions(surfaces)
    meshes = [surface_mesh(s, dist[name]) for name, s in surfaces.items()]
    if body_model == "plates":
        for body in bodies:
            meshes.extend(surface_mesh(p) for p in body_plates(body, PLATE_CHORDWISE * refinement,
                                                                PLATE_SPANWISE * refinement))
    return meshes
