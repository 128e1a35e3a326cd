"""VSPAERO's .polar and .lod files from the lattice (mdao/io/vspaero.py): round trips through readers that
follow OpenVSP 3.50.5's VSPAEROMgr (tables found by their 48 and 62 columns), and the physics they carry."""
import numpy as np
import pytest

from mdao.cli import main
from mdao.config import load_aircraft
from mdao.io.vspaero import LOAD_COLUMNS, POLAR_COLUMNS, lod_text, polar_row, polar_text, read_lod, read_polar
from mdao.studies.analyze import analyze
from tests.conftest import CONFIGS

FT = 0.3048


@pytest.fixture(scope="module")
def tbw():
    ac = load_aircraft(CONFIGS / "tbw")
    return ac, analyze(ac, alpha=2.5)


def test_polar_round_trip_and_its_wake_columns(tbw):
    """Every column parses back to 1e-9. The wake (Trefftz-plane) lift, each strip's circulation on its
    trailing edge in the free stream, equals the near-field lift within 0.2 % on the TBW-I; CDiw is the
    Trefftz drag, CDo the build-up's parts; the lift comes through VSPAERO's own axis formula."""
    ac, an = tbw
    row = polar_row(an, 1.5e7)
    parsed = read_polar(polar_text(ac, [row, row]))
    assert len(parsed) == 2 and list(parsed[0]) == POLAR_COLUMNS
    for k in POLAR_COLUMNS:
        assert parsed[1][k] == pytest.approx(row[k], rel=1e-9, abs=1e-9), k
    c = an.result.coefficients
    assert row["CLtot"] == pytest.approx(c["CL"], rel=1e-12)
    assert row["CLiw"] == pytest.approx(c["CL"], rel=2e-3)
    assert row["CDiw"] == pytest.approx(c["CDi"], rel=1e-12) and row["CDo"] == pytest.approx(c["CD"] - c["CDi"])
    a = np.radians(2.5)
    assert -row["CFxtot"] * np.sin(a) + row["CFztot"] * np.cos(a) == pytest.approx(row["CLtot"], abs=1e-12)


def test_lod_round_trip_and_strip_sum(tbw):
    """The loads file has the case header and one 62-column table per surface; values parse back to 1e-9,
    and the strips' lift, summed over their areas, is the surfaces' lift (CL without the body plates)."""
    ac, an = tbw
    text = lod_text(an)
    header, tables = read_lod(text)
    assert header["Sref_"] == pytest.approx(1588.79) and header["AoA_"] == pytest.approx(2.5)
    lat = an.system.lattice
    sheets = [n for k, n in enumerate(lat.surfaces) if lat.roles[k] != "body"]
    assert len(tables) == len(sheets) and list(tables[0][0]) == LOAD_COLUMNS
    wing = tables[0]
    assert wing[-1]["SoverB"] == pytest.approx(1.0) and all(r["V/Vref"] == 1.0 for r in wing)
    total = sum(r["Cl"] * r["dArea"] for t in tables for r in t) / 1588.79
    surfaces = sum(v for k, v in an.result.surface_CL.items() if k in sheets)
    assert total == pytest.approx(surfaces, rel=2e-3)


def test_cli_writes_them_beside_the_stab_and_for_a_sweep(tmp_path, capsys):
    assert main(["stability", str(CONFIGS / "tbw"), "--alpha", "2.5", "--mach", "0.7", "--out", str(tmp_path)]) == 0
    assert {p.suffix for p in tmp_path.iterdir()} >= {".stab", ".st", ".polar", ".lod"}
    from mdao.io.stab import read_stab

    base = read_stab(next(tmp_path.glob("*.stab")).read_text()).cases["Base_Aero"]
    polar = read_polar(next(tmp_path.glob("*.polar")).read_text())[0]
    assert polar["CLtot"] == pytest.approx(base["CL"], abs=1e-9) and polar["CMytot"] == pytest.approx(base["CMy"], abs=1e-9)
    target = tmp_path / "sweep.polar"
    assert main(["sweep", str(CONFIGS / "tbw"), "--alpha", "0", "4", "1", "--polar", str(target)]) == 0
    rows = read_polar(target.read_text())
    assert [r["AoA"] for r in rows] == [0, 1, 2, 3, 4]
    assert np.all(np.diff([r["CLtot"] for r in rows]) > 0)
    capsys.readouterr()
    assert main(["sweep", str(CONFIGS / "asw24"), "--alpha", "0", "4", "2", "--polar", str(target)]) == 2
    assert "--fidelity vlm" in capsys.readouterr().err
