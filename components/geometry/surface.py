"""Lifting-surface geometry kernel: planform properties, design changes, attachments, meshes, stations.

Plain numpy, no OpenMDAO, complex-step safe (no abs/norm on design-dependent values), so the
OpenMDAO wrapper can differentiate it exactly by complex step.

Axes: geometry axes, x aft, y right, z up, lengths in metres inside the package; angles in degrees
at this interface. A surface's sections run root to tip. Its *spanwise coordinate* is the arclength
of the leading-edge polyline projected on the y-z plane (the member's own span, as OpenVSP measures
it): for a wing with small dihedral it is the semispan, for a strut the true length of the member.
"""
from __future__ import annotations

import dataclasses

from dataclasses import dataclass, field, replace

import numpy as np



@dataclass(frozen=True)
class ControlSpec:
    name: str
    eta_start: float
    eta_end: float
    hinge: float  # x/c
    gain: float
    sign_dup: int


@dataclass(frozen=True)
class AttachSpec:
    end: str  # "root" | "tip"
    host: str
    eta: float
    xc: float


@dataclass(frozen=True)
class SurfaceGeometry:
    """One lifting surface, SI. Arrays have one row per section, root to tip."""

    name: str
    role: str
    symmetric: bool
    le: np.ndarray  # (n_sec, 3) m
    chord: np.ndarray  # (n_sec,) m
    twist: np.ndarray  # (n_sec,) deg, nose up
    airfoils: tuple = ()  # Airfoil | PolarTable per section
    chordwise: int = 1
    spanwise: int = 1
    spacing: str = "cosine"
    controls: tuple[ControlSpec, ...] = ()
    attach: tuple[AttachSpec, ...] = ()
    section_polars: tuple = ()  # per section: tuple of (PolarTable, reynolds)
    component: str | None = None  # surfaces of one component meet without the junction rule's wider core

    @property
    def n_sections(self) -> int:
        return len(self.chord)


def _yz_segment_lengths(le: np.ndarray) -> np.ndarray:
    d = np.diff(le[:, 1:], axis=0)
    return np.sqrt(np.sum(d * d, axis=1))


def spanwise_coordinate(le: np.ndarray) -> np.ndarray:
    """Cumulative y-z arclength of the leading edge at each section, from the root (m)."""
    return np.concatenate([np.zeros(1, dtype=le.dtype), np.cumsum(_yz_segment_lengths(le))])


@dataclass(frozen=True)
class PlanformProperties:
    """Derived planform quantities, SI. Totals include the mirrored half of symmetric surfaces."""

    span: float  # along the surface in the y-z plane (OpenVSP 'span'), m
    projected_span: float  # extent in y, m
    area: float  # planform area in the surface's own plane, m^2
    aspect_ratio: float
    mac: float  # mean aerodynamic chord, m
    mac_le: np.ndarray  # (3,) leading edge of the MAC, m (on the right half)
    sweep_le: np.ndarray  # (n_seg,) deg
    sweep_c4: np.ndarray  # (n_seg,) deg
    dihedral: np.ndarray  # (n_seg,) deg
    taper: float  # tip chord / root chord


