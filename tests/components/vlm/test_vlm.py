"""Vortex-lattice checks against analytic results, published values and its own symmetries."""
import dataclasses

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from components.geometry.aircraft import aircraft_meshes
from components.geometry.surface import SurfaceGeometry, surface_mesh
from components.vlm import Condition, LatticeError, Reference, VLMError, VLMSystem, build_lattice
from mdao.config import load_aircraft
from mdao.dsm import build_group
from mdao.studies.analyze import reference_of, vlm_system

from tests.conftest import CONFIGS, ROOT


def wing(le, chord, nc, ns, spacing="cosine", twist=None):
    le = np.asarray(le, dtype=float)
    return SurfaceGeometry("w", "wing", True, le, np.asarray(chord, dtype=float),
                           np.zeros(len(le)) if twist is None else np.asarray(twist, float), (), nc, ns, spacing)


def rectangular(aspect_ratio=6.0, nc=4, ns=12):
    return wing([[0, 0, 0], [0, aspect_ratio / 2, 0]], [1.0, 1.0], nc, ns)


def lift_slope(surface, mach=0.0, compressibility="none", area=None, span=None):
    lat = build_lattice([surface_mesh(surface)])
    area = area or float(np.sum(lat.area))
    system = VLMSystem(lat, Reference(area, 1.0, span or 1.0, np.zeros(3)), mach, compressibility)
    up, down = system.solve(Condition(alpha=0.5)), system.solve(Condition(alpha=-0.5))
    return (up.coefficients["CL"] - down.coefficients["CL"]) / np.radians(1.0), system


def elliptic_wing(aspect_ratio=8.0, nc=6, ns=40, n_sections=60):
    """Elliptic chord c0 sqrt(1 - (2y/b)^2), straight quarter-chord line, c0 = 1."""
    b = aspect_ratio * np.pi / 4
    theta = np.linspace(0.0, np.pi / 2, n_sections)
    y = b / 2 * np.sin(theta)
    y[-1] = b / 2 * 0.9995
    c = np.sqrt(1 - (2 * y / b) ** 2)
    return wing(np.column_stack([-0.25 * c, y, 0 * y]), c, nc, ns), np.pi * b / 4, b


def test_elliptic_wing_induced_drag_and_uniform_downwash():
    """Prandtl: an elliptic planform has elliptic loading, uniform downwash and CDi = CL^2/(pi AR)
    (Anderson, Fundamentals of Aerodynamics, sec. 5.3.1). Tolerance 1 % (issue 3)."""
    surface, area, span = elliptic_wing()
    lat = build_lattice([surface_mesh(surface)])
    system = VLMSystem(lat, Reference(area, 1.0, span, np.zeros(3)), 0.0, "none")
    result = system.solve(Condition(alpha=4.0))
    CL, CDi = result.coefficients["CL"], result.coefficients["CDi"]
    assert CDi == pytest.approx(CL**2 / (np.pi * 8.0), rel=0.01)
    weights, *_ = system.combination(Condition(alpha=4.0))
    wash = (system.trefftz_unit @ weights) / (lat.b[:, 1] - lat.a[:, 1])  # normal wash per unit width
    inner = np.abs(lat.mid[:, 1]) < 0.9 * span / 2
    # Lifting-surface theory unloads the tips of an elliptic planform slightly (measured here: the
    # loading is 5 % below elliptic at 0.9 b/2 on every mesh), so "nearly uniform" means within 5 %.
    assert np.std(wash[inner]) / abs(np.mean(wash[inner])) < 0.05


def test_mesh_convergence_on_a_rectangular_wing():
    """AR 6 flat rectangular wing: CL at ~100 panels within 0.3 % of CL at 6400 panels (issue 3)."""
    coarse, _ = lift_slope(rectangular(nc=4, ns=12))  # 96 panels
    fine, _ = lift_slope(rectangular(nc=32, ns=100))  # 6400 panels
    assert coarse == pytest.approx(fine, rel=0.003)


def test_rectangular_wing_lift_slope_matches_avl():
    """AR 6 rectangular wing: AVL gives CL_alpha = 4.18 /rad on this machine (issue 6 text); a
    lifting-surface method should agree within 1.5 % (the lifting line gives 4.52)."""
    value, _ = lift_slope(rectangular(nc=8, ns=25))
    assert value == pytest.approx(4.18, rel=0.015)


