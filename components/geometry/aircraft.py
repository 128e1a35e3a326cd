"""Meshes of a whole aircraft: every surface, with strip edges where members attach, plus body plates."""
from __future__ import annotations

from .bodies import body_plates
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


def aircraft_meshes(surfaces: dict[str, SurfaceGeometry], bodies=(), body_model: str = "plates",
                    distributions: dict[str, SpanDistribution] | None = None) -> list[SurfaceMesh]:
    """Lattice meshes of all surfaces (and body plates when body_model == 'plates')."""
    dist = distributions or aircraft_distributions(surfaces)
    meshes = [surface_mesh(s, dist[name]) for name, s in surfaces.items()]
    if body_model == "plates":
        for body in bodies:
            meshes.extend(surface_mesh(p) for p in body_plates(body))
    return meshes
