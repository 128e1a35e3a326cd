"""Stability derivatives: every one against central finite differences of the full analysis (issue 4:
1e-5 relative), neutral-point consistency, textbook signs, the CLI contract and the comparison report."""
import json

import numpy as np
import pytest

from components.stability import COEFFICIENTS, stability_derivatives
from components.stability.derivatives import coefficient_vector
from components.vlm import Condition, Reference, VLMSystem
from mdao.cli import main
from mdao.config import load_aircraft
from mdao.studies.analyze import vlm_system

from tests.conftest import CONFIGS

BASE = Condition(alpha=2.5, beta=1.0, p_hat=0.005, q_hat=0.002, r_hat=-0.003, deflections={"aileron": 1.0})


@pytest.fixture(scope="module")
def tbw():
    ac = load_aircraft(CONFIGS / "tbw")
    cache = {}

    def system_at(mach):
        if mach not in cache:
            cache[mach] = vlm_system(ac, mach, "pg")
        return cache[mach]

    return ac, system_at, stability_derivatives(system_at, BASE, 0.7, ac.si.mass.cg[0])


def _fd(system_at, variable, h):
    def at(delta):
        changes = dict(BASE.__dict__)
        mach = 0.7
        if variable in ("alpha", "beta"):
            changes[variable] += np.degrees(delta)
        elif variable in ("p", "q", "r"):
            changes[f"{variable}_hat"] += delta
        elif variable == "mach":
            mach += delta
        else:  # control, per degree
            changes["deflections"] = {**BASE.deflections, variable[2:]: BASE.deflections.get(variable[2:], 0.0) + delta}
        return coefficient_vector(system_at(mach), Condition(**changes))

    return (at(h) - at(-h)) / (2 * h)


@pytest.mark.parametrize("variable, h", [("alpha", 1e-4), ("beta", 1e-4), ("p", 1e-4), ("q", 1e-4), ("r", 1e-4),
                                         ("mach", 1e-4), ("d:aileron", 1e-3), ("d:elevator", 1e-3), ("d:rudder", 1e-3)])
def test_derivative_matches_central_differences(tbw, variable, h):
    _, system_at, result = tbw
    fd = _fd(system_at, variable, h)
    ours = np.array([result.derivatives[(c, variable)] for c in COEFFICIENTS])
    scale = np.max(np.abs(fd))
    assert np.max(np.abs(ours - fd)) <= 1e-5 * scale, dict(zip(COEFFICIENTS, ours - fd))


def test_u_derivative_is_mach_times_mach_derivative(tbw):
    _, _, result = tbw
    for c in COEFFICIENTS:
        assert result.derivatives[(c, "u")] == pytest.approx(0.7 * result.derivatives[(c, "mach")], rel=1e-12, abs=1e-15)


def test_pitching_moment_about_the_neutral_point_does_not_change_with_alpha(tbw):
    """Definition of the neutral point: Cm_alpha about x_np vanishes. AVL's formula uses CL_alpha for
    the normal-force slope (CN_alpha = CL_alpha cos a - CL sin a + ..., 0.3 % lower here), so the
    residual is bounded by 1 % of Cm_alpha about the reference point."""
    ac, system_at, result = tbw
    system = system_at(0.7)
    ref = system.reference
    moved = Reference(ref.area, ref.chord, ref.span, np.array([result.x_np, ref.point[1], ref.point[2]]))
    shifted = VLMSystem(system.lattice, moved, 0.7, "pg")
    cma = stability_derivatives(lambda m: shifted, Condition(alpha=2.5), 0.7).derivatives[("Cm", "alpha")]
    assert abs(cma) < 0.01 * abs(result.derivatives[("Cm", "alpha")])