def test_prandtl_glauert_equals_stretched_incompressible_wing():
    """Goethert's rule: at Mach M the lift equals that of the wing stretched by 1/beta in x in
    incompressible flow at the same alpha and q (Drela, Flight Vehicle Aerodynamics, sec. 8.3)."""
    mach = 0.6
    beta = np.sqrt(1 - mach**2)
    base = wing([[0, 0, 0], [0.8, 3.0, 0]], [1.2, 0.5], 6, 16)  # swept, tapered
    stretched = dataclasses.replace(base, le=base.le / np.array([beta, 1, 1]), chord=base.chord / beta)
    area = float(np.sum(build_lattice([surface_mesh(base)]).area))
    compressible, _ = lift_slope(base, mach, "pg", area=area)
    incompressible_stretched, _ = lift_slope(stretched, 0.0, "none", area=area)
    assert compressible == pytest.approx(incompressible_stretched, rel=1e-3)
    incompressible, _ = lift_slope(base, 0.0, "none", area=area)
    assert compressible > incompressible  # and the correction goes the right way


@pytest.fixture(scope="module")
def tbw_system():
    return vlm_system(load_aircraft(CONFIGS / "tbw"), 0.7, "pg")


def test_zero_sideslip_gives_no_lateral_loads(tbw_system):
    result = tbw_system.solve(Condition(alpha=2.5))
    for name in ("CY", "Cl", "Cn"):
        assert abs(result.coefficients[name]) < 1e-12


def test_mirrored_input_gives_mirrored_loads(tbw_system):
    plus = tbw_system.solve(Condition(alpha=2.5, beta=3.0, p_hat=0.02, r_hat=0.01)).coefficients
    minus = tbw_system.solve(Condition(alpha=2.5, beta=-3.0, p_hat=-0.02, r_hat=-0.01)).coefficients
    for name in ("CL", "CDi", "Cm"):
        assert plus[name] == pytest.approx(minus[name], rel=1e-9, abs=1e-12)
    for name in ("CY", "Cl", "Cn"):
        assert plus[name] == pytest.approx(-minus[name], rel=1e-9, abs=1e-12)
        assert abs(plus[name]) > 1e-4
    right = tbw_system.solve(Condition(alpha=2.5, deflections={"aileron": 5.0})).coefficients
    left = tbw_system.solve(Condition(alpha=2.5, deflections={"aileron": -5.0})).coefficients
    assert right["Cl"] == pytest.approx(-left["Cl"], rel=1e-9)
    assert right["Cl"] < 0  # right trailing edge down lifts the right wing: roll to the left


def _lift_slopes(system, alpha=2.5):
    """dCL/dalpha per rad of the whole aircraft and of each surface (exact: complex step)."""
    from components.stability.derivatives import H

    y = system.output_vector(Condition(alpha=alpha + 1j * H)).imag / H * 180 / np.pi
    shares = {name[3:]: y[k] for k, name in enumerate(system.output_names) if name.startswith("CL_")}
    return y[0], shares


def test_struts_and_jury_are_lifting_surfaces(tbw_system):
    """The strut carries a real share of the lift slope (about a tenth of it on the TBW-I), and the
    surfaces' shares add up to the total."""
    total, shares = _lift_slopes(tbw_system)
    assert 0.05 * total < shares["strut"] < 0.2 * total
    assert sum(shares.values()) == pytest.approx(total, rel=1e-12)
    result = tbw_system.solve(Condition(alpha=2.5))
    assert sum(result.surface_CL.values()) == pytest.approx(result.coefficients["CL"], rel=1e-12)


def test_tbw_junction_mesh_convergence():
    """Issue 15's mesh study: the TBW-I at alpha 2.5 deg, Mach 0.7 (Prandtl-Glauert), on its own mesh
    and with every surface's and plate's panels doubled spanwise and chordwise (1324 -> 5232 panels).
    CL_alpha moves by at most 0.5 % and every surface's share of it by at most 2 % of the total.
    Measured: 8.5179 -> 8.5173 /rad; strut 0.988 -> 0.910, wing 6.551 -> 6.582 (before the own core
    was capped at 1 % of the bound segment: 8.5282 -> 8.5286; x3 8.507, x4 8.538). Before
    the junction rule (biot_savart: the wider core seen from another surface, strips clustered at
    junctions) the same study gave 8.807 -> 8.350 -> 8.680, the strut's share 1.03 -> 0.49 -> 0.90."""
    ac = load_aircraft(CONFIGS / "tbw")
    base_total, base = _lift_slopes(vlm_system(ac, 0.7, "pg"))
    fine_total, fine = _lift_slopes(vlm_system(ac, 0.7, "pg", refinement=2))
    assert fine_total == pytest.approx(base_total, rel=0.005)
    for name in base:
        assert abs(fine[name] - base[name]) <= 0.02 * base_total, name


