"""The aerodynamic deck of a configuration (mdao.studies.deck, written as DAVE-ML) and the ASW-24 flown
from its own YAML (configs/asw24/glide.yaml). The reference is the project's complete-aircraft model
itself, the deck's source, and the performance stage's trim of it (a separate code path: Brent and
Newton on the model, not least squares on the 6-DOF equations with the tabulated deck)."""
import json

import numpy as np
import pytest

from components.aero.interface import Condition
from components.dynamics.daveml import read_daveml
from mdao.cli import main
from mdao.config import load_aircraft
from mdao.dsm import flight_state_of
from mdao.studies.aircraft import aircraft_model
from mdao.studies.performance import run_performance, summary

from tests.conftest import CONFIGS


@pytest.fixture(scope="module")
def deck(tmp_path_factory):
    """The ASW-24 deck, built into an empty cache (the build itself is under test)."""
    import os

    cache = tmp_path_factory.mktemp("cache")
    old = os.environ.get("MDAO_AERO_CACHE")
    os.environ["MDAO_AERO_CACHE"] = str(cache)
    from mdao.studies.simulate import aircraft_files

    aero, inertia = aircraft_files(CONFIGS / "asw24" / "aircraft.yaml")
    yield aero, inertia, cache
    if old is None:
        del os.environ["MDAO_AERO_CACHE"]
    else:
        os.environ["MDAO_AERO_CACHE"] = old


def test_deck_reproduces_the_model_between_its_breakpoints(deck):
    """At alpha 3.5 deg (between breakpoints) and elevator -6 deg, the DAVE-ML deck gives the model's CL,
    Cm within 2e-3 and CD within 1e-4 (linear interpolation on 1 deg and 2.5 deg grids); at a
    breakpoint, 1e-9."""
    ac = load_aircraft(CONFIGS / "asw24")
    model = aircraft_model(ac, flight_state_of(ac, ac.si.flight.mach))
    dml = read_daveml(deck[0])
    for alpha, delta, tol in ((3.5, -6.0, (2e-3, 1e-4, 2e-3)), (4.0, -5.0, (1e-9, 1e-9, 1e-9))):
        y = model.coefficients(Condition(alpha=alpha, deflections={"elevator": delta}))
        v = dml.evaluate({"vt": 28.0, "alpha": alpha, "beta": 0.0, "d_elevator": delta})
        assert v["CL"] == pytest.approx(y["CL"], abs=tol[0])
        assert v["CD"] == pytest.approx(y["CD"], abs=tol[1])
        assert v["Cm_b"] == pytest.approx(y["Cm_b"], abs=tol[2])
    # the alpha-dot terms at a breakpoint: the deck's input angleOfAttackRate (rad/s) scaled by c/2V gives
    # the model's own derivative per alphadot c/2V (complex step) to 1e-9
    from components.stability.derivatives import COEFFICIENTS, derivative_column

    column = derivative_column(model, Condition(alpha=4.0), "alphadot_hat")
    speed, chord = 28.0, ac.si.reference.chord
    still, moving = (dml.evaluate({"vt": speed, "alpha": 4.0, "beta": 0.0, "adot": rate}) for rate in (0.0, 0.1))
    per_hat = 0.1 * chord / (2 * speed)
    assert (moving["Cm_b"] - still["Cm_b"]) / per_hat == pytest.approx(column[COEFFICIENTS.index("CMy")], rel=1e-9)
    assert (moving["CL"] - still["CL"]) / per_hat == pytest.approx(column[COEFFICIENTS.index("CL")], rel=1e-9)
    assert column[COEFFICIENTS.index("CMy")] < -3.0  # the tail's downwash lag damps pitch (Cm_alphadot < 0)


def test_deck_header_names_its_stage_and_what_it_left_out(deck):
    text = deck[0].read_text()
    assert "lifting line (82 stations" in text and "build-up" in text
    # post-stall sideslip does not converge yet (module docstring): the header says where its table stops
    assert "table beta alphas range: -20 to" in text
    import re

    alphas = [float(v) for v in re.search(r'bpID="ALPHA" units="deg"><bpVals>([^<]*)<', text).group(1).split(",")]
    # the section polars reach +/-180 deg (components.airfoil.deep_stall), so the line converges to 90 deg
    # (with the polars clipped at 90 deg, some alphas near it were left out of every table)
    assert alphas[0] == -20.0 and alphas[-1] == 90.0 and np.all(np.diff(alphas) > 0)


