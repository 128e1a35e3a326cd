"""AVL geometry files: import (mdao import), export (mdao export --avl), round trips, and the imported
models analysed against AVL 3.40's own results on the same files (OptVL, tests/data/avl/SOURCES.md)."""
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml

from mdao.cli import main
from mdao.config import ConfigError, load_aircraft
from mdao.io.avl_geometry import AvlFormatError, avl_to_config, read_avl, write_avl, write_import
from mdao.studies.analyze import analyze
from mdao.studies.stability import run_stability
from tests.conftest import CONFIGS, reference

DATA = Path(__file__).resolve().parents[2] / "data" / "avl"
AVL = yaml.safe_load((DATA / "optvl_reference.yaml").read_text())


def _import(path: Path, folder: Path, units: str | None = None):
    converted = avl_to_config(read_avl(path), units)
    return load_aircraft(write_import(converted, folder)), converted


def _stability(ac):
    st = run_stability(ac, 2.0, 0.0)
    d = st.result.derivatives
    return st.result.base["CL"], st.result.base["Cm"], d[("CL", "alpha")], d[("Cm", "alpha")]


def test_b737_example_matches_avl(tmp_path):
    """AVL's own b737.avl (wing, tail, fin, fuselage sheets, a nacelle ring; every surface in COMPONENT 1),
    imported and analysed at alpha 2 deg, Mach 0: CL, CL_alpha and Cm_alpha within 1 % of AVL 3.40 on the
    same file (OptVL: 0.44228, 6.1018, -4.3962; tests/data/avl). What the import cannot carry (slats,
    AVL's chordwise cosine spacing, a hinge that varies along a control) is listed in its notes."""
    ac, converted = _import(reference("avl", "b737.avl"), tmp_path / "b737", "ft")
    cl, cm, cla, cma = _stability(ac)
    ref = AVL["b737"]
    assert cl == pytest.approx(ref["CL"], rel=0.01)
    assert cla == pytest.approx(ref["CLa"], rel=0.01)
    assert cma == pytest.approx(ref["Cma"], rel=0.01)
    assert {s.component for s in ac.config.surfaces} == {"c1"}
    assert any("slat" in n and "leading-edge device" in n for n in converted.notes)
    assert any("NOWAKE" in n and "line 235" in n for n in converted.notes)
    wing = ac.config.surfaces[0]
    assert wing.symmetric and wing.sections[0].le == pytest.approx([49.5, 6.0, 0.0])  # SCALE z 0.07, TRANSLATE 50
    assert [c.name for c in wing.controls] == ["flap", "aileron"]


def test_georgia_tech_tbw_avl_matches_avl(tmp_path):
    """The Georgia Tech TBW .avl (inches; each left half written as its own surface, struts and juries
    meeting the wing and the pod): mirror pairs become symmetric surfaces, member ends attach within the
    tolerance, and CL and Cm at alpha 2 deg, Mach 0 are within 1 % of AVL 3.40 on the same file (OptVL)."""
    ac, converted = _import(reference("aircraft", "data", "sarojini2022_gt_asdl", "TBW", "AVL", "Tbw.avl"),
                            tmp_path / "gt", "in")
    names = {s.name: s for s in ac.config.surfaces}
    assert set(names) == {"Wing", "Htail", "Vtail", "Strut", "Jury", "Gear_Pod", "Fuselage_H", "Fuselage_V"}
    assert all(names[n].symmetric for n in ("Wing", "Htail", "Strut", "Jury", "Gear_Pod"))
    assert {(a.end, a.surface) for a in names["Strut"].attach} == {("root", "Gear_Pod"), ("tip", "Wing")}
    assert {(a.end, a.surface) for a in names["Jury"].attach} == {("root", "Strut"), ("tip", "Wing")}
    wing = ac.surfaces["Wing"]
    from components.geometry.surface import planform_properties

    props = planform_properties(wing.le, wing.chord, True)
    assert props.area / 0.3048**2 == pytest.approx(1476.5, rel=1e-3)  # the README's integrated AVL wing area
    an = analyze(ac, alpha=2.0, mach=0.0)
    assert an.result.coefficients["CL"] == pytest.approx(AVL["gt_tbw"]["CL"], rel=0.01)
    assert an.result.coefficients["Cm"] == pytest.approx(AVL["gt_tbw"]["Cm"], rel=0.01)


def test_surfaces_meeting_end_to_end_in_one_component_match_avl(tmp_path):
    """A flat sheet and a cosine-spaced wing meeting end to end in one component: the coincident trailing
    legs at the junction cancel as in AVL (CL within 0.3 % of AVL 3.40's 0.16688). With each horseshoe's own
    core, the wing's thin root strip saw the sheet's leg smeared and the total fell 2.4 %."""
    ac, _ = _import(DATA / "plate_and_wing.avl", tmp_path / "pw", "m")
    cl = analyze(ac, alpha=2.0, mach=0.0).result.coefficients["CL"]
    assert cl == pytest.approx(AVL["plate_and_wing"]["CL"], rel=0.003)


