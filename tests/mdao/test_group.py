"""The plug-in group as a larger framework sees it (issue 19): a plain check_partials() passes, and the
dimensional loads and reference quantities it couples to."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from mdao.config import load_aircraft
from mdao.dsm import build_group, reference_of

from tests.conftest import CONFIGS


@pytest.mark.parametrize("config", ["tbw", "asw24"])
def test_plain_check_partials_passes(config):
    """A user's check_partials() with no options passes at OpenMDAO's default tolerances (1e-6): each
    component declares the finite-difference check that suits its outputs (central steps above their
    round-off, directional checks on the lattice's meshes). The TBW-I took 621 s and reported the
    L/D and the build-up's viscosity partials wrong with the defaults; now about 5 s (not asserted:
    speed is measured in benchmarks)."""
    prob = om.Problem(build_group(load_aircraft(CONFIGS / config)), reports=False)
    prob.setup()
    prob.run_model()
    data = prob.check_partials(out_stream=None, compact_print=True)
    assert data
    assert_check_partials(data)


def test_dimensional_loads_and_reference_quantities():
    """aero:lift = q S CL, aero:pitch_moment = q S c Cm (with the bodies' Cm_body when the semi-empirical
    stage is in the model), aero:roll_moment = q S b Cl; the reference quantities are the
    configuration's (SI); partials by complex step."""
    for config in ("tbw", "p92j"):
        ac = load_aircraft(CONFIGS / config)
        prob = om.Problem(build_group(ac), reports=False)
        prob.setup(force_alloc_complex=True)
        prob.set_val("flight:beta", 3.0)
        prob.run_model()
        ref = reference_of(ac)
        q = prob.get_val("flight:dynamic_pressure")[0]
        assert prob.get_val("aero:reference_area", units="m**2")[0] == pytest.approx(ref.area)
        assert prob.get_val("aero:reference_span", units="m")[0] == pytest.approx(ref.span)
        assert prob.get_val("aero:lift", units="N")[0] == pytest.approx(q * ref.area * prob.get_val("aero:CL")[0])
        cm = prob.get_val("aero:Cm")[0]
        outputs = {m["prom_name"] for m in prob.model.get_io_metadata(iotypes="output").values()}
        if "aero:Cm_body" in outputs:
            cm += prob.get_val("aero:Cm_body")[0]
        assert prob.get_val("aero:pitch_moment")[0] == pytest.approx(q * ref.area * ref.chord * cm)
        assert prob.get_val("aero:roll_moment")[0] == pytest.approx(q * ref.area * ref.span * prob.get_val("aero:Cl")[0])
        assert abs(prob.get_val("aero:roll_moment")[0]) > 0  # sideslip rolls it: the test sees a number
        data = prob.check_partials(out_stream=None, includes=["loads"], method="cs")
        assert_check_partials(data, atol=1e-8, rtol=1e-10)
        assert np.isfinite(prob.get_val("aero:drag")[0])


def test_plugin_group_takes_splines():
    """AircraftGroup(splines=...) adds <surface>:twist_cp, and the lifting line (the ASW-24's default)
    takes it at its stations: a uniform change of 1 deg equals adding 1 deg to every section's twist
    (the B-spline basis is a partition of unity), to the solver's tolerance."""
    from mdao.plugin import AircraftGroup

    values = []
    for splines, inputs in (({"wing": {"twist": 5}}, {"ac.wing:twist_cp": np.ones(5)}),
                            (None, {"ac.wing:twist": load_aircraft(CONFIGS / "asw24").surfaces["wing"].twist + 1.0})):
        prob = om.Problem(reports=False)
        prob.model.add_subsystem("ac", AircraftGroup(config=str(CONFIGS / "asw24"), splines=splines))
        prob.setup()
        for k, v in inputs.items():
            prob.set_val(k, v)
        prob.run_model()
        values.append(prob.get_val("ac.aero:CL")[0])
    assert values[0] == pytest.approx(values[1], rel=1e-9)


