"""OpenVSP .vsp3 import: the Georgia Tech TBW and B737 models (../shared/reference/aircraft/data/
sarojini2022_gt_asdl, SOURCES there), checked against the totals OpenVSP stored in the file and against
the .avl OpenVSP exported from the same model."""
import numpy as np
import pytest

from components.geometry.airfoils import Airfoil, naca, split_surfaces
from components.geometry.surface import planform_properties
from mdao.cli import main
from mdao.config import ConfigError, load_aircraft
from mdao.io.avl_geometry import avl_to_config, read_avl, write_import
from mdao.io.vsp3 import Vsp3FormatError, cst_coordinates, read_vsp3, stated_wing, vsp3_to_config
from mdao.studies.analyze import analyze
from tests.conftest import CONFIGS, reference

GT = ("aircraft", "data", "sarojini2022_gt_asdl")
FT = 0.3048


def _wing(ac, name="Wing"):
    s = ac.surfaces[name]
    p = planform_properties(s.le, s.chord, s.symmetric)
    return p.span / FT, p.area / FT**2


def test_georgia_tech_tbw_planform_matches_openvsp_and_avl(tmp_path):
    """Imported wing span and area within 0.1 % of OpenVSP's own TotalSpan and TotalArea in the file, and of
    the .avl export of the same model; every component is read, members attach to what they meet."""
    path = reference(*GT, "TBW", "OpenVSP", "tbw.vsp3")
    root = read_vsp3(path)
    converted = vsp3_to_config(root)
    assert "\nname: tbw\n" in converted.text and "\nname: gt_x\n" in vsp3_to_config(root, name="gt_x").text
    ac = load_aircraft(write_import(converted, tmp_path / "vsp"))
    span, area = _wing(ac)
    stated = stated_wing(root, "Wing")
    assert span == pytest.approx(stated["TotalSpan"], rel=1e-3)
    assert area == pytest.approx(stated["TotalArea"], rel=1e-3)
    avl = load_aircraft(write_import(avl_to_config(read_avl(reference(*GT, "TBW", "AVL", "Tbw.avl")), "in"),
                                     tmp_path / "avl"))
    avl_span, avl_area = _wing(avl)
    assert span == pytest.approx(avl_span, rel=1e-3) and area == pytest.approx(avl_area, rel=1e-3)
    names = {s.name: s for s in ac.config.surfaces}
    assert names["Vtail"].role == "vtail" and not names["Vtail"].symmetric  # X_Rotation 90: a fin
    assert ac.surfaces["Vtail"].le[-1, 2] > ac.surfaces["Vtail"].le[0, 2]
    assert {(a.end, a.surface) for a in names["Strut"].attach} == {("root", "Gear_Pod"), ("tip", "Wing")}
    assert {(a.end, a.surface) for a in names["Jury"].attach} == {("root", "Strut"), ("tip", "Wing")}
    body = ac.config.bodies[0]
    assert body.length == pytest.approx(124.75) and body.nose_length == pytest.approx(0.17 * 124.75, rel=1e-6)
    assert body.max_diameter == pytest.approx(np.sqrt(13.875 * 12.3917), rel=1e-4)  # equal-area circle
    assert analyze(ac, alpha=2.5, mach=0.7).result.coefficients["CL"] > 0


