"""Airfoil discipline: panel method, boundary-layer closures and the coupled solve (issue 5).

References: the Joukowski map (exact potential flow), thin-airfoil theory, Blasius' flat-plate
solution, Schlichting's turbulent flat-plate friction law, and XFOIL 6.99 polars computed on this
machine (../shared/reference/airfoils/peer_polars, SOURCES.md there)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from components.airfoil.boundary_layer import LAMINAR, TURBULENT, interval_jacobians
from components.airfoil.closures import secondary
from components.airfoil.panels import PanelAirfoil, karman_tsien
from components.airfoil.polar import inviscid_polar, panel_airfoil, zero_lift_angle
from components.geometry.airfoils import naca, read_coordinates
from mdao.cli import main

from tests.conftest import reference



def joukowski(mu: complex, n: int):
    """Joukowski airfoil z = zeta + 1/zeta of the circle through zeta = 1 centred at mu, chord-scaled,
    and its exact lift coefficient cl(alpha) = 8 pi a sin(alpha + beta) / c."""
    a = abs(1 - mu)
    theta = np.angle(1 - mu) + np.linspace(0.0, 2.0 * np.pi, n)
    z = mu + a * np.exp(1j * theta)
    z = z + 1.0 / z
    x0, chord = z.real.min(), z.real.max() - z.real.min()
    beta = np.arcsin(mu.imag / a)
    nodes = np.column_stack([(z.real - x0) / chord, z.imag / chord])
    return nodes, (lambda alpha: 8.0 * np.pi * a * np.sin(alpha + beta) / chord)


@pytest.mark.parametrize("mu", [-0.1 + 0j, -0.08 + 0.08j, -0.12 + 0.05j])
def test_panel_method_matches_joukowski_exact_lift(mu):
    """Cusped Joukowski sections, symmetric and cambered: cl within 0.2 % (or 1e-3 where it vanishes)
    of the conformal-map value at 0 and 6 deg."""
    nodes, exact = joukowski(mu, 161)
    panel = PanelAirfoil(nodes)
    for alpha_deg in (0.0, 6.0):
        alpha = np.radians(alpha_deg)
        cl, _, cd = panel.pressure_forces(panel.inviscid.gamma(alpha), alpha)
        assert cl == pytest.approx(exact(alpha), rel=2e-3, abs=1e-3)
        assert abs(cd) < 2e-3  # d'Alembert: no pressure drag in potential flow


def test_zero_lift_angle_of_naca2412_near_thin_airfoil_theory():
    """Thin-airfoil theory for the NACA 24xx mean line: alpha_L0 = -2.08 deg (Abbott & von Doenhoff
    sec. 4.3; measured -2.0 deg). Thickness moves the panel value slightly; allow 0.2 deg."""
    panel = panel_airfoil(naca("naca2412"))
    assert zero_lift_angle(panel) == pytest.approx(-2.08, abs=0.2)


def test_lift_slope_of_symmetric_sections_above_two_pi():
    """Potential-flow lift slope rises with thickness: about 2 pi (1 + 0.77 t/c) (Abbott & von
    Doenhoff fig. 56 trend); NACA 0012 within 2 % of 2 pi * 1.092."""
    panel = panel_airfoil(read_coordinates(reference("airfoils") / "coords" / "naca0012.dat"))
    rows = inviscid_polar(panel, [0.0, 2.0])
    slope = (rows[1]["cl"] - rows[0]["cl"]) / np.radians(2.0)
    assert slope == pytest.approx(2 * np.pi * (1 + 0.77 * 0.12), rel=0.02)


def test_karman_tsien_against_prandtl_glauert():
    """Karman-Tsien tends to Prandtl-Glauert, Cp0/beta, as Cp0 -> 0, and raises suction peaks more
    than it: on NACA 0006 at 1 deg, M 0.5, cl(M)/cl(0) lies between 1/beta and 1.03/beta."""
    beta = np.sqrt(1 - 0.25)
    assert karman_tsien(np.array([-1e-6]), 0.5)[0] == pytest.approx(-1e-6 / beta, rel=1e-5)
    panel = panel_airfoil(naca("naca0006"))
    cl0 = inviscid_polar(panel, [1.0], 0.0)[0]["cl"]
    ratio = inviscid_polar(panel, [1.0], 0.5)[0]["cl"] / cl0
    assert 1 / beta < ratio < 1.03 / beta
    with pytest.raises(ValueError, match="Mach 1.0"):
        inviscid_polar(panel, [1.0], 1.0)


@pytest.mark.parametrize("name", ["s809", "naca0012", "naca2412", "naca4415", "naca23015", "naca652415",
                                  "fx61163", "du84132v"])
def test_every_reference_file_gives_a_panel_solution(name):
    """Files as given (sharp, blunt and cusped edges): finite lift with a slope within 15 % of the
    thickness-corrected 2 pi, and the sharp/blunt classification of SOURCES.md."""
    shape = read_coordinates(reference("airfoils") / "coords" / f"{name}.dat")
    panel = panel_airfoil(shape)
    rows = inviscid_polar(panel, [0.0, 4.0])
    slope = (rows[1]["cl"] - rows[0]["cl"]) / np.radians(4.0)
    assert np.isfinite([r["cl"] for r in rows]).all()
    assert slope == pytest.approx(2 * np.pi * (1 + 0.77 * shape.thickness), rel=0.15)
    if name in ("naca0012",):
        assert not panel.sharp and panel.te_gap == pytest.approx(0.00252, abs=2e-4)


def test_sources_blow_outwards_with_a_stagnant_interior():
    """The Dirichlet condition psi = psi0 with surface sources must leave the interior at rest, so
    that just outside the sheet the normal velocity equals the source strength and the tangential
    velocity equals gamma (potential-flow jump conditions across source and vortex sheets)."""
    from components.airfoil.panels import source_velocity, vortex_velocity
    from components.airfoil.viscous import ViscousAirfoil

    panel = panel_airfoil(read_coordinates(reference("airfoils") / "coords" / "naca4415.dat"))
    solver = ViscousAirfoil(panel, 1e6)
    s_mid = 0.5 * (panel.s[:-1] + panel.s[1:])
    sigma = 0.002 + 0.001 * np.sin(np.pi * s_mid / panel.s[-1])  # one strength per panel
    gamma = solver._gamma_per_airfoil_source @ sigma
    for j in (10, 60, 100, 150):
        mid = 0.5 * (panel.a[j] + panel.b[j])
        t = panel.tangent[j]
        n_out = np.array([t[1], -t[0]])
        for side in (1.0, -1.0):
            point = (mid + side * 1e-6 * n_out)[None]
            va, vb = vortex_velocity(point, panel.a, panel.b)
            sa, sb = source_velocity(point, panel.a, panel.b)
            vel = (np.einsum("ijk,j->ik", va, gamma[:-1]) + np.einsum("ijk,j->ik", vb, gamma[1:])
                   + np.einsum("ijk,j->ik", sa + sb, sigma))
            if not panel.sharp:
                te = panel.te_velocity(point)
                vel += te[:, 0] * gamma[0] + te[:, 1] * gamma[-1]
            outside = side > 0
            assert vel[0] @ n_out == pytest.approx(sigma[j] if outside else 0.0, abs=2e-4)
            tangential = 0.5 * (gamma[j] + gamma[j + 1]) if outside else 0.0
            assert vel[0] @ t == pytest.approx(tangential, abs=2e-4)


def test_coincident_nodes_are_refused():
    nodes, _ = joukowski(-0.08 + 0.08j, 81)
    nodes = np.insert(nodes, 40, nodes[40], axis=0)
    with pytest.raises(ValueError, match="zero-length panel"):
        PanelAirfoil(nodes)


def _march(itype, x, u0, re):
    states = [u0]
    for j in range(1, len(x)):
        u = states[-1].copy()
        for _ in range(30):
            r, _, d2, _ = interval_jacobians(states[-1][None], u[None], x[j - 1 : j], x[j : j + 1],
                                             np.zeros(1), np.zeros(1), np.array([itype]), 9.0, re,
                                             np.array([np.inf]))
            du = np.linalg.solve(d2[0][:, :3], -r[0])
            u[:3] += du
            if np.abs(du[1:] / u[1:3]).max() < 1e-10:
                break
        states.append(u)
    return np.array(states)


def test_laminar_flat_plate_matches_blasius():
    """Blasius: theta = 0.664 x / sqrt(Re_x), H = 2.59. The integral method within 1 % and 1.5 %."""
    re = 1e6
    x = np.geomspace(1e-3, 1.0, 60)
    theta0 = 0.664 * x[0] / np.sqrt(re * x[0])
    u = _march(LAMINAR, x, np.array([0.0, theta0, 2.59 * theta0, 1.0]), re)
    blasius = 0.664 * x / np.sqrt(re * x)
    assert u[-1, 1] / blasius[-1] == pytest.approx(1.0, abs=0.01)
    assert u[-1, 2] / u[-1, 1] == pytest.approx(2.59, rel=0.015)


def test_turbulent_flat_plate_friction_near_schlichting():
    """Schlichting's law cf = (2 log10 Re_x - 0.65)^-2.3 at Re_x = 1e7, from a turbulent start at
    Re_x = 1e5: within 12 % (the lag equation still remembers its start)."""
    re = 1e7
    x = np.geomspace(1e-2, 1.0, 80)
    theta0 = 0.036 * x[0] * (re * x[0]) ** -0.2
    u = _march(TURBULENT, x, np.array([0.04, theta0, 1.4 * theta0, 1.0]), re)
    cf = secondary(u[-1, 1], u[-1, 2], u[-1, 0], 1.0, re, 2)["cf"]
    assert float(cf) == pytest.approx((2 * np.log10(re) - 0.65) ** -2.3, rel=0.12)


def test_cli_inviscid_polar_json(capsys):
    assert main(["polar", "naca2412", "--inviscid", "--alpha", "0", "4", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [p["alpha_deg"] for p in out["points"]] == [0.0, 2.0, 4.0]
    assert out["points"][0]["cl"] == pytest.approx(0.26, abs=0.02)  # 2pi * 2.08 deg, thickness-corrected


def test_cli_polar_refusals(capsys):
    """No Reynolds number and no --inviscid, a zero step, a missing file: one line each, status 2."""
    assert main(["polar", "naca2412", "--alpha", "0", "5", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--re" in err[0]
    assert main(["polar", "naca2412", "--inviscid", "--alpha", "0", "5", "0"]) == 2
    assert "step must be non-zero" in capsys.readouterr().err
    assert main(["polar", "nope.dat", "--inviscid", "--alpha", "0", "5", "1"]) == 2
    assert "nope.dat" in capsys.readouterr().err