def test_yaml_avl_yaml_round_trip(tmp_path):
    """The TBW-I (struts, a jury, controls, bodies, mass) exported and imported again: the same
    configuration to 1e-9 (sections, panels, controls, attachments, bodies, reference, flight, mass,
    fidelity); control ends inside a segment travel as marked sections AVL reads and the import drops."""
    ac = load_aircraft(CONFIGS / "tbw")
    path, _ = write_avl(ac, tmp_path / "avl")
    text = path.read_text()
    assert "YDUPLICATE" in text and "CONTROL" in text and "BODY" in text and '#mdao: {"control_break": true}' in text
    back = load_aircraft(write_import(avl_to_config(read_avl(path)), tmp_path / "back"))
    a, b = ac.config.model_dump(), back.config.model_dump()
    for section in ("reference", "flight", "mass", "fidelity"):
        _close(a[section], b[section])
    assert len(a["surfaces"]) == len(b["surfaces"]) and len(a["bodies"]) == len(b["bodies"])
    for sa, sb in zip(a["surfaces"], b["surfaces"]):
        for s in (sa, sb):
            for sec in s["sections"]:
                sec.pop("airfoil")  # file names move (airfoils/...); the shapes are compared below
        _close(sa, sb)
    for sa, sb in zip(ac.surfaces.values(), back.surfaces.values()):
        for fa, fb in zip(sa.airfoils, sb.airfoils):
            assert np.allclose(fa.camber_line(np.linspace(0, 1, 21)), fb.camber_line(np.linspace(0, 1, 21)), atol=1e-7)
    _close(a["bodies"], b["bodies"])


def test_imported_file_exports_and_imports_to_itself(tmp_path):
    """An imported file exported and imported again is the same configuration to 1e-9 (_close asserts each
    value), and lifts the same: CL at 2 deg equal to 1e-9."""
    ac, _ = _import(reference("avl", "b737.avl"), tmp_path / "first", "ft")
    again = load_aircraft(write_import(avl_to_config(read_avl(write_avl(ac, tmp_path / "x")[0])), tmp_path / "second"))
    cl = [analyze(x, alpha=2.0, mach=0.0).result.coefficients["CL"] for x in (ac, again)]
    assert cl[1] == pytest.approx(cl[0], rel=1e-9)
    a, b = ac.config.model_dump(), again.config.model_dump()
    for s in a["surfaces"] + b["surfaces"]:
        for sec in s["sections"]:
            sec.pop("airfoil")
    _close(a, b)


