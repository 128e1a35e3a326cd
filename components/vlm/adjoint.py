"""Exact sensitivities of the VLM outputs to the mesh, the strip incidences and the flight condition.

Outputs y (solver.OUTPUTS) depend on the circulation, which solves A(theta) gamma = r(theta, w), and
on the panel geometry theta = (a, b, cp, mid, normal, tilt) directly. With the adjoint
psi = A^-T (dy/dgamma)^T (one transposed solve with the stored LU factors, all outputs at once):

    dy/dtheta = dy/dtheta|_gamma + psi^T (dr/dtheta - d(A gamma)/dtheta)

The Biot-Savart kernel's own gradients are taken by complex step on the vectorised kernel (exact to
round-off, no subtractive error) and contracted on the fly, so no n x n x 3 x 3 tensor is stored;
everything else is differentiated by hand. The panel geometry's dependence on its four mesh corners
and its strip incidence is taken by complex step per panel (each panel depends on its own corners
only, so one perturbation covers all panels) and scattered to the mesh nodes.

Frozen in the derivatives (and in the component): the vortex-core radii, own and junction (baseline
geometry), and the
Mach number (its partial is taken by central differences of the whole analysis). Not available for
compressibility 'kt', whose per-panel rule is not differentiated here.
"""
from __future__ import annotations

import numpy as np

from .biot_savart import _block, _row_blocks, receiving_cores, trefftz_pair_wash
from .lattice import panel_geometry
from .solver import OUTPUTS, Condition, VLMError, VLMSystem

H = 1e-30  # complex step


def condition_sensitivities(system: VLMSystem, cond: Condition) -> dict[str, np.ndarray]:
    """d(outputs)/d(alpha deg, beta deg, p_hat, q_hat, r_hat, each deflection deg), by complex step
    through the post-solve (the unit solutions do not depend on the condition)."""
    out = {}
    for name in ("alpha", "beta", "p_hat", "q_hat", "r_hat"):
        perturbed = Condition(**{**cond.__dict__, name: getattr(cond, name) + 1j * H})
        out[name] = system.output_vector(perturbed).imag / H
    for ctl in system.lattice.control_names:
        deflections = dict(cond.deflections)
        deflections[ctl] = deflections.get(ctl, 0.0) + 1j * H
        out[f"control:{ctl}"] = system.output_vector(Condition(**{**cond.__dict__, "deflections": deflections})).imag / H
    return out


def _pair_gradients(fields, a, b, core, field_weights, source_weights):
    """Gradients of  S_o = sum_ij fw_io . V(field_i; a_j, b_j) sw_j  (o = outputs) by complex step.

    Returns d S / d field (N, 3, m), d S / d a (M, 3, m), d S / d b (M, 3, m) and the plain induced
    velocity sum_j V_ij sw_j at each field point (N, 3).
    """
    n, m_out = len(fields), field_weights.shape[2]
    g_field = np.zeros((n, 3, m_out))
    g_a = np.zeros((len(a), 3, m_out))
    g_b = np.zeros((len(a), 3, m_out))
    induced = np.zeros((n, 3))
    for rows in _row_blocks(n, len(a)):
        p = fields[rows]
        fw = field_weights[rows]
        v0 = _block(p, a, b, core, True)
        induced[rows] = np.stack([v @ source_weights for v in v0], axis=1)
        for which, base, g_src in (("a", a, g_a), ("b", b, g_b)):
            for k in range(3):
                shifted = base.astype(complex)
                shifted[:, k] += 1j * H
                vx, vy, vz = _block(p, shifted, b, core, True) if which == "a" else _block(p, a, shifted, core, True)
                # dV_ij/d(src_j,k): (rows, M, 3) -> contract with fw (rows, 3, m) over rows and components.
                dv = (vx.imag / H, vy.imag / H, vz.imag / H)  # dV_ij/d(src_j,k), each (rows, M)
                # sum over field rows and components: BLAS products per component
                contribution = sum(d.T @ fw[:, comp, :] for comp, d in enumerate(dv))
                g_src[:, k, :] += contribution * source_weights[:, None]
                # Translation invariance: d/d(field) = -(d/da + d/db) pairwise.
                summed = np.stack([d @ source_weights for d in dv], axis=1)  # (rows, 3)
                g_field[rows, k, :] -= np.einsum("rc,rco->ro", summed, fw)
    return g_field, g_a, g_b, induced