def test_tbw_lift_curve_slope_breakdown():
    """TBW-I, alpha 2.5 deg, Mach 0.7, per radian on 1588.79 ft^2, mesh-converged (see the mesh study).
    Issue 3 quotes an AVL-class solver (OptVL, Prandtl-Glauert) on a TBW-I derived from the seed and the
    Georgia Tech layout: about 8.2-8.5 without body lift; tails add about 0.7 (same GT tails here). Here:
    wing 7.13, + strut 0.56 (the seed's 448 ft^2 strut; OptVL's 0.3 is on the GT strut of 276 ft^2),
    + jury -0.16 (it converges to about -0.1 with the mesh: -0.16, -0.10, -0.11 at x1, x2, x3; it
    unloads the strut), + tails 0.71, + fuselage and pod plates 0.28: 8.53. FUN3D gives 9.8225."""
    ac = load_aircraft(CONFIGS / "tbw")

    def cla(surfaces, bodies):
        return _lift_slopes(vlm_system(ac, 0.7, "pg", bodies=bodies, surfaces=surfaces))[0]

    wing_only = cla(["wing"], "none")
    with_strut = cla(["wing", "strut"], "none")
    with_jury = cla(["wing", "strut", "jury"], "none")
    with_tails = cla(["wing", "strut", "jury", "htail", "vtail"], "none")
    with_bodies = cla(None, "plates")
    assert 0.2 < with_strut - wing_only < 0.8
    assert -0.25 < with_jury - with_strut < 0.0
    assert with_tails - with_jury == pytest.approx(0.7, abs=0.15)
    assert 8.2 <= with_tails <= 8.5
    assert 0.2 < with_bodies - with_tails < 0.8


def test_tbw_section_lift_slope_and_compressibility_rules():
    """TBW-I CL_alpha at 2.5 deg, Mach 0.7, on the converged lattice (issue 15's comparison):
    - thickness factor (components.airfoil.lift_slope: wing sections 1.19, strut and jury 1.29, tails
      1.16-1.18 at M cos sweep): 9.471 /rad, 1.112 x the thin lattice's 8.518; FUN3D 9.8225 (-3.6 %;
      issue 15 hoped for 2.5 % with the old, mesh-dependent junction, which added about 0.3);
    - vspaero (VSPAERO 6's VLM-mode rule): 9.264, against the thesis's VSPAERO 9.742 (-4.9 %), and at
      Mach 0.8 11.14 against the thesis's 12.16 (Table 4.4, slope of CL at 2-3 deg). Linear in alpha
      as the thesis's is: the two half-degree CL steps over 2-3 deg differ by 0.14 %.
    The bands hold the measured values to 1 % and the references to 5 % / 6 % / 10 %."""
    ac = load_aircraft(CONFIGS / "tbw")
    thin = _lift_slopes(vlm_system(ac, 0.7, "pg"))[0]
    thick = _lift_slopes(vlm_system(ac, 0.7, "pg", section_lift_slope="thickness"))[0]
    vsp7 = _lift_slopes(vlm_system(ac, 0.7, "vspaero"))[0]
    vsp8 = _lift_slopes(vlm_system(ac, 0.8, "vspaero"))[0]
    assert thick == pytest.approx(9.471, rel=0.01) and thick / thin == pytest.approx(1.112, rel=0.01)
    assert thick == pytest.approx(9.8225, rel=0.05)
    assert vsp7 == pytest.approx(9.264, rel=0.01) and vsp7 == pytest.approx(9.742, rel=0.06)
    assert vsp8 == pytest.approx(11.14, rel=0.01) and vsp8 == pytest.approx(12.16, rel=0.10)
    system = vlm_system(ac, 0.7, "vspaero")
    lift = [system.solve(Condition(alpha=a)).coefficients["CL"] for a in (2.0, 2.5, 3.0)]
    assert (lift[2] - lift[1]) == pytest.approx(lift[1] - lift[0], rel=5e-3)