def planform_properties(le: np.ndarray, chord: np.ndarray, symmetric: bool) -> PlanformProperties:
    """Area, MAC and the rest, integrating the linear chord exactly over each segment."""
    seg = _yz_segment_lengths(le)
    c1, c2 = chord[:-1], chord[1:]
    half_area = np.sum(seg * (c1 + c2) / 2)
    c2_integral = np.sum(seg * (c1 * c1 + c1 * c2 + c2 * c2) / 3)
    # First moments of the leading-edge position, weighted by chord (linear c and linear le on a segment).
    le1, le2 = le[:-1], le[1:]
    moment = np.sum(seg[:, None] * ((2 * c1 + c2)[:, None] * le1 + (c1 + 2 * c2)[:, None] * le2) / 6, axis=0)
    factor = 2.0 if symmetric else 1.0
    span = factor * np.sum(seg)
    area = factor * half_area
    # Angles are reported, never differentiated: take them from the real parts.
    le_r, chord_r, seg_r = np.real(le), np.real(chord), np.real(seg)
    dx_le = np.diff(le_r[:, 0])
    dx_c4 = np.diff(le_r[:, 0] + 0.25 * chord_r)
    dy, dz = np.diff(le_r[:, 1]), np.diff(le_r[:, 2])
    projected = 2.0 * le[-1, 1] if symmetric else le[np.argmax(le_r[:, 1]), 1] - le[np.argmin(le_r[:, 1]), 1]
    return PlanformProperties(
        span=span,
        projected_span=projected,
        area=area,
        aspect_ratio=span * span / area,
        mac=c2_integral / half_area,
        mac_le=moment / half_area,
        sweep_le=np.degrees(np.arctan2(dx_le, seg_r)),
        sweep_c4=np.degrees(np.arctan2(dx_c4, seg_r)),
        dihedral=np.degrees(np.arctan2(dz, dy)),
        taper=chord[-1] / chord[0],
    )


def point_on_surface(le: np.ndarray, chord: np.ndarray, eta, xc) -> np.ndarray:
    """Point at spanwise fraction eta (of the y-z arclength) and chord fraction xc of a surface (m)."""
    s = spanwise_coordinate(le)
    target = eta * s[-1]
    # Locate the segment by the real part so the function stays complex-step differentiable.
    i = int(np.clip(np.searchsorted(np.real(s), np.real(target), side="right") - 1, 0, len(s) - 2))
    w = (target - s[i]) / (s[i + 1] - s[i])
    le_p = (1 - w) * le[i] + w * le[i + 1]
    c_p = (1 - w) * chord[i] + w * chord[i + 1]
    return le_p + xc * c_p * np.array([1.0, 0.0, 0.0])


def apply_design(
    base: SurfaceGeometry,
    span=None,
    chord=None,
    twist=None,
    delta_sweep=0.0,
    delta_dihedral=0.0,
) -> SurfaceGeometry:
    """A surface with its planform design variables applied.

    span: new total span (same definition as `planform_properties().span`); the offsets of all sections
        from the root scale by span/span_0, so sweep and dihedral angles are kept.
    chord, twist: new per-section values (m, deg).
    delta_sweep: leading-edge shear added to the baseline, deg (x += tan(d) * spanwise coordinate).
    delta_dihedral: added dihedral, deg (z += tan(d) * (y - y_root)).
    """
    le = base.le.astype(np.result_type(base.le, span if span is not None else 0.0, delta_sweep, delta_dihedral))
    if span is not None:
        span0 = planform_properties(base.le, base.chord, base.symmetric).span
        le = le[0] + (le - le[0]) * (span / span0)
    s = spanwise_coordinate(le)
    shift = np.zeros_like(le)
    shift[:, 0] = np.tan(delta_sweep * (np.pi / 180.0)) * s
    shift[:, 2] = np.tan(delta_dihedral * (np.pi / 180.0)) * (le[:, 1] - le[0, 1])
    return replace(
        base,
        le=le + shift,
        chord=base.chord if chord is None else chord,
        twist=base.twist if twist is None else twist,
    )


def follow_hosts(member: SurfaceGeometry, member_base: SurfaceGeometry, hosts: dict, etas=None) -> SurfaceGeometry:
    """Move a strut/jury so its attached ends lie on their (possibly changed) hosts.

    Each attached end goes to the host point at its (eta, xc); a free end stays. Intermediate sections
    keep their offsets from the straight root-tip line, placed at the same fraction along it.
    `etas` overrides the configured attachment stations, in the order of `member.attach`.
    """
    le_base = member_base.le
    root, tip = le_base[0], le_base[-1]
    new_root, new_tip = root, tip
    for k, spec in enumerate(member.attach):
        eta = spec.eta if etas is None else etas[k]
        host = hosts[spec.host]
        point = point_on_surface(host.le, host.chord, eta, spec.xc)
        if spec.end == "root":
            new_root = point
        else:
            new_tip = point
    axis = tip - root
    frac = ((le_base - root) @ axis) / (axis @ axis)
    straight = root + frac[:, None] * axis
    le = new_root + frac[:, None] * (new_tip - new_root) + (le_base - straight)
    return replace(member, le=le)


