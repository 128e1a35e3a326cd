"""Induced drag as the wake's energy (components/vlm/trefftz.py), the least induced drag at a lift, and
the compiled Biot-Savart gradients the adjoint uses (components/vlm/biot_savart.py)."""
import numpy as np
import pytest

from components.geometry.surface import surface_mesh
from components.vlm import Condition, Reference, VLMSystem, build_lattice
from components.vlm.biot_savart import _block, pair_gradients
from components.vlm.trefftz import drag_gradients, drag_matrix, minimum_induced_drag, strip_circulation, wake_of
from mdao.config import load_aircraft
from mdao.studies.analyze import vlm_system

from tests.components.vlm.test_vlm import elliptic_wing, rectangular
from tests.conftest import CONFIGS

H = 1e-30


def test_planar_wake_least_drag_is_elliptic():
    """Munk's first theorem: a planar wake's least induced drag at a lift is CL^2 / (pi AR), the
    elliptic load (Katz & Plotkin sec. 8.1). AR 6 flat wing, cosine strips: e_min -> 1 at first order
    in the strip count (measured 1.0119, 1.0058, 1.0029 for 25, 50, 100 strips per side)."""
    values = []
    for strips in (25, 50, 100):
        lat = build_lattice([surface_mesh(rectangular(nc=2, ns=strips))])
        system = VLMSystem(lat, Reference(6.0, 1.0, 6.0, np.zeros(3)), 0.0, "none")
        values.append(0.5**2 / (np.pi * 6.0 * minimum_induced_drag(system, 0.5).CDi))
    assert values[-1] == pytest.approx(1.0, abs=0.004)
    assert values[0] > values[1] > values[2] > 1.0  # from above, as the discrete sheet converges


def test_elliptic_planform_induced_drag_in_the_energy_form():
    """Prandtl: the elliptic planform's loading is elliptic and CDi = CL^2 / (pi AR) (Anderson sec.
    5.3.1): within 0.1 % (measured 0.03 %; the sampled form of wave 1 gave 0.7 %)."""
    surface, area, span = elliptic_wing()
    system = VLMSystem(build_lattice([surface_mesh(surface)]), Reference(area, 1.0, span, np.zeros(3)), 0.0, "none")
    c = system.solve(Condition(alpha=4.0)).coefficients
    assert c["CDi"] == pytest.approx(c["CL"] ** 2 / (np.pi * 8.0), rel=1e-3)


def test_rectangular_wing_efficiency_converges_on_any_chordwise_count():
    """AR 6 flat rectangular wing at 4 deg: the span efficiency converges as the strips refine, whatever
    the chordwise count (own core at most 1 % of the bound segment). Measured 0.988, 0.985, 0.983 for
    50, 100, 200 strips per side. Peer: AeroSandbox 4.2.10's vortex lattice (near-field drag, 8
    chordwise panels, cosine strips), run here: e 0.994, 0.989, 0.987 for 50, 100, 200 strips per
    side, CL 0.2942 at 200 (this project: 0.2935)."""
    e = {}
    for nc in (4, 16):
        for ns in (50, 200):
            lat = build_lattice([surface_mesh(rectangular(nc=nc, ns=ns))])
            c = VLMSystem(lat, Reference(6.0, 1.0, 6.0, np.zeros(3)), 0.0, "none").solve(Condition(alpha=4.0)).coefficients
            e[nc, ns] = c["CL"] ** 2 / (np.pi * 6.0 * c["CDi"])
    assert e[4, 200] == pytest.approx(e[16, 200], abs=0.002)
    assert e[4, 200] == pytest.approx(0.987, abs=0.01)  # AeroSandbox, 200 strips
    assert abs(e[4, 200] - e[4, 50]) < 0.01


@pytest.fixture(scope="module")
def tbw_lattice():
    return vlm_system(load_aircraft(CONFIGS / "tbw"), 0.7, "pg")


