"""The section-polar OpenMDAO component (issue 5): values equal to the lifting line's section
polar, analytic partials checked by OpenMDAO's check_partials (finite differences), Re blending,
and the tables computed from the section shape by the viscous code.

Reference polars: XFOIL 6.99 (Debian package, 160 panels, n_crit 9) for NACA 2412, in
../shared/reference/airfoils/peer_polars (SOURCES.md there).
"""

from __future__ import annotations

import numpy as np
import openmdao.api as om
import pytest

from components.airfoil.component import SectionPolarComp, section_polar_from_tables
from components.geometry.airfoils import PolarTable

from tests.conftest import reference



def _xfoil(variant):
    data = np.genfromtxt(reference("airfoils", "peer_polars") / f"naca2412_xfoil_{variant}.csv", delimiter=",", names=True)
    columns = {"alpha": data["alpha_deg"], "cl": data["cl"], "cd": data["cd"], "cm": data["cm"]}
    return PolarTable(name=f"naca2412 {variant}", columns=columns)


def _xfoil_tables():
    """NACA 2412 XFOIL polars, n_crit 9 and 11, standing in for two Reynolds numbers."""
    return ((_xfoil("n9_single"), 2e6), (_xfoil("n11_single"), 4e6))


def _problem(**options):
    n = options.pop("num_points")
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("polar", SectionPolarComp(num_points=n, **options), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    return prob


def test_values_and_partials():
    """Values equal the lifting line's SectionPolar (1e-12); partials in alpha and Re agree with
    central finite differences to 1e-5 relative (inside the tables, off the 0.25-deg grid nodes)."""
    tables = _xfoil_tables()
    alphas = np.array([-3.1, 0.37, 4.55, 9.8, 14.2])
    reynolds = np.array([2.5e6, 3.1e6, 2.2e6, 3.7e6, 3.0e6])
    prob = _problem(num_points=len(alphas), tables=tables)
    prob.set_val("alpha", alphas, units="deg")
    prob.set_val("re", reynolds)
    prob.run_model()
    cl, cd, cm, _, _, _ = section_polar_from_tables(tables).evaluate(alphas, reynolds)
    assert prob.get_val("cl") == pytest.approx(cl, abs=1e-12)
    assert prob.get_val("cd") == pytest.approx(cd, abs=1e-12)
    assert prob.get_val("cm") == pytest.approx(cm, abs=1e-12)
    data = prob.check_partials(method="fd", form="central", out_stream=None)
    for (of, wrt), entry in data["polar"].items():
        fd = entry["J_fd"]
        analytic = entry["J_fwd"]
        scale = np.abs(fd).max() + 1e-12
        assert np.abs(analytic - fd).max() / scale < 1e-5, (of, wrt)


def test_reynolds_blend_and_clipping():
    """At a table's own Reynolds number the component returns that table's XFOIL cl at a tabulated
    angle (to the spline's round-off); midway in log Re the mean of both; outside the tables the
    nearest table, with zero Re derivative."""
    tables = _xfoil_tables()
    low, high = (t.columns for t, _ in tables)
    at4_low = float(low["cl"][low["alpha"] == 4.0][0])
    at4_high = float(high["cl"][high["alpha"] == 4.0][0])
    prob = _problem(num_points=4, tables=tables)
    prob.set_val("alpha", np.full(4, 4.0), units="deg")
    prob.set_val("re", np.array([2e6, np.sqrt(8e12), 1e6, 9e6]))
    prob.run_model()
    cl = prob.get_val("cl")
    assert cl[0] == pytest.approx(at4_low, abs=1e-9)
    assert cl[1] == pytest.approx(0.5 * (at4_low + at4_high), abs=1e-9)
    assert cl[2] == pytest.approx(at4_low, abs=1e-9)
    assert cl[3] == pytest.approx(at4_high, abs=1e-9)
    partials = prob.model.polar._polar.partials(np.full(4, 4.0), np.array([2.5e6, 3e6, 1e6, 9e6]))[2]
    assert np.all(partials[:, 2:] == 0.0) and np.all(partials[0, :2] != 0.0)


def test_tables_computed_from_the_section_shape(tmp_path, monkeypatch):
    """With `section` and `reynolds` the component computes its tables with the viscous code
    (cached): NACA 2412 (the UIUC file) at Re 3e6, n_crit 9, cl and cd at 4 deg, blended from
    tables at 1.8e6 and 4.8e6, within 0.015 and 5 % of XFOIL's at Re 3e6 (runs.json). The viscous
    code itself gives 0.6709 at 3e6 (XFOIL 0.6712), but 0.6873 and 0.6800 at the table Reynolds
    numbers (transition moves: upper x/c 0.33, 0.27, 0.22 at 1.8e6, 3e6, 4.8e6; lower 0.995 behind a
    laminar separation at 0.97, then 0.97 and 0.90): the blend's error, 0.012, is that of a log-Re
    interpolation across those shifts."""
    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path))
    coords = reference("airfoils") / "coords" / "naca2412.dat"  # the file XFOIL ran on
    prob = _problem(num_points=1, section=str(coords), reynolds=3e6, ncrit=9.0)
    prob.set_val("alpha", 4.0, units="deg")
    prob.set_val("re", 3e6)
    prob.run_model()
    xfoil = _xfoil("n9_single").columns
    i = int(np.nonzero(xfoil["alpha"] == 4.0)[0][0])
    assert prob.get_val("cl")[0] == pytest.approx(xfoil["cl"][i], abs=0.015)
    assert prob.get_val("cd")[0] == pytest.approx(xfoil["cd"][i], rel=0.05)
    assert any(tmp_path.iterdir())  # the tables were cached


def test_missing_options_are_refused():
    with pytest.raises(ValueError, match="'polar', 'tables', or 'section' with 'reynolds'"):
        _problem(num_points=1, section="naca2412")
