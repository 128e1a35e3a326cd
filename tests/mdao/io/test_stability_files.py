"""The stability files other tools parse: VSPAERO's `.stab` and AVL's `ST` listing, written from a
stability study and read back by readers that follow those tools' own parsers (OpenVSP's
VSPAEROMgr::ReadStabFile rules; AVL's `name = value` listing, aoutput.f DERMATS/OUTTOT)."""
import math

import numpy as np
import pytest

from components.aero.interface import Condition
from components.stability import COEFFICIENTS
from mdao.config import load_aircraft
from mdao.io.avl import read_st, st_text
from mdao.io.stab import CASE_HEADER, read_stab, stab_text
from mdao.studies.analyze import vlm_system
from mdao.studies.stability import run_stability


@pytest.fixture(scope="module")
def p92j_vlm():
    ac = load_aircraft("configs/p92j")
    return run_stability(ac, 4.0, 0.1, fidelity="vlm")


def test_stab_round_trips_in_vspaero_axes_names_and_units(p92j_vlm):
    """Every value of the .stab file read back equals the study's own, mapped into VSPAERO's geometry
    axes (x aft, z up: CFx = -CX, CFz = -CZ, CMx = -Cl_body, CMz = -Cn_body; CMl, CMm, CMn = the body
    moments), per radian of control (VSPAERO's Delta = Delta_Control * TORAD), to 1e-9."""
    st = p92j_vlm
    r = st.result
    f = read_stab(stab_text(st))
    assert f.controls == list(r.controls) == ["aileron", "flap", "stabilator", "rudder"]
    body = r.base
    expected_total = {"CFx": -body["CFx"], "CFy": body["CFy"], "CFz": -body["CFz"], "CMx": -body["CMx"],
                      "CMy": body["CMy"], "CMz": -body["CMz"], "CL": body["CL"], "CD": body["CD"], "CS": body["CS"],
                      "CMl": body["CMx"], "CMm": body["CMy"], "CMn": body["CMz"]}
    assert list(f.derivatives) == list(expected_total)
    for row, value in expected_total.items():
        assert f.derivatives[row]["Total"] == pytest.approx(value, abs=1e-9)
        assert f.cases["Base_Aero"][row] == pytest.approx(value, abs=1e-9)
    d = r.derivatives
    sign = {"CFx": -1, "CFy": 1, "CFz": -1, "CMx": -1, "CMy": 1, "CMz": -1}
    for column, variable in (("Alpha", "alpha"), ("Beta", "beta"), ("p", "p"), ("q", "q"), ("r", "r"),
                             ("Mach", "mach"), ("U", "u")):
        for row, k in sign.items():
            assert f.derivatives[row][column] == pytest.approx(k * d[(row, variable)], abs=1e-9), (row, column)
        assert f.derivatives["CMl"][column] == pytest.approx(d[("CMx", variable)], abs=1e-9)
        assert f.derivatives["CL"][column] == pytest.approx(d[("CL", variable)], abs=1e-9)
    for k, control in enumerate(r.controls):
        column = f"ConGrp_{k + 1}"
        assert f.derivatives["CMm"][column] == pytest.approx(d[("CMy", f"d:{control}")] * 180 / math.pi, abs=1e-9)
        assert f.derivatives["CMl"][column] == pytest.approx(d[("CMx", f"d:{control}")] * 180 / math.pi, abs=1e-9)
    # VSPAERO's own lift from its geometry-axis forces (VSP_Solver.C: CL = -CFx sin(a) + CFz cos(a))
    a = math.radians(4.0)
    total = {row: f.derivatives[row]["Total"] for row in ("CFx", "CFz")}
    assert -total["CFx"] * math.sin(a) + total["CFz"] * math.cos(a) == pytest.approx(body["CL"], abs=1e-9)
    # header: one unit system, VSPAERO's names; the results block
    assert f.header["Sref_"] == pytest.approx(13.44) and f.header["AoA_"] == 4.0 and f.header["Mach_"] == 0.1
    assert f.header["Rho_"] == pytest.approx(st.flight.density, rel=1e-9)
    assert f.results["SM"] == pytest.approx(r.static_margin, abs=1e-9)
    assert f.results["X_np"] == pytest.approx(r.x_np, abs=1e-9)
    # OpenVSP's flat result names, control groups under their names
    flat = f.flat()
    assert flat["CMm_Alpha"] == pytest.approx(d[("CMy", "alpha")], abs=1e-9)
    assert flat["CL_stabilator"] == pytest.approx(d[("CL", "d:stabilator")] * 180 / math.pi, abs=1e-9)
    assert flat["FC_Bref_"] == pytest.approx(9.6)


def test_stab_layout_is_vspaero_token_for_token(p92j_vlm):
    """OpenVSP's reader needs: the 185-asterisk case header line, three-token header lines, a case
    table of 15 tokens per row, a derivative table whose header is Coef Total Alpha Beta p q r Mach U
    ConGrp_1.., and no line longer than its 1024-character buffer."""
    text = stab_text(p92j_vlm)
    lines = text.splitlines()
    assert CASE_HEADER in lines
    assert max(len(line) for line in lines) < 1024
    coef = next(line.split() for line in lines if line.startswith("Coef"))
    assert coef == ["Coef", "Total", "Alpha", "Beta", "p", "q", "r", "Mach", "U", "ConGrp_1", "ConGrp_2", "ConGrp_3",
                    "ConGrp_4"]
    case = next(line.split() for line in lines if line.startswith("Case"))
    assert case[:3] == ["Case", "Delta", "Units"] and case[3:] == ["CFx", "CFy", "CFz", "CMx", "CMy", "CMz", "CL", "CD",
                                                                    "CS", "CMl", "CMm", "CMn"]
    table = lines[next(i for i, line in enumerate(lines) if line.startswith("Case")):]
    rows = [line.split() for line in table if line.split() and line.split()[0] in ("Base_Aero", "Alpha", "Roll__Rate",
                                                                                      "stabilator")]
    assert len(rows) == 4
    assert all(len(r) == 15 for r in rows)
    units = next(line.split() for line in lines if line.startswith("#") and "rad" in line and "per" not in line)
    assert units == ["#", "-", "rad", "rad", "rad", "rad", "rad", "M", "u", "rad", "rad", "rad", "rad"]


