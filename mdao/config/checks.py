"""Physical checks that need more than one field: every problem is returned, none raised.

Tolerances (stated here and in the messages):
- a strut or jury end meets another surface or body when its leading-edge point is within
  END_TOLERANCE_CHORDS x its own chord at that end of that surface's planform (or inside the body);
- a symmetric surface may not reach below y = -SYMMETRY_TOLERANCE x reference span;
- two consecutive sections closer than SEGMENT_TOLERANCE x reference span in y-z have a zero-length segment;
- two surfaces coincide when every section agrees within SEGMENT_TOLERANCE x reference span.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from components.geometry.surface import SurfaceGeometry, point_on_surface, resolve_order

from .loader import Problem, format_path
from .schema import FREE, Aircraft

END_TOLERANCE_CHORDS = 0.10
SYMMETRY_TOLERANCE = 1e-6
SEGMENT_TOLERANCE = 1e-6
FOLD_LIMIT_DEG = 90.0


def check_aircraft(ac: Aircraft, surfaces: dict[str, SurfaceGeometry], line: Callable, file: str, data) -> list[Problem]:
    problems: list[Problem] = []

    def add(loc: tuple, reason: str):
        problems.append(Problem(file, format_path(loc, data), line(loc), reason))

    b_ref = ac.reference.span
    names = [s.name for s in ac.surfaces] + [b.name for b in ac.bodies]
    for i, surf in enumerate(ac.surfaces):
        if names.index(surf.name) != i:
            add(("surfaces", i, "name"), f"name '{surf.name}' is used twice; surface and body names must be unique")
        _check_sections(surf, i, b_ref, add)
        ctl_names = [c.name for c in surf.controls]
        for k, name in enumerate(ctl_names):
            if ctl_names.index(name) != k:
                add(("surfaces", i, "controls", k, "name"), f"control '{name}' is defined twice on this surface")
    for j, body in enumerate(ac.bodies):
        if names.index(body.name) != len(ac.surfaces) + j:
            add(("bodies", j, "name"), f"name '{body.name}' is used twice; surface and body names must be unique")
    for key in ("laminar_fraction", "interference"):
        for part in getattr(ac.fidelity.drag, key):
            if part not in names:
                add(("fidelity", "drag", key, part), f"'{part}' is not a surface or body of this aircraft "
                    f"({', '.join(names)})")
    _check_size(ac, add)
    _check_altitude(ac, add)
    if not surfaces or problems:
        return problems  # attachments and overlaps are only meaningful on well-formed surfaces
    _check_reference(ac, surfaces, add)
    _check_coincident(ac, surfaces, b_ref, add)
    _check_attachments(ac, surfaces, add)
    return problems


# Memory of the solvers: the lattice peaks at about 22 bytes per panel pair (measured in issue 24: 6400
# panels take 0.9 GB, the influence matrix, its factors and the unit solutions' induced velocities); the
# lifting line keeps two (n, n, 3) float velocity tensors and its Jacobian, 56 bytes per station pair by
# count. With headroom:
LATTICE_BYTES_PER_PAIR = 40
LINE_BYTES_PER_PAIR = 80
MEMORY_LIMIT_GB = 8.0  # default; MDAO_MEMORY_LIMIT_GB (or mdao --memory-limit) raises it


def memory_limit_gb() -> float:
    import os

    try:
        return float(os.environ.get("MDAO_MEMORY_LIMIT_GB", MEMORY_LIMIT_GB))
    except ValueError:
        return MEMORY_LIMIT_GB


def _check_size(ac: Aircraft, add):
    """Refuse, before any allocation, a mesh whose solve would need more memory than the limit: the
    estimate and the limit are in the message, on the surface with the most panels."""
    from components.geometry.bodies import PLATE_CHORDWISE, PLATE_SPANWISE

    panels, stations = [], []
    for surf in ac.surfaces:
        halves = 2 if surf.symmetric else 1
        panels.append(surf.panels.chordwise * surf.panels.spanwise * halves)
        stations.append(surf.panels.spanwise * halves)
    plates = sum(2 * PLATE_CHORDWISE * PLATE_SPANWISE * (2 if b.symmetric else 1) for b in ac.bodies)
    n_panels, n_stations = sum(panels) + plates, sum(stations)
    # counts clamped before squaring: a count of 1e300 is refused as too large, not by a float overflow
    need = max(LATTICE_BYTES_PER_PAIR * min(float(n_panels), 1e12) ** 2,
               LINE_BYTES_PER_PAIR * min(float(n_stations), 1e12) ** 2) / 1e9
    limit = memory_limit_gb()
    if need > limit and panels:
        i = int(max(range(len(panels)), key=panels.__getitem__))
        add(("surfaces", i, "panels"), f"{n_panels} lattice panels ({n_stations} lifting-line stations) in all need "
            f"about {need:,.1f} GB, over the {limit:g} GB limit (mdao --memory-limit GB, or MDAO_MEMORY_LIMIT_GB, "
            "raises it)")


def _check_reference(ac: Aircraft, surfaces: dict[str, SurfaceGeometry], add):
    """The reference area, span and chord within a factor of 100 of the main wing's own: a reference of
    another aircraft (or a mistyped unit) gives coefficients that are finite and absurd (a CL of 3335
    was accepted silently)."""
    from components.geometry.surface import planform_properties

    wings = [s for s in surfaces.values() if s.role == "wing"] or [s for s in surfaces.values() if s.role != "body"]
    if not wings:
        return
    props = planform_properties(wings[0].le, wings[0].chord, wings[0].symmetric)
    for key, own, power in (("area", props.area, 2), ("span", props.projected_span, 1), ("chord", props.mac, 1)):
        given = getattr(ac.reference, key)
        if own > 0 and not 0.01 <= given / own <= 100:
            add(("reference", key), f"{given:g} is {given / own:.3g} times the own value of wing '{wings[0].name}' "
                f"({own:.4g} {'length^2' if power == 2 else 'length'}): the reference belongs to the wing, within "
                "a factor of 100")


def _check_altitude(ac: Aircraft, add):
    """The flight altitude within the ISA 1976 model's range (which `analyze` would otherwise refuse)."""
    from components.atmosphere.isa import H_MAX, H_MIN

    if ac.flight.altitude is None:
        return
    per_metre = 1 / 0.3048 if ac.units.length == "ft" else 1.0
    metres = ac.flight.altitude / per_metre
    if not H_MIN <= metres <= H_MAX:
        add(("flight", "altitude"), f"{ac.flight.altitude:g} {ac.units.length} is outside the ISA model's range "
            f"{H_MIN * per_metre:g} .. {H_MAX * per_metre:g} {ac.units.length}")


