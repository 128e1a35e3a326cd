"""The six aircraft load, and their derived planform matches the seed thesis figures.

Seed figures (Sarode, Virginia Tech thesis, as given in issue 2 and in
../shared/reference/aircraft/{tbw1,tbw2,sbw,cantilever}_transport.yaml, status project_seed):
main wing span 169.62 ft, AR 18.11, area 1588.79 ft^2, root chord 11.16 ft, taper 0.354;
TBW-II span 189.62 ft, AR 20.24, area 1776.125 ft^2; strut span 104.85 ft, area 448.09 ft^2,
AR 24.54 (TBW-II 116.93 ft, 499.64 ft^2, AR 27.36); jury span 27 ft, area 72.23 ft^2
(TBW-II 31.53 ft, 82.40 ft^2, AR 12.07). ASW-24: span 15 m, AR 22.5 [seed], area 10 m^2 [XCSoar].
Tolerance 0.5 % (issue 2, "Done when").
"""
import pytest

from components.geometry.surface import planform_properties
from mdao.config import load_aircraft
from mdao.config.loader import FT

from tests.conftest import CONFIGS

ALL = ["cantilever", "sbw", "tbw", "tbw2", "p92j", "asw24"]
TOL = 0.005

SEED = {
    "cantilever": {"wing": dict(span=169.62, area=1588.79, aspect_ratio=18.11, root=11.16, taper=0.354)},
    "sbw": {"wing": dict(span=169.62, area=1588.79, aspect_ratio=18.11, root=11.16, taper=0.354),
            "strut": dict(span=104.85, area=448.09, aspect_ratio=24.54)},
    "tbw": {"wing": dict(span=169.62, area=1588.79, aspect_ratio=18.11, root=11.16, taper=0.354),
            "strut": dict(span=104.85, area=448.09, aspect_ratio=24.54),
            "jury": dict(span=27.0, area=72.23)},
    "tbw2": {"wing": dict(span=189.62, area=1776.125, aspect_ratio=20.24),
             "strut": dict(span=116.93, area=499.64, aspect_ratio=27.36),
             "jury": dict(span=31.53, area=82.40, aspect_ratio=12.07)},
    "asw24": {"wing": dict(span=15.0 / FT, area=10.0 / FT**2, aspect_ratio=22.5)},
}


@pytest.mark.parametrize("name", ALL)
def test_config_loads(name):
    ac = load_aircraft(CONFIGS / name)
    assert ac.name == name
    assert "wing" in ac.surfaces


@pytest.mark.parametrize("name", sorted(SEED))
def test_derived_planform_matches_seed(name):
    ac = load_aircraft(CONFIGS / name)
    for surface, expected in SEED[name].items():
        geom = ac.surfaces[surface]
        p = planform_properties(geom.le, geom.chord, geom.symmetric)
        got = dict(span=p.span / FT, area=p.area / FT**2, aspect_ratio=p.aspect_ratio,
                   root=geom.chord[0] / FT, taper=p.taper)
        for key, value in expected.items():
            assert got[key] == pytest.approx(value, rel=TOL), f"{name}.{surface}.{key}"


def test_jury_aspect_ratio_is_seed_span_squared_over_area():
    """The seed quotes AR 10.58 for the TBW-I jury, but its own span and area give 27^2/72.23 = 10.09;
    the config keeps span and area (two seed figures) and so must show 10.09."""
    ac = load_aircraft(CONFIGS / "tbw")
    jury = ac.surfaces["jury"]
    p = planform_properties(jury.le, jury.chord, jury.symmetric)
    assert p.aspect_ratio == pytest.approx(27.0**2 / 72.23, rel=1e-3)


def test_members_end_on_their_hosts():
    """After loading, an attached strut/jury end lies exactly on the host point (eta, x/c)."""
    from components.geometry.surface import point_on_surface

    ac = load_aircraft(CONFIGS / "tbw")
    for member in ("strut", "jury"):
        geom = ac.surfaces[member]
        for spec in geom.attach:
            host = ac.surfaces[spec.host]
            target = point_on_surface(host.le, host.chord, spec.eta, spec.xc)
            end = geom.le[0] if spec.end == "root" else geom.le[-1]
            assert end == pytest.approx(target, abs=1e-12)


def test_si_conversion_of_feet_and_slugs():
    ac = load_aircraft(CONFIGS / "tbw")
    assert ac.si.reference.area == pytest.approx(1588.79 * 0.3048**2, rel=1e-12)
    assert ac.si.mass.mass == pytest.approx(4662.15 * 14.593902937, rel=1e-9)
    # slug/ft^3 -> kg/m^3: 515.3788
    assert ac.si.flight.density == pytest.approx(0.0006 * 515.378818, rel=1e-6)


def test_an_edited_polar_table_is_read_again(tmp_path):
    """The loader's in-process cache of section files is keyed by their modification time and size:
    a polar table edited between two loads in one process is read again, not served stale."""
    from mdao.config import load_aircraft

    table = tmp_path / "polar.csv"
    table.write_text("alpha,cl,cd,cm\n-5,-0.4,0.01,0\n0,0.1,0.008,0\n5,0.6,0.01,0\n10,1.0,0.02,0\n")
    source = (CONFIGS.parent / "tests" / "data" / "minimal_valid.yaml").read_text()
    (tmp_path / "a.yaml").write_text(source.replace("airfoil: naca0012", f"airfoil: {table}"))
    first = load_aircraft(tmp_path / "a.yaml").surfaces["wing"].airfoils[0]
    table.write_text("alpha,cl,cd,cm\n-5,-0.3,0.01,0\n0,0.2,0.008,0\n5,0.7,0.01,0\n10,1.1,0.02,0\n12,1.2,0.03,0\n")
    second = load_aircraft(tmp_path / "a.yaml").surfaces["wing"].airfoils[0]
    assert first.columns["cl"][1] == 0.1 and second.columns["cl"][1] == 0.2
