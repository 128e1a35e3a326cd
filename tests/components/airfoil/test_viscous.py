"""Viscous airfoil polars: the coupled panel / integral boundary-layer solution (issue 5).

References:
- XFOIL 6.99 (Debian package, 160 panels, n_crit 9) polars computed on this machine, in
  ../shared/reference/airfoils/peer_polars (how they were run: SOURCES.md there);
- NACA 0012 at Re 6e6, M 0.15, transition fixed with 80 grit: Ladson, NASA TM-4074 (1988), in
  experiment/naca0012_ladson_tm4074_re6e6_m015_tripped.csv (the trip position is not stated in the
  copied sources; 5 % chord is assumed, as for the tripped peer runs);
- S809 at Re 2e6, free transition: Somers, NREL/SR-440-6918 (1997), Delft tunnel scalars in
  experiment/s809_delft_re2e6_scalars.csv.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from components.airfoil.polar import inviscid_polar, panel_airfoil, section, viscous_polar
from components.airfoil.tables import cached_polar, table_key
from components.airfoil.viscous import ViscousAirfoil
from components.geometry.airfoils import read_coordinates, read_polar_table
from mdao.cli import main

from tests.conftest import reference



def _panel(name):
    return panel_airfoil(read_coordinates(reference("airfoils") / "coords" / f"{name}.dat"))


def _xfoil(name, variant="n9_single"):
    with open(reference("airfoils") / "peer_polars" / f"{name}_xfoil_{variant}.csv") as fh:
        return {float(r["alpha_deg"]): {k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)}


def _experiment(name):
    with open(reference("airfoils") / "experiment" / name) as fh:
        rows = list(csv.reader(line for line in fh if not line.startswith("#")))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def naca0012_free():
    return viscous_polar(_panel("naca0012"), 6e6, np.arange(0.0, 16.1, 2.0), ncrit=9.0)


def test_naca0012_matches_xfoil_up_to_stall(naca0012_free):
    """NACA 0012, Re 6e6, n_crit 9, free transition, 0-16 deg: cl within 0.01, cd within 3 %
    (0-10 deg; 6 % above) and both transition points within 0.01 c of XFOIL 6.99. The same
    formulation on XFOIL's own panelling agrees to 4 digits; the rest is the panelling."""
    xfoil = _xfoil("naca0012")
    for point in naca0012_free:
        ref = xfoil[point.alpha_deg]
        assert point.converged, point.message
        assert point.cl == pytest.approx(ref["cl"], abs=0.01)
        assert point.cd == pytest.approx(ref["cd"], rel=0.03 if point.alpha_deg <= 10 else 0.06)
        assert point.xtr_upper == pytest.approx(ref["xtr_top"], abs=0.01)
        assert point.xtr_lower == pytest.approx(ref["xtr_bot"], abs=0.01)


def test_sharp_edged_s809_matches_xfoil_below_stall():
    """S809 (closed edge, bisector closure) at Re 2e6, n_crit 9, 0-6 deg: cl within 0.01, cd within
    3 % and cm within 0.002 of XFOIL 6.99 (peer_polars/s809_xfoil_n9_single.csv)."""
    xfoil = _xfoil("s809")
    for point in viscous_polar(_panel("s809"), 2e6, [0.0, 2.0, 4.0, 6.0], ncrit=9.0):
        ref = xfoil[point.alpha_deg]
        assert point.converged, point.message
        assert point.cl == pytest.approx(ref["cl"], abs=0.01)
        assert point.cd == pytest.approx(ref["cd"], rel=0.03)
        assert point.cm == pytest.approx(ref["cm"], abs=0.002)


def test_drag_is_friction_and_pressure(naca0012_free):
    """cd = cdf + cdp, and at small incidence the drag is mostly friction (XFOIL: cdf 0.0045 of
    0.0053 at 2 deg)."""
    point = naca0012_free[1]
    assert point.cdf + point.cdp == pytest.approx(point.cd, rel=1e-12)
    assert 0.75 < point.cdf / point.cd < 0.95