def test_stab_of_the_lifting_line_marks_what_it_does_not_model():
    """The lifting line has no Mach derivatives: its Mach and U columns hold n/a (kept as strings, as
    OpenVSP keeps them), never zeros, and no Mach case is written."""
    st = run_stability(load_aircraft("configs/asw24"), 2.0, 0.08, fidelity="lifting_line")
    f = read_stab(stab_text(st))
    assert f.derivatives["CL"]["Mach"] == "n/a" and f.derivatives["CMn"]["U"] == "n/a"
    assert "Mach" not in f.cases
    assert f.derivatives["CL"]["Alpha"] == pytest.approx(st.result.derivatives[("CL", "alpha")], abs=1e-9)


def test_st_round_trips_with_avl_names_and_stability_axis_rates(p92j_vlm):
    """The ST listing read back: CLa ... Cnb as the study's; the rate derivatives with respect to
    AVL's stability-axis rates; controls numbered d01.. with body-axis Cld, Cnd (as DERMATS writes
    DIR*CMT_D); Xnp; all to 1e-9."""
    st = p92j_vlm
    r, d = st.result, st.result.derivatives
    v = read_st(st_text(st))
    assert v["controls"] == list(r.controls)
    for c in ("CL", "CY", "Cl", "Cm", "Cn"):
        assert v[f"{c}a"] == pytest.approx(d[(c, "alpha")], abs=1e-9)
        assert v[f"{c}b"] == pytest.approx(d[(c, "beta")], abs=1e-9)
        assert v[f"{c}q"] == pytest.approx(d[(c, "q")], abs=1e-9)
    ca, sa = math.cos(math.radians(4.0)), math.sin(math.radians(4.0))
    assert v["Clp"] == pytest.approx(ca * d[("Cl", "p")] + sa * d[("Cl", "r")], abs=1e-9)
    assert v["Cnr"] == pytest.approx(ca * d[("Cn", "r")] - sa * d[("Cn", "p")], abs=1e-9)
    assert v["Cld01"] == pytest.approx(d[("CMx", "d:aileron")], abs=1e-9)
    assert v["Cmd03"] == pytest.approx(d[("Cm", "d:stabilator")], abs=1e-9)
    assert v["Cnd04"] == pytest.approx(d[("CMz", "d:rudder")], abs=1e-9)
    assert v["Xnp"] == pytest.approx(r.x_np, abs=1e-9)
    assert v["CLtot"] == pytest.approx(r.base["CL"], abs=1e-9) and v["Cl'tot"] == pytest.approx(r.base["Cl"], abs=1e-9)
    assert v["spiral_ratio"] == pytest.approx(v["Clb"] * v["Cnr"] / (v["Clr"] * v["Cnb"]), rel=1e-8)
    assert "V" not in v and v["pb/2V"] == 0.0


def test_st_stability_axis_rates_equal_a_stability_axis_rotation_of_the_lattice():
    """Independent of the conversion formula: spin the lattice about the stability x axis (p' = 0.01:
    body p = p' cos(alpha), r = p' sin(alpha)) and about the stability z axis, difference the
    stability-axis Cl and Cn, and compare with the ST listing's Clp, Cnp, Clr, Cnr (central differences,
    the lattice is linear in the rates: 1e-6)."""
    ac = load_aircraft("configs/p92j")
    alpha = 8.0
    st = run_stability(ac, alpha, 0.1, fidelity="vlm")
    v = read_st(st_text(st))
    system = vlm_system(ac, 0.1, ac.config.fidelity.aero.compressibility)
    ca, sa = math.cos(math.radians(alpha)), math.sin(math.radians(alpha))
    h = 0.01

    def coefficients(p_s, r_s):
        return system.solve(Condition(alpha=alpha, p_hat=p_s * ca - r_s * sa, r_hat=p_s * sa + r_s * ca)).coefficients

    for name, (dp, dr) in (("p", (h, 0.0)), ("r", (0.0, h))):
        plus, minus = coefficients(dp, dr), coefficients(-dp, -dr)
        for c in ("Cl", "Cn", "CY"):
            fd = (plus[c] - minus[c]) / (2 * h)
            assert v[f"{c}{name}"] == pytest.approx(fd, abs=1e-6), (c, name)
    # and they differ from the body-rate derivatives at 8 deg (the rotation matters)
    assert abs(v["Clr"] - st.result.derivatives[("Cl", "r")]) > 0.01


def test_readers_refuse_other_files():
    with pytest.raises(ValueError, match="case header"):
        read_stab("Sref_ 1 Lunit\n")
    with pytest.raises(ValueError, match="ST listing"):
        read_st("CLa = 5\n")
    assert np.isfinite(len(COEFFICIENTS))
