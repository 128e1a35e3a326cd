"""The design structure matrix is read from the built OpenMDAO model: for every shipped configuration,
at its own fidelity, at the other aero method and with the stability stage, the couplings the
disciplines declare (mdao.dsm.Discipline.declares, in vocabulary names) are exactly the model's
connections between its disciplines, no more and no fewer; and every promoted variable of the model
is in the vocabulary with the vocabulary's units."""
import pytest

from components.vocabulary import lookup
from mdao.config import load_aircraft
from mdao.dsm import build_group, context_of, declared_couplings, matrix_of, matrix_text

from tests.conftest import CONFIGS

CASES = [(name, None) for name in ("cantilever", "sbw", "tbw", "tbw2", "p92j", "asw24")]
CASES += [("tbw", {"stability": "derivatives"}), ("p92j", {"aero": "vlm"}),
          ("asw24", {"stability": "derivatives"}), ("sbw", {"aero": "lifting_line"}),
          ("asw24", {"trim": "balance"}), ("p92j", {"trim": "balance", "aero": "vlm"}), ("tbw", {"loads": "spanwise"}),
          ("asw24", {"loads": "spanwise"})]


@pytest.mark.parametrize("name, override", CASES, ids=[f"{n}-{o}" if o else n for n, o in CASES])
def test_declared_couplings_are_the_model_connections(name, override):
    ac = load_aircraft(CONFIGS / name)
    matrix, prob = matrix_of(ac, override)
    declared = declared_couplings(context_of(ac, override), matrix.in_group)
    assert matrix.couplings == declared
    text = matrix_text(matrix)
    for (a, b), names in matrix.couplings.items():
        assert f"{a} -> {b}: {', '.join(names)}" in text
    # every promoted variable is in the vocabulary, with its units
    meta = prob.model.get_io_metadata(iotypes=("input", "output"), metadata_keys=["units"], return_rel_names=False)
    for m in meta.values():
        entry = lookup(m["prom_name"])
        if not entry.discrete:
            assert m["units"] == entry.units, m["prom_name"]


def test_absent_and_outside_stages_are_listed_not_built():
    """Trim (a coupled block) and the simulation (outside the group) appear as ABSENT until built; the
    stability and trim stages appear only when chosen, the trim as a block with the aero stage."""
    ac = load_aircraft(CONFIGS / "tbw")
    matrix, _ = matrix_of(ac)
    text = matrix_text(matrix)
    assert "trim: none [ABSENT, coupled block 'trim']" in text
    assert "simulation: six_dof [ABSENT]" in text
    assert [r.name for r in matrix.in_group] == ["flight", "geometry", "aero", "drag_buildup", "drag", "loads"]
    matrix, _ = matrix_of(ac, {"stability": "derivatives"})
    assert ("geometry", "stability") in matrix.couplings
    matrix, prob = matrix_of(ac, {"trim": "balance"})
    assert "trim: balance [built, coupled block 'trim']" in matrix_text(matrix)
    assert ("trim", "aero") in matrix.couplings and ("aero", "trim") in matrix.couplings
    assert prob.model.trim_block.nonlinear_solver.__class__.__name__ == "NewtonSolver"


def test_kt_is_refused_in_the_group_not_replaced():
    """The group's VLM has partials for Prandtl-Glauert only: asking for Karman-Tsien there is an
    error naming the alternatives (it used to run pg silently)."""
    ac = load_aircraft(CONFIGS / "tbw")
    with pytest.raises(ValueError, match="compressibility 'kt' has no partials"):
        matrix_of(ac, {"aero": {"compressibility": "kt"}})


GROUP_CASES = [(name, None) for name in ("cantilever", "sbw", "tbw", "tbw2", "p92j", "asw24")]
GROUP_CASES += [("p92j", "vlm"), ("asw24", "vlm")]


@pytest.mark.parametrize("name, method", GROUP_CASES, ids=[f"{n}-{m}" if m else n for n, m in GROUP_CASES])
def test_the_group_gives_the_cli_numbers(name, method):
    """Issue 19: the OpenMDAO group and `mdao analyze` are one model. At the configuration's flight state
    (from its YAML) and alpha 2.5 deg, every coefficient agrees to 1e-10. (The meshes once differed by up
    to 0.95 m on the TBW wing: a section break rounded to 12 digits fell short of its node, and the
    geometry component laid the strips out from the wrong knot.)"""
    import openmdao.api as om

    from mdao.studies.analyze import analyze

    ac = load_aircraft(CONFIGS / name)
    prob = om.Problem(build_group(ac, {"aero": method} if method else None), reports=False)
    prob.setup()
    prob.set_val("flight:alpha", 2.5, units="deg")
    prob.run_model()
    cli = analyze(ac, alpha=2.5, fidelity=method).result.coefficients
    for k in ("CL", "CD", "CDi", "CY", "Cl", "Cm", "Cn"):
        assert prob.get_val(f"aero:{k}")[0] == pytest.approx(cli[k], rel=1e-10, abs=1e-12), k
    f = ac.si.flight
    if f.altitude is None:
        assert prob.get_val("flight:dynamic_pressure", units="Pa")[0] == pytest.approx(0.5 * f.density * f.speed**2)