def resolve_order(surfaces: dict[str, SurfaceGeometry]) -> list[str]:
    """Surface names with every host before the members attached to it. Raises on a cycle."""
    order: list[str] = []
    state: dict[str, int] = {}

    def visit(name: str, trail: tuple[str, ...]):
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            raise ValueError("attachment cycle: " + " -> ".join(trail + (name,)))
        state[name] = 1
        for spec in surfaces[name].attach:
            if spec.host in surfaces:
                visit(spec.host, trail + (name,))
        state[name] = 2
        order.append(name)

    for name in surfaces:
        visit(name, ())
    return order


# ----------------------------------------------------------------------------- spanwise distribution


@dataclass(frozen=True)
class SpanDistribution:
    """Strip layout on one half of a surface, fixed for a given baseline so meshes stay smooth.

    node_segment[k], node_u[k]: strip-edge node k lies in segment node_segment[k] at fraction node_u[k].
    cp_segment, cp_u: same for the control-point station of each strip.
    node_t, cp_t: the same stations as fractions of the whole half-span arclength.
    """

    node_segment: np.ndarray
    node_u: np.ndarray
    cp_segment: np.ndarray
    cp_u: np.ndarray
    node_t: np.ndarray
    cp_t: np.ndarray


def span_distribution(le: np.ndarray, n_strips: int, spacing: str, extra_breaks=()) -> SpanDistribution:
    """Place n_strips strips over all segments, every section break on a strip edge.

    extra_breaks: further stations (fractions of the half-span arclength) that must be strip edges,
    e.g. where a strut or jury meets this surface, so the member's end trailing vortex coincides with
    one of this surface's and never passes close to one of its control points.

    Cosine: nodes at t = (1 - cos(theta))/2 with theta uniform over the half-span, the nearest node
    snapped to each break; the control point of each strip sits at its cosine-angle midpoint, as AVL
    does, which makes the lift converge with few strips. Uniform: equal strips, mid-strip points.

    Cosine on a surface that other surfaces meet (extra_breaks): the span is cut at every section
    break and junction, strips are shared out by length, and within each piece they are cosine-
    clustered towards the root, the tip and each junction (uniform towards a plain section break).
    A member meeting this surface at a shallow angle lies within a strip width of it over a length
    that shrinks only with the strips there; clustering them is what makes its load converge with
    the mesh (the TBW-I mesh study in tests/components/vlm).
    """
    s = np.real(spanwise_coordinate(le))
    breaks = s / s[-1]
    n_seg = len(s) - 1
    interior = _interior_stations(breaks, extra_breaks)
    n_strips = max(n_strips, len(interior) + 1)
    junctions = set(np.round(np.asarray(extra_breaks, float), 12)) - {0.0, 1.0}
    if spacing == "cosine" and junctions:
        return _junction_distribution(breaks, interior, junctions, n_strips)
    theta = np.linspace(0.0, np.pi, n_strips + 1)
    t = 0.5 * (1 - np.cos(theta)) if spacing == "cosine" else np.linspace(0.0, 1.0, n_strips + 1)
    # Snap: every interior break takes the nearest free interior node.
    taken = {0, n_strips}
    for b in interior:
        order = np.argsort(np.abs(t - b))
        k = next(int(j) for j in order if int(j) not in taken)
        t[k] = b
        taken.add(k)
    t = np.sort(t)
    # A segment left with no strip (many short segments) gets one by re-spacing uniformly per segment.
    counts = np.histogram(0.5 * (t[1:] + t[:-1]), bins=breaks)[0]
    if np.any(counts == 0):
        edges = np.concatenate([[0.0], interior, [1.0]])
        alloc = np.maximum(1, np.round(np.diff(edges) * n_strips).astype(int))
        t = np.concatenate([np.linspace(edges[i], edges[i + 1], alloc[i] + 1)[:-1] for i in range(len(alloc))] + [[1.0]])
    if spacing == "cosine":
        th = np.arccos(1 - 2 * t)
        t_cp = 0.5 * (1 - np.cos(0.5 * (th[1:] + th[:-1])))
    else:
        t_cp = 0.5 * (t[1:] + t[:-1])

    def locate(tt):
        seg = np.clip(np.searchsorted(breaks, tt, side="right") - 1, 0, n_seg - 1)
        u = (tt - breaks[seg]) / (breaks[seg + 1] - breaks[seg])
        return seg, u

    node_segment, node_u = locate(t)
    cp_segment, cp_u = locate(t_cp)
    return SpanDistribution(node_segment, node_u, cp_segment, cp_u, t, t_cp)