def test_straight_wing_compressibility_agrees_between_lattice_and_lifting_line(tmp_path, monkeypatch):
    """Issue 15: a straight AR 22.5 NACA 0012 wing at Mach 0.7 (sea level, Re 1.6e7). The lifting line on
    the viscous panel code's section polars (Karman-Tsien in 2D; its induction is incompressible, which
    for a straight wing is Goethert's rule to lifting-line order, so nothing is counted twice) and the
    VLM with the same section slopes (fidelity.aero.section_lift_slope viscous) agree within 3 % with
    Weissinger control points: measured 8.152 against 8.044 (1.3 %); classical quarter-chord points
    give 8.371 (4.0 %). The thin lattice gives 7.380: the thickness effect is what it lacks."""
    from mdao.studies.analyze import analyze

    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path / "cache"))
    text = """name: ar22
units: {length: m, mass: kg}
reference: {area: 22.5, chord: 1.0, span: 22.5, cg: [0.25, 0.0, 0.0]}
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:
      - {le: [0.0, 0.0, 0.0], chord: 1.0, twist: 0.0, airfoil: naca0012}
      - {le: [0.0, 11.25, 0.0], chord: 1.0, twist: 0.0, airfoil: naca0012}
    panels: {chordwise: 6, spanwise: 40, spacing: cosine}
flight: {mach: 0.7, altitude: 0.0, alpha: 2.0}
fidelity:
  aero: {method: lifting_line, control_point: three_quarter}
  airfoil: {method: viscous_panel}
"""
    (tmp_path / "ar22.yaml").write_text(text)
    ac = load_aircraft(tmp_path / "ar22.yaml")
    up, down = (analyze(ac, alpha=a).result.coefficients["CL"] for a in (2.5, 1.5))
    line = (up - down) / np.radians(1.0)
    lattice = _lift_slopes(vlm_system(ac, 0.7, "pg", section_lift_slope="viscous"), alpha=2.0)[0]
    assert line == pytest.approx(lattice, rel=0.03)
    assert _lift_slopes(vlm_system(ac, 0.7, "pg"), alpha=2.0)[0] < 0.95 * lattice


def test_trailing_leg_forces_give_avl_dihedral_effect():
    """AVL's default trailing-leg forces (LTRFORCE): on a flat rectangular AR 6 wing at 5 deg (chord 1,
    8 x 20 panels per half, moments about c/4), AVL gives Cl_beta -0.046 with them and 0 without
    (issue 15). Here -0.0464 and exactly 0; the lift slope is unchanged."""
    from components.stability import stability_derivatives

    wing = SurfaceGeometry("wing", "wing", True, np.array([[0.0, 0.0, 0.0], [0.0, 3.0, 0.0]]), np.ones(2),
                           np.zeros(2), (), 8, 20, "cosine")
    lat = build_lattice([surface_mesh(wing)])
    ref = Reference(6.0, 1.0, 6.0, np.array([0.25, 0.0, 0.0]))
    results = {legs: stability_derivatives(lambda m, legs=legs: VLMSystem(lat, ref, 0.0, "none", trailing_legs=legs),
                                           Condition(alpha=5.0), 0.0).derivatives for legs in (True, False)}
    assert results[True][("Cl", "beta")] == pytest.approx(-0.046, rel=0.02)
    assert results[False][("Cl", "beta")] == 0.0
    assert results[True][("CL", "alpha")] == pytest.approx(results[False][("CL", "alpha")], rel=1e-12)


def test_bad_inputs_are_refused(tbw_system):
    with pytest.raises(VLMError, match="subsonic"):
        VLMSystem(tbw_system.lattice, tbw_system.reference, 1.0, "pg")
    with pytest.raises(VLMError, match="unknown control"):
        tbw_system.solve(Condition(deflections={"flaperon": 1.0}))
    flat = rectangular()
    collapsed = surface_mesh(flat)
    collapsed.points[:, -1] = collapsed.points[:, -2]  # a strip of zero width
    with pytest.raises(LatticeError, match="zero-area"):
        build_lattice([collapsed])
    with pytest.raises(LatticeError, match="coincident"):
        build_lattice([surface_mesh(flat), surface_mesh(dataclasses.replace(flat, name="copy"))])
    nan_mesh = surface_mesh(flat)
    nan_mesh.points[0, 0, 0] = np.nan
    with pytest.raises(LatticeError, match="non-finite"):
        build_lattice([nan_mesh])


