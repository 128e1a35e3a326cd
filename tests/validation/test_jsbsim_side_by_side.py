"""The ASW-24 flown in JSBSim and in this project's simulator from the same deck (`mdao export --jsbsim`,
mdao.io.jsbsim) and the same initial state: 30 s of an elevator doublet over the same WGS-84 rotating
Earth. JSBSim (PyPI `jsbsim`, the `bench` extra) is the outside check of the export, of the 6-DOF
equations and of the deck's reading; the test is skipped where it is not installed (the default CI).
Measured (JSBSim at 960 Hz, Adams-Bashforth; this simulator DOP853 at 1e-10): q within 0.013 deg/s of a
4.87 deg/s peak (0.3 %), theta within 0.007 deg over a 5.1 deg range (0.13 %); at 240 Hz JSBSim's own
integration error is 1.1 % in q."""
import os

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from components.dynamics.trim import Control, trim  # noqa: E402
from mdao.config import load_simulation  # noqa: E402
from mdao.cli import main  # noqa: E402
from mdao.studies.simulate import run_simulation, vehicle_of  # noqa: E402

from tests.conftest import CONFIGS  # noqa: E402

FT = 0.3048
SPEED, ALTITUDE = 27.7778, 300.0
ALPHA_DOT_PASSES = 4  # each pass shrinks the alpha-dot error by the factor Z_wdot (about 0.006 here): 4 are ample
# deg about the trim; ramps of 0.2 s, so that JSBSim's hold of each control value over its steps
# (evaluated at the step's midpoint) and this simulator's interpolation see the same input
DOUBLET = [(0.0, 0.0), (2.0, 0.0), (2.2, 2.0), (3.0, 2.0), (3.4, -2.0), (4.2, -2.0), (4.4, 0.0), (30.0, 0.0)]


def _jsbsim(folder):
    root = os.path.dirname(jsbsim.__file__)
    fdm = jsbsim.FGFDMExec(root, None)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(folder))
    assert fdm.load_model("asw24")
    return fdm


def _exported_and_trimmed(tmp_path, monkeypatch):
    """JSBSim with the exported ASW-24 at the equator, and the project's glide trim at JSBSim's apparent
    gravity there (its gravitation less the Earth's rotation's centripetal part): (fdm, simulation, trim)."""
    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path / "cache"))
    assert main(["export", "--jsbsim", str(CONFIGS / "asw24"), "--out", str(tmp_path / "jsb")]) == 0
    fdm = _jsbsim(tmp_path / "jsb")
    fdm["ic/h-sl-ft"], fdm["ic/lat-geod-deg"], fdm["ic/long-gc-deg"] = ALTITUDE / FT, 0.0, 0.0
    fdm["ic/vt-fps"] = SPEED / FT
    fdm.run_ic()
    gravity = fdm["accelerations/gravity-ft_sec2"] * FT - 7.292115e-5**2 * (6378137.0 + ALTITUDE)
    base = load_simulation(CONFIGS / "asw24" / "glide.yaml")
    t0 = trim(vehicle_of(base, with_control=False), [Control("elevator", -25.0, 25.0, -5.0)], SPEED, ALTITUDE,
              gamma=np.radians(-2.0), free_gamma=True, gravity=gravity, fixed={"aileron": 0.0, "rudder": 0.0})
    return fdm, base, t0


