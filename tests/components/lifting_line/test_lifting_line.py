"""Nonlinear lifting line: analytic limits, agreement with the VLM, stall patterns, convergence."""
import json

import numpy as np
import pytest

from components.geometry.airfoils import read_polar_table
from components.geometry.surface import SurfaceGeometry
from components.lifting_line import LiftingLine, LinearPolar, SectionPolar, build_stations, extended_polar, stall_summary
from components.lifting_line.polars import extend_table
from components.vlm import Condition, Reference, VLMSystem, build_lattice
from components.geometry.surface import surface_mesh
from mdao.cli import main
from mdao.config import load_aircraft
from mdao.studies.analyze import analyze

from tests.conftest import CONFIGS, elliptic_wing

POLARS = CONFIGS / "airfoils" / "polars"


def line_for(surface, polar, area=None, span=None, control_point="quarter"):
    stations, _ = build_stations({surface.name: surface}, polar_override=polar)
    area = area or float(np.sum(stations.area))
    span = span or 2 * float(surface.le[-1, 1])
    return LiftingLine(stations, Reference(area, 1.0, span, np.zeros(3)), 1.5e-5, 30.0, control_point)


def rectangular(aspect_ratio, strips=40, twist_tip=0.0, taper=1.0):
    semispan = aspect_ratio * (1 + taper) / 4  # area = b c_mean with c_root 1
    chord = np.array([1.0, taper])
    le = np.array([[0.0, 0.0, 0.0], [0.25 * (1 - taper), semispan, 0.0]])  # straight quarter-chord line
    return SurfaceGeometry("wing", "wing", True, le, chord, np.array([0.0, twist_tip]), (), 1, strips, "cosine")


def naca4415():
    return SectionPolar([extended_polar(read_polar_table(POLARS / "naca4415_re3e6.csv"), 3e6, 8.0)])


def test_elliptic_wing_with_a_linear_polar():
    """Prandtl's elliptic wing (Anderson, Fundamentals of Aerodynamics, sec. 5.3.1): e = 1 and
    CL_alpha = a0 / (1 + a0/(pi AR)); within 0.5 % (discrete stations, near-field drag)."""
    AR = 8.0
    wing, b = elliptic_wing(AR)
    line = line_for(wing, LinearPolar(), area=np.pi * b / 4, span=b)
    r = line.solve(4.0)
    CL, CDi = r.coefficients["CL"], r.coefficients["CDi"]
    assert r.converged
    assert CL / np.radians(4.0) == pytest.approx(2 * np.pi / (1 + 2 * np.pi / (np.pi * AR)), rel=0.005)
    assert CL**2 / (np.pi * AR * CDi) == pytest.approx(1.0, rel=0.005)


def _vlm_slope(surface):
    lat = build_lattice([surface_mesh(surface)])
    system = VLMSystem(lat, Reference(float(np.sum(lat.area)), 1.0, 1.0, np.zeros(3)), 0.0, "none")
    return (system.solve(Condition(alpha=0.5)).coefficients["CL"] - system.solve(Condition(alpha=-0.5)).coefficients["CL"]) / np.radians(1)


def _ll_slope(surface, control_point="quarter"):
    line = line_for(surface, LinearPolar(), control_point=control_point)
    return (line.solve(0.5).coefficients["CL"] - line.solve(-0.5).coefficients["CL"]) / np.radians(1)


def _vlm_wing(wing, strips=40):
    return SurfaceGeometry("wing", "wing", True, wing.le, wing.chord, wing.twist, (), 8, strips, "cosine")


def test_agrees_with_the_vlm_at_high_aspect_ratio():
    """Unswept wings, thin-airfoil section (a0 = 2 pi), CL_alpha against the vortex lattice; issue 6 asks
    for 3 % from AR 12 up. The classical line (control points on the bound vortex) is measured at
    AR 16 rectangular +2.9 %, AR 12 taper 0.5 +3.1 %, AR 12 rectangular +3.9 %: held to 3 % at AR 16 and
    4 % at AR 12. The Weissinger-type 3/4-chord option meets 3 % everywhere (measured within 0.2 %)."""
    assert _ll_slope(rectangular(16.0)) == pytest.approx(_vlm_slope(_vlm_wing(rectangular(16.0))), rel=0.03)
    for wing in (rectangular(12.0), rectangular(12.0, taper=0.5), rectangular(16.0)):
        vlm = _vlm_slope(_vlm_wing(wing))
        assert vlm < _ll_slope(wing) < 1.04 * vlm
        assert _ll_slope(wing, "three_quarter") == pytest.approx(vlm, rel=0.03)