def _naca0012_sharp_edged():
    """The NACA 0012 the NASA Turbulence Modeling Resource compares with Ladson's data: the exact
    0012 thickness form run to its closure at x = 1.008930411365 and scaled to unit chord (a sharp
    edge, t/c 0.11894; crumsey.github.io/turbmodels/naca0012_val.html)."""
    from components.geometry.airfoils import Airfoil

    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 121)))
    y = 0.594689181 * (0.298222773 * np.sqrt(x) - 0.127125232 * x - 0.357907906 * x**2
                       + 0.291984971 * x**3 - 0.105174606 * x**4)
    y[-1] = 0.0
    return Airfoil("naca0012 (TMR sharp edge)", np.r_[x[::-1], x[1:]], np.r_[y[::-1], -y[1:]])


def test_naca0012_tripped_lift_slope_and_drag_match_ladson():
    """Ladson's 80-grit NACA 0012 at Re 6e6, M 0.15, with transition fixed at 5 % chord on both
    sides, on the sharp-edged section that the Turbulence Modeling Resource uses for these data:
    the lift-curve slope (least squares over 0-8 deg, and over Ladson's 0-8.3 deg points) within
    3 % (6.29 /rad against 6.19; XFOIL 6.99 on the same coordinates, transition and Mach: 6.26 from
    0, 0.2226, 0.4442, 0.6626 and 0.8722 at 0-8 deg by 2), and cd_min 0.0080 and cd at cl 0.5
    (0.00842) within 5 %.

    The edge matters: on the blunt UIUC file (gap 0.25 % c) both this code and XFOIL give 6.6 /rad
    (XFOIL 0.4643 and 0.9175 at 4 and 8 deg), 6 % above the measurement."""
    _, rows = _experiment("naca0012_ladson_tm4074_re6e6_m015_tripped.csv")
    data = np.array([[float(v) for v in r] for r in rows])
    grit80 = data[data[:, 0] == 80]
    attached = grit80[(grit80[:, 1] > -0.5) & (grit80[:, 1] < 9)]
    alphas = np.arange(0.0, 8.1, 1.0)
    points = viscous_polar(panel_airfoil(_naca0012_sharp_edged()), 6e6, alphas, ncrit=9.0,
                           xtr=(0.05, 0.05), mach=0.15)
    assert all(p.converged for p in points)
    cl = np.array([p.cl for p in points])
    cd = np.array([p.cd for p in points])
    measured_slope = np.polyfit(np.radians(attached[:, 1]), attached[:, 2], 1)[0]
    assert np.polyfit(np.radians(alphas), cl, 1)[0] == pytest.approx(measured_slope, rel=0.03)
    assert cd.min() == pytest.approx(grit80[:, 3].min(), rel=0.05)
    assert np.interp(0.5, cl, cd) == pytest.approx(np.interp(0.5, attached[:, 2], attached[:, 3]), rel=0.05)


def test_s809_zero_lift_moment_and_drag_bucket_match_delft():
    """S809 at Re 2e6 (Delft): zero-lift cm -0.041 within 0.005, and the top of the low-drag range
    (cl 0.77) within 0.05, taken where cd first exceeds the bucket's minimum by 10 %."""
    points = viscous_polar(_panel("s809"), 2e6, np.arange(-2.0, 7.01, 0.5), ncrit=9.0)
    assert all(p.converged for p in points)
    cl = np.array([p.cl for p in points])
    cd = np.array([p.cd for p in points])
    cm = np.array([p.cm for p in points])
    assert np.interp(0.0, cl, cm) == pytest.approx(-0.041, abs=0.005)
    threshold = 1.1 * cd.min()
    j = int(np.argmax(cd > threshold))
    assert j > 0
    corner = np.interp(threshold, cd[j - 1 : j + 1], cl[j - 1 : j + 1])
    assert corner == pytest.approx(0.77, abs=0.05)