def _check_sections(surf, i: int, b_ref: float, add):
    le = np.array([s.le for s in surf.sections])
    if surf.symmetric:
        for j, y in enumerate(le[:, 1]):
            if y < -SYMMETRY_TOLERANCE * b_ref:
                add(("surfaces", i, "sections", j, "le"),
                    f"y = {y:g} < 0 on a symmetric surface: its sections describe the right half (y >= 0)")
        if np.all(np.abs(le[:, 1]) <= SYMMETRY_TOLERANCE * b_ref):
            add(("surfaces", i, "symmetric"),
                "every section lies in the plane y = 0, so the mirror image would coincide with it: set symmetric: false")
    d = np.diff(le[:, 1:], axis=0)
    lengths = np.sqrt(np.sum(d * d, axis=1))
    for j, length in enumerate(lengths):
        if length <= SEGMENT_TOLERANCE * b_ref:
            add(("surfaces", i, "sections", j + 1, "le"),
                f"same spanwise (y, z) position as section {j}: a zero-length segment has no area")
    for j in range(len(d) - 1):
        if lengths[j] > 0 and lengths[j + 1] > 0:
            cos_turn = float(d[j] @ d[j + 1] / (lengths[j] * lengths[j + 1]))
            turn = np.degrees(np.arccos(np.clip(cos_turn, -1, 1)))
            if turn > FOLD_LIMIT_DEG:
                add(("surfaces", i, "sections", j + 2, "le"),
                    f"sections fold back on themselves: the spanwise direction turns by {turn:.0f} deg "
                    f"(limit {FOLD_LIMIT_DEG:.0f}) between segments {j}-{j + 1} and {j + 1}-{j + 2}")


def _check_coincident(ac: Aircraft, surfaces, b_ref, add):
    items = list(surfaces.values())
    for a in range(len(items)):
        for b in range(a + 1, len(items)):
            sa, sb = items[a], items[b]
            if sa.le.shape == sb.le.shape and np.allclose(sa.le, sb.le, atol=SEGMENT_TOLERANCE * b_ref, rtol=0) \
                    and np.allclose(sa.chord, sb.chord, atol=SEGMENT_TOLERANCE * b_ref, rtol=0):
                add(("surfaces", b, "sections"), f"coincides with surface '{sa.name}': two lattices in one place are singular")