def test_asw24_glides_from_its_own_yaml(deck, capsys):
    """configs/asw24/glide.yaml: the 6-DOF trim of the deck equals the performance stage's trim of the model
    at 100 km/h, 300 m, within 0.01 deg in alpha and flight path and 0.02 deg of elevator (measured 0.003,
    0.004, 0.007), and hands-off the glide holds for 60 s: sink within 0.5 % of the performance polar's."""
    assert main(["trim", str(CONFIGS / "asw24" / "glide.yaml"), "--json"]) == 0
    trimmed = json.loads(capsys.readouterr().out)
    ac = load_aircraft(CONFIGS / "asw24")
    g = summary(run_performance(ac, altitude=300.0, alphas=np.linspace(-2, 8, 5), speeds=[27.7778],
                                fixed_deflections=()))["speed_polar"][0]
    assert trimmed["alpha_deg"] == pytest.approx(g["alpha"], abs=0.01)
    assert trimmed["controls"]["elevator"] == pytest.approx(g["deflection"], abs=0.02)
    assert trimmed["flight_path_deg"] == pytest.approx(-np.degrees(np.arctan(1 / g["glide_ratio"])), abs=0.01)
    assert max(abs(v) for v in trimmed["residuals"].values()) < 1e-7
    from mdao.config import load_simulation
    from mdao.studies.simulate import run_simulation

    run = run_simulation(load_simulation(CONFIGS / "asw24" / "glide.yaml"))
    out = run["result"].outputs
    sink = np.asarray(out["feVelocity_ft_s_Z"]) * 0.3048  # local NED, down positive: the sink rate, m/s
    assert sink[0] == pytest.approx(g["sink"], rel=0.005) and sink[-1] == pytest.approx(g["sink"], rel=0.005)
    assert np.ptp(out["eulerAngle_deg_Pitch"]) < 0.05