def test_aspect_ratio_six_difference_and_the_three_quarter_chord_option():
    """At AR 6 the classical lifting line over-predicts: issue 6 quotes MachUpX (a Python nonlinear lifting
    line) at 4.52/rad on this machine against AVL's 4.18. Classical within 2 % of MachUpX; the
    3/4-chord option within 1.5 % of AVL and 1 % of this project's VLM."""
    wing = rectangular(6.0)
    classical, weissinger = _ll_slope(wing), _ll_slope(wing, "three_quarter")
    vlm = _vlm_slope(_vlm_wing(wing, 25))
    assert classical == pytest.approx(4.52, rel=0.02)
    assert classical > 1.05 * vlm
    assert weissinger == pytest.approx(4.18, rel=0.015)
    assert weissinger == pytest.approx(vlm, rel=0.01)


def _first_stall_station(surface):
    line = line_for(surface, naca4415())
    results = line.sweep(np.arange(0.0, 26.01, 0.5))
    summary = stall_summary(results, line)
    assert summary["alpha_first_station_stall"] is not None
    first = summary["first_station"]
    return abs(line.st.cp[first, 1]) / float(surface.le[-1, 1]), summary


def test_stall_patterns():
    """Stall progression (Raymer, Aircraft Design: A Conceptual Approach, sec. 12.4 / fig. 12.9; Anderson,
    sec. 5.3): an untwisted rectangular wing stalls first at the root; a taper of 0.3 moves first stall
    outboard; 5 deg of wash-out brings it back inboard."""
    root_eta, _ = _first_stall_station(rectangular(8.0))
    tapered_eta, _ = _first_stall_station(rectangular(8.0, taper=0.3))
    washout_eta, _ = _first_stall_station(rectangular(8.0, taper=0.3, twist_tip=-5.0))
    assert root_eta < 0.2
    assert tapered_eta > 0.5
    assert washout_eta < tapered_eta - 0.2


def test_relaxed_iteration_agrees_with_newton():
    line = line_for(rectangular(8.0), naca4415())
    newton, relaxed = line.solve(6.0), line.solve(6.0, method="relaxed")
    assert newton.converged and relaxed.converged and newton.method.startswith("newton")
    assert relaxed.coefficients["CL"] == pytest.approx(newton.coefficients["CL"], rel=1e-7)


@pytest.mark.parametrize("name, ratio_range", [("asw24", (0.8, 1.0)), ("p92j", (0.8, 1.0))])
def test_light_aircraft_lift_curves_to_25_degrees(name, ratio_range):
    """ASW-24 and P92-J wings (issue 6): the sweep -10..25 deg converges at every point up to CL_max (Newton
    within 50 iterations), and past it every point either converges or says it did not, with its residual;
    CL_max lies at 80-100 % of the section cl_max, the usual 3D/2D ratio of unswept high-aspect-ratio
    wings (Raymer, sec. 12.4: CL_max ~ 0.9 cl_max)."""
    from components.atmosphere import flight_state
    from mdao.studies.analyze import reference_of

    ac = load_aircraft(CONFIGS / name)
    f = ac.si.flight
    state = flight_state(f.mach, speed=f.speed, density=f.density)
    stations, _ = build_stations({"wing": ac.surfaces["wing"]})
    line = LiftingLine(stations, reference_of(ac), state.kinematic_viscosity, state.speed)
    results = line.sweep(np.arange(-10.0, 25.01, 1.0))
    summary = stall_summary(results, line)
    before = [r for r in results if r.alpha <= summary["alpha_CL_max"]]
    assert all(r.converged for r in before)
    assert all(r.iterations <= 50 for r in before if r.method.startswith("newton"))
    for r in results:
        assert r.converged or (r.residual > 0 and np.isfinite(r.residual) and r.continued_from is not None)
    clmax_2d = float(np.max(line.clmax))
    assert ratio_range[0] * clmax_2d < summary["CL_max"] < ratio_range[1] * clmax_2d
    assert summary["alpha_first_station_stall"] < summary["alpha_CL_max"] + 1.0
    assert any(r.stalled.any() for r in results)  # the sweep goes past stall
    assert all(np.isfinite(r.coefficients["CL"]) for r in results)