def _trefftz_gradients(lat, gamma):
    """Gradients of the Trefftz drag w.r.t. a, b and gamma (rho = 1, V = 1).

    D = -1/2 sum_s G_s sum_j T(E_s, d_s; a_j, b_j) gamma_j, with G_s the strip's total circulation and
    E_s, d_s the sampling point and normal x width of strip s, taken from its representative panel
    (biot_savart.trefftz_normal_wash, solver.VLMSystem).
    """
    rep = lat.strip_rep
    f = lat.span_fraction[rep]
    a, b = lat.a, lat.b
    strip_gamma = np.bincount(lat.strip, gamma, len(rep))
    groups = list(receiving_cores(lat.surface, lat.core, lat.junction_core, lat.strip_surface))

    def wn_matrix(E_y, E_z, d_y, d_z, ay, az, by, bz):  # strips' samples, each wake; cores by the junction rule
        dtype = np.result_type(E_y, E_z, d_y, d_z, ay, az, by, bz)
        T = np.empty((len(E_y), len(ay)), dtype=dtype)
        for _, sel, core in groups:
            T[sel] = trefftz_pair_wash(E_y[sel], E_z[sel], d_y[sel], d_z[sel], ay, az, by, bz, (core**2)[None, :])
        return T

    ar, br = a[rep], b[rep]
    args = [ar[:, 1] + f * (br[:, 1] - ar[:, 1]), ar[:, 2] + f * (br[:, 2] - ar[:, 2]),
            br[:, 1] - ar[:, 1], br[:, 2] - ar[:, 2], a[:, 1], a[:, 2], b[:, 1], b[:, 2]]
    T = wn_matrix(*args)  # (strips, panels)
    dD_dgamma = -0.5 * ((T @ gamma)[lat.strip] + T.T @ strip_gamma)
    grads = []
    for k in range(8):
        shifted = [x.astype(complex) if i == k else x for i, x in enumerate(args)]
        shifted[k] = shifted[k] + 1j * H
        dT = wn_matrix(*shifted).imag / H
        # arguments 0-3 belong to the sampling strip, 4-7 to the wake vortex of each panel
        grads.append(-0.5 * strip_gamma * (dT @ gamma) if k < 4 else -0.5 * gamma * (dT.T @ strip_gamma))
    gE_y, gE_z, gd_y, gd_z, ga_y, ga_z, gb_y, gb_z = grads
    g_a = np.zeros((len(a), 3))
    g_b = np.zeros((len(a), 3))
    g_a[:, 1], g_a[:, 2] = ga_y, ga_z
    g_b[:, 1], g_b[:, 2] = gb_y, gb_z
    np.add.at(g_a[:, 1], rep, (1 - f) * gE_y - gd_y)
    np.add.at(g_a[:, 2], rep, (1 - f) * gE_z - gd_z)
    np.add.at(g_b[:, 1], rep, f * gE_y + gd_y)
    np.add.at(g_b[:, 2], rep, f * gE_z + gd_z)
    return g_a, g_b, dD_dgamma