def test_jsbsim_flies_the_exported_deck_as_the_project_does(tmp_path, monkeypatch):
    fdm, base, t0 = _exported_and_trimmed(tmp_path, monkeypatch)
    # both fly from the project's trim state
    sim_file = tmp_path / "doublet.yaml"
    (tmp_path / "doublet.csv").write_text("time,elevator\n" + "\n".join(f"{t},{d}" for t, d in DOUBLET) + "\n")
    elevator = t0.controls["elevator"]
    vn, ve, vd = t0.initial.velocity_ned
    sim_file.write_text(f"""name: asw24_doublet
units: m
vehicle: {{aircraft: {CONFIGS / 'asw24' / 'aircraft.yaml'}}}
earth: wgs84
initial: {{latitude: 0.0, longitude: 0.0, altitude: {ALTITUDE}, velocity_ned: [{float(vn)!r}, {float(ve)!r}, {float(vd)!r}],
          euler: [0.0, {float(np.degrees(t0.euler[1]))!r}, 0.0]}}
controls: {{aileron: 0.0, rudder: 0.0}}
control_history: doublet_abs.csv
duration: 30.0
output_step: 0.1
integrator: {{method: DOP853, rtol: 1.0e-10, atol: 1.0e-10}}
""")
    (tmp_path / "doublet_abs.csv").write_text(
        "time,elevator\n" + "\n".join(f"{t},{elevator + d}" for t, d in DOUBLET) + "\n")
    ours = run_simulation(load_simulation(sim_file))["result"].outputs
    t = np.asarray(ours["time"])
    q_ours = np.asarray(ours["bodyAngularRateWrtEi_deg_s_Pitch"])
    theta_ours = np.asarray(ours["eulerAngle_deg_Pitch"])
    # JSBSim from the same state: body velocity and pitch attitude, elevator from the same history
    u, w = SPEED * np.cos(t0.alpha), SPEED * np.sin(t0.alpha)
    fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = u / FT, 0.0, w / FT
    fdm["ic/theta-deg"], fdm["ic/phi-deg"], fdm["ic/psi-true-deg"] = np.degrees(t0.euler[1]), 0.0, 0.0
    fdm["ic/h-sl-ft"] = ALTITUDE / FT
    fdm.set_dt(1.0 / 960.0)
    times, deltas = np.array(DOUBLET).T
    fdm["fcs/elevator-deg"] = elevator
    fdm.run_ic()
    # JSBSim's own accelerations at the project's trim: with dw_dot/dalpha about 82 m/s^2 per rad and
    # dq_dot/d(elevator) about 0.12 rad/s^2 per deg here, |w_dot| < 0.014 m/s^2 and |q_dot| < 1.2e-3 rad/s^2
    # put JSBSim's trim within 0.01 deg of the project's in alpha and elevator (the check)
    assert abs(fdm["accelerations/wdot-ft_sec2"] * FT) < 0.014
    assert abs(fdm["accelerations/udot-ft_sec2"] * FT) < 0.014
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1.2e-3
    rows = []
    while fdm.get_sim_time() <= 30.0 + 1e-9:
        now = fdm.get_sim_time()
        rows.append((now, fdm["velocities/q-rad_sec"] * 180 / np.pi, fdm["attitude/theta-deg"]))
        fdm["fcs/elevator-deg"] = elevator + np.interp(now + 0.5 * fdm.get_delta_t(), times, deltas)
        fdm.run()
    jt, jq, jtheta = np.array(rows).T
    q_jsb, theta_jsb = np.interp(t, jt, jq), np.interp(t, jt, jtheta)
    assert np.max(np.abs(q_jsb - q_ours)) <= 0.01 * np.max(np.abs(q_ours))
    assert np.max(np.abs(theta_jsb - theta_ours)) <= 0.01 * np.ptp(theta_ours)


def test_jsbsim_linearisation_has_the_projects_modes(tmp_path, monkeypatch):
    """The exported ASW-24's modes in JSBSim equal this project's (`mdao modes configs/asw24/glide.yaml`).
    JSBSim is linearised here by central differences of its own body accelerations (udot ... rdot) and the
    Euler kinematics over (u, v, w, p, q, r, phi, theta) at the project's glide trim; its FGLinearization
    crashes (segmentation fault) on a model without an engine. Measured: short period and roll subsidence
    within 0.1 %, Dutch roll 0.2 %, phugoid 0.3 % in frequency and 1 % in its real part, spiral 0.7 %."""
    from mdao.studies.simulate import run_modes

    fdm, base, t0 = _exported_and_trimmed(tmp_path, monkeypatch)
    elevator = t0.controls["elevator"]

    def rates(x):
        u, v, w, p, q, r, phi, theta = x
        fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = u / FT, v / FT, w / FT
        fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = p, q, r
        fdm["ic/phi-deg"], fdm["ic/theta-deg"], fdm["ic/psi-true-deg"] = np.degrees(phi), np.degrees(theta), 0.0
        fdm["ic/h-sl-ft"] = ALTITUDE / FT
        fdm["fcs/elevator-deg"] = elevator
        # JSBSim takes alpha-dot from the accelerations of its previous evaluation: repeated at the same
        # state, that converges to the implicit alpha-dot the project's simulator solves for directly
        for _ in range(ALPHA_DOT_PASSES):
            fdm.run_ic()
        body = [fdm[f"accelerations/{k}dot-ft_sec2"] * FT for k in "uvw"] + [fdm[f"accelerations/{k}dot-rad_sec2"] for k in "pqr"]
        return np.array(body + [p + (q * np.sin(phi) + r * np.cos(phi)) * np.tan(theta), q * np.cos(phi) - r * np.sin(phi)])

    x0 = np.array([SPEED * np.cos(t0.alpha), 0.0, SPEED * np.sin(t0.alpha), 0.0, 0.0, 0.0, 0.0, t0.euler[1]])
    steps = np.array([1e-3] * 3 + [1e-4] * 5)
    a = np.column_stack([(rates(x0 + np.eye(8)[k] * steps[k]) - rates(x0 - np.eye(8)[k] * steps[k])) / (2 * steps[k])
                         for k in range(8)])
    jsb = np.linalg.eigvals(a)
    ours = {m["name"]: complex(*m["eigenvalue"]) for m in run_modes(base)["modes"]}
    for name, tol in (("short period", 1e-3), ("roll subsidence", 1e-3), ("Dutch roll", 3e-3), ("phugoid", 4e-3),
                      ("spiral", 1e-2)):
        lam = ours[name]
        nearest = jsb[np.argmin(np.abs(jsb - lam))]
        assert abs(nearest - lam) <= tol * abs(lam) + (0.02 * abs(lam.real) if name == "phugoid" else 0.0), name