def test_per_surface_planforms_against_the_avl_and_configs_tbw(tmp_path):
    """Span, area and aspect ratio per surface: every wing component as imported (before member ends are
    placed on their hosts) equals the TotalSpan and TotalArea OpenVSP stored for it, to 1e-6; the .vsp3
    import against the .avl import of the same GT model within 0.1 % (the jury 0.2 %; the strut not: the
    .vsp3's strut narrows to 1.81 ft at the jury station where the .avl's keeps 3.93 ft, as the data's
    README notes); and against configs/tbw, whose tails come from the GT model (within 0.1 %) and whose
    wing, strut and jury follow the seed thesis (its wing area 1588.79 ft^2 against the GT 1478; its span
    within 0.6 %)."""
    def planforms(ac):
        out = {}
        for name, s in ac.surfaces.items():
            p = planform_properties(s.le, s.chord, s.symmetric)
            out[name.lower()] = np.array([p.span / FT, p.area / FT**2, p.aspect_ratio])
        return out

    root = read_vsp3(reference(*GT, "TBW", "OpenVSP", "tbw.vsp3"))
    imported = load_aircraft(write_import(vsp3_to_config(root), tmp_path / "vsp"))
    vsp = planforms(imported)
    for s in imported.config.surfaces:
        p = planform_properties(np.array([x.le for x in s.sections]), np.array([x.chord for x in s.sections]), s.symmetric)
        stated = stated_wing(root, s.name.replace("_", " "))
        assert p.span == pytest.approx(stated["TotalSpan"], rel=1e-6), s.name
        assert p.area == pytest.approx(stated["TotalArea"], rel=1e-6), s.name
    avl = planforms(load_aircraft(write_import(avl_to_config(read_avl(reference(*GT, "TBW", "AVL", "Tbw.avl")), "in"),
                                               tmp_path / "avl")))
    derived = planforms(load_aircraft(CONFIGS / "tbw"))
    for name, tol in (("wing", 1e-3), ("htail", 1e-3), ("vtail", 1e-3), ("jury", 2e-3)):
        assert vsp[name] == pytest.approx(avl[name], rel=tol), name
    for name in ("htail", "vtail"):
        assert derived[name] == pytest.approx(vsp[name], rel=1e-3), name
    assert derived["wing"][0] == pytest.approx(vsp["wing"][0], rel=6e-3)
    assert derived["wing"][1] == pytest.approx(1588.79, rel=1e-6) and vsp["wing"][1] == pytest.approx(1478.0, rel=1e-4)


def test_b737_vsp3_imports_and_runs(tmp_path):
    converted = vsp3_to_config(read_vsp3(reference(*GT, "B737", "OpenVSP", "b737.vsp3")))
    ac = load_aircraft(write_import(converted, tmp_path / "b737"))
    assert {s.role for s in ac.config.surfaces} >= {"wing", "htail", "vtail"}
    assert len(ac.config.bodies) == 1
    assert 0.1 < analyze(ac, alpha=2.0, mach=0.0).result.coefficients["CL"] < 1.0


def test_cst_with_openvsps_default_coefficients_is_naca_0012():
    """OpenVSP's default CST section (the CSTAirfoil constructor's coefficients, degree 7, Code-Eli's class
    exponents 0.5 and 1) is a NACA 0012 fit: Kulfan's formula here reproduces NACA 0012 within 1e-3 chord."""
    coeffs = [0.170987592880629, 0.157286894410384, 0.162311658384540, 0.143623187913493, 0.149218456400780,
              0.137218405082418, 0.140720628655908, 0.141104769355436]
    x, y = cst_coordinates(coeffs, [-c for c in coeffs])
    upper, lower = split_surfaces(x, y)
    ref_upper, _ = split_surfaces(naca("naca0012").x, naca("naca0012").y)
    xs = np.linspace(0.01, 0.99, 99)
    assert np.max(np.abs(np.interp(xs, *upper) - np.interp(xs, *ref_upper))) < 1e-3
    assert np.allclose(np.interp(xs, *upper), -np.interp(xs, *lower))
    # equal coefficients: the Bernstein sum is the coefficient, so y = A sqrt(x) (1 - x) exactly
    x, y = cst_coordinates([0.2] * 6, [-0.1] * 4)
    upper, lower = split_surfaces(x, y)
    assert np.allclose(upper[1], 0.2 * np.sqrt(upper[0]) * (1 - upper[0]), atol=1e-12)
    assert np.allclose(lower[1], -0.1 * np.sqrt(lower[0]) * (1 - lower[0]), atol=1e-12)