def test_cusped_and_laminar_sections_return_every_point():
    """The cusped FX 61-163 (XFOIL converges none of its points without opening the edge) and the
    DU 84-132V at Re 1.5e6, -5 to 20 deg in steps of 5: every point converges with finite
    coefficients (the robustness sweep's target is 97 % of points; here, in 5-deg steps, all six
    converge on both), and any that did not would have to carry a flag and a message."""
    for name, needed in (("fx61163", 6), ("du84132v", 6)):
        points = viscous_polar(_panel(name), 1.5e6, np.arange(-5.0, 20.1, 5.0), ncrit=9.0)
        assert len(points) == 6
        assert sum(p.converged for p in points) >= needed
        for p in points:
            assert (p.converged and np.isfinite([p.cl, p.cd, p.cm]).all()) or (not p.converged and p.message)


def _cold_and_continued(panel, reynolds, alpha, neighbour):
    """The point from a cold start, and continued from a converged neighbouring angle."""
    cold = ViscousAirfoil(panel, reynolds, 9.0).solve(alpha)
    solver = ViscousAirfoil(panel, reynolds, 9.0)
    solver.solve(neighbour)
    warm = solver.solve(alpha)
    assert cold.converged and warm.converged
    return cold, warm


def test_warm_and_cold_starts_agree():
    """The same point from a cold start and continued from a neighbour: the same solution."""
    cold, warm = _cold_and_continued(_panel("naca4415"), 3e6, 4.0, 2.0)
    assert warm.cl == pytest.approx(cold.cl, abs=2e-4)
    assert warm.cd == pytest.approx(cold.cd, rel=2e-3)


def test_sharp_edge_cold_start_finds_the_attached_solution():
    """A generated NACA 2412 (closed edge) at 0 deg, Re 3e6: a cold start and the solution continued
    from 2 deg agree (the cold start used to settle on a second solution with the upper layer
    separated at the edge: cl 0.18 against 0.24)."""
    from components.airfoil.polar import section

    panel = panel_airfoil(section("naca2412"))
    assert panel.sharp
    cold, warm = _cold_and_continued(panel, 3e6, 0.0, 2.0)
    assert cold.cl == pytest.approx(warm.cl, abs=2e-3)
    assert cold.cm == pytest.approx(warm.cm, abs=1e-3)


def test_bad_inputs_are_refused():
    panel = _panel("naca0012")
    for kwargs, match in (({"reynolds": -1.0}, "Reynolds"), ({"reynolds": 1e6, "mach": 1.0}, "Mach"),
                          ({"reynolds": 1e6, "ncrit": 0.0}, "n_crit"), ({"reynolds": 1e6, "xtr_upper": 1.5}, "forced")):
        with pytest.raises(ValueError, match=match):
            ViscousAirfoil(panel, **kwargs)


def test_polar_cache_reuses_and_separates(tmp_path):
    """A second identical request comes from the cache with the same numbers; another n_crit or
    another section is a different entry."""
    panel = _panel("naca0012")
    first, cached = cached_polar(panel, 3e6, [2.0], 9.0, cache_dir=tmp_path)
    assert not cached
    again, cached = cached_polar(panel, 3e6, [2.0], 9.0, cache_dir=tmp_path)
    assert cached and again == first
    assert table_key(panel, 3e6, 0.0, 9.0, (1, 1), [2.0]) != table_key(panel, 3e6, 0.0, 11.0, (1, 1), [2.0])
    assert table_key(panel, 3e6, 0.0, 9.0, (1, 1), [2.0]) != table_key(_panel("naca2412"), 3e6, 0.0, 9.0,
                                                                      (1, 1), [2.0])