def geometry_sensitivities(system: VLMSystem, cond: Condition):
    """d(OUTPUTS)/d(panel a, b, cp, mid, normal, tilt): dict of (n, 3, m) arrays, and te_x (n, 2, m),
    the trailing-edge x behind each panel's legs."""
    if system.compressibility in ("kt", "vspaero") and system.mach > 0:
        raise VLMError(f"geometry derivatives are not available for compressibility '{system.compressibility}'; "
                       "use 'pg'")
    lat, ref = system.lattice, system.reference
    beta = system.beta
    S = np.array([1.0 / beta, 1.0, 1.0])
    weights, v, omega, gamma, force = system.panel_forces(cond)
    n, m = lat.n_panels, len(system.output_names)
    f_panel, m_dir = system.panel_output_weights(cond.alpha)
    r = lat.mid - ref.point
    l = system.segment
    c = f_panel + np.cross(m_dir[None, :, :], r[:, None, :])  # (n, m, 3)
    v_local = v - np.cross(omega, r) + system.induced_unit @ weights
    u = gamma[:, None, None] * np.cross(l[:, None, :], c)  # (n, m, 3): y_o = sum_i u_io . V_i
    g = {k: np.zeros((n, 3, m)) for k in ("a", "b", "cp", "mid", "normal", "tilt")}
    # --- explicit: segment, rotation term, moment arm
    dy_dl = gamma[:, None, None] * np.cross(c, v_local[:, None, :])  # (n, m, 3)
    g["b"] += dy_dl.transpose(0, 2, 1)
    g["a"] -= dy_dl.transpose(0, 2, 1)
    g["mid"] += np.cross(omega[None, None, :], u).transpose(0, 2, 1)
    g["mid"] += np.cross(force[:, None, :], m_dir[None, :, :]).transpose(0, 2, 1)
    # --- dy/dgamma: direct, through the induced velocity at the bound midpoints, Trefftz drag
    dy_dgamma = np.einsum("ic,ioc->io", v_local, np.cross(l[:, None, :], c))
    stretch_a, stretch_b = lat.a * S, lat.b * S
    everywhere = np.arange(n)
    u_stretched = u.transpose(0, 2, 1) * S[None, :, None]  # (n, 3, m): physical u . W = (S u) . W_s
    for _, sel, core in system.receiving(everywhere):
        dy_dgamma += _induced_transpose(lat.mid[sel] * S, stretch_a, stretch_b, core, u_stretched[sel])
    # --- trailing-leg forces (solver.leg_loads): linear in each panel's own circulation and geometry
    dy_dgamma += _leg_contributions(system, f_panel, m_dir, np.ones(n), v, omega)
    g["te_x"] = np.zeros((n, 2, m))
    for key, base in (("a", lat.a), ("b", lat.b), ("te_x", lat.trailing_edge_x)):
        for k in range(base.shape[1]):
            shifted = base.astype(complex)
            shifted[:, k] += 1j * H
            geometry = {key: shifted}
            g[key][:, k, :] += _leg_contributions(system, f_panel, m_dir, gamma, v, omega, **geometry).imag / H
    ga_t, gb_t, dD_dgamma = _trefftz_gradients(lat, gamma)
    i_cdi = OUTPUTS.index("CDi")
    scale_cdi = 1.0 / (0.5 * ref.area)
    dy_dgamma[:, i_cdi] = dD_dgamma * scale_cdi
    g["a"][:, :, i_cdi] += ga_t * scale_cdi
    g["b"][:, :, i_cdi] += gb_t * scale_cdi
    # --- induced velocity at the midpoints depends on mid, a, b
    gm, ga, gb, _ = _receiving_pair_gradients(system, lat.mid * S, stretch_a, stretch_b, u_stretched, gamma)
    g["mid"] += gm * S[None, :, None]
    g["a"] += ga * S[None, :, None]
    g["b"] += gb * S[None, :, None]
    # --- adjoint of the circulation equations
    psi = system.solve_linear(dy_dgamma, trans=1)  # (n, m)
    n_scaled = lat.normal * S
    fw = -(psi[:, None, :] * n_scaled[:, :, None])  # field weights of -psi^T (A gamma)
    gc, ga, gb, induced_cp = _receiving_pair_gradients(system, lat.cp * S, stretch_a, stretch_b, fw, gamma)
    g["cp"] += gc * S[None, :, None]
    g["a"] += ga * S[None, :, None]
    g["b"] += gb * S[None, :, None]
    g["normal"] -= (induced_cp * S)[:, :, None] * psi[:, None, :]
    # right-hand side r_i = -v.n_i + (omega x (cp_i - ref)).n_i - sum_c delta_c g_ci v.tilt_i
    rel = np.cross(omega, lat.cp - ref.point)
    g["normal"] += (-v + rel)[:, :, None] * psi[:, None, :]
    g["cp"] += np.cross(lat.normal, omega)[:, :, None] * psi[:, None, :]
    deflection = np.zeros(n)
    for k, ctl in enumerate(lat.control_names):
        deflection += lat.control_gain[k] * np.radians(cond.deflections.get(ctl, 0.0))
    g["tilt"] += -(deflection[:, None] * v[None, :])[:, :, None] * psi[:, None, :]
    return g


