"""Linearisation of the 6-DOF equations and the classical modes (components.dynamics.modes) against the
classical longitudinal and lateral state-space matrices built directly from the same derivatives
(components.dynamics.linear_model.classical_matrices; Nelson, Flight Stability and Automatic Control,
eqs. 4.48 and 5.38). Derivative sets: the Navion (Nelson App. B / Teper 1969) and the Boeing 747 in
power approach (Heffley & Jewell, NASA CR-2144, as in Roskam Part I App. B), from
../shared/reference/aircraft/{navion,boeing747}.yaml (SOURCES.md there)."""
import numpy as np
import pytest

from components.dynamics.earth import FlatEarth
from components.dynamics.linear_model import DerivativeSet, LinearDerivativeModel, classical_matrices
from components.dynamics.modes import euler_rates, linearize, modes, nonzero_eigenvalues, to_quaternion_state, trim_state
from components.dynamics.rigid_body import MassProperties
from components.dynamics.simulate import Vehicle, state_derivatives
from components.dynamics.units import FT, SLUG

G = 9.80665


def _set(S, b, c, V, rho, CL0, CD0, inertia, derivatives):
    """A derivative set at level trim; the mass is the one the set's trim CL carries (W = CL0 q S), so the
    trim point is an exact equilibrium of the nonlinear equations."""
    S, b, c, V, rho = S * FT**2, b * FT, c * FT, V * FT, rho * SLUG / FT**3
    mass = CL0 * 0.5 * rho * V**2 * S / G
    ixx, iyy, izz, ixz = (v * SLUG * FT**2 for v in inertia)
    return DerivativeSet(S, b, c, V, rho, MassProperties.from_moments(mass, ixx, iyy, izz, ixz), CL0, CD0, derivatives)


NAVION = _set(184, 33.4, 5.7, 176, 0.002378, 0.41, 0.05, (1048, 3000, 3530, 0), dict(
    CL_alpha=4.44, CD_alpha=0.33, Cm_alpha=-0.683, CL_alpha_dot=0.0, Cm_alpha_dot=-4.36, CL_q=3.8, Cm_q=-9.96,
    CL_delta_e=0.355, Cm_delta_e=-0.923, CY_beta=-0.564, Cl_beta=-0.074, Cn_beta=0.071, Cl_p=-0.410, Cn_p=-0.0575,
    Cl_r=0.107, Cn_r=-0.125, Cl_delta_a=-0.134, Cn_delta_a=-0.0035, CY_delta_r=0.157, Cl_delta_r=0.107,
    Cn_delta_r=-0.072))
B747 = _set(5500, 195.68, 27.31, 221, 0.002389, 1.76, 0.263, (13.7e6, 30.5e6, 43.1e6, 0.83e6), dict(
    Cm_u=0.071, Cm_alpha=-1.45, Cm_alpha_dot=-3.3, Cm_q=-21.4, CL_u=-0.22, CL_alpha=5.67, CL_alpha_dot=6.7,
    CL_q=5.65, CD_u=1.13, CD_alpha=0.0, Cl_beta=-0.281, Cl_p=-0.502, Cl_r=0.195, Cn_beta=0.184, Cn_p=-0.222,
    Cn_r=-0.36, CY_beta=-1.08))


@pytest.mark.parametrize("name, derivative_set", [("navion", NAVION), ("boeing747", B747)])
def test_linearised_6dof_has_the_classical_eigenvalues(name, derivative_set):
    """The trim point is an equilibrium of the nonlinear equations (residuals below 1e-12), and the
    eigenvalues of the linearised 12-state model (nonzero ones: heading and position are neutral) equal
    those of the classical 4 x 4 longitudinal and lateral matrices to 1e-6 relative (issue 16); the
    alpha-dot terms (the 747's CL_alpha_dot 6.7, Cm_alpha_dot -3.3) and the 747's Ixz are in both."""
    vehicle, earth = Vehicle(derivative_set.mass, LinearDerivativeModel(derivative_set)), FlatEarth(G)
    y0 = trim_state(derivative_set.speed, 0.0)
    residual = euler_rates(y0, state_derivatives(vehicle, earth, 0.0, to_quaternion_state(y0), {}))
    assert np.max(np.abs(residual[:6])) < 1e-12
    a = linearize(vehicle, earth, y0, {})
    a_long, a_lat = classical_matrices(derivative_set, G)
    ours = nonzero_eigenvalues(a[:9, :9])
    classical = np.sort_complex(np.concatenate([np.linalg.eigvals(a_long), np.linalg.eigvals(a_lat)]))
    classical = classical[np.abs(classical) > 1e-9 * np.max(np.abs(classical))]
    assert len(ours) == len(classical) == 8
    for mine, theirs in zip(ours, classical):
        assert abs(mine - theirs) <= 1e-6 * abs(theirs)


def test_modes_are_named_from_their_eigenvectors():
    """The Navion's modes: a lightly damped slow phugoid, a well damped short period, a Dutch roll, a
    fast roll subsidence and a slow spiral, each identified by its eigenvector (measured: phugoid
    0.214 rad/s zeta 0.078; short period 3.57 rad/s zeta 0.70; Dutch roll 2.40 rad/s zeta 0.20; roll
    time to half 0.082 s; spiral 85 s)."""
    vehicle, earth = Vehicle(NAVION.mass, LinearDerivativeModel(NAVION)), FlatEarth(G)
    found = {m.name: m for m in modes(linearize(vehicle, earth, trim_state(NAVION.speed, 0.0), {}))}
    assert set(found) == {"phugoid", "short period", "Dutch roll", "roll subsidence", "spiral"}
    assert found["phugoid"].frequency < 0.5 < found["short period"].frequency
    assert found["phugoid"].damping < 0.2 < found["short period"].damping
    assert found["roll subsidence"].time_constant < 0.5 < found["spiral"].time_constant
    assert all(m.stable for m in found.values())
