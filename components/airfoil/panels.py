"""Linear-vorticity streamfunction panel method (the inviscid half of the viscous/inviscid code).

Conventions
-----------
Coordinates are chord-normalised, x downstream along the chord line, y up. Nodes run counter-clockwise
in Selig order: trailing edge, upper surface, leading edge, lower surface, trailing edge. A panel runs
from node j to node j+1; its tangent ``t`` points along that order and its local normal ``n = rot90(t)``
points into the body. ``gamma`` is the counter-clockwise vortex-sheet strength, which with the
interior stagnant (the Dirichlet condition psi = psi0 on the surface) equals the outer tangential
velocity along ``t``: it is negative on the upper surface of a lifting section. Sources are
outflow per unit length. Velocities are per unit free-stream speed.

The formulation is Drela's (XFOIL, MIT 1989): psi(node) = psi0 for every node, the Kutta condition
gamma_0 + gamma_{N-1} = 0, and a trailing-edge panel carrying source and vorticity when the edge is
blunt. At a closed edge the last node's psi equation (a duplicate of the first's) is replaced: by
zero velocity along the bisector at a point just inside a wedge (XFOIL's GGCALC), or by the
antisymmetric second difference of gamma across a cusp, which leaves no room inside.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit

TWO_PI = 2.0 * np.pi
SHARP_TE_GAP = 1e-4  # chords: a trailing-edge gap below this is closed and treated as sharp
BISECTOR_MIN_TE_ANGLE_DEG = 2.0  # a closed edge with a smaller included angle is a cusp
# repanelling around separated regions: density factor inside them, and the least taper width
# (fraction of the contour length, about 1 % of chord)
REFINE_DENSITY = 2.5
REFINE_TAPER = 0.005


def _rot90(v: np.ndarray) -> np.ndarray:
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


@dataclass(frozen=True)
class _Local:
    """Field points in each panel's frame (rows: points, columns: panels)."""

    x: np.ndarray
    y: np.ndarray
    d: np.ndarray
    log_r1: np.ndarray
    log_r2: np.ndarray
    r1_sq: np.ndarray
    r2_sq: np.ndarray
    beta: np.ndarray  # angle from (P - A) to (P - B), counter-clockwise, in (-pi, pi)
    v0: np.ndarray  # P - A, global
    v1: np.ndarray  # P - B, global
    t: np.ndarray
    n: np.ndarray