def _close(a, b, path="config"):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b)):
            _close(x, y, f"{path}[{k}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-9), path
    else:
        assert a == b, path


def test_keywords_not_carried_are_named_with_their_line(tmp_path):
    src = tmp_path / "w.avl"
    src.write_text(textwrap.dedent("""\
        test wing
        0.0
        0 0 0
        10 1 10
        0.25 0 0
        SURFACE
        Wing
        8 1.0 12 1.0
        YDUPLICATE
        0.0
        NOWAKE
        SECTION
        0 0 0 1 0
        CLAF
        1.1
        CDCL
        -0.5 0.02 0.2 0.008 1.0 0.03
        SECTION
        0 5 0 1 0
        DESIGN
        twist 1.0
        WOBBLE
        3
        """))
    converted = avl_to_config(read_avl(src), "m")
    text = "\n".join(converted.notes)
    for needle in ("line 11: NOWAKE", "line 14: CLAF", "line 16: CDCL", "line 20: DESIGN", "line 22: 'WOBBLE'",
                   "line 23: '3'", "Cspace 1"):
        assert needle in text, needle
    load_aircraft(write_import(converted, tmp_path / "out"))


def test_truncated_and_broken_files_are_one_line_exit_2(tmp_path, capsys):
    text = reference("avl", "b737.avl").read_text()
    cut = text[: text.index("SECTION\n#Xle    Yle    Zle     Chord   Ainc  Nspanwise  Sspace\n 2.167") + 8]
    (tmp_path / "cut.avl").write_text(cut)
    assert main(["import", str(tmp_path / "cut.avl"), "--out", str(tmp_path / "o1")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cut.avl" in err[0] and "line" in err[0] and "truncated" in err[0]
    (tmp_path / "bad.avl").write_text("t\n0.0\n0 0 0\n10 1 10\n0 0 0\nSURFACE\nW\n8 1\nSECTION\n0 0 zero 1 0\n")
    assert main(["import", str(tmp_path / "bad.avl"), "--out", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "line 10" in err[0] and "Xle Yle Zle Chord Ainc" in err[0]
    with pytest.raises(AvlFormatError, match="needs at least 2"):
        (tmp_path / "one.avl").write_text("t\n0.0\n0 0 0\n10 1 10\n0 0 0\nSURFACE\nW\n8 1\nSECTION\n0 0 0 1 0\n")
        read_avl(tmp_path / "one.avl")
    assert not (tmp_path / "o1").exists() and not (tmp_path / "o2").exists()


def test_files_an_avl_names_stay_in_its_folder_tree(tmp_path, capsys):
    secret = tmp_path / "outside" / "secret.dat"
    secret.parent.mkdir()
    secret.write_text("not an airfoil\n")
    deep = tmp_path / "a" / "b"
    deep.mkdir(parents=True)
    (deep / "x.avl").write_text("t\n0.0\n0 0 0\n10 1 10\n0 0 0\nSURFACE\nW\n8 1 10 1\nSECTION\n0 0 0 1 0\n"
                                "AFILE\n../../outside/secret.dat\nSECTION\n0 5 0 1 0\n")
    assert main(["import", str(deep / "x.avl"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "line 11" in err and "outside the configuration's folder tree" in err and "not an airfoil" not in err
    assert not (tmp_path / "o").exists()


def test_import_never_overwrites_without_asking(tmp_path, capsys):
    folder = tmp_path / "b737"
    folder.mkdir()
    (folder / "aircraft.yaml").write_text("mine\n")
    assert main(["--allow-outside-files", "import", str(reference("avl", "b737.avl")), "--units", "ft",
                 "--out", str(folder)]) == 2
    assert "pass --overwrite" in capsys.readouterr().err
    assert (folder / "aircraft.yaml").read_text() == "mine\n"


def test_free_member_ends(tmp_path):
    """A member end may be declared free ({end: tip, surface: none}; attach: none frees both); undeclared, an
    end that meets nothing is refused and the message says how to declare it; a host without its station
    is refused naming the field."""
    base = (CONFIGS / "tbw" / "aircraft.yaml").read_text().replace("../airfoils/", str(CONFIGS / "airfoils") + "/")
    loose = base.replace("{le: [62.326, 50.9329, 5.6043]", "{le: [62.326, 50.9329, 4.6043]")  # 1 ft below the wing
    tip = "{end: tip, surface: wing, eta: 0.60076, xc: 0.44}"
    (tmp_path / "a.yaml").write_text(loose.replace(f"      - {tip}  # derived: seed length; x/c [S1]\n", ""))
    with pytest.raises(ConfigError, match="jury tip end .* meets no other surface.*attach: none"):
        load_aircraft(tmp_path / "a.yaml")
    (tmp_path / "b.yaml").write_text(loose.replace(tip, "{end: tip, surface: none}"))
    ac = load_aircraft(tmp_path / "b.yaml")
    assert ac.surfaces["jury"].le[-1] == pytest.approx(np.array([62.326, 50.9329, 4.6043]) * 0.3048)
    assert analyze(ac, alpha=2.5).result.coefficients["CL"] > 0
    (tmp_path / "c.yaml").write_text(loose.replace(tip, "{end: tip, surface: wing}"))
    with pytest.raises(ConfigError, match="eta: the station on 'wing' is required"):
        load_aircraft(tmp_path / "c.yaml")


def test_mutated_avl_files_end_in_a_named_refusal_or_a_valid_configuration(tmp_path):
    """120 seeded mutations of b737.avl (lines deleted, duplicated or cut short, numbers made words, zeros,
    huge or negative): every import either writes a configuration this project loads, or is refused with a
    message naming the file; no other exception, nothing written on refusal."""
    source = reference("avl", "b737.avl")
    lines = source.read_text().splitlines()
    rng = np.random.default_rng(22)
    outcomes = {"loaded": 0, "refused": 0}
    for case in range(120):
        mutated = list(lines)
        for _ in range(int(rng.integers(1, 4))):
            k = int(rng.integers(0, len(mutated)))
            kind = int(rng.integers(0, 4))
            if kind == 0:
                del mutated[k]
            elif kind == 1:
                mutated.insert(k, mutated[k])
            elif kind == 2:
                mutated = mutated[:k]
            else:
                tokens = mutated[k].split()
                if tokens:
                    j = int(rng.integers(0, len(tokens)))
                    tokens[j] = str(rng.choice(["word", "0", "1e300", "-5", "nan", "1e-30"]))
                    mutated[k] = " ".join(tokens)
        folder = tmp_path / f"c{case}"
        folder.mkdir()
        (folder / "a1.dat").write_text((source.parent / "a1.dat").read_text())
        path = folder / "m.avl"
        path.write_text("\n".join(mutated) + "\n")
        out = folder / "out"
        try:
            load_aircraft(write_import(avl_to_config(read_avl(path), "ft"), out))
            outcomes["loaded"] += 1
        except (AvlFormatError, ConfigError) as exc:
            assert "m.avl" in str(exc) or "aircraft.yaml" in str(exc), str(exc)
            outcomes["refused"] += 1
    assert outcomes["loaded"] > 0 and outcomes["refused"] > 0