def _interior_stations(breaks: np.ndarray, extra_breaks) -> list[float]:
    """The interior section breaks and junction stations, each once, at their exact values: a node
    placed on a rounded value could fall just short of its break and land in the wrong segment, which
    misplaced the geometry component's strip layout (the meshes then differed from the baseline's)."""
    out: dict[float, float] = {}
    for value in np.concatenate([breaks[1:-1], np.asarray(extra_breaks, float)]):
        key = round(float(value), 12)
        if key not in (0.0, 1.0):
            out.setdefault(key, float(value) if key not in np.round(breaks, 12) else float(breaks[np.argmin(
                np.abs(breaks - value))]))
    return sorted(out.values())


def _locate(breaks: np.ndarray, tt: np.ndarray):
    n_seg = len(breaks) - 1
    seg = np.clip(np.searchsorted(breaks, tt, side="right") - 1, 0, n_seg - 1)
    return seg, (tt - breaks[seg]) / (breaks[seg + 1] - breaks[seg])


def _junction_distribution(breaks: np.ndarray, interior: list, junctions: set, n_strips: int) -> SpanDistribution:
    """Per-piece cosine spacing clustered at the root, the tip and the junctions (span_distribution)."""
    edges = np.concatenate([[0.0], interior, [1.0]])
    alloc = np.maximum(2, np.round(np.diff(edges) * n_strips).astype(int))
    nodes, cps = [], []
    for i, n in enumerate(alloc):
        lo, hi = edges[i], edges[i + 1]
        left = i == 0 or round(lo, 12) in junctions
        right = i == len(alloc) - 1 or round(hi, 12) in junctions
        u = np.linspace(0.0, 1.0, n + 1)
        if left and right:
            u = 0.5 * (1 - np.cos(np.pi * u))
        elif left:
            u = 1 - np.cos(0.5 * np.pi * u)
        elif right:
            u = np.sin(0.5 * np.pi * u)
        nodes.append(lo + (hi - lo) * u[:-1])
        cps.append(lo + (hi - lo) * 0.5 * (u[1:] + u[:-1]))
    t, t_cp = np.concatenate(nodes + [[1.0]]), np.concatenate(cps)
    node_segment, node_u = _locate(breaks, t)
    cp_segment, cp_u = _locate(breaks, t_cp)
    return SpanDistribution(node_segment, node_u, cp_segment, cp_u, t, t_cp)


def _interp_sections(values: np.ndarray, seg: np.ndarray, u: np.ndarray) -> np.ndarray:
    u = u.reshape((-1,) + (1,) * (values.ndim - 1))
    return (1 - u) * values[seg] + u * values[seg + 1]


# ----------------------------------------------------------------------------- mesh