def _local(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> _Local:
    ab = b - a
    d = np.linalg.norm(ab, axis=-1)
    t = ab / d[:, None]
    n = _rot90(t)
    v0 = points[:, None, :] - a[None, :, :]
    v1 = points[:, None, :] - b[None, :, :]
    x = np.einsum("ijk,jk->ij", v0, t)
    y = np.einsum("ijk,jk->ij", v0, n)
    r1_sq = np.einsum("ijk,ijk->ij", v0, v0)
    r2_sq = np.einsum("ijk,ijk->ij", v1, v1)
    tiny = 1e-24
    # ln r := 0 where a node sits on a panel end: the log terms carry a factor that vanishes there, or
    # cancel between neighbouring panels whose strengths are continuous at the node.
    log_r1 = np.where(r1_sq > tiny, 0.5 * np.log(np.maximum(r1_sq, tiny)), 0.0)
    log_r2 = np.where(r2_sq > tiny, 0.5 * np.log(np.maximum(r2_sq, tiny)), 0.0)
    cross = v0[..., 0] * v1[..., 1] - v0[..., 1] * v1[..., 0]
    dot = np.einsum("ijk,ijk->ij", v0, v1)
    beta = np.arctan2(cross, dot)
    beta = np.where((r1_sq > tiny) & (r2_sq > tiny), beta, 0.0)
    return _Local(x, y, np.broadcast_to(d, x.shape), log_r1, log_r2, r1_sq, r2_sq, beta, v0, v1, t, n)


def vortex_psi(points, a, b):
    """Streamfunction at `points` of linear vortex panels a->b per unit end strength: (coef_a, coef_b)."""
    g = _local(points, a, b)
    t1, t2 = -g.x, g.d - g.x
    i0 = t2 * g.log_r2 - t1 * g.log_r1 - g.d + g.y * g.beta
    i1 = 0.5 * (g.r2_sq * g.log_r2 - g.r1_sq * g.log_r1) - 0.25 * (t2**2 - t1**2) + g.x * i0
    return -(i0 - i1 / g.d) / TWO_PI, -(i1 / g.d) / TWO_PI


def source_psi(points, a, b, cut_direction, contour_order=False):
    """Streamfunction of linear source panels a->b per unit end strength: (coef_a, coef_b).

    The branch cut of each panel leaves its start node along `cut_direction` (one unit vector per
    panel). With `contour_order`, `points` is the closed-contour node list and any crossing of a cut
    between consecutive points is undone, so that psi is continuous along the contour: the cuts then
    leave the body through the trailing-edge gap, where the Dirichlet condition is not imposed."""
    g = _local(points, a, b)
    ex = -cut_direction
    ey = _rot90(ex)

    def angle(v):
        return np.arctan2(np.einsum("ijk,jk->ij", v, ey), np.einsum("ijk,jk->ij", v, ex))

    tiny = 1e-24
    phi1_raw, phi2_raw = angle(g.v0), angle(g.v1)
    at_a, at_b = g.r1_sq <= tiny, g.r2_sq <= tiny
    phi1 = np.where(at_a, 0.0, phi1_raw)
    phi2 = np.where(at_a, phi2_raw, np.where(at_b, 0.0, phi1 + g.beta))
    t1, t2 = -g.x, g.d - g.x
    k0 = t2 * phi2 - t1 * phi1 - g.y * (g.log_r2 - g.log_r1)
    k1 = 0.5 * (t2**2 * phi2 - t1**2 * phi1) - 0.5 * g.y * g.d + 0.5 * g.y**2 * g.beta + g.x * k0
    coef_a = (k0 - k1 / g.d) / TWO_PI
    coef_b = (k1 / g.d) / TWO_PI
    if contour_order:
        jump = _cut_crossings(points, a, cut_direction)  # (segments, panels): +1/-1 where crossed
        if np.any(jump):
            offset = np.zeros_like(coef_a)
            offset[1:] = np.cumsum(jump, axis=0)
            half = 0.5 * g.d[0]
            coef_a = coef_a + offset * half
            coef_b = coef_b + offset * half
    return coef_a, coef_b


def _cut_crossings(points, a, cut_direction):
    """+1 where the contour segment (P_i, P_i+1) crosses panel j's cut from its +y' to -y' side, -1 the
    other way (y' the cut frame's second axis), 0 elsewhere. The cut is the ray a_j + lam * dir_j."""
    p0, p1 = points[:-1], points[1:]
    rel0 = p0[:, None, :] - a[None, :, :]
    rel1 = p1[:, None, :] - a[None, :, :]
    ex = -cut_direction
    ey = _rot90(ex)
    y0 = np.einsum("ijk,jk->ij", rel0, ey)
    y1 = np.einsum("ijk,jk->ij", rel1, ey)
    x0 = np.einsum("ijk,jk->ij", rel0, ex)
    x1 = np.einsum("ijk,jk->ij", rel1, ex)
    changes = (y0 > 0) != (y1 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = y0 / (y0 - y1)
    x_cross = x0 + frac * (x1 - x0)
    crossed = changes & (x_cross < 0)
    return np.where(crossed, np.where(y0 > 0, 1.0, -1.0), 0.0)


@njit(cache=True)
def _panel_velocity(points, a, b, source):
    """Velocity (global x, y) at `points` of linear vortex (or, with `source`, source) panels a->b
    per unit end strength: (vel_a, vel_b), each (points, panels, 2). In each panel's frame (x along
    it, y normal), with lg = ln(r2 / r1) and beta the angle subtended, a vortex panel induces
    u = -(beta - (y lg + x beta) / d) / 2 pi, v = (-lg - (-d + y beta - x lg) / d) / 2 pi per unit
    strength at its start (and the bracketed terms alone at its end); a source panel swaps the
    roles: (u, v)_source = (v, -u)_vortex. ln r and beta vanish where a point sits on a panel end."""
    n_points, n_panels = points.shape[0], a.shape[0]
    vel_a = np.empty((n_points, n_panels, 2))
    vel_b = np.empty((n_points, n_panels, 2))
    tiny = 1e-24
    for j in range(n_panels):
        tx, ty = b[j, 0] - a[j, 0], b[j, 1] - a[j, 1]
        d = np.sqrt(tx * tx + ty * ty)
        tx, ty = tx / d, ty / d
        nx, ny = -ty, tx
        for i in range(n_points):
            v0x, v0y = points[i, 0] - a[j, 0], points[i, 1] - a[j, 1]
            v1x, v1y = points[i, 0] - b[j, 0], points[i, 1] - b[j, 1]
            x = v0x * tx + v0y * ty
            y = v0x * nx + v0y * ny
            r1_sq = v0x * v0x + v0y * v0y
            r2_sq = v1x * v1x + v1y * v1y
            log_r1 = 0.5 * np.log(r1_sq) if r1_sq > tiny else 0.0
            log_r2 = 0.5 * np.log(r2_sq) if r2_sq > tiny else 0.0
            beta = 0.0
            if r1_sq > tiny and r2_sq > tiny:
                beta = np.arctan2(v0x * v1y - v0y * v1x, v0x * v1x + v0y * v1y)
            lg = log_r2 - log_r1
            end_u = (y * lg + x * beta) / d
            end_v = (-d + y * beta - x * lg) / d
            ua = -(beta - end_u) / TWO_PI
            ub = -end_u / TWO_PI
            va = (-lg - end_v) / TWO_PI
            vb = end_v / TWO_PI
            if source:
                ua, va = va, -ua
                ub, vb = vb, -ub
            vel_a[i, j, 0] = ua * tx + va * nx
            vel_a[i, j, 1] = ua * ty + va * ny
            vel_b[i, j, 0] = ub * tx + vb * nx
            vel_b[i, j, 1] = ub * ty + vb * ny
    return vel_a, vel_b


def vortex_velocity(points, a, b):
    """Velocity (global x, y) at `points` of linear vortex panels per unit end strength.
    Returns (vel_a, vel_b), each of shape (points, panels, 2)."""
    return _panel_velocity(*_contiguous(points, a, b), False)


def source_velocity(points, a, b):
    """Velocity at `points` of linear source panels per unit end strength: (vel_a, vel_b)."""
    return _panel_velocity(*_contiguous(points, a, b), True)


def _contiguous(*arrays):
    return tuple(np.ascontiguousarray(x, dtype=float) for x in arrays)


def _accumulate(coef_a, coef_b, n_nodes):
    """Panel end coefficients -> node coefficients (panel j spans nodes j, j+1)."""
    out = np.zeros(coef_a.shape[:1] + (n_nodes,) + coef_a.shape[2:])
    m = coef_a.shape[1]
    out[:, :m] += coef_a
    out[:, 1 : m + 1] += coef_b
    return out


def repanel(x: np.ndarray, y: np.ndarray, n_nodes: int = 161, le_ratio: float = 0.1,
            te_ratio: float = 0.4, refine: Sequence[tuple[float, float]] = ()) -> np.ndarray:
    """Redistribute nodes along a spline through the coordinates, clustered by curvature.

    Spacing is proportional to 1 / (1 + c * sqrt(curvature)), tightened at the trailing edge, so
    that the leading edge gets about `le_ratio` and the trailing edge about `te_ratio` of the
    mid-chord spacing (XFOIL's PANGEN makes the same kind of choice). `refine` lists contour
    intervals (fractions of the contour length from the upper trailing edge, 0, to the lower one,
    1) whose node density is raised REFINE_DENSITY times, with cosine tapers as wide as half the
    interval (at least REFINE_TAPER) so that the spacing changes gradually; the node count stays
    the same. Returns (n_nodes, 2) in Selig order, starting and ending at the trailing-edge points
    of the input."""
    from scipy.interpolate import make_interp_spline

    pts = np.column_stack([x, y]).astype(float)
    keep = np.r_[True, np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-12]
    pts = pts[keep]
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
    # zero third derivative at both trailing-edge ends, XFOIL's choice (SPLIND with -999): on coarse
    # files the end condition sets the trailing-edge wedge
    spline = make_interp_spline(s, pts, k=3, bc_type=([(3, np.zeros(2))], [(3, np.zeros(2))]))
    fine = np.linspace(0.0, s[-1], 4001)
    d1, d2 = spline(fine, 1), spline(fine, 2)
    curvature = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.maximum(
        np.linalg.norm(d1, axis=1) ** 3, 1e-12)
    # smooth the curvature so that the density changes gradually
    width = 25
    kernel = np.ones(width) / width
    curvature = np.convolve(np.pad(curvature, width, mode="edge"), kernel, mode="same")[width:-width]
    k_le = curvature.max()
    density = 1.0 + (1.0 / le_ratio - 1.0) * np.sqrt(curvature / k_le)
    distance_to_te = np.minimum(fine, s[-1] - fine)
    density *= 1.0 + (1.0 / te_ratio - 1.0) * np.exp(-distance_to_te / 0.03)
    fraction = fine / s[-1]
    for start, end in refine:
        taper = max(0.5 * (end - start), REFINE_TAPER)
        outside = np.maximum(start - fraction, fraction - end) / taper
        weight = np.where(outside <= 0.0, 1.0, 0.5 * (1.0 + np.cos(np.pi * np.clip(outside, 0.0, 1.0))))
        density *= 1.0 + (REFINE_DENSITY - 1.0) * weight
    # the same spacing on both sides of the trailing edge: the closure of a sharp edge (a second
    # difference of gamma across it) assumes it
    mirrored = np.interp(s[-1] - fine, fine, density)
    weight = np.exp(-distance_to_te / 0.03)
    density = (1.0 - weight) * density + weight * np.maximum(density, mirrored)
    cumulative = np.r_[0.0, np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(fine))]
    targets = np.linspace(0.0, cumulative[-1], n_nodes)
    s_new = np.interp(targets, cumulative, fine)
    return spline(s_new)


@dataclass
class InviscidSolution:
    """Surface vorticity for alpha = 0 and 90 deg, superposed as gamma = cos(a) g0 + sin(a) g90."""

    gamma0: np.ndarray
    gamma90: np.ndarray

    def gamma(self, alpha_rad: float) -> np.ndarray:
        return np.cos(alpha_rad) * self.gamma0 + np.sin(alpha_rad) * self.gamma90


class PanelAirfoil:
    """Panelled airfoil: influence matrix factorised once, reused for every angle and source field."""

    def __init__(self, nodes: np.ndarray):
        from scipy.linalg import lu_factor

        self.nodes = np.asarray(nodes, dtype=float)
        self.source = None  # the shape the nodes were distributed on, when known (for repanelling)
        n = len(self.nodes)
        self.n = n
        p = self.nodes
        self.a, self.b = p[:-1], p[1:]
        seg = self.b - self.a
        self.panel_length = np.linalg.norm(seg, axis=1)
        if np.any(self.panel_length <= 1e-10):
            raise ValueError("coincident airfoil nodes (zero-length panel)")
        self.s = np.r_[0.0, np.cumsum(self.panel_length)]
        self.tangent = seg / self.panel_length[:, None]
        gap = p[0] - p[-1]
        self.te_gap = float(np.linalg.norm(gap))
        self.sharp = self.te_gap < SHARP_TE_GAP
        t_up = -self.tangent[0]  # from upper TE node pointing downstream
        t_lo = self.tangent[-1]
        bis = t_up + t_lo
        self.te_bisector = bis / np.linalg.norm(bis)
        self.te_point = 0.5 * (p[0] + p[-1])
        if not self.sharp:
            s_hat = gap / self.te_gap  # TE panel runs node N-1 -> node 0
            n_out = np.array([s_hat[1], -s_hat[0]])
            self.te_scs = float(self.te_bisector @ n_out)
            self.te_sds = float(self.te_bisector @ s_hat)
        # psi0 unknown is the last column
        A = np.zeros((n + 1, n + 1))
        ca, cb = vortex_psi(p, self.a, self.b)
        A[:n, :n] += _accumulate(ca, cb, n)
        A[:n, n] = -1.0
        if not self.sharp:
            A[:n, :n] += self._te_panel_psi(p)
        A[n, 0] = A[n, n - 1] = 1.0  # Kutta
        if self.sharp:
            self.te_angle = float(np.arccos(np.clip(-self.tangent[0] @ self.tangent[-1], -1.0, 1.0)))
            self.bisector_closure = self.te_angle > np.radians(BISECTOR_MIN_TE_ANGLE_DEG)
            A[n - 1, :] = 0.0
            if self.bisector_closure:
                ds_min = min(self.panel_length[0], self.panel_length[-1])
                self.bisector_point = self.te_point - 0.1 * ds_min * self.te_bisector
                va, vb = vortex_velocity(self.bisector_point[None], self.a, self.b)
                A[n - 1, :-1] = _accumulate(va @ self.te_bisector, vb @ self.te_bisector, n)[0]
            else:
                A[n - 1, [0, 1, 2]] += [1.0, -2.0, 1.0]
                A[n - 1, [n - 3, n - 2, n - 1]] += [-1.0, 2.0, -1.0]
        self.matrix = A
        self.lu = lu_factor(A)
        pivots = np.abs(np.diag(self.lu[0]))
        if not np.all(np.isfinite(pivots)) or pivots.min() < 1e-10 * pivots.max():
            raise ValueError("the panel influence matrix is singular: the trailing-edge panels overlap "
                             "(a zero-angle cusp) or the contour crosses itself")
        rhs = np.zeros((n + 1, 2))
        rhs[:n, 0] = -p[:, 1]  # psi_inf = y cos a - x sin a
        rhs[:n, 1] = p[:, 0]
        if self.sharp:
            rhs[n - 1] = -self.te_bisector if self.bisector_closure else 0.0
        sol = self._solve(rhs)
        self.inviscid = InviscidSolution(sol[:n, 0], sol[:n, 1])

    def _solve(self, rhs):
        from scipy.linalg import lu_solve

        return lu_solve(self.lu, rhs)

    def _te_panel_psi(self, points):
        """Psi at points from the blunt-TE panel, per unit gamma_0 and gamma_{N-1} (columns 0, N-1)."""
        a, b = self.nodes[-1:], self.nodes[:1]
        va, vb = vortex_psi(points, a, b)
        sa, sb = source_psi(points, a, b, self.te_bisector[None])
        vortex_unit = (va + vb)[:, 0]
        source_unit = (sa + sb)[:, 0]
        # mean TE speed V = (gamma_{N-1} - gamma_0)/2; source = scs V, vorticity = sds V
        per_v = self.te_scs * source_unit + self.te_sds * vortex_unit
        out = np.zeros((len(points), self.n))
        out[:, 0] = -0.5 * per_v
        out[:, -1] = 0.5 * per_v
        return out

    def source_response(self, source_psi_at_nodes: np.ndarray, velocity_at_bisector=None) -> np.ndarray:
        """d(gamma)/d(source strengths) given, per unit strength of k sources, psi at the nodes (n, k)
        and, at a wedge edge, their velocity at `bisector_point` (k, 2); sources without it (None)
        do not enter the edge condition."""
        rhs = np.zeros((self.n + 1, source_psi_at_nodes.shape[1]))
        rhs[: self.n] = -source_psi_at_nodes
        if self.sharp:
            rhs[self.n - 1] = 0.0
            if self.bisector_closure and velocity_at_bisector is not None:
                rhs[self.n - 1] = -(velocity_at_bisector @ self.te_bisector)
        return self._solve(rhs)[: self.n]

    def velocity(self, points: np.ndarray, gamma: np.ndarray, alpha_rad: float) -> np.ndarray:
        """Inviscid velocity at field points (free stream + vortex sheet + blunt-TE panel)."""
        va, vb = vortex_velocity(points, self.a, self.b)
        vel = np.einsum("ijk,j->ik", va, gamma[:-1]) + np.einsum("ijk,j->ik", vb, gamma[1:])
        vel += np.array([np.cos(alpha_rad), np.sin(alpha_rad)])
        if not self.sharp:
            te = self.te_velocity(points)  # (points, 2 [g0, gN-1], 2)
            vel += te[:, 0] * gamma[0] + te[:, 1] * gamma[-1]
        return vel

    def te_velocity(self, points):
        """Velocity at points from the blunt-TE panel per unit gamma_0 and gamma_{N-1}: (points, 2, 2)."""
        a, b = self.nodes[-1:], self.nodes[:1]
        va, vb = vortex_velocity(points, a, b)
        sa, sb = source_velocity(points, a, b)
        per_v = self.te_scs * (sa + sb)[:, 0] + self.te_sds * (va + vb)[:, 0]
        return np.stack([-0.5 * per_v, 0.5 * per_v], axis=1)

    def pressure_forces(self, gamma: np.ndarray, alpha_rad: float, mach: float = 0.0):
        """cl, cm about (0.25, 0) and pressure drag cdp from the surface speeds `gamma`.

        Cp = 1 - gamma^2, corrected for Mach by the Karman-Tsien rule
        Cp = Cp0 / (beta + M^2 / (1 + beta) * Cp0 / 2), beta = sqrt(1 - M^2) (Karman 1941; Tsien 1939).
        cm is positive nose up; cdp is the pressure integral, zero for inviscid flow to the accuracy
        of the panelling."""
        return self.forces_from_cp(karman_tsien(1.0 - gamma**2, mach), alpha_rad)

    def forces_from_cp(self, cp: np.ndarray, alpha_rad: float):
        cp_mid = 0.5 * (cp[:-1] + cp[1:])
        n_out = np.stack([self.tangent[:, 1], -self.tangent[:, 0]], axis=1)
        f = -(cp_mid * self.panel_length)[:, None] * n_out  # force per unit q on each panel
        fx, fy = f.sum(axis=0)
        ca, sa = np.cos(alpha_rad), np.sin(alpha_rad)
        cl = fy * ca - fx * sa
        cd = fx * ca + fy * sa
        arm = 0.5 * (self.a + self.b) - np.array([0.25, 0.0])
        cm = float(np.sum(-arm[:, 0] * f[:, 1] + arm[:, 1] * f[:, 0]))
        return float(cl), float(cm), float(cd)


def karman_tsien(cp0: np.ndarray, mach: float) -> np.ndarray:
    """Karman-Tsien compressible pressure coefficient from the incompressible one (0 <= M < 1)."""
    if not 0.0 <= mach < 1.0:
        raise ValueError(f"Mach {mach} is outside the Karman-Tsien rule's range 0 <= M < 1")
    if mach == 0.0:
        return cp0
    beta = np.sqrt(1.0 - mach**2)
    return cp0 / (beta + mach**2 / (1.0 + beta) * 0.5 * cp0)