def test_component_partials_and_totals():
    """Adjoint partials of the VLM component (mesh, incidence, flight condition, controls) and total
    derivatives through the geometry, against central finite differences."""
    ac = load_aircraft(ROOT / "tests" / "data" / "minimal_valid.yaml")
    prob = om.Problem(build_group(ac), reports=False)
    for dv in ("wing:span", "wing:twist", "wing:chord", "strut:attach_eta", "flight:alpha"):
        prob.model.add_design_var(dv)
    prob.model.add_objective("aero:CDi")
    prob.model.add_constraint("aero:CL", equals=0.3)
    prob.model.add_constraint("aero:Cm", upper=0.0)
    prob.model.add_constraint("aero:Cl", upper=0.0)
    prob.setup()
    prob.set_val("flight:alpha", 3.0)
    prob.set_val("flight:beta", 2.0)
    prob.set_val("flight:p_hat", 0.01)
    prob.set_val("control:aileron", 2.0)
    prob.run_model()
    data = prob.check_partials(out_stream=None, form="central", step=1e-6, includes=["aero"])
    # The Mach partials are declared as finite differences: nothing analytic to check there.
    data = {comp: {k: v for k, v in pairs.items() if k[1] != "flight:mach"} for comp, pairs in data.items()}
    assert_check_partials(data, atol=1e-6, rtol=1e-5)
    totals = prob.check_totals(out_stream=None, form="central", step=1e-6)
    for key, entry in totals.items():
        fd, analytic = entry["J_fd"], entry["J_rev"]
        assert np.max(np.abs(analytic - fd)) <= 1e-5 * max(1.0, np.max(np.abs(fd))), key


def test_mirror_half_systems_equal_the_full_system():
    """The symmetric/antisymmetric half systems (with in-plane fin and body-plate panels) give the full
    system's solutions of A x = r and A^T x = r, and the same outputs, to round-off."""
    ac = load_aircraft(CONFIGS / "tbw")
    lattice = build_lattice(aircraft_meshes(ac.surfaces, ac.si.bodies, "plates"))
    half = VLMSystem(lattice, reference_of(ac), 0.7, "pg", use_symmetry=True)
    full = VLMSystem(lattice, reference_of(ac), 0.7, "pg", use_symmetry=False)
    assert half.mirror is not None and len(half.mirror.plane) > 0
    rhs = np.random.default_rng(0).random((lattice.n_panels, 4))
    for trans in (0, 1):
        assert np.allclose(half.solve_linear(rhs, trans), full.solve_linear(rhs, trans), rtol=0, atol=1e-11)
    cond = Condition(alpha=2.5, beta=4.0, p_hat=0.02, r_hat=-0.01, deflections={"aileron": 3.0, "rudder": 2.0})
    assert np.allclose(half.output_vector(cond), full.output_vector(cond), rtol=0, atol=1e-13)


def test_asymmetric_geometry_uses_the_full_system():
    flat = surface_mesh(rectangular())
    flat.points[:, -1, 2] += 0.1  # bend one tip up
    system = VLMSystem(build_lattice([flat]), Reference(6.0, 1.0, 6.0, np.zeros(3)), 0.0, "none")
    assert system.mirror is None