def ruled_incidence(twist: np.ndarray, chord: np.ndarray, seg: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Incidence (deg) at fraction u of segment seg of the ruled surface between two sections: the chord
    vector interpolated linearly, so the angle is the arctangent of the interpolated c sin(twist) and
    c cos(twist) (a lofted wing's; AVL's MAKESURF sets its strips' AINC the same way, not by
    interpolating the angle). Equal chords or equal twists give the linear angle back. Complex-step safe."""
    t = twist * (np.pi / 180.0)
    c_sin, c_cos = chord * np.sin(t), chord * np.cos(t)
    return np.arctan(_interp_sections(c_sin, seg, u) / _interp_sections(c_cos, seg, u)) * (180.0 / np.pi)


def ruled_camber_slope(slopes: np.ndarray, chord: np.ndarray, seg: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Camber slopes (n_sections, k) interpolated as the ruled surface's: each section's camber height
    weighted by its chord, over the local chord (AVL's SLOPEC)."""
    weighted = _interp_sections(slopes * chord[:, None], seg, u)
    return weighted / _interp_sections(chord, seg, u)[:, None]


@dataclass(frozen=True)
class SurfaceMesh:
    """Vortex-lattice mesh of one surface, full span for symmetric surfaces (left tip -> right tip).

    points: (nc+1, ns+1, 3) strip-edge points, row 0 the leading edge, uniform in x/c, m.
    cp_fraction: (ns,) spanwise position of each strip's control point between its two edges (0..1).
    incidence: (ns,) twist at the control station, deg.
    camber_slope: (nc, ns) dz/dx of the mean camber line at each panel's 3/4-chord point.
    control_gain: (n_controls, nc, ns) deflection gain of each panel (0 off the control), deg/deg.
    mirrored: (ns,) True for strips on the mirrored (left) half.
    lift_slope_factor: (ns,) AVL's CLAF, each strip's section lift slope / the thin-airfoil 2 pi
      (1: thin lattice; see with_lift_slope).
    """

    name: str
    role: str
    points: np.ndarray
    cp_fraction: np.ndarray
    incidence: np.ndarray
    camber_slope: np.ndarray
    control_gain: np.ndarray
    control_names: tuple[str, ...]
    mirrored: np.ndarray
    hinge: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (n_controls,) x/c
    strip_left: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))  # (ns,) left node of each strip
    lift_slope_factor: np.ndarray | None = None  # (ns,), None = 1 everywhere
    component: str | None = None  # the junction rule's group (AVL's COMPONENT); None: the surface alone

    @property
    def strip_right(self) -> np.ndarray:
        return self.strip_left + 1


ROOT_ON_PLANE = 1e-9  # a symmetric surface whose root y is within this (x chord) shares its root edge


def _piecewise_linear(t, knots_from, knots_to):
    """Map t through the piecewise-linear function knots_from -> knots_to (complex-step safe in knots_to)."""
    k = np.clip(np.searchsorted(np.real(knots_from), np.real(t), side="right") - 1, 0, len(knots_from) - 2)
    w = (t - knots_from[k]) / (knots_from[k + 1] - knots_from[k])
    return knots_to[k] + w * (knots_to[k + 1] - knots_to[k])


def follow_stations(surf: SurfaceGeometry, dist: SpanDistribution, base_stations=(), stations=()) -> SpanDistribution:
    """The baseline strip layout mapped onto the current geometry, with strip edges kept on moving stations.

    Knots are the section breaks (as fractions of the *current* arclength) and the attachment stations;
    `base_stations` are where the baseline put them, `stations` where they are now. Nodes and control
    stations move piecewise-linearly between knots, so a member's end always meets a host strip edge and
    the mesh stays smooth in the design variables. A station may not cross a section break.
    """
    s_now = spanwise_coordinate(surf.le)
    breaks_now = s_now / s_now[-1]
    base_breaks = dist.node_t[np.concatenate([[0], np.flatnonzero(np.diff(dist.node_segment)) + 1, [len(dist.node_t) - 1]])]
    base_knots = np.concatenate([base_breaks, np.asarray(base_stations, float)])
    now_knots = np.concatenate([breaks_now, np.asarray(stations)]) if len(stations) else breaks_now
    order = np.argsort(base_knots)
    base_knots, now_knots = base_knots[order], now_knots[order]
    keep = np.concatenate([[True], np.diff(base_knots) > 1e-12])
    base_knots, now_knots = base_knots[keep], now_knots[keep]
    if np.any(np.diff(np.real(now_knots)) <= 0):
        raise ValueError(f"surface '{surf.name}': an attachment station moved past a section break or another "
                         "station; keep attachment design variables between the host's sections")
    node_t = _piecewise_linear(dist.node_t, base_knots, now_knots)
    cp_t = _piecewise_linear(dist.cp_t, base_knots, now_knots)

    # Knots include every break, so each node keeps the segment the baseline gave it.
    node_segment = dist.node_segment
    node_u = (node_t - breaks_now[node_segment]) / (breaks_now[node_segment + 1] - breaks_now[node_segment])
    cp_segment, cp_u = dist.cp_segment, (cp_t - breaks_now[dist.cp_segment]) / (
        breaks_now[dist.cp_segment + 1] - breaks_now[dist.cp_segment])
    return SpanDistribution(node_segment, node_u, cp_segment, cp_u, node_t, cp_t)


