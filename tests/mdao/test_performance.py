"""Trimmed polars and the ASW-24 speed polar (configs/asw24, lifting line on the shipped NeuralFoil
section tables, build-up of the fuselage, trimmed with the elevator about the configured cg).

References: ../shared/reference/aircraft/asw24.yaml. The XCSoar polar [S20] (350 kg: best L/D 42.0 at
100.6 km/h, minimum sink 0.594 m/s) and the LX-like polar [S21] scaled to 350 kg (L/D 44.6, 0.528 m/s,
95.3 km/h) differ by about 6 % in L/D and 12 % in minimum sink; the issue's bands cover both.
Measured here: best L/D 41.03 at 105.4 km/h, minimum sink 0.639 m/s at 84.4 km/h; sink from 80 to
160 km/h within -5 % .. +9 % of the XCSoar rows.
"""
import json

import numpy as np
import pytest
import yaml

from components.aero.interface import Condition
from components.performance.trim import trim_at_alpha
from mdao.cli import main
from mdao.config import load_aircraft
from mdao.studies.performance import run_performance, summary

from tests.conftest import CONFIGS, reference

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def asw24():
    ac = load_aircraft(CONFIGS / "asw24" / "aircraft.yaml")
    study = run_performance(ac, speeds=np.arange(75.0, 205.0, 5.0) * KMH)
    return ac, study, summary(study)


def test_asw24_glide_performance_within_the_published_bands(asw24):
    """Bands of the issue: maximum L/D [40, 47], minimum sink [0.50, 0.65] m/s, best-L/D speed [90, 106] km/h."""
    o = asw24[2]["optima"]
    assert 40.0 <= o["best_glide"]["glide_ratio"] <= 47.0
    assert 0.50 <= o["min_sink"]["sink"] <= 0.65
    assert 90.0 <= o["best_glide"]["speed_kmh"] <= 106.0
    assert not o["best_glide"]["at_sample_edge"] and not o["min_sink"]["at_sample_edge"]


def test_asw24_sink_rates_follow_the_xcsoar_polar(asw24):
    """Sink from 80 to 160 km/h within 15 % of the XCSoar rows (asw24.yaml polars.xcsoar_winpilot.table_350kg)."""
    rows = yaml.safe_load(reference("aircraft/asw24.yaml").read_text())["polars"]["xcsoar_winpilot"]["table_350kg"]["rows"]
    glide = [g for g in asw24[2]["speed_polar"] if g["trimmed"]]
    v = np.array([g["speed_kmh"] for g in glide])
    sink = np.array([g["sink"] for g in glide])
    for speed, published, _ in rows:
        if 80 <= speed <= 160:
            assert np.interp(speed, v, sink) == pytest.approx(published, rel=0.15), speed


def test_asw24_polar_is_not_parabolic_at_low_lift(asw24):
    """The seed's polar: CD at CL 0.2 lies above the parabola fitted over CL 0.4-1.0 (the sections'
    laminar bucket ends there)."""
    rows = [r for r in asw24[2]["trimmed_polar"] if r["trimmed"]]
    CL = np.array([r["CL"] for r in rows])
    CD = np.array([r["CD"] for r in rows])
    fit = (CL >= 0.4) & (CL <= 1.0)
    parabola = np.polyfit(CL[fit], CD[fit], 2)
    assert np.interp(0.2, CL, CD) > np.polyval(parabola, 0.2) * 1.02


def test_every_trimmed_point_has_zero_pitching_moment_and_untrimmed_ones_say_why(asw24):
    rows = asw24[2]["trimmed_polar"]
    assert all(abs(r["Cm"]) <= 1e-6 for r in rows if r["trimmed"])
    # each surface's share of the trimmed lift: they sum to CL, and the tail carries a download when stable
    for r in (r for r in rows if r["trimmed"]):
        assert sum(r["lift_share"].values()) == pytest.approx(r["CL"], rel=1e-9, abs=1e-12)
    assert all(r["lift_share"]["htail"] < 0 for r in rows if r["trimmed"] and r["CL"] > 0.3)
    untrimmed = [r for r in rows if not r["trimmed"]]
    assert untrimmed and all("elevator" in r["reason"] and "authority" in r["reason"] for r in untrimmed)
    assert asw24[2]["stall"]["limited_by"].startswith("the pitch control's authority")
    assert all(abs(g["CL"] * 0.5 * 1.225 * (g["speed_kmh"] * KMH) ** 2 * 10.0 - 350 * 9.80665
                   * np.cos(np.arctan(1 / g["glide_ratio"]))) < 1e-3 for g in asw24[2]["speed_polar"] if g["trimmed"])