def test_component_stability_share_and_ratio_outputs():
    """The stability stage in the group (stab:CLa, Cma, CYb, Clb, Cnb, Xnp, static_margin; partials:
    central differences in alpha and beta of exact sensitivities), per-surface CL shares and the drag
    stage's L/D: partials against central differences, and every derivative equal to the `mdao
    stability` kernel's (the same interface, to 1e-9)."""
    ac = load_aircraft(ROOT / "tests" / "data" / "minimal_valid.yaml")
    prob = om.Problem(build_group(ac, {"stability": "derivatives"}), reports=False)
    prob.setup()
    prob.set_val("flight:alpha", 3.0)
    prob.set_val("flight:beta", 2.0)
    prob.run_model()
    shares = sum(prob.get_val(f"aero:CL_{s}")[0] for s in ("wing", "strut", "fuselage:h", "fuselage:v"))
    assert shares == pytest.approx(prob.get_val("aero:CL")[0], rel=1e-12)
    assert prob.get_val("aero:L_over_D")[0] == pytest.approx(prob.get_val("aero:CL")[0] / prob.get_val("aero:CD")[0])
    from components.stability import stability_derivatives

    stage = stability_derivatives(lambda m: vlm_system(ac, m, "pg"), Condition(alpha=3.0, beta=2.0), 0.1,
                                  ac.si.mass.cg[0])
    assert prob.get_val("stab:Xnp")[0] == pytest.approx(stage.x_np, rel=1e-9)
    for name, key in (("CLa", ("CL", "alpha")), ("Cma", ("Cm", "alpha")), ("CYb", ("CY", "beta")),
                      ("Clb", ("Cl", "beta")), ("Cnb", ("Cn", "beta"))):
        assert prob.get_val(f"stab:{name}")[0] == pytest.approx(stage.derivatives[key], rel=1e-9, abs=1e-12)
    data = prob.check_partials(out_stream=None, form="central", step=1e-6, includes=["aero", "stability", "drag"])
    data = {comp: {k: v for k, v in pairs.items() if k[1] != "flight:mach"} for comp, pairs in data.items()}
    assert_check_partials(data, atol=1e-5, rtol=1e-4)


def test_karman_tsien_against_prandtl_glauert():
    """The Karman-Tsien rule tends to Prandtl-Glauert as the loading vanishes (von Karman 1941: its
    first-order term is Cp0/beta), and on the TBW-I at Mach 0.7, alpha 2.5 deg, applied to each face's
    share of dCp, it raises CL_alpha by a few per cent (issue 3: "about 2.5 %"; measured here +1.5 %)."""
    lat = build_lattice([surface_mesh(rectangular(nc=8, ns=25))])
    flat_pg, flat_kt = (VLMSystem(lat, Reference(6.0, 1.0, 6.0, np.zeros(3)), 0.7, m) for m in ("pg", "kt"))
    tiny = Condition(alpha=0.01)  # flat plate, vanishing loading
    assert flat_kt.solve(tiny).coefficients["CL"] == pytest.approx(flat_pg.solve(tiny).coefficients["CL"], rel=1e-4)
    ac = load_aircraft(CONFIGS / "tbw")
    pg, kt = vlm_system(ac, 0.7, "pg"), vlm_system(ac, 0.7, "kt")

    def slope(system):
        up = system.solve(Condition(alpha=2.55)).coefficients["CL"]
        down = system.solve(Condition(alpha=2.45)).coefficients["CL"]
        return (up - down) / np.radians(0.1)

    assert 1.005 < slope(kt) / slope(pg) < 1.04


def test_strip_profile_drag_of_a_constant_section_drag():
    """Strip profile drag (components.vlm.profile, fidelity.drag.profile section_polars) on a rectangular
    wing whose sections have a constant cd 0.01: CDp = cd S_wing / S_ref exactly at any alpha, and strip
    theory's yaw damping of that drag, the onset speed falling as (1 - r y / V) across the span:
    dCn/d(r b/2V) = -cd / 3 (within 0.5 %, the discrete strips)."""
    from components.lifting_line import LinearPolar
    from components.stability import stability_derivatives
    from components.vlm.model import VLMModel
    from components.vlm.profile import StripProfile

    wing = SurfaceGeometry("wing", "wing", True, np.array([[0.0, 0.0, 0.0], [0.0, 4.0, 0.0]]), np.ones(2), np.zeros(2),
                           (), 4, 20, "cosine")
    lat = build_lattice([surface_mesh(wing)])
    ref = Reference(8.0, 1.0, 8.0, np.array([0.25, 0.0, 0.0]))
    system = VLMSystem(lat, ref, 0.0, "none")
    polar = LinearPolar(cd=0.01)
    strips = len(lat.strip_chord)
    viscous = VLMModel(system, StripProfile(lat, ref, [(polar, polar, 0.0)] * strips, np.full(strips, 1e6), ["wing"]))
    for alpha in (0.0, 4.0):
        assert viscous.coefficients(Condition(alpha=alpha))["CDp"] == pytest.approx(0.01, rel=1e-12)
    with_drag = stability_derivatives(lambda m: viscous, Condition(alpha=4.0), 0.0).as_dict()["Cnr"]
    inviscid = stability_derivatives(lambda m: VLMModel(system), Condition(alpha=4.0), 0.0).as_dict()["Cnr"]
    assert with_drag - inviscid == pytest.approx(-0.01 / 3, rel=0.005)