def with_lift_slope(mesh: SurfaceMesh, surf: SurfaceGeometry, dist: SpanDistribution,
                    factors: np.ndarray) -> SurfaceMesh:
    """The mesh with strip lift-slope factors from factors (n_segments, 2): each segment's factor at its
    inner and outer section (a section's factor can differ between its two segments, whose sweep sets
    the normal Mach number), interpolated to each strip's control station."""
    seg, u = dist.cp_segment, dist.cp_u
    strip = (1 - u) * factors[seg, 0] + u * factors[seg, 1]
    if surf.symmetric:
        strip = np.concatenate([strip[::-1], strip])
    return dataclasses.replace(mesh, lift_slope_factor=strip)


def surface_mesh(surf: SurfaceGeometry, dist: SpanDistribution | None = None) -> SurfaceMesh:
    """Mesh of a surface. Pass the baseline's `dist` when differentiating with respect to the planform."""
    if dist is None:
        dist = span_distribution(surf.le, surf.spanwise, surf.spacing)
    nc = surf.chordwise
    le_nodes = _interp_sections(surf.le, dist.node_segment, dist.node_u)  # (ns+1, 3)
    c_nodes = _interp_sections(surf.chord, dist.node_segment, dist.node_u)
    xi = np.linspace(0.0, 1.0, nc + 1)
    points = le_nodes[None, :, :] + (xi[:, None] * c_nodes[None, :])[:, :, None] * np.array([1.0, 0.0, 0.0])
    n_half = points.shape[1] - 1
    strip_left = np.arange(n_half)
    incidence = ruled_incidence(surf.twist, surf.chord, dist.cp_segment, dist.cp_u)
    xi_cp = (np.arange(nc) + 0.75) / nc
    slopes = np.array([af.camber_slope(xi_cp) for af in surf.airfoils]) if surf.airfoils else np.zeros((surf.n_sections, nc))
    camber = ruled_camber_slope(slopes, surf.chord, dist.cp_segment, dist.cp_u).T  # (nc, ns)
    ns = len(dist.cp_t)
    xi_mid = (np.arange(nc) + 0.5) / nc
    gains = np.zeros((len(surf.controls), nc, ns))
    for k, ctl in enumerate(surf.controls):
        on_span = (dist.cp_t >= ctl.eta_start) & (dist.cp_t <= ctl.eta_end)
        aft = xi_mid > ctl.hinge
        gains[k] = ctl.gain * (aft[:, None] & on_span[None, :])
    mirrored = np.zeros(ns, dtype=bool)
    cp_frac = (dist.cp_t - dist.node_t[:-1]) / np.diff(dist.node_t)
    if surf.symmetric:
        mirror = np.array([1.0, -1.0, 1.0])
        left = (points * mirror)[:, ::-1, :]
        if abs(np.real(surf.le[0, 1])) <= ROOT_ON_PLANE * (1.0 + abs(np.real(surf.chord[0]))):
            points = np.concatenate([left[:, :-1, :], points], axis=1)  # halves share the root edge
            strip_left = np.arange(2 * n_half)
        else:  # root off the plane of symmetry (struts, pods): two separate halves, no strip between them
            points = np.concatenate([left, points], axis=1)
            strip_left = np.concatenate([np.arange(n_half), n_half + 1 + np.arange(n_half)])
        cp_frac = np.concatenate([(1 - cp_frac)[::-1], cp_frac])
        incidence = np.concatenate([incidence[::-1], incidence])
        camber = np.concatenate([camber[:, ::-1], camber], axis=1)
        signs = np.array([c.sign_dup for c in surf.controls], dtype=float).reshape(-1, 1, 1)
        gains = np.concatenate([gains[:, :, ::-1] * signs, gains], axis=2)
        mirrored = np.concatenate([np.ones(ns, dtype=bool), mirrored])
    return SurfaceMesh(
        name=surf.name,
        role=surf.role,
        points=points,
        cp_fraction=cp_frac,
        incidence=incidence,
        camber_slope=camber,
        control_gain=gains,
        control_names=tuple(c.name for c in surf.controls),
        mirrored=mirrored,
        hinge=np.array([c.hinge for c in surf.controls]),
        strip_left=strip_left,
        component=surf.component,
    )


