"""B-spline design variables (components/geometry/bspline.py): the basis, the geometry's and the lifting
line's twist and chord changes, exact partials, and the group's lattice equal to a fresh one at a design."""
import dataclasses

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from components.geometry.aircraft import aircraft_meshes
from components.geometry.bspline import SplineSpec, bspline_basis
from components.geometry.group import GeometryComp
from components.vlm import Condition, VLMSystem, build_lattice
from mdao.config import load_aircraft
from mdao.dsm import build_group, reference_of, with_splines

from tests.conftest import CONFIGS, ROOT


def test_basis_is_a_clamped_partition_of_unity():
    """de Boor: a clamped B-spline basis sums to 1 everywhere, is non-negative, and its first and last
    functions are 1 at the ends (the root and tip values are the end control points); degree 1 on
    two points is the straight line between them."""
    eta = np.linspace(0.0, 1.0, 57)
    for spec in (SplineSpec(8), SplineSpec(4, 2), SplineSpec(2, 1)):
        B = bspline_basis(eta, spec)
        assert B.shape == (57, spec.control_points)
        assert np.allclose(B.sum(axis=1), 1.0, atol=1e-14) and B.min() >= -1e-15
        assert B[0, 0] == pytest.approx(1.0) and B[-1, -1] == pytest.approx(1.0)
    assert np.allclose(bspline_basis(eta, SplineSpec(2, 1)) @ [1.0, 3.0], 1.0 + 2.0 * eta)
    with pytest.raises(ValueError, match="at least 4"):
        SplineSpec(3, 3)


def test_geometry_spline_inputs_change_twist_and_chord_with_exact_partials():
    """wing:twist_cp adds the spline's value at each strip's station to its incidence (a uniform change
    of 2 deg moves every strip by 2 deg: partition of unity); wing:chord_cp adds to every section's
    chord; all zero is the configuration as written. Partials against central differences."""
    ac = load_aircraft(ROOT / "tests" / "data" / "minimal_valid.yaml")
    splines = {"wing": {"twist": SplineSpec(4), "chord": SplineSpec(3, 2)}, "strut": {"twist": SplineSpec(2, 1)}}
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("g", GeometryComp(surfaces=ac.surfaces, splines=splines), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.run_model()
    base_inc, base_area = prob.get_val("wing:incidence").copy(), prob.get_val("wing:area").copy()
    prob.set_val("wing:twist_cp", 2.0 * np.ones(4))
    prob.set_val("wing:chord_cp", 0.1 * np.ones(3))
    prob.run_model()
    assert np.allclose(prob.get_val("wing:incidence"), base_inc + 2.0, atol=1e-12)
    span = ac.surfaces["wing"].le[-1, 1] * 2
    assert prob.get_val("wing:area")[0] == pytest.approx(base_area[0] + 0.1 * span, rel=1e-9)
    prob.set_val("wing:twist_cp", [0.5, -1.0, 2.0, 0.3])
    prob.set_val("strut:twist_cp", [1.0, -2.0])
    data = prob.check_partials(out_stream=None, method="fd", form="central", step=1e-6,
                               includes=["g"], excludes=[])
    data = {c: {k: v for k, v in pairs.items() if k[1].endswith("_cp")} for c, pairs in data.items()}
    assert any(data["g"])  # the spline inputs were checked
    assert_check_partials(data, atol=1e-6, rtol=1e-6)


def test_group_lattice_is_a_fresh_lattice_at_any_design():
    """At a design away from the configuration (twist spline, strut station), the group's aero outputs
    equal a vortex lattice built afresh from the group's own meshes (same cores, same rule): nothing of
    the baseline is frozen in the group, so it gives what `mdao analyze` gives for that geometry."""
    ac = with_splines(load_aircraft(CONFIGS / "tbw"), {"wing": {"twist": SplineSpec(6)}})
    prob = om.Problem(build_group(ac), reports=False)
    prob.setup()
    prob.set_val("wing:twist_cp", [1.0, -0.5, 0.8, -1.2, 0.4, -2.0])
    prob.set_val("strut:attach_eta", 0.85)
    prob.set_val("flight:alpha", 2.3)
    prob.run_model()
    meshes = [dataclasses.replace(m, points=prob.get_val(f"{m.name}:mesh"), incidence=prob.get_val(f"{m.name}:incidence"))
              for m in aircraft_meshes(ac.surfaces)]
    plates = aircraft_meshes({}, ac.si.bodies, ac.config.fidelity.aero.bodies)
    fresh = VLMSystem(build_lattice(meshes + plates), reference_of(ac), ac.si.flight.mach, "pg")
    c = fresh.solve(Condition(alpha=2.3)).coefficients
    for name in ("CL", "CDi", "Cm"):
        assert prob.get_val(f"aero:{name}")[0] == pytest.approx(c[name], rel=1e-10), name