def test_deck_cli_writes_and_refuses_to_overwrite(deck, tmp_path, capsys):
    assert main(["deck", str(CONFIGS / "asw24"), "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["written"]) == 2 and (tmp_path / "asw24_aero.dml").is_file()
    assert main(["deck", str(CONFIGS / "asw24"), "--out", str(tmp_path)]) == 2
    assert "--overwrite" in capsys.readouterr().err


def test_simulator_trim_equals_the_group_trim(deck, capsys):
    """The 6-DOF glide trim of the deck (configs/asw24/glide.yaml) and the OpenMDAO model's trim stage
    (fidelity.trim balance) at the same speed, density and lift (W cos gamma) agree within 0.01 deg in
    alpha and elevator, as the issue asks."""
    import openmdao.api as om

    from components.atmosphere import isa
    from mdao import build_group

    assert main(["trim", str(CONFIGS / "asw24" / "glide.yaml"), "--json"]) == 0
    sim = json.loads(capsys.readouterr().out)
    ac = load_aircraft(CONFIGS / "asw24")
    prob = om.Problem(build_group(ac, {"trim": "balance"}), reports=False)
    prob.setup()
    prob.set_val("flight:speed", 27.7778, units="m/s")
    prob.set_val("flight:density", isa(300.0).density, units="kg/m**3")
    prob.set_val("mass:weight", 350.0 * 9.80665 * np.cos(np.radians(sim["flight_path_deg"])), units="N")
    prob.run_model()
    assert prob.get_val("flight:alpha", units="deg")[0] == pytest.approx(sim["alpha_deg"], abs=0.01)
    assert prob.get_val("control:elevator", units="deg")[0] == pytest.approx(sim["controls"]["elevator"], abs=0.01)


def test_asw24_gliding_turn_at_45_deg_bank(deck, capsys):
    """configs/asw24/turn.yaml, 100 km/h at 20.228 deg/s: the coordinated gliding turn trims at 45 deg
    bank (g tan(phi) = V psi_dot, within 0.1 deg); its sink equals the energy balance D V / W with the
    drag of the performance kernel's trim at the turn's lift coefficient, CL = W cos(gamma) / (q S cos(phi)),
    within 2 % (the rates' own drag is the difference; measured 1.083 against 1.089 m/s); flown one full
    turn, it comes back within 1 m of its start on a circle of radius V cos(gamma) / psi_dot (1 %)."""
    from components.atmosphere import isa
    from components.performance.trim import trim_for_lift
    from mdao.config import load_simulation
    from mdao.studies.performance import speed_models
    from mdao.studies.simulate import run_simulation

    assert main(["trim", str(CONFIGS / "asw24" / "turn.yaml"), "--json"]) == 0
    sim = json.loads(capsys.readouterr().out)
    V, rate = 27.7778, np.radians(20.228)
    phi, gamma = np.radians(sim["euler_deg"][2]), np.radians(sim["flight_path_deg"])
    assert np.degrees(phi) == pytest.approx(np.degrees(np.arctan(V * rate / 9.80665)), abs=0.1)
    model = speed_models(load_aircraft(CONFIGS / "asw24"), "lifting_line", 300.0)[1](V)
    q = 0.5 * isa(300.0).density * V**2
    cl = 350 * 9.80665 * np.cos(gamma) / (q * 10.0 * np.cos(phi))
    point = trim_for_lift(model, cl, "elevator", (-25.0, 25.0))
    sink_energy = V * point.coefficients["CD"] / (cl * np.cos(phi))
    assert -V * np.sin(gamma) == pytest.approx(sink_energy, rel=0.02)
    out = run_simulation(load_simulation(CONFIGS / "asw24" / "turn.yaml"))["result"].outputs
    t = np.asarray(out["time"])
    x, y = (np.asarray(out[f"gePosition_ft_{k}"]) * 0.3048 for k in "XY")
    period = 2 * np.pi / rate
    assert np.hypot(np.interp(period, t, x), np.interp(period, t, y)) < 1.0
    assert (y.max() - y.min()) / 2 == pytest.approx(V * np.cos(gamma) / rate, rel=0.01)


def test_a_flight_beyond_the_deck_stops_where_declared(deck, tmp_path, capsys):
    """Full up elevator from a glide: alpha passes the end of the deck's first table to end (the sideslip's
    and the rudder's, 35 deg); with outside_tables: stop the run ends there and names the variable and the
    limit; a configuration without mass is refused, naming the field."""
    sim = tmp_path / "pitch_up.yaml"
    sim.write_text(f"""name: asw24_pitch_up
units: m
vehicle: {{aircraft: {CONFIGS / 'asw24' / 'aircraft.yaml'}}}
earth: flat
initial: {{latitude: 0.0, longitude: 0.0, altitude: 300.0, velocity_ned: [27.78, 0.0, 0.7]}}
controls: {{elevator: -20.0}}
duration: 10.0
output_step: 0.1
outside_tables: stop
""")
    assert main(["simulate", str(sim), "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    import re

    assert "left a model's range at t = " in out
    ends = re.search(r"angleOfAttack above the table range ([0-9.]+)", out)
    assert ends and 30.0 <= float(ends.group(1)) <= 40.0  # the first table to end (sideslip and rudder, 35 deg)
    text = (CONFIGS / "asw24" / "aircraft.yaml").read_text().replace("../airfoils", str(CONFIGS / "airfoils"))
    start, end = text.index("\nmass:"), text.index("\nflight:")
    (tmp_path / "aircraft.yaml").write_text(text[:start] + text[end:])
    sim.write_text(sim.read_text().replace(str(CONFIGS / "asw24" / "aircraft.yaml"), str(tmp_path / "aircraft.yaml")))
    assert main(["simulate", str(sim), "--out", str(tmp_path / "out2")]) == 2
    assert "aircraft.yaml: mass: the configuration has no mass block" in capsys.readouterr().err


def test_glide_modes_from_the_deck_equal_the_derivative_model(deck):
    """`mdao modes configs/asw24/glide.yaml` (the 6-DOF equations linearised on the tabulated deck) against
    the classical small-perturbation matrices (components.dynamics.linear_model, Nelson eq. 4.48) built from
    the stability stage's derivatives of the same model at the same trim, alpha-dot included on both sides
    (the deck's angleOfAttackRate input, solved for implicitly by the simulator; Nelson's Z_wdot, M_wdot):
    short period within 2 %, phugoid frequency within 2 % and damping within 0.01. Measured: -2.173 +- 2.510j
    against -2.193 +- 2.512j (without alpha-dot on both sides: -2.070 +- 2.608j and -2.090 +- 2.611j, so the
    downwash lag adds 0.10 1/s of short-period damping on each); phugoid 0.0075 +- 0.4154j against
    0.0100 +- 0.4129j. Both say the
    phugoid is neutral to slightly divergent at this trim (damping -0.02): a property of these derivatives
    (CL 0.75, static margin 0.40), not of the tables; not checked against flight data."""
    from components.atmosphere import isa
    from components.dynamics.linear_model import DerivativeSet, classical_matrices
    from components.dynamics.rigid_body import MassProperties
    from components.stability import stability_derivatives
    from mdao.config import load_simulation
    from mdao.studies.performance import speed_models
    from mdao.studies.simulate import run_modes

    run = run_modes(load_simulation(CONFIGS / "asw24" / "glide.yaml"))
    found = {m["name"]: complex(*m["eigenvalue"]) for m in run["modes"]}
    ac = load_aircraft(CONFIGS / "asw24")
    V = 27.7778
    model = speed_models(ac, "lifting_line", 300.0)[1](V)
    trimmed = run["trim"]
    cond = Condition(alpha=trimmed["alpha_deg"], deflections={"elevator": trimmed["controls"]["elevator"]})
    d = stability_derivatives(lambda m: model, cond, model.mach, ac.si.mass.cg[0]).as_dict()
    y = model.coefficients(cond)
    i = ac.si.mass.inertia
    mass = MassProperties.from_moments(ac.si.mass.mass, i.Ixx, i.Iyy, i.Izz, i.Ixz, 0.0, 0.0)
    s = DerivativeSet(10.0, 15.0, ac.si.reference.chord, V, isa(300.0).density, mass, y["CL"], y["CD"],
                      {"CL_alpha": d["CLa"], "CD_alpha": d["CDa"], "Cm_alpha": d["Cma"], "CL_q": d["CLq"],
                       "Cm_q": d["Cmq"], "CL_alpha_dot": d["CLad"], "Cm_alpha_dot": d["Cmad"]})
    eigen = np.linalg.eigvals(classical_matrices(s)[0])
    short, phugoid = eigen[np.argmax(np.abs(eigen))], eigen[np.argmin(np.abs(eigen))]
    for ours, theirs in ((found["short period"], short), (found["phugoid"], phugoid)):
        assert abs(ours.imag) == pytest.approx(abs(theirs.imag), rel=0.02)
    assert found["short period"].real == pytest.approx(short.real, rel=0.02)
    zeta = [-e.real / abs(e) for e in (found["phugoid"], phugoid)]
    assert abs(zeta[0] - zeta[1]) < 0.01


def test_p92j_stall_minimum_speed(deck):
    """configs/p92j/stall.yaml: from the 90 km/h glide at 1000 m, a 1 kt/s stabilator deceleration into the
    stall (the P92-J's own deck, built into the test's cache). The minimum speed is within 3 % of
    sqrt(2 W / (rho S CL_max,trim)) with the trimmed CL_max of the performance stage (1.594 at 19 deg:
    19.25 m/s); measured 18.86 m/s (-2.0 %; -1.8 % before the alpha-dot terms), alpha up to 20.6 deg (the pitch rate's lift on
    top), 83 m lost to the recovery. The lifting line's stall is gentle: the load factor falls when the
    stabilator pushes, not in an aerodynamic break (reported, not asserted)."""
    from components.atmosphere import isa
    from mdao.config import load_simulation
    from mdao.studies.simulate import run_simulation

    out = run_simulation(load_simulation(CONFIGS / "p92j" / "stall.yaml"))["result"].outputs
    t = np.asarray(out["time"])
    speed = np.asarray(out["trueAirspeed_nmi_h"]) * 1852.0 / 3600.0
    ac = load_aircraft(CONFIGS / "p92j")
    stall = summary(run_performance(ac, altitude=1000.0, alphas=np.arange(14.0, 21.0, 0.5), speeds=[25.0, 22.0, 20.0],
                                    fixed_deflections=()))["stall"]
    v_stall = np.sqrt(2 * 450 * 9.80665 / (isa(1000.0).density * ac.si.reference.area * stall["CL_max_trimmed"]))
    assert speed[t < 16.0].min() == pytest.approx(v_stall, rel=0.03)


def test_p92j_three_consecutive_stalls(deck):
    """configs/p92j/three_stalls.yaml: three power-off stalls in a row from the 90 km/h glide at 1000 m, driven by
    the stabilator history three_stalls.csv (made by a scripted pilot, three_stalls_pilot.py; the seed's own
    flight-test history is not public). Per stall, reported: the minimum speed, the g-break (the lift
    coefficient's peak, from the deck's forces, and the load factor's fall after it) and the altitude lost
    from the break until the flight path is back at the glide's. Measured: 18.17 / 18.17 / 18.13 m/s (the
    trimmed CL_max's quasi-static stall speed at 1000 m: 19.25 m/s; the pull's pitch rate adds lift), peak CL
    1.81 / 1.80 / 1.74 at the break, 28.6 / 28.8 / 28.7 m lost. Asserted: three stalls, each past the trimmed
    CL_max's 19 deg of alpha, the load factor falling within 0.25 s after the CL peak, and each minimum speed
    within 0.5 % of the first (the recovery returns the aircraft to the same glide)."""
    from components.atmosphere import isa
    from components.dynamics.units import FT, LBF
    from mdao.config import load_simulation
    from mdao.studies.simulate import run_simulation

    out = run_simulation(load_simulation(CONFIGS / "p92j" / "three_stalls.yaml"))["result"].outputs
    t = np.asarray(out["time"])
    speed = np.asarray(out["trueAirspeed_nmi_h"]) * 1852.0 / 3600.0
    altitude = np.asarray(out["altitudeMsl_ft"]) * FT
    alpha = np.radians(np.asarray(out["angleOfAttack_deg"]))
    ac = load_aircraft(CONFIGS / "p92j")
    weight, area = ac.si.mass.mass * 9.80665, ac.si.reference.area
    fx, fz = (np.asarray(out[f"aero_bodyForce_lbf_{a}"]) * LBF for a in "XZ")
    density = np.array([isa(h).density for h in altitude])
    lift = (fx * np.sin(alpha) - fz * np.cos(alpha)) / (0.5 * density * speed**2 * area)
    load = -fz / weight
    gamma = np.arcsin(np.asarray(out["altitudeRateWrtMsl_ft_min"]) * FT / 60.0 / speed)
    slow = np.flatnonzero(np.diff((speed < 20.0).astype(int)))  # in and out of each stall's slow part
    assert len(slow) == 6
    minima, report = [], []
    for enter, leave in zip(slow[::2] + 1, slow[1::2] + 1):
        window = slice(enter - 80, leave)
        peak = window.start + int(np.argmax(lift[window]))
        falling = peak + int(np.argmin(np.gradient(load, t)[peak:peak + 20]))
        recovered = np.flatnonzero((t > t[peak] + 1.0) & (gamma > gamma[0]))[0]
        minima.append(speed[enter:leave].min())
        report.append((minima[-1], lift[peak], altitude[peak] - altitude[recovered]))
        assert np.degrees(alpha[window]).max() > 19.0
        assert t[falling] - t[peak] <= 0.25
        assert altitude[peak] - altitude[recovered] > 0.0
    assert np.allclose(minima, minima[0], rtol=5e-3), report


def test_deck_built_on_two_processes_equals_one(monkeypatch):
    """On the lifting line the deck walks beta and the first control in a second process (a fresh
    interpreter) while this one walks the others: every table equals the one-process build exactly, also
    past stall (24 deg), and where the second process fails its grids are walked here instead."""
    import os

    import mdao.studies.deck as deck_module

    ac = load_aircraft(CONFIGS / "asw24")
    alphas = [-4.0, 0.0, 4.0, 22.0, 24.0]

    def tables(d):
        return (d.alphas.tolist(), {k: v.tolist() for k, v in d.base.items()}, {k: v.tolist() for k, v in d.sideslip.items()},
                {c: {k: v.tolist() for k, v in inc.items()} for c, inc in d.increments.items()},
                {r: {k: v.tolist() for k, v in col.items()} for r, col in d.rates.items()},
                {k: np.asarray(v).tolist() for k, v in d.table_alphas.items()}, d.sources)

    started = []
    real_start = deck_module._start_walk
    monkeypatch.setattr(deck_module, "_start_walk", lambda *a: started.append(a[-1]) or real_start(*a))
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    two = tables(deck_module.build_deck(ac, alphas=alphas))
    assert started == [["beta", "aileron"]]

    class Failed:
        def result(self):
            return None

    monkeypatch.setattr(deck_module, "_start_walk", lambda *a: Failed())
    fallback = tables(deck_module.build_deck(ac, alphas=alphas))
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    one = tables(deck_module.build_deck(ac, alphas=alphas))
    assert two == one and fallback == one