def _loop(system):
    """A closed loop of unit circulation around the TBW-I's wing-strut-jury cell (right side): +1 on the
    wing strips between the jury and the strut junctions, and +-1 on the strut strips between the jury's
    root and the strut's tip and on the jury, the signs that make every vortex of the loop cancel."""
    lat = system.lattice
    rep = lat.strip_rep
    y = lat.mid[rep, 1]
    names = np.asarray(lat.surfaces)[lat.strip_surface]
    jury, strut = (names == "jury") & (y > 0), (names == "strut") & (y > 0)
    ends_y = np.concatenate([lat.a[rep, 1:2], lat.b[rep, 1:2]], axis=1)  # (strips, 2)
    y_jury_top, y_jury_root, y_strut_tip = ends_y[jury].max(), ends_y[jury].min(), ends_y[strut].max()
    wing = (names == "wing") & (y > y_jury_top) & (y < y_strut_tip)
    strut_part = strut & (y > y_jury_root)
    best = None
    for s_strut in (-1, 1):
        for s_jury in (-1, 1):
            G = np.where(wing, 1.0, 0.0) + s_strut * strut_part + s_jury * jury
            kappa = np.bincount(system.wake.node, np.concatenate([-G, G]), len(system.wake.count))
            if best is None or np.abs(kappa).max() < best[0]:
                best = (np.abs(kappa).max(), G)
    return best


def test_a_closed_loop_of_circulation_costs_no_drag(tbw_lattice):
    """Prandtl's box-wing theorem: a constant circulation around a closed cell of the wake (the wing,
    the strut and the jury between their junctions) sheds no vortex, so it changes neither lift nor
    induced drag. The loop's vortices cancel at every node (the junctions' ends are one vortex) and D
    of any load is unchanged by adding it, to round-off."""
    residual, loop = _loop(tbw_lattice)
    assert residual < 1e-12
    M = drag_matrix(tbw_lattice.wake)
    G = strip_circulation(tbw_lattice, tbw_lattice.panel_forces(Condition(alpha=2.0))[3])
    assert abs(loop @ M @ loop) < 1e-12 * abs(G @ M @ G) / (G @ G) * (loop @ loop)
    assert (G + 0.3 * loop) @ M @ (G + 0.3 * loop) == pytest.approx(G @ M @ G, rel=1e-12)


def test_least_drag_bounds_the_lattice_and_converges_with_mesh(tbw_lattice):
    """The least induced drag at the lattice's own lift is below its CDi (it is a minimum over every
    load), and its span efficiency converges with mesh: 1.020, 1.013, 1.012 for meshes x1-x3 of the
    TBW-I (all surfaces free), above 1 because the strut and jury make the wake non-planar."""
    c = tbw_lattice.solve(Condition(alpha=2.0)).coefficients
    optimum = minimum_induced_drag(tbw_lattice, c["CL"])
    assert optimum.CDi < c["CDi"]
    ref = tbw_lattice.reference
    e1 = c["CL"] ** 2 / (np.pi * ref.span**2 / ref.area * optimum.CDi)
    fine = vlm_system(load_aircraft(CONFIGS / "tbw"), 0.7, "pg", refinement=2)
    e2 = c["CL"] ** 2 / (np.pi * ref.span**2 / ref.area * minimum_induced_drag(fine, c["CL"]).CDi)
    assert 1.0 < e2 < e1 < 1.03
    assert e1 == pytest.approx(e2, abs=0.01)
    assert sum(optimum.surface_CL.values()) == pytest.approx(c["CL"], rel=1e-10)
    # with the other surfaces' loads as solved, the wing alone can do no better than all together
    G = strip_circulation(tbw_lattice, tbw_lattice.panel_forces(Condition(alpha=2.0))[3])
    wing_only = minimum_induced_drag(tbw_lattice, c["CL"], ["wing"], G)
    assert optimum.CDi < wing_only.CDi < c["CDi"]