def test_cli_viscous_polar_json_and_lifting_line_table(capsys, tmp_path, monkeypatch):
    """`mdao polar FILE --re` gives flagged points as JSON (cl within 0.01 of XFOIL for NACA 2412 at
    Re 3e6), and --csv a table the lifting line reads; a negative Re is one line and status 2."""
    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path))
    coords = str(reference("airfoils") / "coords" / "naca2412.dat")
    xfoil = _xfoil("naca2412")
    assert main(["polar", coords, "--re", "3e6", "--alpha", "0", "4", "2", "--ncrit", "9", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [p["alpha_deg"] for p in out["points"]] == [0.0, 2.0, 4.0]
    assert all(p["converged"] for p in out["points"])
    for p in out["points"]:
        assert p["cl"] == pytest.approx(xfoil[p["alpha_deg"]]["cl"], abs=0.01)
    assert main(["polar", coords, "--re", "3e6", "--alpha", "0", "4", "2", "--ncrit", "9", "--csv"]) == 0
    path = tmp_path / "naca2412.csv"
    path.write_text(capsys.readouterr().out)
    table = read_polar_table(path)
    assert table.columns["cl"] == pytest.approx([p["cl"] for p in out["points"]], abs=1e-5)
    assert main(["polar", "naca2412", "--re", "-3", "--alpha", "0", "4", "2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "argument --re" in err[0] and "outside [10000, 1e+09]" in err[0]


def test_cli_polar_plot_draws_lift_moment_and_drag_polar(capsys, tmp_path, monkeypatch):
    """`mdao polar --plot` writes a PNG: cl and cm against alpha and, for a viscous polar, the drag
    polar; the figure for the inviscid polar has two panels, the viscous one three (checked by
    the image widths, 9 and 13 inches at 120 dpi)."""
    from PIL import Image

    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("MDAO_ALLOW_OUTSIDE_FILES", "1")  # the wing in tmp_path names the reference coordinates
    viscous, inviscid = tmp_path / "viscous.png", tmp_path / "inviscid.png"
    assert main(["polar", "naca2412", "--re", "3e6", "--alpha", "0", "4", "2", "--plot", str(viscous)]) == 0
    assert main(["polar", "naca2412", "--inviscid", "--alpha", "0", "4", "2", "--plot", str(inviscid)]) == 0
    assert Image.open(viscous).size[0] == 13 * 120 and Image.open(inviscid).size[0] == 9 * 120


def test_cli_post_stall_flag(capsys, tmp_path, monkeypatch):
    """`mdao polar --post-stall` applies the trailing-edge vortex: on S809 at Re 1e6, 16 deg (OSU
    1.01 at 16.2 deg), cl is lowered below the boundary layer's alone by more than 0.1, the JSON
    carries the vortex strength and the flag, and the two polars are cached apart."""
    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path))
    coords = str(reference("airfoils") / "coords" / "s809.dat")
    args = ["polar", coords, "--re", "1e6", "--alpha", "14", "16", "2", "--ncrit", "9", "--json"]
    assert main(args) == 0
    alone = json.loads(capsys.readouterr().out)
    assert main([*args, "--post-stall"]) == 0
    vortex = json.loads(capsys.readouterr().out)
    assert vortex["post_stall"] and not alone["post_stall"] and not vortex["from_cache"]
    a, b = alone["points"][-1], vortex["points"][-1]
    assert a["converged"] and b["converged"]
    assert a["vortex_strength"] == 0.0 and b["vortex_strength"] > 0.02
    assert b["cl"] < a["cl"] - 0.1


WING_YAML = """name: {name}
units: {{length: m, mass: kg}}
reference: {{area: 8.0, chord: 1.0, span: 8.0, cg: [0.25, 0.0, 0.0]}}
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:
      - {{le: [0.0, 0.0, 0.0], chord: 1.0, twist: 0.0, airfoil: {airfoil}{polars}}}
      - {{le: [0.0, 4.0, 0.0], chord: 1.0, twist: 0.0, airfoil: {airfoil}{polars}}}
    panels: {{chordwise: 4, spanwise: 20, spacing: cosine}}
mass:
  mass: 500.0
  cg: [0.25, 0.0, 0.0]
  inertia: {{Ixx: 500.0, Iyy: 800.0, Izz: 1200.0, Ixz: 0.0}}
flight: {{mach: 0.129, speed: 43.8, density: 1.225, alpha: 4.0}}
fidelity: {{aero: {{method: lifting_line}}, airfoil: {{method: {fidelity}}}}}
"""


def test_lifting_line_on_computed_polars_matches_it_on_xfoil_polars(tmp_path, monkeypatch):
    """fidelity.airfoil viscous_panel: the lifting line computes its section polars (NACA 2412, Re about 3e6
    at 43.8 m/s on a 1 m chord). An AR 8 rectangular wing at 4 deg gives CL within 2 % of the same
    lifting line on XFOIL's NACA 2412 polar at Re 3e6 (peer_polars/naca2412_xfoil_n9_single.csv)."""
    from mdao.config import load_aircraft
    from mdao.studies.analyze import analyze

    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("MDAO_ALLOW_OUTSIDE_FILES", "1")  # the wing in tmp_path names the reference coordinates
    coords = reference("airfoils") / "coords" / "naca2412.dat"
    table = tmp_path / "naca2412_xfoil.csv"
    xfoil = _xfoil("naca2412")
    table.write_text("alpha,cl,cd,cm\n" + "".join(f"{a},{xfoil[a]['cl']},{xfoil[a]['cd']},{xfoil[a]['cm']}\n"
                                                   for a in sorted(xfoil)))
    (tmp_path / "computed.yaml").write_text(WING_YAML.format(name="computed", airfoil=coords, polars="",
                                                             fidelity="viscous_panel"))
    (tmp_path / "xfoil.yaml").write_text(WING_YAML.format(name="xfoil", airfoil=coords, fidelity="table",
                                                          polars=f", polars: [{{file: {table}, re: 3.0e6}}]"))
    computed = analyze(load_aircraft(tmp_path / "computed.yaml"), alpha=4.0)
    on_xfoil = analyze(load_aircraft(tmp_path / "xfoil.yaml"), alpha=4.0)
    assert computed.result.converged and on_xfoil.result.converged
    assert computed.result.coefficients["CL"] == pytest.approx(on_xfoil.result.coefficients["CL"], rel=0.02)


def test_lifting_line_post_stall_switch_lowers_the_stalled_wing_lift(tmp_path, monkeypatch):
    """fidelity.airfoil.post_stall: the computed section tables carry the trailing-edge vortex, so
    the same AR 8 wing (NACA 2412, Re about 3e6) keeps its lift at 4 deg (attached flow: within
    0.5 %) and loses lift at 18 deg, where its sections (local incidence near 16 deg) separate ahead
    of the edge: more than 2 % lower. Measured on this code: CL 1.576 -> 1.457 at 18 deg. (At 16 deg
    the stations stay below 14 deg, where the tables differ by under 1 %: 1.472 both ways. The
    1.472 -> 1.409 quoted before came from tables computed before the refined-panel restarts.)"""
    from mdao.config import load_aircraft
    from mdao.studies.analyze import analyze

    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("MDAO_ALLOW_OUTSIDE_FILES", "1")  # the wing in tmp_path names the reference coordinates
    coords = reference("airfoils") / "coords" / "naca2412.dat"
    plain = WING_YAML.format(name="plain", airfoil=coords, polars="", fidelity="viscous_panel")
    (tmp_path / "plain.yaml").write_text(plain)
    vortex = plain.replace("airfoil: {method: viscous_panel}", "airfoil: {method: viscous_panel, post_stall: true}")
    (tmp_path / "vortex.yaml").write_text(vortex)
    lift = {}
    for name in ("plain", "vortex"):
        ac = load_aircraft(tmp_path / f"{name}.yaml")
        assert ac.config.fidelity.airfoil.post_stall == (name == "vortex")
        lift[name] = [analyze(ac, alpha=a).result.coefficients["CL"] for a in (4.0, 18.0)]
    assert lift["vortex"][0] == pytest.approx(lift["plain"][0], rel=0.005)
    assert lift["vortex"][1] < 0.98 * lift["plain"][1]


def test_post_stall_vortex_brings_s809_stall_towards_osu():
    """S809 at Re 1e6, n_crit 9, 10-21 deg, against the OSU polar at that Reynolds number (OpenFAST
    CertTest S809_AD15.dat, experiment/s809_osu_re1e6_openfast_ad15.csv): cl_max 1.03 at 15.2 deg,
    0.67 at 20 deg. With the trailing-edge vortex the computed cl_max is within 0.10 of 1.03 and
    the polar falls past it by more than 0.15 (1.07 at 17 deg, 0.89 at 21 deg, measured). The
    boundary layer alone (XFOIL's formulation) reaches 1.21 at 18 deg, and is checked to stay more
    than 0.10 higher."""
    alphas = np.arange(10.0, 21.1, 1.0)
    panel = _panel("s809")
    with_vortex = viscous_polar(panel, 1e6, alphas, ncrit=9.0, post_stall=True)
    assert all(p.converged for p in with_vortex), [p.message for p in with_vortex]
    cl = np.array([p.cl for p in with_vortex])
    _, rows = _experiment("s809_osu_re1e6_openfast_ad15.csv")
    osu_max = max(float(r[1]) for r in rows if 10.0 <= float(r[0]) <= 22.5)
    assert cl.max() == pytest.approx(osu_max, abs=0.10)
    assert cl[-1] < cl.max() - 0.15
    alone = viscous_polar(panel, 1e6, alphas, ncrit=9.0)
    assert max(p.cl for p in alone) > cl.max() + 0.10


def _first_local_maximum(alphas, cl):
    falls = np.nonzero(np.diff(cl) < 0.0)[0]
    return (alphas[falls[0]], cl[falls[0]]) if len(falls) else (alphas[-1], cl[-1])


@pytest.mark.parametrize("ncrit", [9.0, 11.0])
def test_post_stall_vortex_gives_s809_delft_cl_max(ncrit):
    """S809 at Re 2e6, free transition, 6-20 deg by 0.5 (Somers, NREL/SR-440-6918, Delft
    low-turbulence tunnel: cl_max about 1.01). Somers did not take the higher lift measured at
    larger angles as cl_max, because of massive separation; so cl_max here is the same quantity,
    the first local maximum of the polar, before the lift rises again as separation spreads. With
    the trailing-edge vortex it is within 0.10 (n_crit 9: 1.076 at 10.5 deg; 11, the seed's
    default and apt for a low-turbulence tunnel: 1.069 at 10 deg; measured). The boundary layer
    alone gives 1.23 at 13.5 deg (n_crit 9) and 1.26 at 14.5 deg (11); XFOIL over-predicts by 0.28
    (the issue)."""
    alphas = np.arange(6.0, 20.01, 0.5)
    panel = _panel("s809")
    points = viscous_polar(panel, 2e6, alphas, ncrit=ncrit, post_stall=True)
    assert all(p.converged for p in points), [p.message for p in points]
    _, cl_max = _first_local_maximum(alphas, np.array([p.cl for p in points]))
    assert cl_max == pytest.approx(1.01, abs=0.10)
    alone = viscous_polar(panel, 2e6, alphas, ncrit=ncrit)
    assert _first_local_maximum(alphas, np.array([p.cl for p in alone]))[1] > 1.01 + 0.10


def test_post_stall_vortex_brings_naca0012_stall_angle_to_ladson():
    """NACA 0012 (the Turbulence Modeling Resource's sharp-edged section) at Re 6e6, M 0.15,
    transition fixed at 5 % chord, 14-20 deg by 0.5, against Ladson (NASA TM-4074, 80 grit:
    cl_max 1.6116 at 17.13 deg): with the trailing-edge vortex, cl_max within 0.08 at an angle
    within 1.5 deg (1.583 at 17.5 deg, measured). The boundary layer alone peaks later, 1.627 at
    19 deg, outside the angle tolerance. Not reproduced: the measured collapse to 1.0 at 18 deg (a
    leading-edge stall; here the lift falls gradually, 1.46 at 20 deg)."""
    _, rows = _experiment("naca0012_ladson_tm4074_re6e6_m015_tripped.csv")
    data = np.array([[float(v) for v in r] for r in rows])
    grit80 = data[(data[:, 0] == 80) & (data[:, 1] < 17.5)]
    measured = grit80[np.argmax(grit80[:, 2])]
    alphas = np.arange(14.0, 20.01, 0.5)
    panel = panel_airfoil(_naca0012_sharp_edged())
    points = viscous_polar(panel, 6e6, alphas, ncrit=9.0, xtr=(0.05, 0.05), mach=0.15, post_stall=True)
    assert all(p.converged for p in points), [p.message for p in points]
    cl = np.array([p.cl for p in points])
    assert cl.max() == pytest.approx(measured[2], abs=0.08)
    assert alphas[np.argmax(cl)] == pytest.approx(measured[1], abs=1.5)
    alone = viscous_polar(panel, 6e6, alphas, ncrit=9.0, xtr=(0.05, 0.05), mach=0.15)
    assert alphas[np.argmax([p.cl for p in alone])] > measured[1] + 1.5


def test_post_stall_vortex_vanishes_as_separation_reaches_the_edge():
    """The vortex closes the dead-air region at the pressure of separation, so it is absent for
    attached flow and its strength and effect go to zero as separation reaches the trailing edge
    (the loads stay continuous through the onset of trailing-edge stall). Counter-clockwise (lift
    reducing) for upper-surface separation, clockwise for lower-surface separation at negative
    incidence."""
    panel = _panel("s809")
    alphas = [-10.0, 0.0, 4.0, 8.0, 9.0, 12.0, 14.0]
    plain = viscous_polar(panel, 1e6, alphas, ncrit=9.0)
    vortex = viscous_polar(panel, 1e6, alphas, ncrit=9.0, post_stall=True)
    for a, b in zip(plain, vortex, strict=True):
        assert a.converged and b.converged, (a.message, b.message)
        if 0.0 <= a.alpha_deg <= 8.0:  # attached at the edge
            assert b.vortex_strength == 0.0 and b.cl == pytest.approx(a.cl, abs=1e-6)
        elif a.alpha_deg == 9.0:  # separated over the last few per cent of the chord
            assert 0.0 < b.vortex_strength < 0.002
            assert abs(b.cl - a.cl) < 0.02
        elif a.alpha_deg > 9.0:
            assert b.vortex_strength > 0.02
            assert b.cl < a.cl - 0.1 and b.cd > a.cd
        else:
            assert b.vortex_strength < 0.0


def test_points_failing_on_the_base_panels_converge_on_panels_refined_around_separation():
    """FX 61-163 at Re 1.5e6, -9 to -13 deg: the base panelling converges only to -10 deg (a
    leading-edge bubble 1 % of chord long on the lower side, a few panels across, and a second
    separated region). The points beyond converge once the panels are redistributed around the
    neighbour's separated regions, with the same node count, as the seed restarts bubbles. The
    result must join its neighbours (|dcl| < 0.2 per degree; the polar's slope here is about 0.06
    to 0.17 per degree on 160 to 320 panels) and say how it was obtained."""
    points = viscous_polar(_panel("fx61163"), 1.5e6, [-9.0, -10.0, -11.0, -12.0, -13.0], ncrit=9.0)
    assert all(p.converged for p in points), [p.message for p in points]
    refined = [p for p in points if "refined" in p.message]
    assert refined and refined[0].alpha_deg == -11.0
    cl = np.array([p.cl for p in points])
    assert np.all(np.abs(np.diff(cl)) < 0.2)
    assert np.all(cl < 0)


def test_refinement_clusters_nodes_in_the_requested_interval():
    """repanel's `refine`: the spacing inside a contour interval shrinks by about REFINE_DENSITY
    (2.5) and the node count is unchanged."""
    from components.airfoil.panels import REFINE_DENSITY, repanel
    from components.geometry.airfoils import naca

    shape = naca("naca0012")
    base = repanel(shape.x, shape.y, 161)
    fine = repanel(shape.x, shape.y, 161, refine=[(0.70, 0.75)])
    assert len(fine) == len(base)

    def spacing(nodes, where):
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(nodes, axis=0), axis=1))]
        mid = 0.5 * (s[1:] + s[:-1]) / s[-1]
        return np.median(np.diff(s)[(mid > where[0]) & (mid < where[1])])

    ratio = spacing(base, (0.71, 0.74)) / spacing(fine, (0.71, 0.74))
    assert ratio == pytest.approx(REFINE_DENSITY, rel=0.25)