def test_viterna_extension_is_continuous_and_flat_plate_like():
    table = read_polar_table(POLARS / "naca0012_re6e6.csv")
    a, cl, cd = table.columns["alpha"], table.columns["cl"], table.columns["cd"]
    grid, ecl, ecd, _ = extend_table(a, cl, cd, table.columns["cm"], aspect_ratio=10.0)
    end = np.argmin(np.abs(grid - a.max()))
    assert ecl[end] == pytest.approx(cl[np.argmax(a)], abs=1e-9)
    assert ecd[end] == pytest.approx(cd[np.argmax(a)], abs=1e-9)
    assert ecd[np.argmin(np.abs(grid - 90))] == pytest.approx(1.11 + 0.018 * 10, rel=0.05)  # CD_max at 90 deg
    assert abs(ecl[np.argmin(np.abs(grid - 90))]) < 0.1


def test_analyze_cli_lifting_line(capsys):
    assert main(["analyze", str(CONFIGS / "p92j"), "--alpha", "8", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fidelity"] == "lifting_line" and out["converged"]
    assert {"CL", "CD", "CDi", "CY", "Cl", "Cm", "Cn"} <= set(out)
    assert out["CD"] > out["CDi"] > 0
    assert "strut" in out["not_modelled"]
    span = out["spanwise"]
    assert len(span["cl"]) == len(span["y"]) == len(span["local_alpha_deg"]) == out["stations"]
    assert main(["analyze", str(CONFIGS / "p92j"), "--alpha", "8", "--fidelity", "vlm", "--json"]) == 0
    vlm = json.loads(capsys.readouterr().out)
    assert vlm["fidelity"] == "vlm"
    assert vlm["CL"] == pytest.approx(out["CL"], rel=0.15)  # two models of the same aircraft, linear range


def test_missing_polar_is_a_clear_error():
    ac = load_aircraft(CONFIGS / "tbw")  # the transports carry no polar tables
    with pytest.raises(ValueError, match="needs section polars"):
        analyze(ac, fidelity="lifting_line")


def test_component_partials_through_the_newton_solve():
    """Complex-step partials of the lifting-line component (alpha, beta, rates, controls, section twists)
    against central differences, on the ASW-24 built by the design structure matrix."""
    import openmdao.api as om
    from openmdao.utils.assert_utils import assert_check_partials

    from mdao.dsm import build_group

    prob = om.Problem(build_group(load_aircraft(CONFIGS / "asw24")), reports=False)
    prob.setup(force_alloc_complex=True)
    prob.set_val("flight:alpha", 6.0)
    prob.set_val("flight:beta", 2.0)
    prob.set_val("wing:twist", [0.5, -3.0])
    prob.set_val("flight:p_hat", 0.02)
    prob.set_val("flight:r_hat", -0.01)
    prob.set_val("control:elevator", -3.0)
    prob.set_val("control:aileron", 2.0)
    prob.run_model()
    assert prob.get_val("aero:CD")[0] > prob.get_val("aero:CDi")[0] > 0
    data = prob.check_partials(out_stream=None, form="central", step=1e-5, includes=["aero"])
    assert_check_partials(data, atol=1e-6, rtol=1e-5)


def test_sweep_cli(tmp_path, capsys):
    plot = tmp_path / "asw24.png"
    assert main(["sweep", str(CONFIGS / "asw24"), "--alpha", "-4", "24", "2", "--json", "--plot", str(plot)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fidelity"] == "lifting_line" and len(out["points"]) == 15
    assert all(p["converged"] for p in out["points"])
    assert out["summary"]["CL_max"] == max(p["CL"] for p in out["points"])
    assert plot.stat().st_size > 10_000
    assert main(["sweep", str(CONFIGS / "tbw"), "--alpha", "0", "4", "2", "--json"]) == 0
    vlm = json.loads(capsys.readouterr().out)
    cl = [p["CL"] for p in vlm["points"]]
    # circulation is linear in sin(alpha), so CL steps are equal to within the axis rotation (< 1 %)
    assert cl[2] - cl[1] == pytest.approx(cl[1] - cl[0], rel=0.01)


def test_symmetric_half_equals_the_full_solve():
    """Symmetric flight is solved on the folded right half; the full system gives the same circulation."""
    line = line_for(rectangular(8.0, taper=0.5, twist_tip=-2.0), naca4415())
    half = line.solve(8.0)
    assert half.method == "newton (symmetric half)"
    from components.vlm.solver import freestream

    v = freestream(8.0, 0.0)
    G, ok, _, _ = line._newton(line.initial_guess(v, line.u_a, line.u_n), v, line.u_a, line.u_n)
    assert ok and np.allclose(G, half.gamma, rtol=0, atol=1e-12 * np.max(np.abs(G)))
    assert line.solve(8.0, beta=3.0).method == "newton"  # sideslip: the full system


def test_roll_damping_of_theelliptic_wing():
    """Lifting-line roll damping of an elliptic wing with section slope a0 (the antisymmetric sin 2theta
    mode of Prandtl's equation; e.g. Phillips, Mechanics of Flight, 2nd ed., eq. 9.3.x / Etkin & Reid):
    Cl_p = -(a0 / 8) / (1 + 2 a0 / (pi AR)); a0 = 2 pi, AR 8: -0.5236. Within 1 % (discrete stations)."""
    from components.lifting_line.model import LiftingLineModel
    from components.stability import stability_derivatives

    AR = 8.0
    wing, b = elliptic_wing(AR)
    line = line_for(wing, LinearPolar(), area=np.pi * b / 4, span=b)
    result = stability_derivatives(lambda m: LiftingLineModel(line), Condition(alpha=2.0), 0.0).as_dict()
    a0 = 2 * np.pi
    assert result["Clp"] == pytest.approx(-(a0 / 8) / (1 + 2 * a0 / (np.pi * AR)), rel=0.01)
    # Symmetric wing: no roll from pitch rate, no lift from roll rate.
    assert abs(result["CLp"]) < 1e-9 and abs(result["Clq"]) < 1e-9


def test_full_span_flap_shifts_the_lift_curve_by_thin_airfoil_effectiveness():
    """A full-span plain flap hinged at 75 % chord on an elliptic wing: the lift curve moves by
    tau = 1 - (theta_h - sin theta_h)/pi = 0.609 of the deflection (Abbott & von Doenhoff sec. 5.4), so
    CL_delta / CL_alpha = tau within 0.1 % on a linear polar (the free-stream angle reaches the sections
    through the velocity components, the shift directly: they differ at second order in alpha); and the section moment change is
    dcm/ddelta = -sin(theta_h)(1 - cos theta_h)/2 = -0.650 per rad."""
    from components.geometry.surface import ControlSpec
    from components.lifting_line.model import LiftingLineModel
    from components.lifting_line.stations import flap_effectiveness
    from components.stability import stability_derivatives

    tau, dcm = flap_effectiveness(0.75)
    assert tau == pytest.approx(1 - (2 * np.pi / 3 - np.sqrt(3) / 2) / np.pi, rel=1e-12)
    assert tau == pytest.approx(0.609, abs=5e-4) and dcm == pytest.approx(-0.6495, abs=5e-4)
    wing, b = elliptic_wing(8.0, controls=(ControlSpec("flap", 0.0, 1.0, 0.75, 1.0, 1),))
    line = line_for(wing, LinearPolar(), area=np.pi * b / 4, span=b)
    d = stability_derivatives(lambda m: LiftingLineModel(line), Condition(alpha=2.0), 0.0).as_dict()
    assert d["CLd_flap"] / np.radians(1.0) / d["CLa"] == pytest.approx(tau, rel=1e-3)
    # An aileron (sign_dup -1) rolls the wing and leaves the lift alone.
    wing, b = elliptic_wing(8.0, controls=(ControlSpec("aileron", 0.5, 1.0, 0.75, 1.0, -1),))
    line = line_for(wing, LinearPolar(), area=np.pi * b / 4, span=b)
    d = stability_derivatives(lambda m: LiftingLineModel(line), Condition(alpha=2.0), 0.0).as_dict()
    assert abs(d["CLd_aileron"]) < 1e-9 and d["Cld_aileron"] < -1e-4


def test_rate_and_control_derivatives_agree_with_the_vlm_on_the_sailplane():
    """The two branches on the ASW-24 (configs/asw24) at alpha 2 deg: the lattice's rate derivatives are
    checked against AVL in the VLM tests; the lifting line (section polars, quarter-chord angle points,
    rotation seen at 3/4 chord) gives the same within the tolerances below. Measured: CL_q 11.10 vs
    10.92, Cm_q -31.96 vs -30.86, Cl_p -0.690 vs -0.676, Cl_r 0.108 vs 0.118, Cn_r -0.045 vs -0.035.
    Cn_r differs most: it is mostly the fin's profile drag and lift, which the lattice does not hold."""
    from mdao.studies.stability import run_stability

    ac = load_aircraft(CONFIGS / "asw24" / "aircraft.yaml")
    ll = run_stability(ac, 2.0, 0.082, fidelity="lifting_line").result.as_dict()
    vlm = run_stability(ac, 2.0, 0.082, fidelity="vlm").result.as_dict()
    for name, rel in (("CLq", 0.05), ("Cmq", 0.06), ("Clp", 0.04), ("Clr", 0.15), ("Cnr", 0.35), ("CYr", 0.45)):
        assert ll[name] == pytest.approx(vlm[name], rel=rel), name


def test_three_quarter_chord_points_on_a_swept_fin_agree_with_the_lattice():
    """The Navion's fin alone (AR 1.9, LE sweep 20 deg; tests/data/navion_lifting_line.yaml): with 3/4-chord
    control points along the chord, the lifting line on a 2 pi polar gives the lattice's CY_beta within
    2 % (measured -0.002928 against -0.002917 per deg; the classical quarter-chord line over-predicts this
    low aspect ratio by 30 %). The points were once laid normal to the swept span line, which put the
    root station's point below the fin's own root vortex and reversed the sign of CY_beta."""
    from mdao.dsm import reference_of
    from mdao.studies.analyze import vlm_system

    from tests.conftest import ROOT

    ac = load_aircraft(ROOT / "tests" / "data" / "navion_lifting_line.yaml")
    system = vlm_system(ac, 0.0, "none", bodies="none", surfaces=["vtail"])
    vlm = [system.solve(Condition(alpha=0.0, beta=b)).coefficients["CY"] for b in (-1, 1)]
    stations, _ = build_stations({"vtail": ac.surfaces["vtail"]}, polar_override=LinearPolar())
    line = LiftingLine(stations, reference_of(ac), 1.5e-5, 53.6, "three_quarter")
    ll = [line.solve(0.0, b).coefficients["CY"] for b in (-1.0, 1.0)]
    assert (ll[1] - ll[0]) / 2 == pytest.approx((vlm[1] - vlm[0]) / 2, rel=0.02)


def test_a_rudder_deflection_is_solved_on_the_full_line():
    """A finite rudder deflection at zero sideslip (ASW-24) makes the same side force as its exact
    derivative times the deflection (linear range, 1 deg: within 1 %); the folded symmetric problem,
    which sets the fin's circulation to zero, must not take it."""
    from components.lifting_line.model import LiftingLineModel
    from mdao.dsm import flight_state_of
    from mdao.studies.analyze import lifting_line_of

    ac = load_aircraft(CONFIGS / "asw24")
    model = LiftingLineModel(lifting_line_of(ac, flight_state_of(ac, ac.si.flight.mach))[0])
    finite = model.coefficients(Condition(alpha=2.0, deflections={"rudder": 1.0}))["CY"]
    exact = model.coefficients(Condition(alpha=2.0, deflections={"rudder": 1e-30j}))["CY"].imag / 1e-30
    assert abs(exact) > 1e-3 and finite == pytest.approx(exact, rel=0.01)