def test_linear_trim_agrees_with_the_nonlinear_trim_near_cruise(asw24):
    """-(Cm at zero deflection) / Cm_delta against the Brent trim at alpha 2 deg: within 0.1 deg."""
    ac, study, _ = asw24
    from mdao.studies.aircraft import aircraft_model
    from mdao.dsm import flight_state_of

    model = aircraft_model(ac, flight_state_of(ac, ac.si.flight.mach, 2.0))
    h = 1e-30
    cm0 = model.coefficients(Condition(alpha=2.0, deflections={"elevator": 0.0}))["Cm"]
    cm_delta = model.coefficients(Condition(alpha=2.0, deflections={"elevator": 1j * h}))["Cm"].imag / h
    point = trim_at_alpha(model, 2.0, "elevator", (-25.0, 25.0))
    assert point.trimmed and point.deflection == pytest.approx(-cm0 / cm_delta, abs=0.1)


def test_performance_cli_json_and_files(tmp_path, capsys):
    code = main(["performance", str(CONFIGS / "asw24"), "--speeds", "80", "160", "9", "--json",
                 "--csv", str(tmp_path), "--plot", str(tmp_path / "asw24.png")])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and len(out["speed_polar"]) == 9
    assert (tmp_path / "trimmed_polar.csv").read_text().startswith("alpha,trimmed,deflection")
    assert (tmp_path / "asw24.png").stat().st_size > 20000


def test_performance_without_a_pitch_control_is_exit_2(tmp_path, capsys):
    text = (CONFIGS / "asw24" / "aircraft.yaml").read_text().replace("../airfoils", str(CONFIGS / "airfoils"))
    text = text.replace("      - {name: elevator, eta: [0.0, 1.0], hinge: 0.65, gain: 1.0, sign_dup: 1}   # estimate\n", "")
    text = text.replace("    controls:\n  - name: fin", "  - name: fin")
    (tmp_path / "aircraft.yaml").write_text(text)
    assert main(["performance", str(tmp_path)]) == 2
    assert "no control on a horizontal tail" in capsys.readouterr().err


def test_tbw_drag_breakdown_by_part_and_kind(capsys):
    """`mdao performance configs/tbw`: every body and surface has its build-up row, and each trimmed point's
    CD is the sum of its kinds (induced, friction, form, interference, wave) to 1e-12."""
    assert main(["performance", str(CONFIGS / "tbw"), "--speeds", "700", "900", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ac = load_aircraft(CONFIGS / "tbw")
    assert {p["name"] for p in out["parts"]} == set(ac.surfaces) | {b.name for b in ac.si.bodies}
    for row in (r for r in out["trimmed_polar"] if r["trimmed"]):
        kinds = sum(row[k] for k in ("CDi", "CD_friction", "CD_form", "CD_interference", "CD_wave"))
        assert row["CD"] == pytest.approx(kinds, rel=1e-12)
        assert abs(row["Cm"]) <= 1e-6


def test_reynolds_numbers_outside_the_section_tables_are_flagged(asw24):
    """The ASW-24's wing table is at Re 1.5e6 only (configs/airfoils/polars): over the speed polar the
    wing's stations run from about 0.6e6 to 2.8e6, and the report says so instead of extrapolating quietly."""
    wing = asw24[2]["section_reynolds"]["wing"]
    assert wing["tables"] == [1.5e6] and wing["outside_tables"]
    assert wing["lowest"] < 1.5e6 < wing["highest"]


def test_p92j_flaps_up_stall_speed():
    """P92-J, 450 kg, flaps up, power off, ISA sea level (configs/p92j): the trimmed CL_max is within 10 % of
    Raymer's estimate for an unswept wing of aspect ratio above 5, CL_max = 0.9 cl_max (Aircraft Design,
    eq. 12.15), on the NACA 4415 table's cl_max 1.786 at Re 3e6. Measured: 1.573 (stall 67.4 km/h, 36.4 kt).
    No published flaps-up figure of the P92-J was found (tecnam_p92j.yaml: a gap)."""
    ac = load_aircraft(CONFIGS / "p92j")
    study = run_performance(ac, alphas=np.arange(10.0, 21.0, 1.0), speeds=np.linspace(25.0, 40.0, 3),
                            fixed_deflections=())
    stall = summary(study)["stall"]
    assert stall["CL_max_trimmed"] == pytest.approx(0.9 * 1.786, rel=0.10)
    assert stall["limited_by"].startswith("stall")
    lift = study.density * ac.si.reference.area * stall["CL_max_trimmed"]
    assert stall["speed"] == pytest.approx(np.sqrt(2 * 450 * 9.80665 / lift), rel=1e-12)


@pytest.mark.parametrize("args", [["--mass", "-5"], ["--mass", "nan"], ["--altitude", "inf"],
                                  ["--speeds", "80", "inf", "5"], ["--speeds", "80", "100", "3.5"]])
def test_performance_bad_arguments_exit_2(args, capsys):
    assert main(["performance", str(CONFIGS / "asw24"), *args]) == 2
    assert capsys.readouterr().err.startswith("mdao performance: ")
