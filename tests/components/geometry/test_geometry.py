"""Geometry kernel: airfoils, planform properties, strip layout, meshes, members following hosts."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from components.geometry.airfoils import AirfoilError, load_airfoil, naca, read_coordinates, split_surfaces
from components.geometry.group import GeometryComp
from components.geometry.surface import (
    SurfaceGeometry, apply_design, follow_hosts, lifting_line_stations, planform_properties, point_on_surface,
    span_distribution, surface_mesh,
)
from mdao.config import load_aircraft
from mdao.config.loader import FT

from tests.conftest import CONFIGS


# ----------------------------------------------------------------------------- airfoils

def test_naca_four_digit_definition():
    """NACA 2412: max camber 2 % at 40 % chord, 12 % thick (Abbott & von Doenhoff, sec. 6.4)."""
    af = naca("naca2412", n_points=401)
    x = np.linspace(0.01, 0.99, 981)
    camber = af.camber_line(x)
    assert camber.max() == pytest.approx(0.02, abs=2e-4)
    assert x[np.argmax(camber)] == pytest.approx(0.40, abs=0.01)
    assert naca("naca0012", n_points=401).thickness == pytest.approx(0.12, rel=0.005)


def test_naca_five_digit_max_camber_position():
    """NACA 230xx: the mean line's maximum lies at 15 % chord (second digit x 5 %), 1.83 % high for the
    design cl 0.3 (Abbott & von Doenhoff, sec. 6.6 and Appendix II, 23012 mean line)."""
    af = naca("naca23012", n_points=801)
    x = np.linspace(0.01, 0.99, 981)
    camber = af.camber_line(x)
    assert x[np.argmax(camber)] == pytest.approx(0.15, abs=0.01)
    assert camber.max() == pytest.approx(0.0183, abs=4e-4)


@pytest.mark.parametrize("name", ["naca2412", "naca23015", "naca4415"])
def test_generated_naca_thickness_matches_published_coordinates(name, reference_dir):
    """Thickness distribution against the UIUC coordinate files in ../shared/reference/airfoils/coords
    (SOURCES.md there), within 0.001 c, once the closed-TE coefficient (-0.1036, ours) is turned back into
    the open-TE one (-0.1015, theirs): a thickness difference of 2 x 5 t x 0.0021 x^4.
    Camber is checked against the definitions above instead: the UIUC naca4415/naca23015 files carry
    less camber than the NACA equations (0.0326 against 0.0375 at x/c 0.3 for the 4415, whose
    definition m/p^2 (2 p x - x^2) Abbott & von Doenhoff tabulate as 11.25/-3.75 % there)."""
    published = read_coordinates(reference_dir / "airfoils" / "coords" / f"{name}.dat")
    generated = naca(name, n_points=401)
    x = np.linspace(0.1, 0.9, 60)  # nearer the LE, vertical thickness also depends on the files' camber

    def thickness(af):
        upper, lower = split_surfaces(af.x, af.y)
        return np.interp(x, *upper) - np.interp(x, *lower)

    t = int(name[-2:]) / 100
    open_te = thickness(generated) + 10 * t * 0.0021 * x**4
    assert np.max(np.abs(open_te - thickness(published))) < 1e-3


def test_naca_4415_camber_line_equation():
    """Mean line of the 4-digit series: y_c = m/p^2 (2 p x - x^2) ahead of p (Abbott & von Doenhoff, eq. 6.4)."""
    af = naca("naca4415", n_points=801)
    m, p = 0.04, 0.4
    for x in (0.1, 0.2, 0.3):
        assert af.camber_line(np.array([x]))[0] == pytest.approx(m / p**2 * (2 * p * x - x**2), abs=2e-4)


def test_lednicer_file_is_read(reference_dir):
    """naca0012.dat of the reference folder is in Lednicer format (SOURCES.md): symmetric, 12 % thick."""
    af = read_coordinates(reference_dir / "airfoils" / "coords" / "naca0012.dat")
    x = np.linspace(0.02, 0.98, 50)
    assert np.max(np.abs(af.camber_line(x))) < 1e-3
    assert af.thickness == pytest.approx(0.12, abs=2e-3)
    upper, lower = split_surfaces(af.x, af.y)
    assert np.all(np.diff(upper[0]) > 0) and np.all(np.diff(lower[0]) > 0)


def test_clockwise_file_is_stored_in_selig_order():
    """The GT TBW wing files run TE-lower-LE-upper: the reader flips them so the upper surface comes first."""
    af = read_coordinates(CONFIGS / "airfoils" / "gt_tbw" / "wing_section_0.dat")
    i_le = int(np.argmin(af.x))
    assert np.mean(af.y[:i_le]) > np.mean(af.y[i_le:])
    assert af.thickness == pytest.approx(0.1192, abs=0.002)  # t/c 0.1192 [S1 tbw.vsp3]


@pytest.mark.parametrize("bad", ["naca12", "naca26012", "nacaXYZ1"])
def test_bad_naca_designations(bad):
    with pytest.raises(AirfoilError):
        load_airfoil(bad)


# ----------------------------------------------------------------------------- planform

def trapezoid(c_root=2.0, taper=0.5, semispan=5.0, sweep_le=30.0, sections=2, symmetric=True, **kw):
    y = np.linspace(0.0, semispan, sections)
    chord = c_root * (1 + (taper - 1) * y / semispan)
    le = np.column_stack([y * np.tan(np.radians(sweep_le)), y, np.zeros_like(y)])
    return SurfaceGeometry(name="w", role="wing", symmetric=symmetric, le=le, chord=chord,
                           twist=np.zeros_like(y), **kw)


def test_trapezoid_planform_is_exact():
    """Closed forms for a straight-tapered wing: S = b c_r (1 + l)/2, MAC = 2/3 c_r (1 + l + l^2)/(1 + l),
    y_MAC = b/6 (1 + 2 l)/(1 + l) (e.g. Raymer, Aircraft Design, fig. 7.5)."""
    w = trapezoid(sections=4)  # extra sections on a straight taper change nothing
    p = planform_properties(w.le, w.chord, True)
    lam, b, cr = 0.5, 10.0, 2.0
    assert p.area == pytest.approx(b * cr * (1 + lam) / 2, rel=1e-12)
    assert p.mac == pytest.approx(2 / 3 * cr * (1 + lam + lam**2) / (1 + lam), rel=1e-12)
    y_mac = b / 6 * (1 + 2 * lam) / (1 + lam)
    assert p.mac_le[1] == pytest.approx(y_mac, rel=1e-12)
    assert p.mac_le[0] == pytest.approx(y_mac * np.tan(np.radians(30.0)), rel=1e-12)
    assert p.aspect_ratio == pytest.approx(b**2 / p.area, rel=1e-12)
    assert np.allclose(p.sweep_le, 30.0)


def test_cosine_layout_puts_breaks_on_strip_edges_and_points_at_cosine_midpoints():
    le = np.array([[0, 0, 0], [0, 2.0, 0], [0, 5.0, 0]], dtype=float)
    dist = span_distribution(le, 12, "cosine")
    assert len(dist.node_t) == 13 and len(dist.cp_t) == 12
    assert np.any(np.isclose(dist.node_t, 0.4))  # the break at y = 2 of 5
    assert np.all(np.diff(dist.node_t) > 0)
    theta = np.arccos(1 - 2 * dist.node_t)
    expected_cp = 0.5 * (1 - np.cos(0.5 * (theta[1:] + theta[:-1])))
    assert dist.cp_t == pytest.approx(expected_cp, abs=1e-14)
    assert np.all((dist.cp_t > dist.node_t[:-1]) & (dist.cp_t < dist.node_t[1:]))


def test_mesh_is_mirrored_and_covers_the_planform():
    w = trapezoid(chordwise=4, spanwise=10)
    mesh = surface_mesh(w)
    pts = mesh.points
    assert pts.shape == (5, 21, 3)
    assert pts[:, ::-1, 1] == pytest.approx(-pts[:, :, 1])
    # Panel areas of the (planar) mesh add up to the planform area.
    a, b, c, d = pts[:-1, :-1], pts[:-1, 1:], pts[1:, 1:], pts[1:, :-1]
    area = 0.5 * np.linalg.norm(np.cross(c - a, b - d), axis=-1).sum()
    assert area == pytest.approx(planform_properties(w.le, w.chord, True).area, rel=1e-12)


def test_control_gains_follow_sign_dup():
    from components.geometry.surface import ControlSpec

    w = trapezoid(chordwise=4, spanwise=10, controls=(ControlSpec("ail", 0.5, 1.0, 0.75, 1.0, -1),))
    mesh = surface_mesh(w)
    gains = mesh.control_gain[0]
    assert gains.shape == (4, 20)
    assert np.all(gains[:3] == 0)  # panels ahead of the 0.75 hinge
    right, left = gains[3, 10:], gains[3, :10]
    assert set(right[right != 0]) == {1.0} and set(left[left != 0]) == {-1.0}
    assert np.array_equal(right != 0, (left != 0)[::-1])


def test_lifting_line_stations_are_on_the_quarter_chord():
    w = trapezoid(spanwise=8, sweep_le=0.0)
    st = lifting_line_stations(w)
    assert st.quarter_chord.shape == (16, 3)
    assert st.quarter_chord[:, 0] == pytest.approx(0.25 * st.chord)
    assert st.width.sum() == pytest.approx(10.0)


def test_design_span_scales_and_keeps_sweep():
    w = trapezoid()
    w2 = apply_design(w, span=12.0)
    p2 = planform_properties(w2.le, w2.chord, True)
    assert p2.span == pytest.approx(12.0)
    assert np.allclose(p2.sweep_le, 30.0)
    w3 = apply_design(w, delta_sweep=10.0)
    assert w3.le[-1, 0] == pytest.approx(5.0 * (np.tan(np.radians(30.0)) + np.tan(np.radians(10.0))))


def test_strut_follows_the_wing_when_span_and_station_change():
    ac = load_aircraft(CONFIGS / "tbw")
    wing, strut = ac.surfaces["wing"], ac.surfaces["strut"]
    longer = apply_design(wing, span=189.62 * FT)
    moved = follow_hosts(strut, strut, {"wing": longer})
    spec = strut.attach[0]
    assert moved.le[-1] == pytest.approx(point_on_surface(longer.le, longer.chord, spec.eta, spec.xc), abs=1e-12)
    assert moved.le[0] == pytest.approx(strut.le[0])  # the root stays on the gear pod
    outboard = follow_hosts(strut, strut, {"wing": wing}, etas=[0.8])
    assert outboard.le[-1] == pytest.approx(point_on_surface(wing.le, wing.chord, 0.8, spec.xc), abs=1e-12)


def test_geometry_component_partials_and_following():
    """Complex-step partials of the geometry component against central finite differences."""
    ac = load_aircraft(CONFIGS / "tbw")
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("geometry", GeometryComp(surfaces=ac.surfaces), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("wing:delta_sweep", 2.0)
    prob.set_val("strut:attach_eta", 0.74)  # within the wing segment 0.705-0.956 (GT aileron sections)
    prob.run_model()
    data = prob.check_partials(out_stream=None, form="central", step=1e-6)
    assert_check_partials(data, atol=1e-6, rtol=1e-6)
    prob.set_val("wing:span", 189.62, units="ft")
    prob.run_model()
    assert prob.get_val("wing:area", units="ft**2")[0] == pytest.approx(1776.125, rel=5e-4)
    strut_tip = prob.get_val("strut:sections_le", units="m")[-1]
    wing_le = prob.get_val("wing:sections_le", units="m")
    chords = prob.get_val("wing:chord", units="m")
    assert strut_tip == pytest.approx(point_on_surface(wing_le, chords, 0.74, 0.23), abs=1e-9)
    # The wing keeps a strip edge exactly where the strut now meets it (the VLM junction rule).
    mesh = prob.get_val("wing:mesh", units="m")
    le_nodes = mesh[0]
    assert np.min(np.linalg.norm(le_nodes - point_on_surface(wing_le, chords, 0.74, 0.0), axis=1)) < 1e-9
    prob.set_val("strut:attach_eta", 0.65)  # across the section break at 0.705
    with pytest.raises(Exception, match="moved past a section break"):
        prob.run_model()