XFOIL_SURFACE = Path(__file__).resolve().parents[2] / "data" / "xfoil"


def _on_grid(x, values, grid):
    order = np.argsort(x)
    return np.interp(grid, x[order], values[order])


def test_surface_distributions_match_xfoil():
    """NACA 2412, Re 1e6, 4 deg, n_crit 9, 160 panels, against XFOIL 6.99's CPWR and DUMP of the same
    case (tests/data/xfoil/SOURCES.md; XFOIL: CL 0.7146, transition 0.398 upper). Measured here: Cp rms
    0.013 (upper) and 0.007 (lower) over x/c 0.05-0.95; delta* within 3.0 % of XFOIL's on the turbulent
    upper side (x/c 0.5-0.9) and 1.7 % on the laminar lower side (0.1-0.7); cf within 2.5 % on the
    upper side (0.5-0.9) and 1.8 % on the lower (0.1-0.6); upper transition 0.385 against 0.398. Near
    the transition points and the lower trailing edge (laminar, near separation) the two differ more.
    The inviscid Cp integrates to the inviscid cl, and the friction to the point's own cdf."""
    panel = panel_airfoil(section("naca2412"), 160)
    point = viscous_polar(panel, 1e6, [4.0], ncrit=9.0)[0]
    assert point.converged
    d = point.surface
    cp_xf = np.loadtxt(XFOIL_SURFACE / "naca2412_re1e6_a4_n9_cp.txt", comments="#")
    dump = np.loadtxt(XFOIL_SURFACE / "naca2412_re1e6_a4_n9_dump.txt", comments="#", usecols=range(8))[:len(cp_xf)]
    le = int(np.argmin(dump[:, 1]))
    sides = {"upper": (d.upper, slice(0, le + 1)), "lower": (d.lower, slice(le, len(cp_xf)))}
    grid = np.linspace(0.05, 0.95, 37)
    checks = {"upper": ((0.5, 0.9, 0.04), (0.5, 0.9, 0.04)), "lower": ((0.1, 0.7, 0.03), (0.1, 0.6, 0.02))}
    for name, (order, rows) in sides.items():
        x_xf = dump[rows, 1]
        cp = _on_grid(d.x[order], d.cp[order], grid) - _on_grid(x_xf, cp_xf[rows, 1], grid)
        assert np.sqrt(np.mean(cp**2)) < (0.02 if name == "upper" else 0.012), name
        (d0, d1, d_tol), (c0, c1, c_tol) = checks[name]
        for (lo, hi, tol), ours, theirs in (((d0, d1, d_tol), d.delta_star, dump[rows, 4]),
                                             ((c0, c1, c_tol), d.cf, dump[rows, 6])):
            g = np.linspace(lo, hi, 17)
            ratio = _on_grid(d.x[order], ours[order], g) / _on_grid(x_xf, theirs, g)
            assert np.max(np.abs(ratio - 1)) < tol, (name, lo, hi, np.round(ratio, 3))
    assert point.xtr_upper == pytest.approx(0.398, abs=0.02)
    # the inviscid Cp of the same angle integrates to the inviscid lift; the skin friction to cdf
    cl_inviscid = panel.forces_from_cp(d.cp_inviscid, np.radians(4.0))[0]
    assert cl_inviscid == pytest.approx(inviscid_polar(panel, [4.0])[0]["cl"], rel=1e-9)
    wind = np.array([np.cos(np.radians(4.0)), np.sin(np.radians(4.0))])
    cdf = 0.0
    for order in (d.upper, d.lower):
        xy = np.column_stack([d.x[order], d.y[order]])
        cdf += float(np.sum(0.5 * (d.cf[order][1:] + d.cf[order][:-1]) * (np.diff(xy, axis=0) @ wind)))
    assert cdf == pytest.approx(point.cdf, rel=1e-9)