def test_files_that_are_not_openvsp_are_one_line_exit_2(tmp_path, capsys):
    (tmp_path / "a.vsp3").write_text("<Vsp_Geometry><Vehicle>\n<Geom>\n</Vehicle>")
    assert main(["import", str(tmp_path / "a.vsp3"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "a.vsp3" in err[0] and "line 3" in err[0] and "not well-formed XML" in err[0]
    (tmp_path / "b.vsp3").write_text("<?xml version='1.0'?><Other/>")
    assert main(["import", str(tmp_path / "b.vsp3"), "--out", str(tmp_path / "o")]) == 2
    assert "<Other>, not OpenVSP's <Vsp_Geometry>" in capsys.readouterr().err
    (tmp_path / "c.vsp3").write_text('<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaa">]><Vsp_Geometry/>')
    with pytest.raises(Vsp3FormatError, match="ENTITY"):
        read_vsp3(tmp_path / "c.vsp3")
    assert not (tmp_path / "o").exists()


def test_mutated_vsp3_files_end_in_a_named_refusal_or_a_valid_configuration(tmp_path):
    """60 seeded mutations of the GT TBW .vsp3 (elements removed, parameter values made words, zero,
    negative or huge): every import loads or is refused naming the file; no other exception."""
    import xml.etree.ElementTree as ET

    text = reference(*GT, "TBW", "OpenVSP", "tbw.vsp3").read_text()
    rng = np.random.default_rng(22)
    outcomes = {"loaded": 0, "refused": 0}
    for case in range(60):
        root = ET.fromstring(text)
        elements = list(root.iter())
        parents = {child: parent for parent in elements for child in parent}
        for _ in range(int(rng.integers(1, 4))):
            element = elements[int(rng.integers(1, len(elements)))]
            if rng.random() < 0.4 and element in parents:
                try:
                    parents[element].remove(element)
                except ValueError:
                    pass
            elif element.get("Value") is not None:
                element.set("Value", str(rng.choice(["word", "0", "-3", "1e300", "nan"])))
        path = tmp_path / f"m{case}.vsp3"
        path.write_text(ET.tostring(root, encoding="unicode"))
        try:
            load_aircraft(write_import(vsp3_to_config(read_vsp3(path)), tmp_path / f"o{case}"))
            outcomes["loaded"] += 1
        except (Vsp3FormatError, ConfigError) as exc:
            assert f"m{case}.vsp3" in str(exc) or "aircraft.yaml" in str(exc), str(exc)
            outcomes["refused"] += 1
    assert outcomes["loaded"] > 0 and outcomes["refused"] > 0


def test_file_airfoil_points_kept_in_the_model(tmp_path):
    """A FILE_AIRFOIL section (OpenVSP keeps the points in the .vsp3: UpperPnts and LowerPnts, x, y, z
    triples): the GT TBW's horizontal tail given NACA 2412's points reads back as NACA 2412 (camber within
    1e-4), and with ThickChord 0.06 half as thick about the same camber line, as OpenVSP composes it."""
    import xml.etree.ElementTree as ET

    shape = naca("naca2412")
    upper, lower = split_surfaces(shape.x, shape.y)

    def triples(x, y):
        return ", ".join(f"{a:.8f}, {b:.8f}, 0.0" for a, b in zip(x, y))

    for thick, expected in ((0.12, 0.12), (0.06, 0.06)):
        root = ET.fromstring(reference(*GT, "TBW", "OpenVSP", "tbw.vsp3").read_text())
        tail = next(g for g in root.find("Vehicle").findall("Geom") if g.findtext("ParmContainer/Name") == "Htail")
        for xsec in tail.findall("WingGeom/XSecSurf/XSec"):
            curve = xsec.find("XSec/XSecCurve")
            curve.find("XSecCurve/Type").text = "12"
            curve.find("ParmContainer/XSecCurve/ThickChord").set("Value", str(thick))
            file_airfoil = ET.SubElement(curve, "FileAirfoil")
            ET.SubElement(file_airfoil, "AirfoilName").text = "NACA 2412"
            ET.SubElement(file_airfoil, "UpperPnts").text = triples(*upper)
            ET.SubElement(file_airfoil, "LowerPnts").text = triples(*lower)
        path = tmp_path / f"t{thick}.vsp3"
        path.write_text(ET.tostring(root, encoding="unicode"))
        ac = load_aircraft(write_import(vsp3_to_config(read_vsp3(path)), tmp_path / f"o{thick}"))
        section = ac.surfaces["Htail"].airfoils[0]
        xs = np.linspace(0.02, 0.98, 49)
        points_only = Airfoil("NACA 2412 points", shape.x, shape.y)  # the camber of the points, as the import's
        assert np.allclose(section.camber_line(xs), points_only.camber_line(xs), atol=1e-4)
        top, bottom = split_surfaces(section.x, section.y)
        assert np.max(np.interp(xs, *top) - np.interp(xs, *bottom)) == pytest.approx(expected, rel=0.01)