# ----------------------------------------------------------------------------- lifting-line stations


@dataclass(frozen=True)
class Stations:
    """Lifting-line stations of one surface (full span for symmetric ones), SI.

    quarter_chord: (n, 3) control point on the quarter-chord line; left_edge, right_edge: (n, 3)
    quarter-chord strip edges (the trailing-vortex roots); chord (n,) m; twist (n,) deg; width (n,) m in y-z;
    section_index/weight: each station interpolates the airfoils of sections i and i+1 with weight w.
    """

    name: str
    quarter_chord: np.ndarray
    left_edge: np.ndarray
    right_edge: np.ndarray
    chord: np.ndarray
    twist: np.ndarray
    width: np.ndarray
    section_index: np.ndarray
    section_weight: np.ndarray
    eta: np.ndarray = None  # (n,) fraction of the half-span arclength at the station (controls' eta)
    mirrored: np.ndarray = None  # (n,) station on the mirrored (left) half of a symmetric surface


def lifting_line_stations(surf: SurfaceGeometry, dist: SpanDistribution | None = None) -> Stations:
    if dist is None:
        dist = span_distribution(surf.le, surf.spanwise, surf.spacing)
    c4 = surf.le + 0.25 * surf.chord[:, None] * np.array([1.0, 0.0, 0.0])
    edges = _interp_sections(c4, dist.node_segment, dist.node_u)
    points = _interp_sections(c4, dist.cp_segment, dist.cp_u)
    chord = _interp_sections(surf.chord, dist.cp_segment, dist.cp_u)
    twist = _interp_sections(surf.twist, dist.cp_segment, dist.cp_u)
    index, weight = dist.cp_segment, dist.cp_u
    eta, mirrored = dist.cp_t, np.zeros(len(dist.cp_t), dtype=bool)
    left_edge, right_edge = edges[:-1], edges[1:]
    if surf.symmetric:
        mirror = np.array([1.0, -1.0, 1.0])
        left_edge, right_edge = (np.concatenate([(right_edge * mirror)[::-1], left_edge]),
                                 np.concatenate([(left_edge * mirror)[::-1], right_edge]))
        points = np.concatenate([(points * mirror)[::-1], points])
        chord, twist = (np.concatenate([a[::-1], a]) for a in (chord, twist))
        index, weight, eta = (np.concatenate([a[::-1], a]) for a in (index, weight, eta))
        mirrored = np.concatenate([np.ones(len(mirrored), dtype=bool), mirrored])
    d = (right_edge - left_edge)[:, 1:]
    width = np.sqrt(np.sum(d * d, axis=1))
    return Stations(surf.name, points, left_edge, right_edge, chord, twist, width, index, weight, eta, mirrored)