def test_textbook_signs(tbw):
    """A statically stable conventional transport (Etkin & Reid, Dynamics of Flight, ch. 5): Cm_alpha < 0,
    Cn_beta > 0, CY_beta < 0, Cl_p < 0, Cm_q < 0, Cn_r < 0, and positive static margin."""
    _, _, r = tbw
    d = r.derivatives
    assert d[("Cm", "alpha")] < 0 and d[("Cn", "beta")] > 0 and d[("CY", "beta")] < 0
    assert d[("Cl", "p")] < 0 and d[("Cm", "q")] < 0 and d[("Cn", "r")] < 0
    assert r.static_margin > 0


def test_stability_cli_json_and_files(tmp_path, capsys):
    assert main(["stability", str(CONFIGS / "asw24"), "--alpha", "2", "--mach", "0.08", "--json", "--fidelity", "vlm",
                 "--out", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    avl_names = ["CLa", "CLb", "CLp", "CLq", "CLr", "CYb", "CYp", "CYr", "Clb", "Clp", "Clr", "Cma", "Cmq",
                 "Cnb", "Cnp", "Cnr", "CLM", "CLu", "Xnp"]
    assert all(name in out for name in avl_names)
    assert out["fidelity"] == "vlm" and out["compressibility"] == "pg"
    assert out["reynolds_per_ref_chord"] > 1e5
    stab = next(tmp_path.glob("*.stab")).read_text()
    assert "Sref_" in stab and "SM " in stab and "vlm" in stab
    assert len(next(tmp_path.glob("*.csv")).read_text().splitlines()) == len(COEFFICIENTS) + 1


def test_compare_report(tmp_path, capsys):
    code = main(["compare", str(CONFIGS / "sbw"), str(CONFIGS / "tbw"), "--alpha", "2", "2.5", "--mach", "0.7",
                 "--out", str(tmp_path)])
    assert code == 0
    report = (tmp_path / "compare.md").read_text()
    for title in ("Tables 4.1-4.6", "Table 4.7", "Table 4.8", "Table B.1", "Table B.2", "Table 4.9", "FUN3D"):
        assert title in report
    rows = (tmp_path / "coefficients.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2  # 2 configs x 2 alphas x 1 Mach
    assert list(tmp_path.glob("*_spanwise.png"))
    # the thesis's own tables (mdao/data/sarode_thesis) beside this project's values
    assert "## Against the thesis" in report and "not printed in the thesis" in report
    import csv

    thesis = list(csv.DictReader((tmp_path / "thesis_comparison.csv").open()))
    by_key = {(r["config"], r["quantity"]): r for r in thesis}
    cla = by_key[("tbw", "CLa (Table 4.7)")]
    assert float(cla["thesis"]) == 9.742 and abs(float(cla["difference_percent"])) < 10
    assert by_key[("sbw", "CMya (Table B.2)")]["note"].startswith("not physical")
    assert by_key[("tbw", "CLb (Table 4.7)")]["note"] == "zero by symmetry"
    assert abs(float(by_key[("tbw", "CLb (Table 4.7)")]["ours"])) < 1e-9


def test_lifting_line_derivatives_through_the_same_interface():
    """The stability stage takes any model: on the ASW-24 (lifting line, its default), the group's
    stab:* equal `mdao stability`'s kernel to 1e-9 (both the lifting line with the fuselage's Multhopp,
    Raymer and DATCOM terms), CL_alpha and Cm_alpha equal central differences of that complete model's
    CL and Cm over +/-0.1 deg (1e-4 relative: the complex step is exact, the
    differences are second order), and the lifting line reports rates, alpha-dot and its controls but
    no Mach derivatives (its sections' polars are at one Mach number; none is returned as a zero)."""
    import openmdao.api as om

    from components.aero.interface import Condition
    from mdao import build_group
    from mdao.dsm import flight_state_of
    from mdao.studies.aircraft import aircraft_model
    from mdao.studies.stability import run_stability

    ac = load_aircraft(CONFIGS / "asw24")
    f = ac.si.flight
    st = run_stability(ac, f.alpha, f.mach)
    assert st.fidelity == "lifting_line"
    assert st.result.computed == ("alpha", "beta", "p", "q", "r", "alphadot")
    assert st.result.controls == ("aileron", "elevator", "rudder")
    assert not any(key[1] in ("mach", "u") for key in st.result.derivatives)
    model = aircraft_model(ac, flight_state_of(ac, f.mach), "lifting_line")  # the line and the bodies' terms
    up, down = (model.coefficients(Condition(alpha=f.alpha + d)) for d in (0.1, -0.1))
    for coefficient in ("CL", "Cm"):
        fd = (up[coefficient] - down[coefficient]) / np.radians(0.2)
        assert st.result.derivatives[(coefficient, "alpha")] == pytest.approx(fd, rel=1e-4)
    prob = om.Problem(build_group(ac, {"stability": "derivatives"}), reports=False)
    prob.setup()
    prob.run_model()
    for name, key in (("CLa", ("CL", "alpha")), ("Cma", ("Cm", "alpha")), ("Cnb", ("Cn", "beta")),
                      ("Clb", ("Cl", "beta"))):
        assert prob.get_val(f"stab:{name}")[0] == pytest.approx(st.result.derivatives[key], rel=1e-9, abs=1e-12)
    assert prob.get_val("stab:Xnp", units="m")[0] == pytest.approx(st.result.x_np, rel=1e-9)


@pytest.mark.parametrize("branch", ["lifting_line", "vlm"])
def test_alpha_dot_lag_gives_the_far_field_downwash_of_an_elliptic_wing(branch):
    """CL_alphadot of a tiny tail 10 spans behind an elliptic wing (AR 8), both branches: the lag model
    gives CL_alphadot = CL_delta_tail x (2 l / c) x deps/dalpha, and far behind an elliptic loading the
    downwash is uniform, eps = 2 CL / (pi AR) (Prandtl; Anderson, Fundamentals of Aerodynamics, sec.
    5.3.1), so deps/dalpha = 2 CL_alpha / (pi AR) within 2 % (the model's own CL_alpha; the tail's
    incidence derivative from a full-chord 'stabilator', tau = 1)."""
    from components.geometry.surface import ControlSpec, SurfaceGeometry, surface_mesh
    from components.lifting_line import LiftingLine, LinearPolar, build_stations
    from components.lifting_line.model import LiftingLineModel
    from components.vlm import Reference, VLMSystem, build_lattice
    from components.vlm.model import VLMModel

    from tests.conftest import elliptic_wing

    AR = 8.0
    wing, b = elliptic_wing(AR, chordwise=4, spanwise=30)
    x_tail = 10 * b
    tail = SurfaceGeometry("tail", "htail", True, np.array([[x_tail, 0.0, 0.0], [x_tail, 0.3, 0.0]]),
                           np.array([0.1, 0.1]), np.zeros(2), (), 2, 6, "cosine",
                           (ControlSpec("stab", 0.0, 1.0, 0.0, 1.0, 1),))
    ref = Reference(np.pi * b / 4, 1.0, b, np.zeros(3))
    if branch == "lifting_line":
        stations, _ = build_stations({"wing": wing, "tail": tail}, polar_override=LinearPolar())
        model = LiftingLineModel(LiftingLine(stations, ref, 1.5e-5, 30.0, "quarter"))
    else:
        model = VLMModel(VLMSystem(build_lattice([surface_mesh(wing), surface_mesh(tail)]), ref, 0.0, "none"))
    d = stability_derivatives(lambda m: model, Condition(alpha=2.0), 0.0).as_dict()
    l_over_c = x_tail + 0.25 * 0.1  # tail quarter chord from the wing's (x = 0), reference chord 1
    deps = d["CLad"] / (d["CLd_stab"] / np.radians(1.0) * 2 * l_over_c)
    assert deps == pytest.approx(2 * d["CLa"] / (np.pi * AR), rel=0.02)