def test_spanwise_loads_sum_to_the_total_and_take_moments_about_their_points():
    """The strip loads (SpanLoadsComp) of every surface and plate sum to the lattice's total force:
    lift = q S CL within round-off (the plates' strips carry the rest); each strip's moment is about
    its quarter-chord point, so the total moment about the reference point is sum(r x F) + sum(M),
    which gives q S c Cm_b (body axes). Partials with respect to the flight condition against
    central differences. Reference: Kutta-Joukowski per panel, the lattice's own totals."""
    from components.vlm.component import VLMComp
    from components.vlm.solver import freestream

    ac = load_aircraft(CONFIGS / "tbw")
    prob = om.Problem(build_group(ac, {"loads": "spanwise"}), reports=False)
    prob.setup()
    prob.set_val("flight:alpha", 2.5)
    prob.set_val("flight:beta", 1.5)
    prob.run_model()
    comp = next(prob.model.system_iter(recurse=True, typ=VLMComp))
    cache = comp.options["lattice"]
    inputs = {n: prob.get_val(f"{comp.pathname}.{n}") for n in comp._var_rel_names["input"]}
    system = cache.system(inputs)
    q = prob.get_val("flight:dynamic_pressure")[0]
    force, moment = system.strip_loads(cache.condition(inputs))
    surfaces = cache.names
    total_force = sum(prob.get_val(f"{s}:strip_force").sum(axis=0) for s in surfaces)
    plates = 2 * q * sum(force[system.lattice.strip_surface == k].sum(axis=0)
                         for k, name in enumerate(system.lattice.surfaces) if name not in surfaces)
    ref = reference_of(ac)
    alpha, beta = np.radians(2.5), np.radians(1.5)
    lift_dir = np.array([-np.sin(alpha), 0.0, np.cos(alpha)])  # normal to the free stream, in x-z
    assert (total_force + plates) @ lift_dir == pytest.approx(q * ref.area * prob.get_val("aero:CL")[0], rel=1e-9)
    assert np.allclose(freestream(2.5, 1.5), [np.cos(alpha) * np.cos(beta), -np.sin(beta), np.sin(alpha) * np.cos(beta)])
    strip_m = 2 * q * (np.cross(system.lattice.strip_centre - ref.point, force) + moment).sum(axis=0)
    # body-axis pitching moment: geometry y is body y (x aft, z up in geometry; Cm nose up positive)
    assert strip_m[1] == pytest.approx(q * ref.area * ref.chord * prob.get_val("aero:Cm_b")[0], rel=1e-8)
    # partials for the flight condition against central differences (the mesh columns are themselves
    # central differences, declared so; checking them would only compare a difference with itself)
    for wrt in ("flight:alpha", "flight:beta", "control:aileron", "flight:density"):
        base = {s: prob.get_val(f"{s}:strip_force").copy() for s in ("wing", "strut")}
        step = 1e-4 if wrt != "flight:density" else 1e-5
        value = prob.get_val(wrt)[0]
        prob.set_val(wrt, value + step)
        prob.run_model()
        moved = {s: prob.get_val(f"{s}:strip_force").copy() for s in ("wing", "strut")}
        prob.set_val(wrt, value - step)
        prob.run_model()
        back = {s: prob.get_val(f"{s}:strip_force").copy() for s in ("wing", "strut")}
        prob.set_val(wrt, value)
        prob.run_model()
        J = prob.compute_totals([f"{s}:strip_force" for s in ("wing", "strut")], [wrt], return_format="dict")
        for s in ("wing", "strut"):
            fd = ((moved[s] - back[s]) / (2 * step)).ravel()
            analytic = J[f"{s}:strip_force"][wrt].ravel()
            assert np.allclose(analytic, fd, rtol=1e-5, atol=1e-6 * np.abs(base[s]).max()), (s, wrt)


def test_lifting_line_station_loads_sum_to_its_coefficients():
    """On the lifting line (ASW-24), fidelity.loads spanwise gives each surface's station loads: their
    forces sum to the line's lift, q S CL (Kutta-Joukowski plus section drag per station), and each
    station's moment is its section pitching moment about its quarter-chord point, so
    sum(r x F) + sum(M) about the reference point is q S c Cm. Partials (complex step through the
    Newton solve) against central differences for alpha."""
    ac = load_aircraft(CONFIGS / "asw24")
    prob = om.Problem(build_group(ac, {"loads": "spanwise"}), reports=False)
    prob.setup()
    prob.run_model()
    q = prob.get_val("flight:dynamic_pressure")[0]
    ref = reference_of(ac)
    alpha = np.radians(prob.get_val("flight:alpha", units="deg")[0])
    lift_dir = np.array([-np.sin(alpha), 0.0, np.cos(alpha)])
    names = [n for n in ac.surfaces if f"{n}:strip_force" in
             {m["prom_name"] for m in prob.model.get_io_metadata(iotypes="output").values()}]
    assert "wing" in names
    force = sum(prob.get_val(f"{n}:strip_force").sum(axis=0) for n in names)
    assert force @ lift_dir == pytest.approx(q * ref.area * prob.get_val("aero:CL")[0], rel=1e-9)
    moment = sum((np.cross(prob.get_val(f"{n}:strip_point") - ref.point, prob.get_val(f"{n}:strip_force"))
                  + prob.get_val(f"{n}:strip_moment")).sum(axis=0) for n in names)
    assert moment[1] == pytest.approx(q * ref.area * ref.chord * prob.get_val("aero:Cm")[0], rel=1e-6)
    data = prob.check_partials(out_stream=None, includes=["aero"], compact_print=True)
    data = {c: {k: v for k, v in pairs.items() if k[0].endswith(("strip_force", "strip_moment"))
                and k[1] in ("flight:alpha", "flight:dynamic_pressure")} for c, pairs in data.items()}
    assert any(data.values())
    assert_check_partials(data, atol=1e-6, rtol=1e-5)