def test_drag_gradients_against_complex_step():
    """The analytic gradients of the wake energy (positions and node cores) against complex steps, on
    a wing with a strut ending on one of its strip edges."""
    y = np.linspace(0.0, 1.0, 13)
    z = 0.1 * y**2
    ys, zs = np.linspace(0.3, y[8], 5), np.linspace(-0.2, z[8], 5)
    a = np.concatenate([np.column_stack([y[:-1], z[:-1]]), np.column_stack([ys[:-1], zs[:-1]])])
    b = np.concatenate([np.column_stack([y[1:], z[1:]]), np.column_stack([ys[1:], zs[1:]])])
    G = np.random.default_rng(0).normal(size=len(a))
    wake = wake_of(a, b)
    assert wake.count.max() == 3  # the junction: two wing strips and the strut's tip
    D, dG, da, db = drag_gradients(wake, G)
    assert D == pytest.approx(G @ drag_matrix(wake) @ G, rel=1e-13)
    for ends, grad, which in ((a, da, "a"), (b, db, "b")):
        step = np.zeros(ends.shape)
        for i in range(len(ends)):
            for c in range(2):
                shifted = ends.astype(complex)
                shifted[i, c] += 1j * H
                w = wake_of(shifted, b) if which == "a" else wake_of(a, shifted)
                step[i, c] = (G @ drag_matrix(w) @ G).imag / H
        assert np.allclose(grad, step, rtol=0, atol=1e-12 * np.abs(step).max())


def test_compiled_pair_gradients_against_complex_step():
    """biot_savart.pair_gradients (analytic, compiled) against complex steps of the vectorised
    Biot-Savart kernel: field points, both horseshoe ends, the cores, and the induced velocity;
    field points on their own bound segments included (the velocity there is 0, its gradient is not)."""
    rng = np.random.default_rng(1)
    n, m, r = 40, 30, 3
    fields = rng.normal(size=(n, 3))
    a = rng.normal(size=(m, 3))
    b = a + 0.3 * rng.normal(size=(m, 3))
    fields[:4] = 0.5 * (a[:4] + b[:4])
    core = 0.01 + 0.05 * np.abs(rng.normal(size=m))
    fw, sw = rng.normal(size=(n, 3, r)), rng.normal(size=m)

    def total(fields, a, b, core):
        v = _block(fields, a, b, core, True)
        return sum(np.einsum("ij,j,io->o", v[c], sw, fw[:, c]) for c in range(3))

    g_field, g_a, g_b, induced, g_core, g_sw = pair_gradients(fields, a, b, core, fw, sw)
    v = _block(fields, a, b, core, True)
    assert np.allclose(induced, np.stack([v[c] @ sw for c in range(3)], axis=1), rtol=0, atol=1e-13)
    for arr, grad, k in ((fields, g_field, 0), (a, g_a, 1), (b, g_b, 2)):
        for i in (0, 3, len(arr) - 1):
            for c in range(3):
                args = [fields, a, b, core]
                shifted = arr.astype(complex)
                shifted[i, c] += 1j * H
                args[k] = shifted
                assert np.allclose(grad[i, c], total(*args).imag / H, rtol=1e-10, atol=1e-10)
    for j in (0, m - 1):
        shifted = core.astype(complex)
        shifted[j] += 1j * H
        assert np.allclose(g_core[j], total(fields, a, b, shifted).imag / H, rtol=1e-10, atol=1e-10)
    # d S / d sw_j = sum_i fw_i . V_ij
    assert np.allclose(g_sw, sum(v[c].T @ fw[:, c] for c in range(3)), rtol=1e-12, atol=1e-12)
    # rank-one weights fw_ic,o = n_ic s_io give the same as the full tensor
    normals, scalars = rng.normal(size=(n, 3)), rng.normal(size=(n, r))
    full = pair_gradients(fields, a, b, core, normals[:, :, None] * scalars[:, None, :], sw)
    for x, y in zip(full, pair_gradients(fields, a, b, core, (normals, scalars), sw)):
        assert np.allclose(x, y, rtol=1e-12, atol=1e-12)