def _leg_contributions(system: VLMSystem, f_panel, m_dir, gamma, v, omega, **geometry) -> np.ndarray:
    """(n, m): each panel's trailing legs' share of every output (solver.leg_loads with this geometry)."""
    force, moment = system.leg_loads(gamma, v, omega, **geometry)
    return np.einsum("ioc,ic->io", f_panel, force) + moment @ m_dir.T


def _receiving_pair_gradients(system: VLMSystem, fields, a, b, field_weights, source_weights):
    """_pair_gradients with every panel's field point seeing the cores of its own surface (the
    junction rule): the field gradients and induced velocities by rows, the source gradients summed."""
    n = len(fields)
    g_field = np.zeros((n, 3, field_weights.shape[2]))
    induced = np.zeros((n, 3))
    g_a = np.zeros((len(a), 3, field_weights.shape[2]))
    g_b = np.zeros_like(g_a)
    for _, sel, core in system.receiving(np.arange(n)):
        gf, ga, gb, ind = _pair_gradients(fields[sel], a, b, core, field_weights[sel], source_weights)
        g_field[sel], induced[sel] = gf, ind
        g_a += ga
        g_b += gb
    return g_field, g_a, g_b, induced


def _induced_transpose(fields, a, b, core, field_weights):
    """sum_i fw_io . V(field_i; a_j, b_j) for each source j: (M, m)."""
    out = np.zeros((len(a), field_weights.shape[2]))
    for rows in _row_blocks(len(fields), len(a)):
        vx, vy, vz = _block(fields[rows], a, b, core, True)
        fw = field_weights[rows]
        out += vx.T @ fw[:, 0, :] + vy.T @ fw[:, 1, :] + vz.T @ fw[:, 2, :]
    return out


def chain_to_mesh(lat, g: dict, node_points: np.ndarray, incidence: np.ndarray):
    """Chain panel-quantity gradients g (n, 3, m) to mesh nodes (N, 3, m) and strip incidences (K, m).

    node_points: (N, 3) all mesh nodes in Lattice.corners numbering; incidence: (K,) deg.
    """
    m = next(iter(g.values())).shape[2]
    corners = [node_points[lat.corners[:, k]] for k in range(4)]
    inc = incidence[lat.incidence_index]
    keys = ("a", "b", "cp", "mid", "normal", "tilt")

    def contract(geo_imag):
        return sum(np.einsum("nc,nco->no", geo_imag[k], g[k]) for k in keys)

    d_nodes = np.zeros((len(node_points), 3, m))
    for corner in range(4):
        for comp in range(3):
            shifted = [c.astype(complex) if i == corner else c for i, c in enumerate(corners)]
            shifted[corner] = shifted[corner].copy()
            shifted[corner][:, comp] += 1j * H
            geo = panel_geometry(*shifted, lat.span_fraction, inc, lat.camber, lat.lift_slope_factor)
            d_panel = contract({k: geo[k].imag / H for k in keys})  # (n, m)
            np.add.at(d_nodes[:, comp, :], lat.corners[:, corner], d_panel)
    if "te_x" in g:  # the trailing-edge x behind each leg is a mesh node's x
        for side in range(2):
            np.add.at(d_nodes[:, 0, :], lat.trailing_edge_nodes[:, side], g["te_x"][:, side, :])
    geo = panel_geometry(*corners, lat.span_fraction, inc + 1j * H, lat.camber, lat.lift_slope_factor)
    d_panel = contract({k: geo[k].imag / H for k in keys})
    d_incidence = np.zeros((len(incidence), m))
    np.add.at(d_incidence, lat.incidence_index, d_panel)
    return d_nodes, d_incidence