def _check_attachments(ac: Aircraft, surfaces: dict[str, SurfaceGeometry], add):
    names = list(surfaces)
    try:
        resolve_order(surfaces)
    except ValueError as exc:
        add(("surfaces",), str(exc))
        return
    for i, surf in enumerate(ac.surfaces):
        geom = surfaces[surf.name]
        attached_ends = set()
        if surf.name == FREE:
            add(("surfaces", i, "name"), f"'{FREE}' names a free end in attach lists; give the surface another name")
        for k, spec in enumerate(surf.attach):
            loc = ("surfaces", i, "attach", k)
            if spec.end in attached_ends:
                add(loc + ("end",), f"the {spec.end} end is attached twice")
            attached_ends.add(spec.end)
            if spec.surface == FREE:
                continue
            if spec.surface not in surfaces:
                add(loc + ("surface",), f"host surface '{spec.surface}' does not exist (surfaces: {', '.join(names)})")
                continue
            if spec.surface == surf.name:
                add(loc + ("surface",), "a surface cannot attach to itself")
                continue
            end_index = 0 if spec.end == "root" else -1
            host = surfaces[spec.surface]
            target = point_on_surface(host.le, host.chord, spec.eta, spec.xc)
            gap = float(np.sqrt(np.sum((geom.le[end_index] - target) ** 2)))
            tol = END_TOLERANCE_CHORDS * geom.chord[end_index]
            if gap > tol:
                add(loc, f"the {spec.end} leading edge {_fmt(geom.le[end_index])} is {gap:.3g} m from '{spec.surface}' "
                         f"at eta {spec.eta:g}, x/c {spec.xc:g} {_fmt(target)}; tolerance {tol:.3g} m "
                         f"({END_TOLERANCE_CHORDS:g} x the member chord)")
        if surf.role in ("strut", "jury"):
            for end, end_index, j in (("root", 0, 0), ("tip", -1, len(surf.sections) - 1)):
                if end in attached_ends or end in surf.free_ends:
                    continue
                tol = END_TOLERANCE_CHORDS * geom.chord[end_index]
                gap, nearest = _nearest_other(geom.le[end_index], surf.name, surfaces, ac)
                if gap > tol:
                    add(("surfaces", i, "sections", j, "le"),
                        f"{surf.role} {end} end {_fmt(geom.le[end_index])} meets no other surface or body: nearest is "
                        f"'{nearest}' at {gap:.3g} m; tolerance {tol:.3g} m ({END_TOLERANCE_CHORDS:g} x the member chord); "
                        f"attach: none (or {{end: {end}, surface: none}}) declares it free")


def _fmt(p) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in np.real(p)) + ") m"


def _nearest_other(point, own: str, surfaces: dict[str, SurfaceGeometry], ac: Aircraft) -> tuple[float, str]:
    best, best_name = np.inf, "none"
    for name, geom in surfaces.items():
        if name == own:
            continue
        d = planform_distance(point, geom)
        if d < best:
            best, best_name = d, name
    for body in ac.bodies:
        d = body_distance(point, body)
        if d < best:
            best, best_name = d, body.name
    return best, best_name


def planform_distance(point: np.ndarray, geom: SurfaceGeometry) -> float:
    """Distance from a point to a surface's flat planform (both halves if symmetric), m."""
    chord_vec = geom.chord[:, None] * np.array([1.0, 0.0, 0.0])
    halves = [np.array([1.0, 1.0, 1.0])] + ([np.array([1.0, -1.0, 1.0])] if geom.symmetric else [])
    best = np.inf
    for m in halves:
        le, te = geom.le * m, (geom.le + chord_vec) * m
        for j in range(geom.n_sections - 1):
            for tri in ((le[j], le[j + 1], te[j + 1]), (le[j], te[j + 1], te[j])):
                best = min(best, _point_triangle_distance(point, *tri))
    return best


def body_distance(point: np.ndarray, body) -> float:
    """How far a point lies outside a body of revolution (0 when inside or on it), m.

    The radius is max_diameter/2 over the constant section, tapering linearly to zero over the nose
    and tail lengths; the axis runs aft (+x) from `position`. Mirrored twins count when symmetric.
    """
    best = np.inf
    for sign in ((1.0, -1.0) if body.symmetric else (1.0,)):
        nose = np.array(body.position) * np.array([1.0, sign, 1.0])
        xi = point[0] - nose[0]
        radial = float(np.hypot(point[1] - nose[1], point[2] - nose[2]))
        if xi < 0:
            best = min(best, float(np.hypot(xi, radial)))
            continue
        if xi > body.length:
            best = min(best, float(np.hypot(xi - body.length, radial)))
            continue
        r_max = body.max_diameter / 2
        r = r_max
        if body.nose_length > 0:
            r = min(r, r_max * xi / body.nose_length)
        if body.tail_length > 0:
            r = min(r, r_max * (body.length - xi) / body.tail_length)
        best = min(best, max(0.0, radial - r))
    return best


def _point_triangle_distance(p, a, b, c) -> float:
    """Closest-point distance to triangle abc (Ericson, Real-Time Collision Detection, sec. 5.1.5)."""
    ab, ac_, ap = b - a, c - a, p - a
    d1, d2 = ab @ ap, ac_ @ ap
    if d1 <= 0 and d2 <= 0:
        return float(np.linalg.norm(ap))
    bp = p - b
    d3, d4 = ab @ bp, ac_ @ bp
    if d3 >= 0 and d4 <= d3:
        return float(np.linalg.norm(bp))
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        v = d1 / (d1 - d3)
        return float(np.linalg.norm(p - (a + v * ab)))
    cp = p - c
    d5, d6 = ab @ cp, ac_ @ cp
    if d6 >= 0 and d5 <= d6:
        return float(np.linalg.norm(cp))
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        w = d2 / (d2 - d6)
        return float(np.linalg.norm(p - (a + w * ac_)))
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return float(np.linalg.norm(p - (b + w * (c - b))))
    denom = 1.0 / (va + vb + vc)
    v, w = vb * denom, vc * denom
    if not np.isfinite(v + w):  # degenerate (zero-area) triangle: fall back to its edges' endpoints
        return float(min(np.linalg.norm(p - a), np.linalg.norm(p - b), np.linalg.norm(p - c)))
    return float(np.linalg.norm(p - (a + ab * v + ac_ * w)))
